//! Evaluates the paper design many times (for profilers).
//! `cargo run --release -p suspension --example hot_loop -- 20000`
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    let model = suspension::FrequencyModel::paper().expect("paper model");
    let d = suspension::Design::paper();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += model
            .evaluate(std::hint::black_box(&d))
            .expect("evaluates")
            .hvrs
            .power_total;
    }
    println!("{acc}");
}

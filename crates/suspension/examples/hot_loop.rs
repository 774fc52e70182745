//! Evaluates the paper design many times, for profilers:
//! `cargo run --release -p suspension --example hot_loop -- 20000 [setup|lean]`
//! (`setup` times only the per-design set-up of the fast path, `lean` the
//! metrics a search needs: no averages).
fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let mode = args.next();
    let setup_only = mode.as_deref() == Some("setup");
    let needs = if mode.as_deref() == Some("lean") {
        suspension::frequency::fast::Needs {
            means: false,
            blend: true,
            traditional: true,
            comfort: false,
        }
    } else {
        suspension::frequency::fast::Needs::ALL
    };
    let model = suspension::FrequencyModel::paper().expect("paper model");
    let d = suspension::Design::paper();
    let mut acc = 0.0;
    for _ in 0..n {
        if setup_only {
            let (t, h) = model.networks(std::hint::black_box(&d)).expect("networks");
            let (st, sh) = (
                suspension::frequency::TransferSet::new(&t),
                suspension::frequency::TransferSet::new(&h),
            );
            acc += st.determinant.coeff(0) + sh.determinant.coeff(0);
        } else {
            acc += model
                .evaluate_with(std::hint::black_box(&d), needs)
                .expect("evaluates")
                .hvrs
                .power_total;
        }
    }
    println!("{acc}");
}

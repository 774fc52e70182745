use suspension::frequency::TransferSet;
use suspension::frequency::fast::{Needs, pair_sums, pair_sums_portable};
fn main() {
    let model = suspension::FrequencyModel::paper().unwrap();
    let d = suspension::Design::paper();
    let (t, h) = model.networks(&d).unwrap();
    let (st, sh) = (TransferSet::new(&t), TransferSet::new(&h));
    for (name, needs) in [
        (
            "lean",
            Needs {
                means: false,
                blend: true,
                traditional: true,
                comfort: false,
            },
        ),
        (
            "nothing",
            Needs {
                means: false,
                blend: false,
                traditional: true,
                comfort: false,
            },
        ),
        ("all", Needs::ALL),
    ] {
        for portable in [false, true] {
            let f = if portable {
                pair_sums_portable
            } else {
                pair_sums
            };
            let n = 20000;
            let start = std::time::Instant::now();
            let mut acc = 0.0;
            for _ in 0..n {
                let s = f(
                    std::hint::black_box(&st),
                    &sh,
                    model.grid(),
                    model.blend(),
                    model.mh(&d),
                    needs,
                );
                acc += s.blended.squares[suspension::OutputKind::Deflection];
            }
            println!(
                "{name} portable={portable}: {:.2} µs ({acc:e})",
                start.elapsed().as_secs_f64() / n as f64 * 1e6
            );
        }
    }
}

//! A driver for instruction counts of the frequency kernel
//! (`valgrind --tool=callgrind`): evaluates the paper design `n` times in
//! one of the modes below. Per evaluation = (count at 2n − count at n)/n.
//!
//! `cargo run --release -p suspension --example kernel_count -- MODE N`, MODE one of
//! `search` (compiled path, what a search of the HVRS asks), `all` (compiled,
//! every metric), `search-sets` and `all-sets` (the generic TransferSet path),
//! `setup` (the compiled set-up of both networks alone), `portable` (the
//! set-up and the compiled kernel built for the baseline instruction set,
//! a search's needs).

use std::hint::black_box;
use suspension::frequency::compiled::QuarterCar;
use suspension::frequency::fast::Needs;
use suspension::{Design, FrequencyModel};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("search", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let model = match FrequencyModel::paper() {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let d = Design::paper();
    let search = Needs {
        means: false,
        blend: true,
        traditional: false,
        comfort: false,
    };
    let car = QuarterCar::new(model.vehicle());
    let e = d.physical(model.design_vehicle());
    let mut acc = 0.0;
    for _ in 0..n {
        let d = black_box(&d);
        acc += match mode {
            "search" => model.evaluate_with(d, search).map(|m| m.hvrs.accel_rms),
            "all" => model.evaluate(d).map(|m| m.hvrs.accel_rms),
            "search-sets" => model
                .evaluate_with_sets(d, search)
                .map(|m| m.hvrs.accel_rms),
            "all-sets" => model
                .evaluate_with_sets(d, Needs::ALL)
                .map(|m| m.hvrs.accel_rms),
            "setup" => {
                let (t, h) = car.setup(black_box(&e));
                Ok(black_box(t).re[0] + black_box(h).re[0])
            }
            "portable" => {
                let (t, h) = car.setup(black_box(&e));
                let s = suspension::frequency::compiled::pair_sums_portable(
                    &t,
                    &h,
                    model.grid(),
                    model.blend(),
                    model.mh(d),
                    search,
                );
                Ok(s.hvrs.squares[suspension::OutputKind::Deflection])
            }
            other => panic!("unknown mode {other}"),
        }
        .unwrap_or(f64::NAN);
    }
    println!("{mode} {n}: {acc}");
}

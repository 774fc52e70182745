//! The hot path of the tool: one design in the frequency domain, both
//! configurations, every metric and the blend on the paper's 1000-point grid.
//! The complex-solve reference path is the baseline measured in the same run.
//!
//! `cargo bench -p suspension --bench frequency` (or `just bench`).

use divan::{Bencher, black_box};
use suspension::samples::random_designs;
use suspension::{Design, FrequencyModel, Network, Road, WhiteNoiseResponse};

fn main() {
    divan::main();
}

/// Fast path (compiled closed forms), paper design (velocity blend), every metric.
#[divan::bench]
fn fast_paper_design(b: Bencher) {
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    b.bench(|| model.evaluate(black_box(&d)).unwrap());
}

/// Baseline: the previous fast path (TransferSet per design, the moments
/// kernel of `fast`), paper design, every metric.
#[divan::bench]
fn previous_paper_design(b: Bencher) {
    use suspension::frequency::fast::Needs;
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    b.bench(|| model.evaluate_with_sets(black_box(&d), Needs::ALL).unwrap());
}

/// Fast path over 64 random designs within the study bounds (per design).
#[divan::bench]
fn fast_random_designs(b: Bencher) {
    let model = FrequencyModel::paper().unwrap();
    let designs = random_designs(64, 1);
    b.counter(divan::counter::ItemsCount::new(designs.len()))
        .bench(|| {
            for d in &designs {
                black_box(model.evaluate(black_box(d)).unwrap());
            }
        });
}

/// Baseline: complex LU solve per frequency (nalgebra), same metrics.
#[divan::bench(sample_count = 20)]
fn reference_paper_design(b: Bencher) {
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    b.bench(|| model.evaluate_reference(black_box(&d)).unwrap());
}

/// Exact infinite-band covariance of both networks of one design (Lyapunov).
#[divan::bench]
fn lyapunov_both_networks(b: Bencher) {
    let model = FrequencyModel::paper().unwrap();
    let (trad, hvrs) = model.networks(&Design::paper()).unwrap();
    let gv = Road::paper().velocity_psd();
    b.bench(|| {
        let t = WhiteNoiseResponse::new(black_box(&trad), gv).unwrap();
        let h = WhiteNoiseResponse::new(black_box(&hvrs), gv).unwrap();
        (
            t.damper_power(0).unwrap(),
            h.damper_power(0).unwrap(),
            h.damper_power(1).unwrap(),
        )
    });
}

/// Exact infinite-band covariance of the HVRS network alone.
#[divan::bench]
fn lyapunov_hvrs(b: Bencher) {
    let v = suspension::Vehicle::paper();
    let net = Network::hvrs(&v, &Design::paper().physical(&v)).unwrap();
    let gv = Road::paper().velocity_psd();
    b.bench(|| WhiteNoiseResponse::new(black_box(&net), gv).unwrap());
}

/// Building the polynomial transfer functions of both networks (per design set-up).
#[divan::bench]
fn transfer_sets(b: Bencher) {
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    b.bench(|| {
        let (t, h) = model.networks(black_box(&d)).unwrap();
        (
            suspension::frequency::TransferSet::new(&t),
            suspension::frequency::TransferSet::new(&h),
        )
    });
}

/// The compiled set-up alone: both networks' closed-form coefficients of
/// one design (what replaces `transfer_sets` on the fast path).
#[divan::bench]
fn compiled_setup(b: Bencher) {
    use suspension::frequency::compiled::QuarterCar;
    let model = FrequencyModel::paper().unwrap();
    let car = QuarterCar::new(model.vehicle());
    let e = Design::paper().physical(model.design_vehicle());
    b.bench(|| car.setup(black_box(&e)));
}

/// The compiled kernel alone (set-up outside the timing), dispatched and
/// portable, every metric (`all`) or what a search of the HVRS asks
/// (`search`: the blend, no averages, the traditional car only where the
/// blend mixes it in).
#[divan::bench(args = ["all dispatched", "all portable", "search dispatched", "search portable"])]
fn compiled_kernel_only(b: Bencher, which: &str) {
    use suspension::frequency::compiled::{QuarterCar, pair_sums, pair_sums_portable};
    use suspension::frequency::fast::Needs;
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let (t, h) = QuarterCar::new(model.vehicle()).setup(&d.physical(model.design_vehicle()));
    let needs = if which.starts_with("search") {
        Needs {
            means: false,
            blend: true,
            traditional: false,
            comfort: false,
        }
    } else {
        Needs::ALL
    };
    let f = if which.ends_with("portable") {
        pair_sums_portable
    } else {
        pair_sums
    };
    let (grid, blend, mh) = (model.grid(), model.blend(), model.mh(&d));
    b.bench(|| f(black_box(&t), black_box(&h), grid, blend, mh, needs));
}

/// The band-sum kernel alone (transfer functions built outside the timing):
/// the moments kernel dispatched (AVX-512 or AVX2 where present) and
/// portable, with everything (`all`: blend and averages) or only what a
/// search needs (`lean`: the blend, no averages), beside the previous kernel
/// (every output at every frequency) measured in the same run.
#[divan::bench(args = ["all dispatched", "all portable", "lean dispatched", "lean portable", "previous dispatched", "previous portable"])]
fn kernel_only(b: Bencher, which: &str) {
    use suspension::frequency::baseline;
    use suspension::frequency::fast::{Needs, pair_sums, pair_sums_portable};
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let (t, h) = model.networks(&d).unwrap();
    let (st, sh) = (
        suspension::frequency::TransferSet::new(&t),
        suspension::frequency::TransferSet::new(&h),
    );
    let needs = if which.starts_with("lean") {
        Needs {
            means: false,
            blend: true,
            traditional: true,
            comfort: false,
        }
    } else {
        Needs::ALL
    };
    let portable = which.ends_with("portable");
    let (grid, blend, mh) = (model.grid(), model.blend(), model.mh(&d));
    if which.starts_with("previous") {
        let f = if portable {
            baseline::pair_sums_portable
        } else {
            baseline::pair_sums
        };
        b.bench(|| f(black_box(&st), black_box(&sh), grid, blend, mh));
    } else {
        let f = if portable {
            pair_sums_portable
        } else {
            pair_sums
        };
        b.bench(|| f(black_box(&st), black_box(&sh), grid, blend, mh, needs));
    }
}

/// One design as a search of the HVRS evaluates it (compiled path): no
/// averages, and the traditional car only at the frequencies where the
/// blend mixes it in.
#[divan::bench]
fn fast_paper_design_search(b: Bencher) {
    use suspension::frequency::fast::Needs;
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let needs = Needs {
        means: false,
        blend: true,
        traditional: false,
        comfort: false,
    };
    b.bench(|| model.evaluate_with(black_box(&d), needs).unwrap());
}

/// Baseline: [`fast_paper_design_search`]'s work by the previous fast path
/// (TransferSet, the traditional car's set built on demand).
#[divan::bench]
fn previous_paper_design_search(b: Bencher) {
    use suspension::frequency::fast::Needs;
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let needs = Needs {
        means: false,
        blend: true,
        traditional: false,
        comfort: false,
    };
    b.bench(|| model.evaluate_with_sets(black_box(&d), needs).unwrap());
}

/// One design, the metrics a search needs (no averages), fast path.
#[divan::bench]
fn fast_paper_design_lean(b: Bencher) {
    use suspension::frequency::fast::Needs;
    let model = FrequencyModel::paper().unwrap();
    let d = Design::paper();
    let needs = Needs {
        means: false,
        blend: true,
        traditional: true,
        comfort: false,
    };
    b.bench(|| model.evaluate_with(black_box(&d), needs).unwrap());
}

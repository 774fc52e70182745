//! The search engine on standard constrained test problems it was not
//! written for: the hypervolume of each found front within 1 % of the
//! analytic front's (same reference point). The analytic hypervolume is that
//! of 200 000 points on the known front (its own staircase error < 1e-5).

use optimize::search::benchmarks::{Benchmark, Bnh, Osy, Tnk};
use optimize::search::{Silent, front, pareto};

fn ratio<B: Benchmark>(b: &B) -> f64 {
    let settings = pareto::Settings {
        samples: 4096,
        points: 100,
        ..pareto::Settings::default()
    };
    let run = pareto::run(b, &settings, &Silent).expect("a benchmark has two objectives");
    assert!(run.front.iter().all(|p| p.feasible()), "{}", b.name());
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    front::hypervolume(&objs, &b.reference()) / b.analytic_hypervolume()
}

#[test]
fn bnh_within_one_percent() {
    let r = ratio(&Bnh);
    assert!((r - 1.0).abs() < 0.01, "BNH hypervolume ratio {r}");
}

#[test]
fn osy_within_one_percent() {
    let r = ratio(&Osy);
    assert!((r - 1.0).abs() < 0.01, "OSY hypervolume ratio {r}");
}

#[test]
fn tnk_within_one_percent() {
    let r = ratio(&Tnk);
    assert!((r - 1.0).abs() < 0.01, "TNK hypervolume ratio {r}");
}

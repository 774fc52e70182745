//! The search engine on standard constrained two-objective test problems
//! with analytic fronts (BNH, TNK, OSY): each front's hypervolume beside the
//! analytic front's, the point count and the evaluations.
//!
//! `cargo run --release -p optimize --example benchmarks`

use optimize::search::benchmarks::{Benchmark, Bnh, Osy, Tnk};
use optimize::search::{Silent, front, pareto};

fn report<B: Benchmark>(b: &B, settings: &pareto::Settings) {
    let started = std::time::Instant::now();
    let run = pareto::run(b, settings, &Silent).expect("a benchmark has two objectives");
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    let hv = front::hypervolume(&objs, &b.reference());
    let exact = b.analytic_hypervolume();
    println!(
        "{:<4} hypervolume {:>12.6} analytic {:>12.6} ratio {:.5}  {:>4} points  {:>7} evaluations  {:.2} s",
        b.name(),
        hv,
        exact,
        hv / exact,
        run.front.len(),
        run.evaluations,
        started.elapsed().as_secs_f64()
    );
}

fn main() {
    let settings = pareto::Settings {
        samples: 4096,
        points: std::env::args()
            .nth(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or(100),
        ..pareto::Settings::default()
    };
    println!(
        "pareto engine, {} Sobol samples, {} points, seed {}; reference points BNH (140, 55), TNK (1.2, 1.2), OSY (0, 80)",
        settings.samples, settings.points, settings.seed
    );
    report(&Bnh, &settings);
    report(&Tnk, &settings);
    report(&Osy, &settings);
}

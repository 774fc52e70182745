//! The search engine on standard test problems with analytic fronts (see
//! `pareto_search::benchmarks`): two objectives BNH, TNK, OSY, SRN,
//! CONSTR, ZDT1, Kursawe; three DTLZ2-3 and C2-DTLZ2; four DTLZ2-4. One row
//! per problem: objectives, the found front's hypervolume beside the
//! analytic front's (same reference point), their ratio, the point count,
//! the evaluations and the wall time (the engine's run only). A run the
//! engine refuses (a typed `pareto::Error`) is reported as failed.
//!
//! `cargo run --release -p optimize --example benchmarks -- [--seed N]
//! [--points N] [--json]`: `--json` prints one JSON object per line
//! (problem, objectives, seed, hv, analytic_hv, ratio, reference, points,
//! evaluations, seconds; hv, ratio, points and evaluations null and
//! "failed": true for a run the engine refused).

use pareto_search::benchmarks::{
    Benchmark, Bnh, C2Dtlz2, Constr, Dtlz2, Kursawe, Osy, Srn, Tnk, Zdt1,
};
use pareto_search::{Silent, front, pareto};
use serde_json::json;

struct Options {
    seed: u64,
    points: usize,
    json: bool,
}

fn report<B: Benchmark>(b: &B, options: &Options) {
    let settings = pareto::Settings {
        samples: 4096,
        points: options.points,
        seed: options.seed,
        ..pareto::Settings::default()
    };
    let exact = b.analytic_hypervolume();
    let reference = b.reference();
    let started = std::time::Instant::now();
    let run = pareto::run(b, &settings, &Silent);
    let seconds = started.elapsed().as_secs_f64();
    let found = run.ok().map(|run| {
        let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
        let feasible = run.front.iter().all(|p| p.feasible());
        (
            front::hypervolume(&objs, &reference),
            run.front.len(),
            run.evaluations,
            feasible,
        )
    });
    if options.json {
        let line = match found {
            Some((hv, points, evaluations, feasible)) => json!({
                "problem": b.name(), "objectives": b.objectives(), "seed": options.seed,
                "hv": hv, "analytic_hv": exact, "ratio": hv / exact, "reference": reference,
                "points": points, "evaluations": evaluations, "feasible": feasible,
                "seconds": seconds,
            }),
            None => json!({
                "problem": b.name(), "objectives": b.objectives(), "seed": options.seed,
                "hv": null, "analytic_hv": exact, "ratio": null, "reference": reference,
                "points": null, "evaluations": null, "failed": true, "seconds": seconds,
            }),
        };
        println!("{line}");
    } else {
        match found {
            Some((hv, points, evaluations, feasible)) => println!(
                "{:<9} {:>2} {:>14.6} {:>14.6} {:>8.5} {:>6} {:>9} {:>8.2}{}",
                b.name(),
                b.objectives(),
                hv,
                exact,
                hv / exact,
                points,
                evaluations,
                seconds,
                if feasible {
                    ""
                } else {
                    "  (infeasible points!)"
                }
            ),
            None => println!(
                "{:<9} {:>2} {:>14} {:>14.6} {:>8} {:>6} {:>9} {:>8.2}",
                b.name(),
                b.objectives(),
                "failed",
                exact,
                "-",
                "-",
                "-",
                seconds
            ),
        }
    }
}

fn main() {
    let mut options = Options {
        seed: 1,
        points: 100,
        json: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--json" => options.json = true,
            "--seed" | "--points" => {
                let Some(v) = args.next().and_then(|v| v.parse::<u64>().ok()) else {
                    eprintln!("{a} needs a non-negative integer");
                    std::process::exit(2);
                };
                if a == "--seed" {
                    options.seed = v;
                } else {
                    options.points = v as usize;
                }
            }
            other => {
                eprintln!("unknown argument {other}: [--seed N] [--points N] [--json]");
                std::process::exit(2);
            }
        }
    }
    if !options.json {
        println!(
            "pareto engine, 4096 Sobol samples, {} points, seed {}",
            options.points, options.seed
        );
        println!(
            "{:<9} {:>2} {:>14} {:>14} {:>8} {:>6} {:>9} {:>8}",
            "problem", "k", "hypervolume", "analytic", "ratio", "points", "evals", "seconds"
        );
    }
    report(&Bnh, &options);
    report(&Tnk, &options);
    report(&Osy, &options);
    report(&Srn, &options);
    report(&Constr, &options);
    report(&Zdt1, &options);
    report(&Kursawe, &options);
    report(&Dtlz2::<3>, &options);
    report(&C2Dtlz2, &options);
    report(&Dtlz2::<4>, &options);
}

//! moors' NSGA-II beside the project's search, on the same evaluator.
//!
//! ```text
//! cargo run --release --manifest-path peers/moors/Cargo.toml -- studies/pareto.json [seeds]
//! ```
//!
//! For each seed (default 1–5) it runs the study with `optimize` (as the
//! binary would, verification included) and moors' NSGA-II (population 100,
//! 200 generations: about 20 000 evaluations, SBX η = 15, Gaussian mutation,
//! single-threaded as moors is) on the study's own `SuspensionProblem`, then
//! prints each front's hypervolume as a fraction of the best front known (the
//! non-dominated union of every run), its size and the wall time.

use anyhow::{Context, Result, bail};
use moors::{
    algorithms::Nsga2Builder,
    duplicates::CloseDuplicatesCleaner,
    operators::{GaussianMutation, RandomSamplingFloat, SimulatedBinaryCrossover},
};
use ndarray::{Array1, Array2};
use optimize::kinds::pareto::Pareto;
use pareto_search::Problem;
use pareto_search::front::{dominates, hypervolume};
use optimize::{RunOptions, run};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

/// Objectives and constraint values of one design.
type Values = (Vec<f64>, Vec<f64>);

/// Objectives and constraints of one design, cached by its genes' bits
/// (moors calls the fitness and the constraints separately, on parents and
/// offspring alike).
struct Cached<'a> {
    problem: &'a optimize::problem::SuspensionProblem,
    bounds: Vec<(f64, f64)>,
    constraints: usize,
    cache: Mutex<HashMap<Vec<u64>, Values>>,
}

impl Cached<'_> {
    fn get(&self, genes: &[f64]) -> Values {
        let key: Vec<u64> = genes.iter().map(|g| g.to_bits()).collect();
        if let Some(v) = self.cache.lock().expect("cache").get(&key) {
            return v.clone();
        }
        let x: Vec<f64> = genes
            .iter()
            .zip(&self.bounds)
            .map(|(g, (lo, hi))| lo + g.clamp(0.0, 1.0) * (hi - lo))
            .collect();
        let v = match self.problem.evaluate(&x) {
            Ok(e) => (e.objectives, e.constraints),
            // A design the model rejects: far worse than any and infeasible.
            Err(_) => (
                vec![1e30; self.problem.objectives()],
                vec![1e30; self.constraints],
            ),
        };
        self.cache.lock().expect("cache").insert(key, v.clone());
        v
    }

    fn evaluations(&self) -> usize {
        self.cache.lock().expect("cache").len()
    }
}

fn nondominated(points: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for p in &points {
        if !points.iter().any(|q| dominates(q, p)) && !out.contains(p) {
            out.push(p.clone());
        }
    }
    out
}

struct RunResult {
    name: &'static str,
    seed: u64,
    front: Vec<Vec<f64>>,
    evaluations: usize,
    wall_s: f64,
}

fn ours(text: &str, path: &Path, seed: u64) -> Result<RunResult> {
    let study = optimize::kinds::parse(text, path)?;
    let t = Instant::now();
    let outcome = run(
        study.as_ref(),
        text,
        path,
        RunOptions {
            quiet: true,
            seed: Some(seed),
            csv: false,
            shard: None,
        },
    )?;
    let wall_s = t.elapsed().as_secs_f64();
    let json = outcome.json();
    let names: Vec<String> = json["objectives"]
        .as_array()
        .context("objectives")?
        .iter()
        .filter_map(|n| n.as_str().map(str::to_string))
        .collect();
    let front = json["front"]
        .as_array()
        .context("front")?
        .iter()
        .map(|p| {
            names
                .iter()
                .map(|n| p["objectives"][n].as_f64().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok(RunResult {
        name: "ours",
        seed,
        front,
        evaluations: json["evaluations"].as_u64().unwrap_or(0) as usize,
        wall_s,
    })
}

fn nsga2(study: &Pareto, seed: u64) -> Result<RunResult> {
    let problem = &study.space.problem;
    let bounds = problem.bounds();
    let n = bounds.len();
    let probe = problem
        .evaluate(
            &bounds
                .iter()
                .map(|(lo, hi)| 0.5 * (lo + hi))
                .collect::<Vec<_>>(),
        )
        .context("the midpoint design")?;
    let k = problem.objectives();
    let cached = Cached {
        problem,
        bounds: bounds.clone(),
        constraints: probe.constraints.len(),
        cache: Mutex::new(HashMap::new()),
    };
    let m = cached.constraints;
    let fitness = |genes: &Array2<f64>| -> Array2<f64> {
        let mut out = Array2::zeros((genes.nrows(), k));
        for (i, row) in genes.rows().into_iter().enumerate() {
            let (f, _) = cached.get(row.as_slice().expect("contiguous"));
            for j in 0..k {
                out[[i, j]] = f[j];
            }
        }
        out
    };
    // The study's constraints, then the genes' box [0, 1].
    let constraints = |genes: &Array2<f64>| -> Array2<f64> {
        let mut out = Array2::zeros((genes.nrows(), m + 2 * n));
        for (i, row) in genes.rows().into_iter().enumerate() {
            let (_, g) = cached.get(row.as_slice().expect("contiguous"));
            for j in 0..m {
                out[[i, j]] = g[j];
            }
            for (j, x) in row.iter().enumerate() {
                out[[i, m + 2 * j]] = -x;
                out[[i, m + 2 * j + 1]] = x - 1.0;
            }
        }
        out
    };
    let t = Instant::now();
    let mut algo = Nsga2Builder::default()
        .fitness_fn(fitness)
        .constraints_fn(constraints)
        .sampler(RandomSamplingFloat::new(0.0, 1.0))
        .crossover(SimulatedBinaryCrossover::new(15.0))
        .mutation(GaussianMutation::new(1.0 / n as f64, 0.1))
        .duplicates_cleaner(CloseDuplicatesCleaner::new(1e-9))
        .num_vars(n)
        .population_size(100)
        .num_offsprings(100)
        .num_iterations(200)
        .crossover_rate(0.9)
        .mutation_rate(0.9)
        .keep_infeasible(false)
        .verbose(false)
        .seed(seed)
        .build()
        .map_err(|e| anyhow::anyhow!("building NSGA-II: {e:?}"))?;
    algo.run()
        .map_err(|e| anyhow::anyhow!("running NSGA-II: {e:?}"))?;
    let wall_s = t.elapsed().as_secs_f64();
    let population = algo.population.context("no population")?;
    let mut feasible = Vec::new();
    for row in population.genes.rows() {
        let genes: Array1<f64> = row.to_owned();
        let (f, g) = cached.get(genes.as_slice().expect("contiguous"));
        let inside = genes.iter().all(|x| (0.0..=1.0).contains(x));
        if inside && g.iter().all(|v| *v <= 0.0) {
            feasible.push(f);
        }
    }
    Ok(RunResult {
        name: "moors NSGA-II",
        seed,
        front: nondominated(feasible),
        evaluations: cached.evaluations(),
        wall_s,
    })
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(file) = args.first() else {
        bail!("usage: peer-moors STUDY.json [SEED ...]");
    };
    let seeds: Vec<u64> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|s| s.parse().with_context(|| format!("seed {s:?}")))
            .collect::<Result<_>>()?
    } else {
        (1..=5).collect()
    };
    let path = Path::new(file);
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {file}"))?;
    let study = Pareto::from_text(&text, path)?;
    let mut runs = Vec::new();
    for &seed in &seeds {
        runs.push(ours(&text, path, seed)?);
        runs.push(nsga2(&study, seed)?);
    }
    let best = nondominated(runs.iter().flat_map(|r| r.front.clone()).collect());
    if best.is_empty() {
        bail!("no run found a feasible design");
    }
    let k = best[0].len();
    // Reference: the best front's worst value in each objective plus 10 % of
    // its spread (as the study's derived reference).
    let reference: Vec<f64> = (0..k)
        .map(|j| {
            let (lo, hi) = best
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[j]), b.max(p[j])));
            hi + 0.1 * (hi - lo).max(1e-12 * hi.abs())
        })
        .collect();
    let hv_best = hypervolume(&best, &reference);
    println!(
        "{file}: best front known {} points (union of every run), reference {reference:?}",
        best.len()
    );
    println!(
        "{:<14} {:>4} {:>7} {:>12} {:>10} {:>12}",
        "method", "seed", "points", "evaluations", "wall (s)", "HV / best"
    );
    for r in &runs {
        println!(
            "{:<14} {:>4} {:>7} {:>12} {:>10.2} {:>12.5}",
            r.name,
            r.seed,
            r.front.len(),
            r.evaluations,
            r.wall_s,
            hypervolume(&r.front, &reference) / hv_best
        );
    }
    Ok(())
}

//! One objective under constraints: the SQP from the best points of a Sobol
//! exploration (and from a given start), the best result kept.

use super::sample::sobol;
use super::{EvaluationError, Observer, Point, Problem, Space, Termination, sqp};
use rayon::prelude::*;

/// How a minimum is searched.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Exploration sample size (scrambled Sobol points).
    pub samples: usize,
    /// Seed of the scrambling.
    pub seed: u64,
    /// SQP starts from the best sampled points (at least 4 are used).
    pub starts: usize,
    /// A start of the caller's own, scaled into the unit box.
    pub start: Option<Vec<f64>>,
    /// The SQP's settings.
    pub sqp: sqp::Settings,
}

/// The result of a minimisation.
#[derive(Debug, Clone)]
pub struct Minimum<T> {
    /// The best run (least violation, then least objective), if any could run.
    pub best: Option<sqp::Outcome<T>>,
    /// The objective's scale the SQP used (its best sampled magnitude).
    pub scale: f64,
    /// The caller's start, evaluated.
    pub start: Option<Result<Point<T>, String>>,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused.
    pub failed: usize,
    /// Whether every stage ran.
    pub termination: Termination,
}

/// Minimises objective 0 of `problem` under its constraints.
pub fn run<P: Problem>(
    problem: &P,
    settings: &Settings,
    observer: &dyn Observer,
) -> Minimum<P::Payload> {
    let space = Space::new(problem);
    let xs = sobol(settings.samples, space.dim(), settings.seed);
    let (sampled, failed) = space.evaluate_all(&xs, observer, "exploration");
    let mut ranked: Vec<&Point<P::Payload>> = sampled.iter().collect();
    ranked.sort_by(|a, b| {
        (a.violation(), a.objectives[0])
            .partial_cmp(&(b.violation(), b.objectives[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut starts: Vec<Vec<f64>> = Vec::new();
    let start = settings.start.as_ref().map(|x| {
        space
            .evaluate(x)
            .map_err(|e: EvaluationError<P::Error>| e.to_string())
    });
    if let Some(x) = &settings.start {
        starts.push(x.clone());
    }
    starts.extend(
        ranked
            .iter()
            .take(settings.starts.max(4))
            .map(|q| q.x.clone()),
    );
    let scale = ranked
        .first()
        .map_or(1.0, |q| q.objectives[0].abs().max(1e-12));
    let target = sqp::Target {
        space: &space,
        objective: 0,
        epsilon: Vec::new(),
        scale,
    };
    let runs: Vec<Option<sqp::Outcome<P::Payload>>> = starts
        .par_iter()
        .map(|x0| target.solve(x0, &settings.sqp, observer).ok())
        .collect();
    observer.finish();
    let best = runs.into_iter().flatten().min_by(|a, b| {
        (a.point.violation(), a.point.objectives[0])
            .partial_cmp(&(b.point.violation(), b.point.objectives[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Minimum {
        best,
        scale,
        start,
        evaluations: space.evaluations(),
        failed,
        termination: if observer.interrupted() {
            Termination::Interrupted
        } else {
            Termination::Completed
        },
    }
}

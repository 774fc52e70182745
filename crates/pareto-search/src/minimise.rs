//! One objective under constraints: the SQP from the best points of a Sobol
//! exploration (and from a given start), the best result kept.

use super::sample::sobol;
use super::settings::{SettingsError, builder, require, sample_count};
use super::{EvaluationError, Observer, Point, Problem, Reason, Refused, Space, sqp};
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

impl Default for Settings {
    fn default() -> Self {
        Self {
            samples: 4096,
            seed: 1,
            starts: 4,
            start: None,
            sqp: sqp::Settings::default(),
        }
    }
}

impl Settings {
    /// Checks every value ([`run`] calls it first): 1 ≤ `samples` ≤ 2³²,
    /// `starts` ≥ 1, a `start` of finite values in [0, 1], and the SQP's
    /// (as `sqp.…`). The start's length is the problem's to check.
    pub fn validate(&self) -> Result<(), SettingsError> {
        sample_count(self.samples)?;
        require(
            self.starts >= 1,
            "starts",
            self.starts,
            "must be at least 1",
        )?;
        if let Some(x) = &self.start
            && let Some(v) = x.iter().find(|v| !(0.0..=1.0).contains(*v))
        {
            return Err(SettingsError {
                within: None,
                field: "start",
                value: (*v).into(),
                allowed: "must lie in the unit box (every value from 0 to 1)",
            });
        }
        self.sqp.validate().map_err(|e| e.within("sqp"))
    }
}

builder!(
    /// Builds validated [`Settings`]: `minimise::Settings::builder().samples(1024).build()?`.
    Settings => SettingsBuilder {
        samples: usize,
        seed: u64,
        starts: usize,
        start: Option<Vec<f64>>,
        sqp: sqp::Settings,
    }
);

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
    /// Evaluations the problem refused: how many, the first few.
    pub refused: Refused,
    /// Whether every stage ran.
    pub termination: Reason,
}

/// Minimises objective 0 of `problem` under its constraints
/// ([`SettingsError`] when a setting is not allowed).
pub fn run<P: Problem>(
    problem: &P,
    settings: &Settings,
    observer: &dyn Observer,
) -> Result<Minimum<P::Payload>, SettingsError> {
    settings.validate()?;
    let space = Space::new(problem);
    let xs = sobol(settings.samples, space.dim(), settings.seed);
    let (sampled, refused) = space.evaluate_all(&xs, observer, "exploration");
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
    Ok(Minimum {
        best,
        scale,
        start,
        evaluations: space.evaluations(),
        refused,
        termination: if observer.interrupted() {
            Reason::Interrupted
        } else {
            Reason::Completed
        },
    })
}

//! A constrained multi-objective search engine, independent of what it
//! optimises: any [`Problem`] (bounds, objectives, constraints g ≤ 0, an
//! evaluation that may fail with a typed error) is explored by a scrambled
//! Sobol sample, refined by Pascoletti–Serafini subproblems solved by an
//! SQP with Clarabel QPs where the front is still sparse, and summarised by
//! its front and exact hypervolume. Progress and interruption reach the solvers through an
//! [`Observer`] (after argmin's split of problem, solver and executor).
//!
//! - [`sample`]: Sobol and grid samples of the unit box;
//! - [`qp`]: the QP subproblem, solved with Clarabel;
//! - [`sqp`]: one SQP run (optionally with ε-constraints);
//! - [`settings`]: settings that validate ([`SettingsError`]), each solver's
//!   `Settings::builder()`;
//! - [`reason`]: why a run, a refinement or an SQP run stopped: one [`Reason`];
//! - [`pareto`]: exploration → ends → gap refinement and chord passes (two
//!   objectives) or a reference lattice with hole and patch refinement (any
//!   k ≥ 3) → front, within budgets of subproblems, evaluations and time;
//! - [`minimise`]: a single objective from several starts;
//! - [`front`]: non-dominated sorting and exact hypervolume (any k);
//! - [`benchmarks`]: standard test problems of two to four objectives with
//!   analytic or densely computed fronts (BNH, TNK, OSY, SRN, CONSTR, ZDT1,
//!   Kursawe, DTLZ2, C2-DTLZ2).
//!
//! ```
//! use pareto_search::{Evaluation, Problem, Silent, pareto};
//!
//! /// Schaffer's problem N.1 with a constraint: min (x², (x − 2)²) s.t. x ≥ 0.5.
//! struct Schaffer;
//! impl Problem for Schaffer {
//!     type Payload = ();
//!     type Error = std::convert::Infallible;
//!     fn bounds(&self) -> Vec<(f64, f64)> { vec![(-5.0, 5.0)] }
//!     fn objectives(&self) -> usize { 2 }
//!     fn evaluate(&self, x: &[f64]) -> Result<Evaluation<()>, Self::Error> {
//!         Ok(Evaluation {
//!             objectives: vec![x[0] * x[0], (x[0] - 2.0).powi(2)],
//!             constraints: vec![0.5 - x[0]],
//!             payload: (),
//!         })
//!     }
//! }
//! // 20 points, no gap wider than 10 % of each objective's range: settings
//! // are checked when built (and again by `run`).
//! let settings = pareto::Settings::builder()
//!     .samples(256)
//!     .points(20)
//!     .spacing(Some(0.1))
//!     .build()
//!     .expect("valid settings");
//! assert!(pareto::Settings::builder().samples(0).build().is_err());
//! let run = pareto::run(&Schaffer, &settings, &Silent).expect("two objectives");
//! // The front is x ∈ [0.5, 2]: f1 from 0.25 to 4, f2 from 2.25 to 0.
//! let f1: Vec<f64> = run.front.iter().map(|p| p.objectives[0]).collect();
//! assert!((f1[0] - 0.25).abs() < 1e-6 && (f1[f1.len() - 1] - 4.0).abs() < 1e-2);
//! assert!(run.front.len() >= 20 && run.front.iter().all(|p| p.feasible()));
//! assert_eq!(run.spacing.stopped, pareto_search::Reason::SpacingMet);
//! ```

pub mod benchmarks;
pub mod front;
pub mod minimise;
pub mod pareto;
pub mod qp;
pub mod reason;
pub mod sample;
pub mod settings;
pub mod sqp;

pub use reason::Reason;
pub use settings::SettingsError;

use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use thiserror::Error;

/// What the engine optimises. Variables are physical values within
/// [`Problem::bounds`]; the engine works in the unit box and maps into them.
pub trait Problem: Sync {
    /// What an evaluation carries besides its objectives and constraints
    /// (for the suspension: the design and every metric).
    type Payload: Clone + Send + Sync;
    /// Why an evaluation failed.
    type Error: std::error::Error + Send + Sync + 'static;
    /// [lower, upper] of each variable (finite, lower < upper).
    fn bounds(&self) -> Vec<(f64, f64)>;
    /// Number of objectives, all minimised.
    fn objectives(&self) -> usize;
    /// Objectives and constraint values (feasible when every gᵢ ≤ 0; scale
    /// them to be comparable, e.g. value/limit − 1) at physical `x`.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<Self::Payload>, Self::Error>;
    /// Derivatives of the objectives and constraints at physical `x`,
    /// where `at` is the evaluation there (so that a gradient may share its
    /// set-up), per physical variable. `None`, the default, lets the engine
    /// take forward differences ([`Space::jacobian`]).
    fn jacobian(
        &self,
        _x: &[f64],
        _at: &Evaluation<Self::Payload>,
    ) -> Option<Result<Jacobian, Self::Error>> {
        None
    }
}

/// Derivatives of a [`Problem`]'s functions: one row per objective and per
/// constraint, one column per variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    /// ∂fᵢ/∂xₖ, rows by objective.
    pub objectives: Vec<Vec<f64>>,
    /// ∂gⱼ/∂xₖ, rows by constraint.
    pub constraints: Vec<Vec<f64>>,
}

/// One evaluation of a [`Problem`].
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation<P> {
    /// Objective values, minimised.
    pub objectives: Vec<f64>,
    /// Constraint values gᵢ (feasible when ≤ 0).
    pub constraints: Vec<f64>,
    /// Whatever else the problem wants to keep with the point.
    pub payload: P,
}

/// Why the engine could not use an evaluation.
#[derive(Debug, Error)]
pub enum EvaluationError<E: std::error::Error + 'static> {
    /// The problem's evaluation failed.
    #[error(transparent)]
    Problem(E),
    /// An evaluation returned another number of objectives than the problem
    /// declares, or another number of constraints than its first evaluation.
    #[error("the evaluation returned {returned} {what} where {expected} were expected")]
    Shape {
        /// "objectives" or "constraints".
        what: &'static str,
        /// The count declared ([`Problem::objectives`]) or first returned.
        expected: usize,
        /// The count returned.
        returned: usize,
    },
    /// An objective or constraint came out NaN or infinite.
    #[error("objective or constraint {index} is not finite ({value})")]
    NotFinite {
        /// Index among objectives, then constraints.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// Evaluations the problem refused: how many, and the first few with their
/// variables, so that a report can say which designs failed and why.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Refused {
    /// How many evaluations were refused.
    pub count: usize,
    /// The first [`Refused::KEPT`] of them, in the order of their inputs.
    pub first: Vec<Failure>,
}

/// One refused evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The physical variables evaluated.
    pub x: Vec<f64>,
    /// Why the evaluation failed, in the error's words.
    pub error: String,
}

impl Refused {
    /// Failures kept with their variables.
    pub const KEPT: usize = 3;

    /// Adds another batch's refusals (its failures after this one's).
    pub fn add(&mut self, other: Refused) {
        self.count += other.count;
        let room = Self::KEPT.saturating_sub(self.first.len());
        self.first.extend(other.first.into_iter().take(room));
    }
}

/// Tolerance on gᵢ for feasibility.
pub const FEASIBILITY_TOL: f64 = 1e-9;

/// An evaluated point of the unit box.
#[derive(Debug, Clone, PartialEq)]
pub struct Point<P> {
    /// Scaled variables in [0, 1].
    pub x: Vec<f64>,
    /// Objective values.
    pub objectives: Vec<f64>,
    /// Constraint values gᵢ (feasible when ≤ 0).
    pub constraints: Vec<f64>,
    /// The problem's payload.
    pub payload: P,
}

impl<P> Point<P> {
    /// All constraints hold (to [`FEASIBILITY_TOL`]).
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(|g| *g <= FEASIBILITY_TOL)
    }
    /// Σ max(0, gᵢ).
    pub fn violation(&self) -> f64 {
        self.constraints.iter().map(|g| g.max(0.0)).sum()
    }
}

/// Progress and interruption, passed in by whoever runs the engine.
pub trait Observer: Sync {
    /// A stage begins with this many units of work.
    fn stage(&self, _name: &str, _total: usize) {}
    /// Units of work done.
    fn advance(&self, _n: usize) {}
    /// True when the run should stop taking new work (it then returns what
    /// it has, marked interrupted).
    fn interrupted(&self) -> bool {
        false
    }
    /// A stage ended.
    fn finish(&self) {}
}

/// An observer that reports nothing and never interrupts.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// A problem seen in the unit box: scaling, evaluation counting, finiteness.
#[derive(Debug)]
pub struct Space<'a, P: Problem> {
    problem: &'a P,
    bounds: Vec<(f64, f64)>,
    objectives: usize,
    /// Constraints per evaluation, set by the first (plus one; 0 before).
    constraints: AtomicUsize,
    /// The first shape mismatch seen: what, expected, returned.
    mismatch: std::sync::OnceLock<(&'static str, usize, usize)>,
    evaluations: AtomicUsize,
    gradient_evaluations: AtomicUsize,
    gradients: AtomicUsize,
}

impl<'a, P: Problem> Space<'a, P> {
    /// The problem in the unit box of its bounds.
    pub fn new(problem: &'a P) -> Self {
        Self {
            bounds: problem.bounds(),
            objectives: problem.objectives(),
            constraints: AtomicUsize::new(0),
            mismatch: std::sync::OnceLock::new(),
            problem,
            evaluations: AtomicUsize::new(0),
            gradient_evaluations: AtomicUsize::new(0),
            gradients: AtomicUsize::new(0),
        }
    }

    /// The problem.
    pub fn problem(&self) -> &'a P {
        self.problem
    }

    /// Number of variables.
    pub fn dim(&self) -> usize {
        self.bounds.len()
    }

    /// Width of variable k (physical units per scaled unit).
    pub fn width(&self, k: usize) -> f64 {
        self.bounds[k].1 - self.bounds[k].0
    }

    /// The first evaluation whose shape did not match (what, expected,
    /// returned): objectives against [`Problem::objectives`], constraints
    /// against the first evaluation's. Such evaluations are refused.
    pub fn mismatch(&self) -> Option<(&'static str, usize, usize)> {
        self.mismatch.get().copied()
    }

    /// Evaluations so far (those of finite differences included).
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Evaluations taken by finite differences so far (part of
    /// [`Space::evaluations`]).
    pub fn gradient_evaluations(&self) -> usize {
        self.gradient_evaluations.load(Ordering::Relaxed)
    }

    /// Jacobians computed so far (by the problem's hook or by differences).
    pub fn gradients(&self) -> usize {
        self.gradients.load(Ordering::Relaxed)
    }

    /// The Jacobian at an evaluated point, per scaled variable: the
    /// problem's [`Problem::jacobian`] when it has one, else forward
    /// differences of step `h` (backward where the step would leave the
    /// box), one evaluation per variable, the point's own reused.
    pub fn jacobian(
        &self,
        at: &Point<P::Payload>,
        h: f64,
    ) -> Result<Jacobian, EvaluationError<P::Error>> {
        self.gradients.fetch_add(1, Ordering::Relaxed);
        let v = self.physical(&at.x);
        let evaluation = Evaluation {
            objectives: at.objectives.clone(),
            constraints: at.constraints.clone(),
            payload: at.payload.clone(),
        };
        if let Some(j) = self.problem.jacobian(&v, &evaluation) {
            let mut j = j.map_err(EvaluationError::Problem)?;
            for row in j.objectives.iter_mut().chain(j.constraints.iter_mut()) {
                for (k, d) in row.iter_mut().enumerate() {
                    *d *= self.width(k);
                }
            }
            return Ok(j);
        }
        let n = at.x.len();
        let mut j = Jacobian {
            objectives: vec![vec![0.0; n]; at.objectives.len()],
            constraints: vec![vec![0.0; n]; at.constraints.len()],
        };
        for k in 0..n {
            let step = if at.x[k] + h <= 1.0 { h } else { -h };
            let mut xp = at.x.clone();
            xp[k] += step;
            self.gradient_evaluations.fetch_add(1, Ordering::Relaxed);
            let p = self.evaluate(&xp)?;
            for (row, (a, b)) in j
                .objectives
                .iter_mut()
                .zip(p.objectives.iter().zip(&at.objectives))
            {
                row[k] = (a - b) / step;
            }
            for (row, (a, b)) in j
                .constraints
                .iter_mut()
                .zip(p.constraints.iter().zip(&at.constraints))
            {
                row[k] = (a - b) / step;
            }
        }
        Ok(j)
    }

    /// Physical values at scaled `x` (clamped into the box).
    pub fn physical(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.bounds)
            .map(|(xi, (lo, hi))| lo + xi.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }

    /// Scaled coordinates of physical values (clamped into the box).
    pub fn scaled(&self, v: &[f64]) -> Vec<f64> {
        v.iter()
            .zip(&self.bounds)
            .map(|(v, (lo, hi))| ((v - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    /// Evaluates scaled `x`.
    pub fn evaluate(&self, x: &[f64]) -> Result<Point<P::Payload>, EvaluationError<P::Error>> {
        let v = self.physical(x);
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let e = self
            .problem
            .evaluate(&v)
            .map_err(EvaluationError::Problem)?;
        let shape = |what, expected, returned| {
            let _ = self.mismatch.set((what, expected, returned));
            EvaluationError::Shape {
                what,
                expected,
                returned,
            }
        };
        if e.objectives.len() != self.objectives {
            return Err(shape("objectives", self.objectives, e.objectives.len()));
        }
        let m = e.constraints.len() + 1;
        if let Err(first) =
            self.constraints
                .compare_exchange(0, m, Ordering::Relaxed, Ordering::Relaxed)
            && first != m
        {
            return Err(shape("constraints", first - 1, m - 1));
        }
        if let Some((index, &value)) = e
            .objectives
            .iter()
            .chain(&e.constraints)
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(EvaluationError::NotFinite { index, value });
        }
        Ok(Point {
            x: x.iter().map(|v| v.clamp(0.0, 1.0)).collect(),
            objectives: e.objectives,
            constraints: e.constraints,
            payload: e.payload,
        })
    }

    /// Evaluates scaled points in parallel, results in input order (whatever
    /// the thread count); points the problem cannot evaluate are dropped,
    /// counted and the first few kept ([`Refused`]). Stops taking work when
    /// the observer interrupts.
    pub fn evaluate_all(
        &self,
        xs: &[Vec<f64>],
        observer: &dyn Observer,
        stage: &str,
    ) -> (Vec<Point<P::Payload>>, Refused) {
        observer.stage(stage, xs.len());
        self.evaluate_many(xs, observer)
    }

    /// [`Space::evaluate_all`] within the observer's current stage: the
    /// points evaluated, in input order, and those the problem refused.
    pub fn evaluate_many(
        &self,
        xs: &[Vec<f64>],
        observer: &dyn Observer,
    ) -> (Vec<Point<P::Payload>>, Refused) {
        type Outcome<P> =
            Option<Result<Point<<P as Problem>::Payload>, EvaluationError<<P as Problem>::Error>>>;
        let results: Vec<Outcome<P>> = xs
            .par_iter()
            .map(|x| {
                if observer.interrupted() {
                    return None;
                }
                let r = self.evaluate(x);
                observer.advance(1);
                Some(r)
            })
            .collect();
        let mut points = Vec::with_capacity(results.len());
        let mut refused = Refused::default();
        for (x, r) in xs.iter().zip(results) {
            match r {
                Some(Ok(p)) => points.push(p),
                Some(Err(e)) => {
                    refused.count += 1;
                    if refused.first.len() < Refused::KEPT {
                        refused.first.push(Failure {
                            x: self.physical(x),
                            error: e.to_string(),
                        });
                    }
                }
                None => {}
            }
        }
        (points, refused)
    }
}

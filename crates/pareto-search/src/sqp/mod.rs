//! An SQP for one objective under constraints and bounds, in the problem's
//! scaled variables x ∈ [0, 1]^d: forward-difference gradients, a damped BFGS
//! Hessian, at each step a QP (bounds, linearised constraints with elastic
//! slacks, an ∞-norm trust region) solved with Clarabel, and an ℓ1 merit
//! function deciding acceptance. The paper's blend makes the functions kinked,
//! so a rejected step shrinks the trust region, and a run that ends without
//! converging is polished by Nelder–Mead (argmin) on the same merit.

// Dense small matrices indexed as in the formulas (gⱼ, ∂gⱼ/∂xₖ).
#![allow(clippy::needless_range_loop)]

use super::qp::{Qp, dot, quad};
use super::settings::{SettingsError, builder, require};
use super::{EvaluationError, Observer, Point, Problem, Reason, Space};
use thiserror::Error;

mod iterate;
mod polish;
mod settings;
mod step;
use iterate::Iterate;
pub use settings::{Settings, SettingsBuilder};
use step::{bfgs_damped, identity, step_qp};

/// What is minimised: objective `objective` scaled by `scale`, subject to the
/// problem's constraints and, optionally, objective `k` ≤ level (ε-constraint).
#[derive(Debug)]
pub struct Target<'s, 'p, P: Problem> {
    /// The problem in its unit box.
    pub space: &'s Space<'p, P>,
    /// Index of the objective minimised.
    pub objective: usize,
    /// ε-constraints: (objective index, level, scale).
    pub epsilon: Vec<(usize, f64, f64)>,
    /// Scale of the minimised objective (a typical magnitude, SI).
    pub scale: f64,
}

/// Margin (in the constraints' relative units) the SQP keeps inside them.
pub const MARGIN: f64 = 1e-9;

/// Why a run could not start.
#[derive(Debug, Error)]
pub enum SqpError<E: std::error::Error + 'static> {
    /// The start, or the gradient there, could not be evaluated.
    #[error("the start cannot be evaluated: {0}")]
    Start(#[source] EvaluationError<E>),
    /// A setting is outside what the SQP accepts.
    #[error("SQP settings: {0}")]
    Settings(#[from] SettingsError),
}

/// What a run hands on to a run nearby (a neighbouring subproblem): its
/// quasi-Newton matrix, multipliers, trust region and penalty at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct Warm {
    /// The damped-BFGS approximation of the Lagrangian's Hessian (row-major
    /// n×n, scaled variables).
    pub hessian: Vec<f64>,
    /// Multipliers of the constraints (problem's, then ε).
    pub multipliers: Vec<f64>,
    /// The trust region's radius.
    pub radius: f64,
    /// The ℓ1 merit's penalty.
    pub penalty: f64,
}

/// The outcome of one run.
#[derive(Debug, Clone)]
pub struct Outcome<T> {
    /// The final point.
    pub point: Point<T>,
    /// F and the scaled constraint values there.
    pub values: (f64, Vec<f64>),
    /// Gradient of the scaled objective (per scaled variable).
    pub gradient: Vec<f64>,
    /// Multipliers of the constraints (problem's, then ε) from the last QP.
    pub multipliers: Vec<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// QPs solved (one an iteration, one more after a polish).
    pub qps: usize,
    /// Jacobians computed (the start's, one per accepted step, one after a
    /// polish).
    pub gradients: usize,
    /// The state a neighbouring run may start from.
    pub warm: Warm,
    /// How the SQP iterations ended.
    pub status: Reason,
    /// True when the Nelder–Mead polish replaced the SQP's last iterate.
    pub polished: bool,
}

impl<T> Outcome<T> {
    /// The SQP converged on its own (no polish was needed), or stalled at
    /// a feasible point.
    pub fn converged(&self) -> bool {
        self.status.converged()
    }
}

/// An evaluated point: F (the scaled objective) and the scaled
/// constraints with their margin (ε rows last).
struct Eval<T> {
    point: Point<T>,
    f: f64,
    g: Vec<f64>,
}

type EvalResult<P> = Result<Eval<<P as Problem>::Payload>, EvaluationError<<P as Problem>::Error>>;
/// ∇f and the Jacobian of the constraints (rows gⱼ), per scaled variable.
type Gradients<P> = Result<(Vec<f64>, Vec<Vec<f64>>), EvaluationError<<P as Problem>::Error>>;

impl<P: Problem> Target<'_, '_, P> {
    fn eval(&self, x: &[f64]) -> EvalResult<P> {
        let point = self.space.evaluate(x)?;
        let f = point.objectives[self.objective] / self.scale;
        // Aim a margin inside every constraint, so that solutions met to the
        // QP's accuracy satisfy the true constraints to FEASIBILITY_TOL.
        let mut g: Vec<f64> = point.constraints.iter().map(|g| g + MARGIN).collect();
        for &(k, level, scale) in &self.epsilon {
            g.push((point.objectives[k] - level) / scale + MARGIN);
        }
        Ok(Eval { point, f, g })
    }

    fn merit(e: &Eval<P::Payload>, mu: f64) -> f64 {
        e.f + mu * e.g.iter().map(|v| v.max(0.0)).sum::<f64>()
    }

    /// ∇F and the Jacobian of the constraints (ε rows last) at an evaluated
    /// point: the space's Jacobian ([`Space::jacobian`]: the problem's hook
    /// or forward differences that reuse the point's evaluation).
    fn gradients(&self, e: &Eval<P::Payload>, h: f64) -> Gradients<P> {
        let j = self.space.jacobian(&e.point, h)?;
        let df: Vec<f64> = j.objectives[self.objective]
            .iter()
            .map(|v| v / self.scale)
            .collect();
        let mut dg = j.constraints;
        for &(k, _, scale) in &self.epsilon {
            dg.push(j.objectives[k].iter().map(|v| v / scale).collect());
        }
        Ok((df, dg))
    }

    /// Runs the SQP from `x0`.
    pub fn solve(
        &self,
        x0: &[f64],
        s: &Settings,
        observer: &dyn Observer,
    ) -> Result<Outcome<P::Payload>, SqpError<P::Error>> {
        self.solve_warm(x0, None, s, observer)
    }

    /// Runs the SQP from `x0`, starting from a neighbouring run's
    /// quasi-Newton matrix, multipliers, radius and penalty when given (and
    /// of this problem's dimensions; else as [`Target::solve`] does).
    pub fn solve_warm(
        &self,
        x0: &[f64],
        warm: Option<&Warm>,
        s: &Settings,
        observer: &dyn Observer,
    ) -> Result<Outcome<P::Payload>, SqpError<P::Error>> {
        s.validate()?;
        let mut it = self.start(x0, warm, s)?;
        let status = loop {
            if it.iterations >= s.max_iterations {
                break Reason::IterationLimit;
            }
            if observer.interrupted() {
                break Reason::Interrupted;
            }
            if let Some(status) = self.iterate(&mut it, s) {
                break status;
            }
        };
        let converged = status.converged();
        let mut out = it.outcome(status);
        if !converged && out.status != Reason::Interrupted {
            self.polish_into(&mut out, &it, s);
        }
        Ok(out)
    }
}

/// Accepted steps over which a stall is judged.
pub(super) const STALL_STEPS: usize = 4;

/// Largest penalty of the ℓ1 merit (the objective and constraints are scaled
/// to order one, so multipliers beyond it mean a degenerate QP).
pub const MU_MAX: f64 = 1e6;

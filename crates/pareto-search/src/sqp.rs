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
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use thiserror::Error;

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

/// SQP settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Iteration limit.
    pub max_iterations: usize,
    /// Initial trust-region radius (scaled units).
    pub radius: f64,
    /// Smallest radius before giving up.
    pub min_radius: f64,
    /// Forward-difference step (scaled units).
    pub fd_step: f64,
    /// Converged when the step's ∞-norm falls below this.
    pub step_tolerance: f64,
    /// Nelder–Mead iterations of the polish.
    pub polish_iterations: u64,
    /// Converged when the QP predicts a reduction of the merit below this
    /// (relative) at a feasible point.
    pub reduction_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_iterations: 40,
            radius: 0.1,
            min_radius: 1e-7,
            fd_step: 1e-7,
            step_tolerance: 1e-7,
            polish_iterations: 150,
            reduction_tolerance: 1e-12,
        }
    }
}

impl Settings {
    /// Checks every value: at least one iteration; 0 < `min_radius` <
    /// `radius` ≤ 1; 0 < `fd_step` ≤ 0.1; `step_tolerance` > 0;
    /// `reduction_tolerance` ≥ 0 (all in scaled units, finite).
    pub fn validate(&self) -> Result<(), SettingsError> {
        require(
            self.max_iterations >= 1,
            "max_iterations",
            self.max_iterations,
            "must be at least 1",
        )?;
        require(
            self.radius > 0.0 && self.radius <= 1.0,
            "radius",
            self.radius,
            "must be above 0 and at most 1 (the unit box's width)",
        )?;
        require(
            self.min_radius > 0.0 && self.min_radius < self.radius,
            "min_radius",
            self.min_radius,
            "must be above 0 and below radius",
        )?;
        require(
            self.fd_step > 0.0 && self.fd_step <= 0.1,
            "fd_step",
            self.fd_step,
            "must be above 0 and at most 0.1 (scaled units)",
        )?;
        require(
            self.step_tolerance > 0.0 && self.step_tolerance.is_finite(),
            "step_tolerance",
            self.step_tolerance,
            "must be a finite number above 0",
        )?;
        require(
            self.reduction_tolerance >= 0.0 && self.reduction_tolerance.is_finite(),
            "reduction_tolerance",
            self.reduction_tolerance,
            "must be a finite number of at least 0",
        )
    }
}

builder!(
    /// Builds validated [`Settings`]:
    /// `sqp::Settings::builder().max_iterations(60).build()?`.
    Settings => SettingsBuilder {
        max_iterations: usize,
        radius: f64,
        min_radius: f64,
        fd_step: f64,
        step_tolerance: f64,
        polish_iterations: u64,
        reduction_tolerance: f64,
    }
);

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
        let n = x0.len();
        let mut x = x0.to_vec();
        let mut e = self.eval(&x).map_err(SqpError::Start)?;
        let m = e.g.len();
        let (mut df, mut dg) = self.gradients(&e, s.fd_step).map_err(SqpError::Start)?;
        let mut gradients = 1;
        let mut qps = 0;
        let warm = warm.filter(|w| w.hessian.len() == n * n && w.multipliers.len() == m);
        let mut b = warm.map_or_else(|| identity(n), |w| w.hessian.clone());
        let mut radius = warm.map_or(s.radius, |w| w.radius.clamp(1e-3, s.radius));
        let mut mu = warm.map_or(10.0, |w| w.penalty);
        let mut lambda = warm.map_or_else(|| vec![0.0; m], |w| w.multipliers.clone());
        let status: Reason;
        let mut iterations = 0;
        // F at the last accepted points (feasible ones), for the stall test.
        let mut history: Vec<f64> = Vec::new();
        loop {
            if iterations >= s.max_iterations {
                status = Reason::IterationLimit;
                break;
            }
            if observer.interrupted() {
                status = Reason::Interrupted;
                break;
            }
            iterations += 1;
            let qp = step_qp(&x, &e.g, &df, &dg, &b, mu, radius);
            qps += 1;
            let sol = match qp.solve() {
                Ok(sol) => sol,
                Err(e) => {
                    status = Reason::QpFailed(e);
                    break;
                }
            };
            let p = sol.p[..n].to_vec();
            let step = p.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            let qp_lambda = sol.row_multipliers.clone();
            // The step is judged with the penalty its QP was solved with; the
            // penalty for the next QP grows with the multipliers (capped).
            let mu_qp = mu;
            if let Some(max_l) = qp_lambda.iter().copied().reduce(f64::max)
                && max_l > 0.5 * mu
            {
                mu = (2.0 * max_l).min(MU_MAX);
            }
            if step < s.step_tolerance {
                lambda = qp_lambda;
                status = Reason::Converged;
                break;
            }
            let model = |p: &[f64]| {
                e.f + dot(&df, p)
                    + 0.5 * quad(&b, p)
                    + mu_qp
                        * (0..m)
                            .map(|j| (e.g[j] + dot(&dg[j], p)).max(0.0))
                            .sum::<f64>()
            };
            let predicted = Self::merit(&e, mu_qp) - model(&p);
            // Nothing left to gain in the model at a feasible point: a
            // stationary point, even where the step itself stays finite
            // (kinks, a radius pinned by the bounds).
            if e.g.iter().all(|g| *g <= 0.0)
                && predicted <= s.reduction_tolerance * (1.0 + e.f.abs())
            {
                lambda = qp_lambda;
                status = Reason::Converged;
                break;
            }
            let xn: Vec<f64> = x
                .iter()
                .zip(&p)
                .map(|(a, b)| (a + b).clamp(0.0, 1.0))
                .collect();
            let trial = self.eval(&xn);
            let ratio = match (&trial, predicted > 0.0) {
                (Ok(t), true) => (Self::merit(&e, mu_qp) - Self::merit(t, mu_qp)) / predicted,
                _ => -1.0,
            };
            if ratio > 0.1
                && let Ok(t) = trial
            {
                gradients += 1;
                let Ok((dfn, dgn)) = self.gradients(&t, s.fd_step) else {
                    status = Reason::GradientFailed;
                    break;
                };
                // Damped BFGS on the Lagrangian's gradient.
                let grad_l = |df: &[f64], dg: &[Vec<f64>]| -> Vec<f64> {
                    (0..n)
                        .map(|k| df[k] + (0..m).map(|j| qp_lambda[j] * dg[j][k]).sum::<f64>())
                        .collect()
                };
                let (l0, l1) = (grad_l(&df, &dg), grad_l(&dfn, &dgn));
                let sv: Vec<f64> = xn.iter().zip(&x).map(|(a, b)| a - b).collect();
                let mut y: Vec<f64> = l1.iter().zip(&l0).map(|(a, b)| a - b).collect();
                bfgs_damped(&mut b, &sv, &mut y);
                x = xn;
                e = t;
                if e.g.iter().all(|g| *g <= 0.0) {
                    history.push(e.f);
                } else {
                    history.clear();
                }
                if history.len() > STALL_STEPS
                    && history[history.len() - 1 - STALL_STEPS] - e.f
                        <= 1e3 * s.reduction_tolerance * (1.0 + e.f.abs())
                {
                    df = dfn;
                    lambda = qp_lambda;
                    status = Reason::Stalled;
                    break;
                }
                df = dfn;
                dg = dgn;
                lambda = qp_lambda;
                if ratio > 0.75 && step > 0.9 * radius {
                    radius = (2.0 * radius).min(0.5);
                } else if ratio < 0.25 {
                    radius *= 0.5;
                }
            } else {
                radius = 0.25 * step;
                if radius < s.min_radius {
                    status = Reason::TrustRegionCollapsed;
                    break;
                }
            }
        }
        let converged = status.converged();
        let mut out = Outcome {
            values: (e.f, e.g.clone()),
            point: e.point.clone(),
            gradient: df.clone(),
            warm: Warm {
                hessian: b.clone(),
                multipliers: lambda.clone(),
                radius,
                penalty: mu,
            },
            multipliers: lambda,
            iterations,
            qps,
            gradients,
            status,
            polished: false,
        };
        if !converged
            && out.status != Reason::Interrupted
            && let Some(better) = self.polish(&x, mu, s)
        {
            let current = Self::merit(&e, mu);
            if Self::merit(&better, mu) < current - 1e-12 * current.abs() {
                // Gradient and multipliers at the point reported, not at the
                // SQP's last iterate.
                let xb = better.point.x.clone();
                out.gradients += 1;
                if let Ok((dfb, dgb)) = self.gradients(&better, s.fd_step) {
                    out.qps += 1;
                    if let Ok(sol) = step_qp(&xb, &better.g, &dfb, &dgb, &b, mu, s.radius).solve() {
                        out.multipliers = sol.row_multipliers;
                    }
                    out.gradient = dfb;
                }
                out.values = (better.f, better.g.clone());
                out.point = better.point;
                out.polished = true;
            }
        }
        Ok(out)
    }

    /// Nelder–Mead (argmin) on the ℓ1 merit, inside the unit box.
    fn polish(&self, x: &[f64], mu: f64, s: &Settings) -> Option<Eval<P::Payload>> {
        struct Merit<'a, 'b, 'c, P: Problem>(&'a Target<'b, 'c, P>, f64);
        impl<P: Problem> CostFunction for Merit<'_, '_, '_, P> {
            type Param = Vec<f64>;
            type Output = f64;
            fn cost(&self, p: &Vec<f64>) -> Result<f64, argmin::core::Error> {
                let outside: f64 = p.iter().map(|v| (v - v.clamp(0.0, 1.0)).abs()).sum();
                let clamped: Vec<f64> = p.iter().map(|v| v.clamp(0.0, 1.0)).collect();
                Ok(match self.0.eval(&clamped) {
                    Ok(e) => Target::<P>::merit(&e, self.1) + 1e3 * outside,
                    Err(_) => f64::MAX,
                })
            }
        }
        let n = x.len();
        let mut simplex = vec![x.to_vec()];
        for k in 0..n {
            let mut v = x.to_vec();
            v[k] = if v[k] + 0.02 <= 1.0 {
                v[k] + 0.02
            } else {
                v[k] - 0.02
            };
            simplex.push(v);
        }
        let solver = NelderMead::new(simplex).with_sd_tolerance(1e-12).ok()?;
        let res = Executor::new(Merit(self, mu), solver)
            .configure(|st| st.max_iters(s.polish_iterations))
            .run()
            .ok()?;
        let best: Vec<f64> = res
            .state()
            .get_best_param()?
            .iter()
            .map(|v| v.clamp(0.0, 1.0))
            .collect();
        self.eval(&best).ok()
    }
}

/// Accepted steps over which a stall is judged.
const STALL_STEPS: usize = 4;

/// Largest penalty of the ℓ1 merit (the objective and constraints are scaled
/// to order one, so multipliers beyond it mean a degenerate QP).
pub const MU_MAX: f64 = 1e6;

/// The step QP in (p, t): ½pᵀBp + ∇fᵀp + μΣt subject to ∇gⱼᵀp − tⱼ ≤ −gⱼ,
/// t ≥ 0, and the trust region ∩ the unit box on p.
fn step_qp(
    x: &[f64],
    g_values: &[f64],
    df: &[f64],
    dg: &[Vec<f64>],
    b: &[f64],
    mu: f64,
    radius: f64,
) -> Qp {
    let n = x.len();
    let m = g_values.len();
    let nv = n + m;
    let mut h = vec![0.0; nv * nv];
    for i in 0..n {
        for j in 0..n {
            h[i * nv + j] = b[i * n + j];
        }
    }
    let mut g = df.to_vec();
    g.extend(std::iter::repeat_n(mu, m));
    let mut a = vec![0.0; m * nv];
    for j in 0..m {
        a[j * nv..j * nv + n].copy_from_slice(&dg[j]);
        a[j * nv + n + j] = -1.0;
    }
    let rhs: Vec<f64> = g_values.iter().map(|v| -v).collect();
    let mut lo: Vec<f64> = x.iter().map(|xi| (-radius).max(-xi)).collect();
    let mut hi: Vec<f64> = x.iter().map(|xi| radius.min(1.0 - xi)).collect();
    lo.extend(std::iter::repeat_n(0.0, m));
    hi.extend(std::iter::repeat_n(1e6, m));
    Qp {
        h,
        g,
        a,
        b: rhs,
        lo,
        hi,
    }
}

fn identity(n: usize) -> Vec<f64> {
    let mut b = vec![0.0; n * n];
    for i in 0..n {
        b[i * n + i] = 1.0;
    }
    b
}

/// Powell-damped BFGS update of B (row-major n×n) with step s and gradient change y.
fn bfgs_damped(b: &mut [f64], s: &[f64], y: &mut [f64]) {
    let n = s.len();
    let bs: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| b[i * n + j] * s[j]).sum())
        .collect();
    let sbs = dot(s, &bs);
    if sbs <= 1e-300 {
        return;
    }
    let sy = dot(s, y);
    if sy < 0.2 * sbs {
        let theta = 0.8 * sbs / (sbs - sy);
        for i in 0..n {
            y[i] = theta * y[i] + (1.0 - theta) * bs[i];
        }
    }
    let sy = dot(s, y);
    if sy <= 1e-300 {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] += y[i] * y[j] / sy - bs[i] * bs[j] / sbs;
        }
    }
}

//! The SQP's iterations: the state between them, one iteration (the QP
//! step, its model reduction, the trust-region test) and an accepted step's
//! update (damped BFGS, the stall test, the radius).

use super::*;

/// The SQP's state between iterations.
pub(super) struct Iterate<T> {
    /// The current point (scaled variables) and its evaluation.
    pub(super) x: Vec<f64>,
    pub(super) e: Eval<T>,
    /// ∇F and the constraints' Jacobian there.
    pub(super) df: Vec<f64>,
    pub(super) dg: Vec<Vec<f64>>,
    /// The damped-BFGS matrix (row-major n×n).
    pub(super) b: Vec<f64>,
    pub(super) radius: f64,
    /// The ℓ1 merit's penalty.
    pub(super) mu: f64,
    pub(super) lambda: Vec<f64>,
    /// F at the last accepted points (feasible ones), for the stall test.
    pub(super) history: Vec<f64>,
    pub(super) iterations: usize,
    pub(super) qps: usize,
    pub(super) gradients: usize,
}

impl<T: Clone> Iterate<T> {
    /// The run's outcome, before any polish.
    pub(super) fn outcome(&self, status: Reason) -> Outcome<T> {
        Outcome {
            values: (self.e.f, self.e.g.clone()),
            point: self.e.point.clone(),
            gradient: self.df.clone(),
            warm: Warm {
                hessian: self.b.clone(),
                multipliers: self.lambda.clone(),
                radius: self.radius,
                penalty: self.mu,
            },
            multipliers: self.lambda.clone(),
            iterations: self.iterations,
            qps: self.qps,
            gradients: self.gradients,
            status,
            polished: false,
        }
    }
}

impl<P: Problem> Target<'_, '_, P> {
    /// The state at `x0`: its evaluation and gradients, and the warm start's
    /// matrix, multipliers, radius and penalty when they fit.
    pub(super) fn start(
        &self,
        x0: &[f64],
        warm: Option<&Warm>,
        s: &Settings,
    ) -> Result<Iterate<P::Payload>, SqpError<P::Error>> {
        let n = x0.len();
        let e = self.eval(x0).map_err(SqpError::Start)?;
        let m = e.g.len();
        let (df, dg) = self.gradients(&e, s.fd_step).map_err(SqpError::Start)?;
        let warm = warm.filter(|w| w.hessian.len() == n * n && w.multipliers.len() == m);
        Ok(Iterate {
            x: x0.to_vec(),
            e,
            df,
            dg,
            b: warm.map_or_else(|| identity(n), |w| w.hessian.clone()),
            radius: warm.map_or(s.radius, |w| w.radius.clamp(1e-3, s.radius)),
            mu: warm.map_or(10.0, |w| w.penalty),
            lambda: warm.map_or_else(|| vec![0.0; m], |w| w.multipliers.clone()),
            history: Vec::new(),
            iterations: 0,
            qps: 0,
            gradients: 1,
        })
    }

    /// One iteration: the QP step, then the step taken or the trust region
    /// shrunk. `Some` when the run ends.
    pub(super) fn iterate(&self, it: &mut Iterate<P::Payload>, s: &Settings) -> Option<Reason> {
        let (n, m) = (it.x.len(), it.e.g.len());
        it.iterations += 1;
        let qp = step_qp(&it.x, &it.e.g, &it.df, &it.dg, &it.b, it.mu, it.radius);
        it.qps += 1;
        let sol = match qp.solve() {
            Ok(sol) => sol,
            Err(e) => return Some(Reason::QpFailed(e)),
        };
        let p = sol.p[..n].to_vec();
        let step = p.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let qp_lambda = sol.row_multipliers.clone();
        // The step is judged with the penalty its QP was solved with; the
        // penalty for the next QP grows with the multipliers (capped).
        let mu_qp = it.mu;
        if let Some(max_l) = qp_lambda.iter().copied().reduce(f64::max)
            && max_l > 0.5 * it.mu
        {
            it.mu = (2.0 * max_l).min(MU_MAX);
        }
        if step < s.step_tolerance {
            it.lambda = qp_lambda;
            return Some(Reason::Converged);
        }
        let e = &it.e;
        let model = |p: &[f64]| {
            e.f + dot(&it.df, p)
                + 0.5 * quad(&it.b, p)
                + mu_qp
                    * (0..m)
                        .map(|j| (e.g[j] + dot(&it.dg[j], p)).max(0.0))
                        .sum::<f64>()
        };
        let predicted = Self::merit(e, mu_qp) - model(&p);
        // Nothing left to gain in the model at a feasible point: a
        // stationary point, even where the step itself stays finite
        // (kinks, a radius pinned by the bounds).
        if e.g.iter().all(|g| *g <= 0.0) && predicted <= s.reduction_tolerance * (1.0 + e.f.abs()) {
            it.lambda = qp_lambda;
            return Some(Reason::Converged);
        }
        let xn: Vec<f64> =
            it.x.iter()
                .zip(&p)
                .map(|(a, b)| (a + b).clamp(0.0, 1.0))
                .collect();
        let trial = self.eval(&xn);
        let ratio = match (&trial, predicted > 0.0) {
            (Ok(t), true) => (Self::merit(e, mu_qp) - Self::merit(t, mu_qp)) / predicted,
            _ => -1.0,
        };
        if ratio > 0.1
            && let Ok(t) = trial
        {
            return self.accept(it, s, xn, t, qp_lambda, (ratio, step));
        }
        it.radius = 0.25 * step;
        (it.radius < s.min_radius).then_some(Reason::TrustRegionCollapsed)
    }

    /// An accepted step to `xn` (evaluated `t`): the gradients there, the
    /// damped BFGS update of the Lagrangian's Hessian, the stall test, and
    /// the radius by the step's `(ratio, length)`. `Some` when the run ends.
    fn accept(
        &self,
        it: &mut Iterate<P::Payload>,
        s: &Settings,
        xn: Vec<f64>,
        t: Eval<P::Payload>,
        qp_lambda: Vec<f64>,
        (ratio, step): (f64, f64),
    ) -> Option<Reason> {
        let (n, m) = (it.x.len(), it.e.g.len());
        it.gradients += 1;
        let Ok((dfn, dgn)) = self.gradients(&t, s.fd_step) else {
            return Some(Reason::GradientFailed);
        };
        // Damped BFGS on the Lagrangian's gradient.
        let grad_l = |df: &[f64], dg: &[Vec<f64>]| -> Vec<f64> {
            (0..n)
                .map(|k| df[k] + (0..m).map(|j| qp_lambda[j] * dg[j][k]).sum::<f64>())
                .collect()
        };
        let (l0, l1) = (grad_l(&it.df, &it.dg), grad_l(&dfn, &dgn));
        let sv: Vec<f64> = xn.iter().zip(&it.x).map(|(a, b)| a - b).collect();
        let mut y: Vec<f64> = l1.iter().zip(&l0).map(|(a, b)| a - b).collect();
        bfgs_damped(&mut it.b, &sv, &mut y);
        it.x = xn;
        it.e = t;
        let e = &it.e;
        if e.g.iter().all(|g| *g <= 0.0) {
            it.history.push(e.f);
        } else {
            it.history.clear();
        }
        let history = &it.history;
        if history.len() > STALL_STEPS
            && history[history.len() - 1 - STALL_STEPS] - e.f
                <= 1e3 * s.reduction_tolerance * (1.0 + e.f.abs())
        {
            it.df = dfn;
            it.lambda = qp_lambda;
            return Some(Reason::Stalled);
        }
        it.df = dfn;
        it.dg = dgn;
        it.lambda = qp_lambda;
        if ratio > 0.75 && step > 0.9 * it.radius {
            it.radius = (2.0 * it.radius).min(0.5);
        } else if ratio < 0.25 {
            it.radius *= 0.5;
        }
        None
    }
}

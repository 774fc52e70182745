//! The Nelder–Mead polish of a run that did not converge.

use super::*;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;

impl<P: Problem> Target<'_, '_, P> {
    /// Polishes a run that did not converge from its last iterate `it`:
    /// when the polish lowers the merit, `out` reports its point, with the
    /// gradient and multipliers there.
    pub(super) fn polish_into(
        &self,
        out: &mut Outcome<P::Payload>,
        it: &Iterate<P::Payload>,
        s: &Settings,
    ) {
        let mu = it.mu;
        let Some(better) = self.polish(&it.x, mu, s) else {
            return;
        };
        let current = Self::merit(&it.e, mu);
        if Self::merit(&better, mu) < current - 1e-12 * current.abs() {
            // Gradient and multipliers at the point reported, not at the
            // SQP's last iterate.
            let xb = better.point.x.clone();
            out.gradients += 1;
            if let Ok((dfb, dgb)) = self.gradients(&better, s.fd_step) {
                out.qps += 1;
                if let Ok(sol) = step_qp(&xb, &better.g, &dfb, &dgb, &it.b, mu, s.radius).solve() {
                    out.multipliers = sol.row_multipliers;
                }
                out.gradient = dfb;
            }
            out.values = (better.f, better.g.clone());
            out.point = better.point;
            out.polished = true;
        }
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

//! Single-input single-output state-space systems x' = A x + b u,
//! y = cᵀx + d u (time in s, frequencies in rad/s unless named `_hz`), and
//! their series connection: how a weighting's states are appended to a
//! model's.

use crate::error::{ModelError, Result};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// x' = A x + b u, y = cᵀx + d u.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix A, n × n, 1/s.
    pub a: DMatrix<f64>,
    /// Input column b, n.
    pub b: DVector<f64>,
    /// Output column c (the output row is cᵀ), n.
    pub c: DVector<f64>,
    /// Direct feed-through d.
    pub d: f64,
}

impl StateSpace {
    /// The identity y = u, with no state.
    pub fn identity() -> Self {
        Self {
            a: DMatrix::zeros(0, 0),
            b: DVector::zeros(0),
            c: DVector::zeros(0),
            d: 1.0,
        }
    }

    /// The number of states n.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// `self` followed by `then` (the output of `self` drives `then`):
    /// x = [x₁; x₂], A = [[A₁, 0], [b₂c₁ᵀ, A₂]], b = [b₁; b₂d₁],
    /// c = [d₂c₁; c₂], d = d₂d₁. For a quarter car's sprung acceleration
    /// (A₁, b₁, c₁, d₁ = 0) followed by a weighting (d₂ = 0), the result is
    /// the weighted acceleration with d = 0: the Lyapunov equation's
    /// augmented system.
    pub fn series(&self, then: &StateSpace) -> StateSpace {
        let (n1, n2) = (self.order(), then.order());
        let n = n1 + n2;
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&then.a);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&then.b * self.c.transpose()));
        let mut b = DVector::zeros(n);
        b.rows_mut(0, n1).copy_from(&self.b);
        b.rows_mut(n1, n2).copy_from(&(&then.b * self.d));
        let mut c = DVector::zeros(n);
        c.rows_mut(0, n1).copy_from(&(&self.c * then.d));
        c.rows_mut(n1, n2).copy_from(&then.c);
        StateSpace {
            a,
            b,
            c,
            d: then.d * self.d,
        }
    }

    /// The output multiplied by `k` (c and d scaled).
    pub fn scaled(mut self, k: f64) -> StateSpace {
        self.c *= k;
        self.d *= k;
        self
    }

    /// cᵀ(sI − A)⁻¹b + d at the complex frequency `s`, rad/s.
    pub fn response_s(&self, s: Complex64) -> Result<Complex64> {
        let n = self.order();
        let m = DMatrix::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
            diag - self.a[(i, j)]
        });
        let rhs = self.b.map(|v| Complex64::new(v, 0.0));
        let x = m.lu().solve(&rhs).ok_or(ModelError::Singular {
            frequency_hz: s.im / (2.0 * PI),
        })?;
        Ok(self
            .c
            .iter()
            .zip(x.iter())
            .map(|(&ci, xi)| xi * ci)
            .sum::<Complex64>()
            + self.d)
    }

    /// The frequency response at `f_hz`, Hz (s = j2πf).
    pub fn response(&self, f_hz: f64) -> Result<Complex64> {
        self.response_s(Complex64::new(0.0, 2.0 * PI * f_hz))
    }

    /// The k-th Markov parameter: d for k = 0, cᵀAᵏ⁻¹b after (the
    /// coefficients of s⁻ᵏ in the expansion at infinity; the first non-zero
    /// one is at the relative degree).
    pub fn markov(&self, k: usize) -> f64 {
        if k == 0 {
            return self.d;
        }
        let mut v = self.b.clone();
        for _ in 1..k {
            v = &self.a * v;
        }
        self.c.dot(&v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_order(tau: f64) -> StateSpace {
        // 1/(1 + τ s)
        StateSpace {
            a: DMatrix::from_element(1, 1, -1.0 / tau),
            b: DVector::from_element(1, 1.0 / tau),
            c: DVector::from_element(1, 1.0),
            d: 0.0,
        }
    }

    #[test]
    fn series_multiplies_the_responses() {
        let (g1, g2) = (first_order(0.1), first_order(0.02));
        let lead = StateSpace {
            d: 0.5,
            ..first_order(0.3)
        };
        for sys in [g1.series(&g2), lead.series(&g1), g2.series(&lead)] {
            assert_eq!(sys.order(), 2);
        }
        for f in [0.1, 1.0, 10.0, 100.0] {
            let s = Complex64::new(0.0, 2.0 * PI * f);
            let a = lead.response_s(s).expect("regular") * g1.response_s(s).expect("regular");
            let b = lead.series(&g1).response(f).expect("regular");
            assert!((a - b).norm() < 1e-14 * a.norm(), "{f}");
        }
        let id = StateSpace::identity();
        assert_eq!(id.series(&g1).response(3.0), g1.response(3.0));
        assert_eq!(g1.series(&id).response(3.0), g1.response(3.0));
    }

    #[test]
    fn a_pole_on_the_axis_is_singular() {
        let integrator = StateSpace {
            a: DMatrix::zeros(1, 1),
            b: DVector::from_element(1, 1.0),
            c: DVector::from_element(1, 1.0),
            d: 0.0,
        };
        assert_eq!(
            integrator.response(0.0),
            Err(ModelError::Singular { frequency_hz: 0.0 })
        );
        assert_eq!(integrator.markov(1), 1.0);
        assert_eq!(integrator.markov(2), 0.0);
    }
}

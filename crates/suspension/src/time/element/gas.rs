//! The paper's gas spring (Eq. 32, Table 5) as a force element.

use super::{ElementState, ForceElement, Linearised};
use crate::error::{Result, positive};

/// Fraction of the gas column beyond which the gas-spring force continues
/// along its tangent (C¹), so that no integrator meets the singularity at L0.
pub const GAS_GUARD: f64 = 0.98;

/// The paper's accumulator (Eq. 32, Table 5): two chambers free at rest,
/// F = sign(s)·A·p0·[(L0/(L0 − |s|))^m − 1], A = πD²/4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasSpring {
    /// Polytropic exponent m (–).
    pub m: f64,
    /// Initial pressure p0, Pa.
    pub p0: f64,
    /// Initial gas column length L0, m.
    pub l0: f64,
    /// Piston diameter D, m.
    pub d: f64,
}

impl GasSpring {
    /// Validates every value (> 0; m ≠ 1).
    pub fn new(m: f64, p0: f64, l0: f64, d: f64) -> Result<Self> {
        positive("gas_spring.m", m)?;
        if m == 1.0 {
            return Err(crate::ModelError::NotPositive {
                field: "gas_spring.m - 1",
                value: 0.0,
            });
        }
        Ok(Self {
            m,
            p0: positive("gas_spring.p0_pa", p0)?,
            l0: positive("gas_spring.l0_m", l0)?,
            d: positive("gas_spring.d_m", d)?,
        })
    }

    /// Table 5: m 1.27, p0 4 MPa, L0 15 mm, D 40 mm.
    pub fn paper() -> Self {
        Self {
            m: 1.27,
            p0: 4.0e6,
            l0: 0.015,
            d: 0.040,
        }
    }

    /// Piston area A = πD²/4, m².
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.d * self.d / 4.0
    }

    /// Small-stroke stiffness A·p0·m/L0, N/m.
    pub fn stiffness_at_rest(&self) -> f64 {
        self.area() * self.p0 * self.m / self.l0
    }

    /// Energy (J), force (N) and stiffness dF/d|s| (N/m) of the law itself
    /// at |s| = `a` (m), 0 ≤ a < L0, without the tangent continuation. With
    /// u = ln(L0/(L0 − a)): F = A·p0·(eᵐᵘ − 1) and
    /// E = A·p0·L0·[(e⁽ᵐ⁻¹⁾ᵘ − 1)/(m − 1) + e⁻ᵘ − 1], each term by `expm1`
    /// so that small strokes keep their digits (E ≈ k·a²/2 is a difference
    /// of two terms ≈ u).
    pub fn exact_law(&self, a: f64) -> (f64, f64, f64) {
        let ap = self.area() * self.p0;
        let u = -(-a / self.l0).ln_1p();
        (
            ap * self.l0 * (((self.m - 1.0) * u).exp_m1() / (self.m - 1.0) + (-u).exp_m1()),
            ap * (self.m * u).exp_m1(),
            ap * self.m / self.l0 * ((self.m + 1.0) * u).exp(),
        )
    }

    /// Force (N) and stored energy (J) at stroke `s` (m), by the exact law
    /// (the integrators' inner loop uses [`GasTable`](super::GasTable), the
    /// same law tabulated).
    pub fn force_energy(&self, s: f64) -> (f64, f64) {
        let a = s.abs();
        let guard = GAS_GUARD * self.l0;
        let (f, e) = if a <= guard {
            let (e, f, _) = self.exact_law(a);
            (f, e)
        } else {
            beyond_guard(self.exact_law(guard), a - guard)
        };
        (f.copysign(s), e)
    }
}

/// Force (N) and energy (J) `x` (m) beyond the guard, along the tangent of
/// the law's (energy, force, stiffness) there: the C¹ continuation that keeps
/// every integrator away from the singularity at L0.
#[inline(always)]
pub(super) fn beyond_guard((e, f, k): (f64, f64, f64), x: f64) -> (f64, f64) {
    (f + k * x, e + f * x + 0.5 * k * x * x)
}

impl ForceElement for GasSpring {
    fn name(&self) -> &'static str {
        "gas spring"
    }
    #[inline]
    fn state(&self, s: f64, _sd: f64) -> ElementState {
        let (force, energy) = self.force_energy(s);
        ElementState {
            force,
            power: 0.0,
            energy,
            engaged: false,
        }
    }
    /// The small-stroke stiffness A·p0·m/L0, its softest state.
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: self.stiffness_at_rest(),
            damping: 0.0,
        }
    }
    /// dF/d|s| = A·p0·m/L0·(L0/(L0 − |s|))^(m+1) grows with the stroke, so
    /// the bound is its value at `stroke`, capped at the guard (beyond it the
    /// tangent's slope holds): 31 times the stiffness at rest at the paper's
    /// 11.7 mm peak, 7190 times at the guard.
    fn stiffest(&self, stroke: f64) -> Linearised {
        let a = stroke.abs().min(GAS_GUARD * self.l0);
        Linearised {
            stiffness: self.exact_law(a).2.max(self.stiffness_at_rest()),
            damping: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gas_spring_force_is_the_derivative_of_its_energy() {
        let g = GasSpring::paper();
        for s in [-0.0147, -0.01, -1e-3, 2e-4, 5e-3, 0.0145, 0.0149] {
            let h = 1e-7;
            let (f, _) = g.force_energy(s);
            let de = (g.force_energy(s + h).1 - g.force_energy(s - h).1) / (2.0 * h);
            assert!(
                (f - de).abs() <= 1e-6 * f.abs().max(1.0),
                "{s}: {f} vs {de}"
            );
        }
    }
}

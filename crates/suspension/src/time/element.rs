//! The HVRS element of the time-domain model: a spring law (linear or the
//! paper's gas spring), a damper with a one-way throttle valve, and an
//! optional end-stop. It acts on the HVRS stroke s = zu − zh (positive in
//! compression); its force F(s, s') pushes the HVRS mass up and the wheel down.

use crate::error::{Result, non_negative, positive};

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

    /// Force (N) and stored energy (J) at stroke `s` (m).
    #[inline]
    pub fn force_energy(&self, s: f64) -> (f64, f64) {
        let a = s.abs();
        let ap = self.area() * self.p0;
        let guard = GAS_GUARD * self.l0;
        let law = |a: f64| {
            let r = self.l0 / (self.l0 - a);
            let rm1 = ((self.m - 1.0) * r.ln()).exp();
            let force = ap * (rm1 * r - 1.0);
            let energy = ap * (self.l0 / (self.m - 1.0) * (rm1 - 1.0) - a);
            (force, energy)
        };
        let (f, e) = if a <= guard {
            law(a)
        } else {
            let (fg, eg) = law(guard);
            let k = ap * self.m / self.l0 * (self.l0 / (self.l0 - guard)).powf(self.m + 1.0);
            let x = a - guard;
            (fg + k * x, eg + fg * x + 0.5 * k * x * x)
        };
        (f.copysign(s), e)
    }
}

/// The HVRS spring law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringLaw {
    /// F = k·s, k in N/m.
    Linear(f64),
    /// The paper's gas spring.
    Gas(GasSpring),
}

/// A hard stop: beyond |s| = `limit` a stiff spring engages (friction-free).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndStop {
    /// HVRS stroke limit Lh = u_h·Ls, m.
    pub limit: f64,
    /// Stop stiffness, N/m.
    pub stiffness: f64,
}

impl EndStop {
    /// Validates the values (> 0).
    pub fn new(limit: f64, stiffness: f64) -> Result<Self> {
        Ok(Self {
            limit: positive("endstop.limit", limit)?,
            stiffness: positive("endstop.stiffness", stiffness)?,
        })
    }
}

/// The whole HVRS element between the HVRS mass and the wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HvrsElement {
    /// Spring law.
    pub spring: SpringLaw,
    /// Damping ch while the stroke grows, N·s/m.
    pub damping: f64,
    /// Ratio of the return-stroke damping to ch (the one-way valve; 1 = symmetric).
    pub return_ratio: f64,
    /// Optional end-stop.
    pub endstop: Option<EndStop>,
}

/// Force on the HVRS mass and what it dissipates and stores, at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementState {
    /// Force pushing the HVRS mass up (and the wheel down), N.
    pub force: f64,
    /// Power dissipated by the damper, W.
    pub power: f64,
    /// Energy stored in the spring and the stop, J.
    pub energy: f64,
    /// True when the stop is engaged.
    pub at_stop: bool,
}

impl HvrsElement {
    /// A linear, symmetric element: kh (N/m), ch (N·s/m), no stop.
    pub fn linear(kh: f64, ch: f64) -> Result<Self> {
        Ok(Self {
            spring: SpringLaw::Linear(non_negative("kh", kh)?),
            damping: non_negative("ch", ch)?,
            return_ratio: 1.0,
            endstop: None,
        })
    }

    /// The gas spring with a one-way valve of return ratio r (0 < r ≤ 1 in use;
    /// any r ≥ 0 is accepted).
    pub fn gas(gas: GasSpring, ch: f64, return_ratio: f64) -> Result<Self> {
        Ok(Self {
            spring: SpringLaw::Gas(gas),
            damping: non_negative("ch", ch)?,
            return_ratio: non_negative("return_ratio", return_ratio)?,
            endstop: None,
        })
    }

    /// The same element with an end-stop.
    pub fn with_endstop(self, stop: EndStop) -> Self {
        Self {
            endstop: Some(stop),
            ..self
        }
    }

    /// Force, damper power and stored energy at stroke `s` (m) and stroke rate `sd` (m/s).
    #[inline]
    pub fn state(&self, s: f64, sd: f64) -> ElementState {
        let (fs, es) = match self.spring {
            SpringLaw::Linear(k) => (k * s, 0.5 * k * s * s),
            SpringLaw::Gas(g) => g.force_energy(s),
        };
        let c = if s * sd > 0.0 {
            self.damping
        } else {
            self.damping * self.return_ratio
        };
        let (mut force, mut energy, mut at_stop) = (fs + c * sd, es, false);
        if let Some(stop) = self.endstop {
            let over = s.abs() - stop.limit;
            if over > 0.0 {
                force += (stop.stiffness * over).copysign(s);
                energy += 0.5 * stop.stiffness * over * over;
                at_stop = true;
            }
        }
        ElementState {
            force,
            power: c * sd * sd,
            energy,
            at_stop,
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

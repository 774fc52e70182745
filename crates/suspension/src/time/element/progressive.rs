//! A progressive (hardening) spring, the common model of a bump rubber.

use super::{ElementState, ForceElement, Linearised};
use crate::error::{Result, positive};

/// F = k·s·(1 + (s/s₀)²), stored energy k·(s²/2 + s⁴/(4·s₀²)): the
/// stiffness k at rest, doubled at |s| = s₀/√3 and quadrupled at s₀·1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressiveSpring {
    /// Stiffness at rest k, N/m.
    pub stiffness: f64,
    /// Stroke s₀ at which the cubic term equals the linear one, m.
    pub s0: f64,
}

impl ProgressiveSpring {
    /// Validates the values (> 0, finite).
    pub fn new(stiffness: f64, s0: f64) -> Result<Self> {
        Ok(Self {
            stiffness: positive("progressive_spring.stiffness", stiffness)?,
            s0: positive("progressive_spring.s0_m", s0)?,
        })
    }
}

impl ForceElement for ProgressiveSpring {
    fn name(&self) -> &'static str {
        "progressive spring"
    }
    #[inline]
    fn state(&self, s: f64, _sd: f64) -> ElementState {
        let r = s / self.s0;
        let r2 = r * r;
        ElementState {
            force: self.stiffness * s * (1.0 + r2),
            power: 0.0,
            energy: self.stiffness * s * s * (0.5 + 0.25 * r2),
            engaged: false,
        }
    }
    /// dF/ds = k at rest.
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: self.stiffness,
            damping: 0.0,
        }
    }
    /// dF/ds = k·(1 + 3(s/s₀)²) grows with |s|: its value at `stroke`.
    fn stiffest(&self, stroke: f64) -> Linearised {
        let r = stroke / self.s0;
        Linearised {
            stiffness: self.stiffness * (1.0 + 3.0 * r * r),
            damping: 0.0,
        }
    }
}

//! Linear springs and dampers: the links of a network as force elements.

use super::{ElementState, ForceElement, Linearised};
use crate::error::{Result, non_negative};

/// F = k·s, stored energy ½k·s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpring {
    /// Stiffness, N/m.
    pub stiffness: f64,
}

impl LinearSpring {
    /// A spring of stiffness `k` N/m (≥ 0).
    pub fn new(k: f64) -> Result<Self> {
        Ok(Self {
            stiffness: non_negative("stiffness", k)?,
        })
    }
}

impl ForceElement for LinearSpring {
    fn name(&self) -> &'static str {
        "linear spring"
    }
    fn state(&self, s: f64, _sd: f64) -> ElementState {
        ElementState {
            force: self.stiffness * s,
            power: 0.0,
            energy: 0.5 * self.stiffness * s * s,
            engaged: false,
        }
    }
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: self.stiffness,
            damping: 0.0,
        }
    }
    fn stiffest(&self, _stroke: f64) -> Linearised {
        self.linearised()
    }
    fn as_linear(&self) -> Option<Linearised> {
        Some(self.linearised())
    }
}

/// F = c·ṡ, dissipating c·ṡ².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearDamper {
    /// Damping, N·s/m.
    pub damping: f64,
}

impl LinearDamper {
    /// A damper of coefficient `c` N·s/m (≥ 0).
    pub fn new(c: f64) -> Result<Self> {
        Ok(Self {
            damping: non_negative("damping", c)?,
        })
    }
}

impl ForceElement for LinearDamper {
    fn name(&self) -> &'static str {
        "linear damper"
    }
    fn state(&self, _s: f64, sd: f64) -> ElementState {
        ElementState {
            force: self.damping * sd,
            power: self.damping * sd * sd,
            energy: 0.0,
            engaged: false,
        }
    }
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: 0.0,
            damping: self.damping,
        }
    }
    fn stiffest(&self, _stroke: f64) -> Linearised {
        self.linearised()
    }
    fn as_linear(&self) -> Option<Linearised> {
        Some(self.linearised())
    }
}

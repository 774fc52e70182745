//! A friction-free end-stop.

use super::{ElementState, ForceElement, Linearised};
use crate::error::{Result, positive};

/// A hard stop: beyond |s| = `limit` a stiff spring engages (friction-free).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndStop {
    /// Stroke limit (for the HVRS Lh = u_h·Ls), m.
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

impl ForceElement for EndStop {
    fn name(&self) -> &'static str {
        "end-stop"
    }
    #[inline]
    fn state(&self, s: f64, _sd: f64) -> ElementState {
        let over = s.abs() - self.limit;
        if over > 0.0 {
            ElementState {
                force: (self.stiffness * over).copysign(s),
                power: 0.0,
                energy: 0.5 * self.stiffness * over * over,
                engaged: true,
            }
        } else {
            ElementState::default()
        }
    }
    /// Engaged: the stiffest case for the step limit.
    fn builtin(&self) -> Option<super::Builtin> {
        Some(super::Builtin::EndStop(*self))
    }
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: self.stiffness,
            damping: 0.0,
        }
    }
}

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
    fn state(&self, s: f64, sd: f64) -> ElementState {
        self.state_on(self.piece(s, sd), s, sd)
    }
    /// 0 within the limit (the stop engages strictly beyond |s| = limit),
    /// 1 beyond +limit, 2 beyond −limit: the force's slope jumps by k_stop
    /// at each.
    #[inline]
    fn piece(&self, s: f64, _sd: f64) -> u8 {
        if s > self.limit {
            1
        } else if s < -self.limit {
            2
        } else {
            0
        }
    }
    #[inline]
    fn state_on(&self, piece: u8, s: f64, _sd: f64) -> ElementState {
        let (over, sign) = match piece {
            1 => (s - self.limit, 1.0),
            2 => (-s - self.limit, -1.0),
            _ => return ElementState::default(),
        };
        ElementState {
            force: sign * self.stiffness * over,
            power: 0.0,
            energy: 0.5 * self.stiffness * over * over,
            engaged: true,
        }
    }
    /// Free at rest: no stiffness, no damping.
    fn linearised(&self) -> Linearised {
        Linearised::default()
    }
    /// The stop's stiffness once `stroke` reaches beyond the limit, else
    /// nothing.
    fn stiffest(&self, stroke: f64) -> Linearised {
        Linearised {
            stiffness: if stroke.abs() > self.limit {
                self.stiffness
            } else {
                0.0
            },
            damping: 0.0,
        }
    }
}

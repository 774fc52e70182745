//! A damper with a one-way throttle valve.

use super::{ElementState, ForceElement, Linearised};
use crate::error::{Result, non_negative};

/// Damping c while the stroke grows in magnitude (s·ṡ > 0), r·c while it
/// shrinks: the paper's one-way throttle valve (it gives no r; r = 1 is a
/// symmetric damper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneWayDamper {
    /// Damping while the stroke grows, N·s/m.
    pub damping: f64,
    /// Return-stroke damping / `damping` (–).
    pub return_ratio: f64,
}

impl OneWayDamper {
    /// A valve of damping `c` N·s/m (≥ 0) and return ratio `r` (≥ 0).
    pub fn new(c: f64, r: f64) -> Result<Self> {
        Ok(Self {
            damping: non_negative("ch", c)?,
            return_ratio: non_negative("return_ratio", r)?,
        })
    }
}

impl OneWayDamper {
    /// The damping of each piece, N·s/m: [r·c (piece 0, the return
    /// stroke), c (piece 1, the stroke growing)], what `state_on` weighs
    /// the rate by (the inner loop computes it once, not at every stage).
    #[inline(always)]
    pub(crate) fn dampings(&self) -> [f64; 2] {
        [self.damping * self.return_ratio, self.damping]
    }

    /// The state at rate `sd` (m/s) with damping `c` (N·s/m), one of
    /// [`OneWayDamper::dampings`].
    #[inline(always)]
    pub(crate) fn state_damped(c: f64, sd: f64) -> ElementState {
        ElementState {
            force: c * sd,
            power: c * sd * sd,
            energy: 0.0,
            engaged: false,
        }
    }
}

impl ForceElement for OneWayDamper {
    fn name(&self) -> &'static str {
        "one-way valve"
    }
    #[inline]
    fn state(&self, s: f64, sd: f64) -> ElementState {
        self.state_on(self.piece(s, sd), s, sd)
    }
    /// 1 while the stroke grows (s·ṡ > 0: damping c), 0 otherwise (r·c,
    /// also at s·ṡ = 0, as from rest). Across s = 0 the force jumps by
    /// (1 − r)·c·ṡ; at ṡ = 0 its slope does. A symmetric valve (r = 1) is
    /// smooth: one piece.
    #[inline]
    fn piece(&self, s: f64, sd: f64) -> u8 {
        u8::from(self.return_ratio != 1.0 && s * sd > 0.0)
    }
    #[inline]
    fn state_on(&self, piece: u8, _s: f64, sd: f64) -> ElementState {
        let [back, open] = self.dampings();
        Self::state_damped(if piece == 1 { open } else { back }, sd)
    }
    /// The valve open (c, the design's ch): what a linear model of the
    /// element takes.
    fn linearised(&self) -> Linearised {
        Linearised {
            stiffness: 0.0,
            damping: self.damping,
        }
    }
    /// The most damped piece at any stroke: the valve open (c), or the
    /// return stroke (r·c) with a return ratio above 1.
    fn stiffest(&self, _stroke: f64) -> Linearised {
        Linearised {
            stiffness: 0.0,
            damping: if self.return_ratio > 1.0 {
                self.damping * self.return_ratio
            } else {
                self.damping
            },
        }
    }
}

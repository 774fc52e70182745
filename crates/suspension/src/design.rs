//! The five dimensionless design variables of the HVRS suspension.

use crate::error::{Result, positive};
use crate::vehicle::Vehicle;

/// The shock absorber of the paper's Table 1, N·s/m.
pub const PAPER_CS: f64 = 9613.0;

/// An HVRS design in the paper's dimensionless variables.
///
/// Physical values follow from a [`Vehicle`] by [`Design::physical`]:
/// cs = 2ξ√(ks·ms), kh = δ·ks, ch = χ·cu, mh = ς·mu.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Design {
    delta: f64,
    chi: f64,
    varsigma: f64,
    u_h: f64,
    xi: f64,
}

/// The physical element values of a design on a given vehicle, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HvrsElements {
    /// Shock-absorber damping cs, N·s/m.
    pub cs: f64,
    /// HVRS spring stiffness kh, N/m.
    pub kh: f64,
    /// HVRS damping ch, N·s/m.
    pub ch: f64,
    /// HVRS mass mh, kg.
    pub mh: f64,
}

impl Design {
    /// Builds a design, checking that each variable is finite and positive.
    ///
    /// * `delta` δ = kh/ks, stiffness ratio (–)
    /// * `chi` χ = ch/cu, damping ratio of HVRS to tyre (–)
    /// * `varsigma` ς = mh/mu, mass ratio (–)
    /// * `u_h` HVRS stroke / suspension stroke (–), used by the paper's P(H) blend
    /// * `xi` ξ = cs/(2√(ks·ms)), suspension damping ratio (–)
    pub fn new(delta: f64, chi: f64, varsigma: f64, u_h: f64, xi: f64) -> Result<Self> {
        Ok(Self {
            delta: positive("delta", delta)?,
            chi: positive("chi", chi)?,
            varsigma: positive("varsigma", varsigma)?,
            u_h: positive("u_h", u_h)?,
            xi: positive("xi", xi)?,
        })
    }

    /// The paper's design (Table 2): δ 1.5, χ 5, ς 0.01, u_h 0.1, and the
    /// shock absorber of Table 1, cs = 9613 N·s/m exactly, which on the Table 1
    /// vehicle is ξ = 9613/(2√(ks·ms)) = 0.250013 (Table 2 rounds it to 0.25).
    pub fn paper() -> Self {
        let v = Vehicle::paper();
        Self {
            delta: 1.5,
            chi: 5.0,
            varsigma: 0.01,
            u_h: 0.1,
            xi: PAPER_CS / (2.0 * (v.ks() * v.ms()).sqrt()),
        }
    }

    /// δ = kh/ks (–).
    pub fn delta(&self) -> f64 {
        self.delta
    }
    /// χ = ch/cu (–).
    pub fn chi(&self) -> f64 {
        self.chi
    }
    /// ς = mh/mu (–).
    pub fn varsigma(&self) -> f64 {
        self.varsigma
    }
    /// u_h = HVRS stroke / suspension stroke (–).
    pub fn u_h(&self) -> f64 {
        self.u_h
    }
    /// ξ = cs/(2√(ks·ms)) (–).
    pub fn xi(&self) -> f64 {
        self.xi
    }

    /// The physical element values on `vehicle`.
    ///
    /// With a tyre without damping (cu = 0) the HVRS damping ch = χ·cu is zero.
    pub fn physical(&self, vehicle: &Vehicle) -> HvrsElements {
        HvrsElements {
            cs: vehicle.shock_absorber_for(self.xi),
            kh: self.delta * vehicle.ks(),
            ch: self.chi * vehicle.cu(),
            mh: self.varsigma * vehicle.mu(),
        }
    }
}

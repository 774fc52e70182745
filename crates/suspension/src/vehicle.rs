//! The quarter-car vehicle: masses, suspension spring, tyre.

use crate::error::{Result, non_negative, positive};

/// A quarter car without its shock absorber (whose coefficient follows from the
/// design's damping ratio). All values SI.
///
/// Fields are private so that every `Vehicle` has passed validation; read them
/// with the accessors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    ms: f64,
    mu: f64,
    ks: f64,
    ku: f64,
    cu: f64,
    g: f64,
}

impl Vehicle {
    /// Builds a vehicle, checking every value.
    ///
    /// * `ms` sprung mass, kg (> 0)
    /// * `mu` unsprung mass, kg (> 0)
    /// * `ks` suspension stiffness, N/m (> 0)
    /// * `ku` tyre stiffness, N/m (> 0)
    /// * `cu` tyre damping, N·s/m (≥ 0)
    /// * `g` gravitational acceleration, m/s² (> 0), used for the relative
    ///   dynamic load Fd/G with G = (ms + mu)·g
    pub fn new(ms: f64, mu: f64, ks: f64, ku: f64, cu: f64, g: f64) -> Result<Self> {
        Ok(Self {
            ms: positive("ms", ms)?,
            mu: positive("mu", mu)?,
            ks: positive("ks", ks)?,
            ku: positive("ku", ku)?,
            cu: non_negative("cu", cu)?,
            g: positive("g", g)?,
        })
    }

    /// The vehicle of the paper's Table 1: ms 2400 kg, mu 125 kg, ks 154 N/mm,
    /// ku 1940 N/mm, cu 786 N·s/m, g 9.8 m/s².
    pub fn paper() -> Self {
        Self {
            ms: 2400.0,
            mu: 125.0,
            ks: 154_000.0,
            ku: 1_940_000.0,
            cu: 786.0,
            g: 9.8,
        }
    }

    /// Sprung mass, kg.
    pub fn ms(&self) -> f64 {
        self.ms
    }
    /// Unsprung (wheel) mass, kg.
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// Suspension spring stiffness, N/m.
    pub fn ks(&self) -> f64 {
        self.ks
    }
    /// Tyre stiffness, N/m.
    pub fn ku(&self) -> f64 {
        self.ku
    }
    /// Tyre damping, N·s/m.
    pub fn cu(&self) -> f64 {
        self.cu
    }
    /// Gravitational acceleration, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// Static weight G = (ms + mu)·g, N: the reference of the relative dynamic load.
    pub fn weight(&self) -> f64 {
        (self.ms + self.mu) * self.g
    }

    /// Shock-absorber coefficient for a damping ratio ξ: cs = 2ξ√(ks·ms), N·s/m.
    pub fn shock_absorber_for(&self, xi: f64) -> f64 {
        2.0 * xi * (self.ks * self.ms).sqrt()
    }

    /// The same vehicle with another tyre damping `cu`, N·s/m (≥ 0).
    pub fn with_cu(self, cu: f64) -> Result<Self> {
        Ok(Self {
            cu: non_negative("cu", cu)?,
            ..self
        })
    }
}

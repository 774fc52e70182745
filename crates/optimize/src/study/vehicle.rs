//! The `vehicle` block: the quarter car of the paper's Table 1 by default.

use super::Ctx;
use crate::error::StudyError;
use serde::Deserialize;
use suspension::Vehicle;

/// The vehicle block; every key defaults to the paper's Table 1 (SI units).
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleFile {
    /// Sprung mass, kg (> 0).
    ms: f64,
    /// Unsprung mass, kg (> 0).
    mu: f64,
    /// Suspension stiffness, N/m (> 0).
    ks: f64,
    /// Tyre stiffness, N/m (> 0).
    ku: f64,
    /// Tyre damping, N·s/m (≥ 0).
    cu: f64,
    /// Gravitational acceleration, m/s² (> 0).
    g: f64,
}

impl Default for VehicleFile {
    fn default() -> Self {
        let v = Vehicle::paper();
        Self {
            ms: v.ms(),
            mu: v.mu(),
            ks: v.ks(),
            ku: v.ku(),
            cu: v.cu(),
            g: v.g(),
        }
    }
}

impl VehicleFile {
    /// The validated vehicle (errors name `vehicle.<key>`).
    pub fn resolve(&self, ctx: &Ctx) -> Result<Vehicle, StudyError> {
        // Each key on its own, so that every bad one is reported.
        use suspension::ModelError::{Negative, NotPositive};
        let keys = [
            ("ms", self.ms),
            ("mu", self.mu),
            ("ks", self.ks),
            ("ku", self.ku),
            ("cu", self.cu),
            ("g", self.g),
        ];
        super::each(keys.map(|(field, value)| {
            let zero_ok = field == "cu";
            if value.is_finite() && (value > 0.0 || zero_ok && value == 0.0) {
                Ok(())
            } else if zero_ok {
                Err(ctx.model("vehicle", Negative { field, value }))
            } else {
                Err(ctx.model("vehicle", NotPositive { field, value }))
            }
        }))?;
        Vehicle::new(self.ms, self.mu, self.ks, self.ku, self.cu, self.g)
            .map_err(|e| ctx.model("vehicle", e))
    }
}

/// A scenario's changes to the vehicle: any of `ms`, `mu`, `ks`, `ku`, `cu`
/// (SI, as in the vehicle block); the rest is the study's vehicle.
#[derive(Debug, Clone, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleChanges {
    /// Sprung mass, kg (> 0).
    ms: Option<f64>,
    /// Unsprung mass, kg (> 0).
    mu: Option<f64>,
    /// Suspension stiffness, N/m (> 0).
    ks: Option<f64>,
    /// Tyre stiffness, N/m (> 0).
    ku: Option<f64>,
    /// Tyre damping, N·s/m (≥ 0).
    cu: Option<f64>,
}

impl VehicleFile {
    /// This vehicle with a scenario's changes.
    pub fn changed(&self, c: &VehicleChanges) -> Self {
        Self {
            ms: c.ms.unwrap_or(self.ms),
            mu: c.mu.unwrap_or(self.mu),
            ks: c.ks.unwrap_or(self.ks),
            ku: c.ku.unwrap_or(self.ku),
            cu: c.cu.unwrap_or(self.cu),
            g: self.g,
        }
    }
}

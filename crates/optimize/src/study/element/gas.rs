//! `{"type": "gas_spring"}`: the paper's gas spring (Table 5) with a
//! one-way valve, its keys, validation, report and build.

use super::StudyElement;
use crate::error::StudyError;
use crate::study::Ctx;
use serde::{Deserialize, Serialize};
use suspension::ModelError;
use suspension::time::{GasSpring, HvrsElement};

/// The paper's gas spring (Table 5) with a one-way valve, as written and,
/// validated, as chosen.
#[derive(Debug, Clone, Copy, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSpringFile {
    /// Return-stroke damping / ch (an assumption; the paper gives none).
    #[serde(default = "default_return_ratio")]
    pub return_ratio: f64,
    /// Polytropic exponent.
    #[serde(default = "default_gas_m")]
    pub m: f64,
    /// Initial pressure, Pa.
    #[serde(default = "default_gas_p0")]
    pub p0_pa: f64,
    /// Initial gas column, m.
    #[serde(default = "default_gas_l0")]
    pub l0_m: f64,
    /// Piston diameter, m.
    #[serde(default = "default_gas_d")]
    pub d_m: f64,
}

fn default_return_ratio() -> f64 {
    0.1
}
fn default_gas_m() -> f64 {
    GasSpring::paper().m
}
fn default_gas_p0() -> f64 {
    GasSpring::paper().p0
}
fn default_gas_l0() -> f64 {
    GasSpring::paper().l0
}
fn default_gas_d() -> f64 {
    GasSpring::paper().d
}

/// The gas spring as reported in a result's conventions.
#[derive(Debug, Clone, Serialize)]
pub struct GasSpringReport {
    /// Polytropic exponent.
    m: f64,
    /// Initial pressure, Pa.
    p0_pa: f64,
    /// Initial gas column, m.
    l0_m: f64,
    /// Piston diameter, m.
    d_m: f64,
    /// Return-stroke damping / ch.
    return_ratio: f64,
    /// Stiffness at rest, N/m.
    stiffness_at_rest_n_m: f64,
}

impl GasSpringFile {
    /// The accumulator (its values checked by [`StudyElement::validate`]).
    fn gas(&self) -> Result<GasSpring, ModelError> {
        GasSpring::new(self.m, self.p0_pa, self.l0_m, self.d_m)
    }
}

impl StudyElement for GasSpringFile {
    type Report = GasSpringReport;
    const LABEL: &'static str = "gas spring";

    fn validate(self, prefix: &str, ctx: &Ctx) -> Result<Self, StudyError> {
        if !(self.return_ratio.is_finite() && self.return_ratio >= 0.0) {
            return Err(ctx.value(
                &format!("{prefix}.return_ratio"),
                "must be finite and non-negative",
                &serde_json::json!(self.return_ratio),
            ));
        }
        self.gas().map_err(|e| ctx.model("", e))?;
        Ok(self)
    }

    fn report(&self) -> GasSpringReport {
        let gas = GasSpring {
            m: self.m,
            p0: self.p0_pa,
            l0: self.l0_m,
            d: self.d_m,
        };
        GasSpringReport {
            m: gas.m,
            p0_pa: gas.p0,
            l0_m: gas.l0,
            d_m: gas.d,
            return_ratio: self.return_ratio,
            stiffness_at_rest_n_m: gas.stiffness_at_rest(),
        }
    }

    fn build(&self, _kh: f64, ch: f64) -> Result<HvrsElement, ModelError> {
        HvrsElement::gas(self.gas()?, ch, self.return_ratio)
    }
}

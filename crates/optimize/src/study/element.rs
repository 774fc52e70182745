//! The HVRS element of a simulation (`hvrs_element`) and its end-stop
//! (`endstop`): the file keys, their validation, how they are reported, and
//! the time models of a design built from them. A new element type is a
//! variant here and one [`ForceElement`](suspension::time::ForceElement) file
//! in the model crate.

use super::Ctx;
use crate::error::StudyError;
use serde::{Deserialize, Serialize};
use suspension::time::{EndStop, GasSpring, HvrsElement, TimeModel};
use suspension::{Design, FrequencyModel, ModelError};

/// `hvrs_element` as written.
#[derive(Debug, Clone, Default, schemars::JsonSchema, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ElementFile {
    /// kh and ch of the design, symmetric.
    #[default]
    Linear,
    /// The paper's gas spring (Table 5) with a one-way valve.
    GasSpring {
        /// Return-stroke damping / ch (an assumption; the paper gives none).
        #[serde(default = "default_return_ratio")]
        return_ratio: f64,
        /// Polytropic exponent.
        #[serde(default = "default_gas_m")]
        m: f64,
        /// Initial pressure, Pa.
        #[serde(default = "default_gas_p0")]
        p0_pa: f64,
        /// Initial gas column, m.
        #[serde(default = "default_gas_l0")]
        l0_m: f64,
        /// Piston diameter, m.
        #[serde(default = "default_gas_d")]
        d_m: f64,
    },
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

/// The HVRS element of a simulation, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ElementChoice {
    /// kh and ch of the design, symmetric.
    Linear,
    /// The gas spring with a one-way valve of this return ratio.
    GasSpring {
        /// The accumulator.
        gas: GasSpring,
        /// Return-stroke damping / ch.
        return_ratio: f64,
    },
}

impl ElementFile {
    /// The validated element; errors name `<prefix>.<key>`.
    pub fn resolve(&self, prefix: &str, ctx: &Ctx) -> Result<ElementChoice, StudyError> {
        Ok(match *self {
            ElementFile::Linear => ElementChoice::Linear,
            ElementFile::GasSpring {
                return_ratio,
                m,
                p0_pa,
                l0_m,
                d_m,
            } => {
                if !(return_ratio.is_finite() && return_ratio >= 0.0) {
                    return Err(ctx.value(
                        &format!("{prefix}.return_ratio"),
                        "must be finite and non-negative",
                        &serde_json::json!(return_ratio),
                    ));
                }
                let gas = GasSpring::new(m, p0_pa, l0_m, d_m).map_err(|e| ctx.model("", e))?;
                ElementChoice::GasSpring { gas, return_ratio }
            }
        })
    }
}

/// The element as reported in a result's conventions.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ElementReport {
    /// kh and ch of the design.
    Linear,
    /// The gas spring.
    GasSpring {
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
    },
}

impl ElementChoice {
    /// How the element is reported.
    pub fn report(&self) -> ElementReport {
        match *self {
            ElementChoice::Linear => ElementReport::Linear,
            ElementChoice::GasSpring { gas, return_ratio } => ElementReport::GasSpring {
                m: gas.m,
                p0_pa: gas.p0,
                l0_m: gas.l0,
                d_m: gas.d,
                return_ratio,
                stiffness_at_rest_n_m: gas.stiffness_at_rest(),
            },
        }
    }

    /// A short name for legends ("linear", "gas spring").
    pub fn label(&self) -> &'static str {
        match self {
            ElementChoice::Linear => "linear",
            ElementChoice::GasSpring { .. } => "gas spring",
        }
    }
}

/// `endstop` as written (absent: no stop; `{}`: the defaults).
#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndstopFile {
    /// Ls, m; the HVRS limit is u_h·Ls. Default: three RMS deflections of the
    /// traditional car at ξ = 0.25 on the study's road.
    suspension_stroke_m: Option<f64>,
    /// Stop stiffness, N/m. Default: ten times the element's stiffness at rest.
    stiffness_n_m: Option<f64>,
}

/// The end-stop of a simulation (values as given; defaults resolved per design).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndstopChoice {
    /// Suspension stroke Ls, m; the HVRS limit is u_h·Ls. None: three RMS
    /// deflections of the traditional reference (ξ = 0.25) on the study's road.
    pub suspension_stroke_m: Option<f64>,
    /// Stop stiffness, N/m. None: ten times the HVRS spring's stiffness at rest.
    pub stiffness_n_m: Option<f64>,
}

impl EndstopFile {
    /// The validated stop (errors name `endstop.<key>`).
    pub fn resolve(&self, ctx: &Ctx) -> Result<EndstopChoice, StudyError> {
        for (field, v) in [
            ("endstop.suspension_stroke_m", self.suspension_stroke_m),
            ("endstop.stiffness_n_m", self.stiffness_n_m),
        ] {
            if let Some(v) = v {
                ctx.positive(field, v)?;
            }
        }
        Ok(EndstopChoice {
            suspension_stroke_m: self.suspension_stroke_m,
            stiffness_n_m: self.stiffness_n_m,
        })
    }
}

/// The default suspension stroke: three RMS deflections of the traditional
/// suspension at ξ = 0.25 on the model's road (frequency domain), m.
pub fn reference_stroke(model: &FrequencyModel) -> Result<f64, ModelError> {
    let reference = Design::new(
        1.0,
        1.0,
        0.01,
        0.1,
        suspension::frequency::blend::REFERENCE_XI,
    )?;
    Ok(3.0 * model.evaluate(&reference)?.traditional.deflection_rms)
}

/// The traditional and the HVRS time models of a design.
pub fn time_models(
    model: &FrequencyModel,
    element: ElementChoice,
    endstop: Option<EndstopChoice>,
    design: &Design,
) -> Result<(TimeModel, TimeModel), ModelError> {
    let (trad, hvrs) = model.networks(design)?;
    let e = design.physical(model.design_vehicle());
    let base = match element {
        ElementChoice::Linear => HvrsElement::linear(e.kh, e.ch)?,
        ElementChoice::GasSpring { gas, return_ratio } => {
            HvrsElement::gas(gas, e.ch, return_ratio)?
        }
    };
    let hvrs_model = match endstop {
        None if element == ElementChoice::Linear => TimeModel::linear(&hvrs),
        None => TimeModel::with_element(&hvrs, base)?,
        Some(stop) => {
            let stroke = match stop.suspension_stroke_m {
                Some(s) => s,
                None => reference_stroke(model)?,
            };
            let k_rest = base.linearised().stiffness;
            let stiffness = stop.stiffness_n_m.unwrap_or(10.0 * k_rest);
            TimeModel::with_element(
                &hvrs,
                base.with_endstop(EndStop::new(design.u_h() * stroke, stiffness)?),
            )?
        }
    };
    Ok((TimeModel::linear(&trad), hvrs_model))
}

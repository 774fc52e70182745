//! The HVRS element of a simulation (`hvrs_element`) and its end-stop
//! (`endstop`): the file keys, their validation, how they are reported, and
//! the time models of a design built from them. Each element a study file
//! can select is one file here whose type implements [`StudyElement`] (its
//! keys, validation, report, legend label and build) and one line in the
//! `elements!` list below, beside its
//! [`ForceElement`](suspension::time::ForceElement) in the model crate.

mod gas;
mod progressive;

pub use gas::{GasSpringFile, GasSpringReport};
pub use progressive::{ProgressiveFile, ProgressiveReport};

use super::Ctx;
use crate::error::StudyError;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;
use suspension::time::{EndStop, HvrsElement, TimeModel};
use suspension::{Design, FrequencyModel, ModelError};

/// An HVRS element a study file selects by its `"type"`: the type is its
/// keys as written (serde and the schema), and, validated, the choice.
pub trait StudyElement: Copy + PartialEq + Debug {
    /// What a result's conventions say of it (beside its `type`).
    type Report: Serialize;
    /// A short name for legends and summaries ("gas spring").
    const LABEL: &'static str;
    /// The element validated; errors name `<prefix>.<key>`.
    fn validate(self, prefix: &str, ctx: &Ctx) -> Result<Self, StudyError>;
    /// How it is reported.
    fn report(&self) -> Self::Report;
    /// The HVRS element of a design whose spring is `kh` (N/m) and damper
    /// `ch` (N·s/m).
    fn build(&self, kh: f64, ch: f64) -> Result<HvrsElement, ModelError>;
}

/// The study file's element types, from one list: each entry a variant
/// (its `"type"` in snake case) and a [`StudyElement`] type. `linear`, the
/// design's kh and ch as the network has them, is always there (and the
/// default).
macro_rules! elements {
    ($($(#[$doc:meta])* $variant:ident($ty:ty),)+) => {
        /// `hvrs_element` as written.
        #[derive(Debug, Clone, Default, schemars::JsonSchema, Deserialize)]
        #[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
        pub enum ElementFile {
            /// kh and ch of the design, symmetric.
            #[default]
            Linear,
            $($(#[$doc])* $variant($ty),)+
        }

        /// The HVRS element of a simulation, validated.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum ElementChoice {
            /// kh and ch of the design, symmetric.
            Linear,
            $($(#[$doc])* $variant($ty),)+
        }

        /// The element as reported in a result's conventions.
        #[derive(Debug, Clone, Serialize)]
        #[serde(tag = "type", rename_all = "snake_case")]
        pub enum ElementReport {
            /// kh and ch of the design.
            Linear,
            $($(#[$doc])* $variant(<$ty as StudyElement>::Report),)+
        }

        impl ElementFile {
            /// The validated element; errors name `<prefix>.<key>`.
            pub fn resolve(&self, prefix: &str, ctx: &Ctx) -> Result<ElementChoice, StudyError> {
                Ok(match *self {
                    ElementFile::Linear => ElementChoice::Linear,
                    $(ElementFile::$variant(e) => ElementChoice::$variant(e.validate(prefix, ctx)?),)+
                })
            }
        }

        impl ElementChoice {
            /// How the element is reported.
            pub fn report(&self) -> ElementReport {
                match self {
                    ElementChoice::Linear => ElementReport::Linear,
                    $(ElementChoice::$variant(e) => ElementReport::$variant(e.report()),)+
                }
            }

            /// A short name for legends ("linear", "gas spring").
            pub fn label(&self) -> &'static str {
                match self {
                    ElementChoice::Linear => "linear",
                    $(ElementChoice::$variant(_) => <$ty as StudyElement>::LABEL,)+
                }
            }

            /// The HVRS element of a design with spring `kh` (N/m) and
            /// damper `ch` (N·s/m).
            fn build(&self, kh: f64, ch: f64) -> Result<HvrsElement, ModelError> {
                match self {
                    ElementChoice::Linear => HvrsElement::linear(kh, ch),
                    $(ElementChoice::$variant(e) => e.build(kh, ch),)+
                }
            }
        }
    };
}

elements! {
    /// The paper's gas spring (Table 5) with a one-way valve.
    GasSpring(GasSpringFile),
    /// kh as a progressive spring, kh·s·(1 + (s/s₀)²), beside ch.
    ProgressiveSpring(ProgressiveFile),
}

/// `endstop` as written (absent: no stop; `{}`: the defaults).
#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndstopFile {
    /// Ls, m; the HVRS limit is u_h·Ls. Default: three RMS deflections of the
    /// traditional car at ξ = 0.25 on the study's road.
    suspension_stroke_m: Option<f64>,
    /// Stop stiffness, N/m. Default: ten times the element's stiffest over
    /// the stroke up to the stop (kh for the linear element).
    stiffness_n_m: Option<f64>,
}

/// The end-stop of a simulation (values as given; defaults resolved per design).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndstopChoice {
    /// Suspension stroke Ls, m; the HVRS limit is u_h·Ls. None: three RMS
    /// deflections of the traditional reference (ξ = 0.25) on the study's road.
    pub suspension_stroke_m: Option<f64>,
    /// Stop stiffness, N/m. None: ten times the HVRS element's stiffest
    /// over the stroke up to the stop.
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
    let base = element.build(e.kh, e.ch)?;
    let hvrs_model = match endstop {
        None if element == ElementChoice::Linear => TimeModel::linear(&hvrs),
        None => TimeModel::with_element(&hvrs, base)?,
        Some(stop) => {
            let stroke = match stop.suspension_stroke_m {
                Some(s) => s,
                None => reference_stroke(model)?,
            };
            let limit = design.u_h() * stroke;
            // Ten times the element's stiffest over the stroke up to the
            // stop (kh for a linear element; a gas spring's slope where the
            // stop engages).
            let stiffness = stop
                .stiffness_n_m
                .unwrap_or_else(|| 10.0 * base.stiffest(limit).stiffness);
            TimeModel::with_element(&hvrs, base.with_endstop(EndStop::new(limit, stiffness)?))?
        }
    };
    Ok((TimeModel::linear(&trad), hvrs_model))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use suspension::network::Role;
    use suspension::time::ForceElement;

    fn file(json: serde_json::Value) -> ElementFile {
        serde_json::from_value(json).unwrap()
    }

    /// The progressive spring as written, validated, reported and built:
    /// kh·s·(1 + (s/s0)²) beside ch, its report its own keys, its bad s0
    /// refused at its key.
    #[test]
    fn a_progressive_spring_reads_reports_and_builds() {
        let ctx = Ctx::new(Path::new("s.json"));
        let choice = file(serde_json::json!({"type": "progressive_spring", "s0_m": 0.01}))
            .resolve("hvrs_element", &ctx)
            .unwrap();
        assert_eq!(choice.label(), "progressive spring");
        assert_eq!(
            serde_json::to_value(choice.report()).unwrap(),
            serde_json::json!({"type": "progressive_spring", "s0_m": 0.01})
        );
        let bad = file(serde_json::json!({"type": "progressive_spring", "s0_m": 0.0}))
            .resolve("hvrs_element", &ctx)
            .unwrap_err();
        assert!(bad.to_string().contains("hvrs_element.s0_m"), "{bad}");
        let model = FrequencyModel::paper().unwrap();
        let design = Design::paper();
        let (_, hvrs) = time_models(&model, choice, None, &design).unwrap();
        let e = design.physical(model.design_vehicle());
        let s = 0.02;
        let force: f64 = hvrs
            .connections()
            .iter()
            .filter(|c| c.role == Role::Hvrs)
            .map(|c| c.element.state(s, 0.0).force)
            .sum();
        let expected = e.kh * s * (1.0 + (s / 0.01) * (s / 0.01));
        assert!(
            (force / expected - 1.0).abs() < 1e-12,
            "{force} vs {expected}"
        );
    }

    /// The default end-stop is ten times the element's stiffest up to the
    /// stop: kh for the linear element, the gas spring's slope at the limit.
    #[test]
    fn the_default_stop_is_ten_times_the_stiffest_up_to_it() {
        let model = FrequencyModel::paper().unwrap();
        let design = Design::paper();
        let e = design.physical(model.design_vehicle());
        let stop = EndstopChoice {
            suspension_stroke_m: Some(0.0629),
            stiffness_n_m: None,
        };
        let limit = design.u_h() * 0.0629;
        let stop_of = |choice: ElementChoice| {
            let (_, h) = time_models(&model, choice, Some(stop), &design).unwrap();
            let last = h.connections().last().unwrap().element.clone();
            last.stiffest(2.0 * limit).stiffness
        };
        assert_eq!(stop_of(ElementChoice::Linear), 10.0 * e.kh);
        let ctx = Ctx::new(Path::new("s.json"));
        let gas = file(serde_json::json!({"type": "gas_spring"}))
            .resolve("hvrs_element", &ctx)
            .unwrap();
        let k = suspension::time::GasSpring::paper()
            .stiffest(limit)
            .stiffness;
        assert_eq!(stop_of(gas), 10.0 * k);
        assert!(k > 3.0 * suspension::time::GasSpring::paper().stiffness_at_rest());
    }
}

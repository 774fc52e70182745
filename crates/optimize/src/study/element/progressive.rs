//! `{"type": "progressive_spring"}`: the design's kh as a progressive
//! (hardening) spring, a bump rubber's law, beside its linear ch.

use super::StudyElement;
use crate::error::StudyError;
use crate::study::Ctx;
use serde::{Deserialize, Serialize};
use suspension::ModelError;
use suspension::time::{HvrsElement, LinearDamper, ProgressiveSpring};

/// F = kh·s·(1 + (s/s₀)²) in parallel with the design's ch, as written and,
/// validated, as chosen.
#[derive(Debug, Clone, Copy, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgressiveFile {
    /// Stroke s₀ at which the cubic term equals the linear one (the
    /// spring's slope there 4·kh), m.
    pub s0_m: f64,
}

/// The progressive spring as reported in a result's conventions.
#[derive(Debug, Clone, Serialize)]
pub struct ProgressiveReport {
    /// s₀, m.
    s0_m: f64,
}

impl StudyElement for ProgressiveFile {
    type Report = ProgressiveReport;
    const LABEL: &'static str = "progressive spring";

    fn validate(self, prefix: &str, ctx: &Ctx) -> Result<Self, StudyError> {
        ctx.positive(&format!("{prefix}.s0_m"), self.s0_m)?;
        Ok(self)
    }

    fn report(&self) -> ProgressiveReport {
        ProgressiveReport { s0_m: self.s0_m }
    }

    fn build(&self, kh: f64, ch: f64) -> Result<HvrsElement, ModelError> {
        Ok(HvrsElement::new()
            .with(ProgressiveSpring::new(kh, self.s0_m)?)
            .with(LinearDamper::new(ch)?))
    }
}

//! The `model` block: the P(H) blend and the frequency grid, resolved with
//! the vehicle and the road into a frequency-domain model.

use super::Ctx;
use crate::error::StudyError;
use serde::Deserialize;
use suspension::{Blend, FrequencyGrid, FrequencyModel, Road, Vehicle};

/// The model block: the blend and the frequency grid.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelFile {
    /// The paper's P(H) blend: "velocity" (default), "displacement" or "none".
    pub blend: BlendFile,
    /// The frequency grid.
    pub grid: GridFile,
}

impl Default for ModelFile {
    fn default() -> Self {
        Self {
            blend: BlendFile::Velocity,
            grid: GridFile::default(),
        }
    }
}

/// The blend as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BlendFile {
    /// No blend: the linear model.
    None,
    /// The velocity reading.
    Velocity,
    /// The displacement reading.
    Displacement,
}

impl BlendFile {
    /// The model's blend.
    pub fn blend(self) -> Blend {
        match self {
            BlendFile::None => Blend::None,
            BlendFile::Velocity => Blend::Velocity,
            BlendFile::Displacement => Blend::Displacement,
        }
    }
}

/// The frequency grid.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridFile {
    /// Lowest frequency, Hz (> 0).
    f_min_hz: f64,
    /// Highest frequency, Hz (> f_min_hz).
    f_max_hz: f64,
    /// Number of points (≥ 2).
    points: usize,
    /// "linear" (default) or "log".
    spacing: SpacingFile,
}

impl Default for GridFile {
    fn default() -> Self {
        Self {
            f_min_hz: 0.1,
            f_max_hz: 100.0,
            points: 1000,
            spacing: SpacingFile::Linear,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
enum SpacingFile {
    Linear,
    Log,
}

impl GridFile {
    /// The validated grid (errors name `model.grid.<key>`); the paper's grid
    /// is built exactly (multiples of 0.1 Hz).
    pub fn resolve(&self, ctx: &Ctx) -> Result<FrequencyGrid, StudyError> {
        ctx.positive("model.grid.f_min_hz", self.f_min_hz)?;
        if !(self.f_max_hz.is_finite() && self.f_max_hz > self.f_min_hz) {
            return Err(ctx.value(
                "model.grid.f_max_hz",
                &format!("must be finite and above f_min_hz = {}", self.f_min_hz),
                &serde_json::json!(self.f_max_hz),
            ));
        }
        if self.points < 2 {
            return Err(ctx.value(
                "model.grid.points",
                "needs at least 2 points",
                &serde_json::json!(self.points),
            ));
        }
        let paper_grid = self.spacing == SpacingFile::Linear
            && self.f_min_hz == 0.1
            && self.f_max_hz == 100.0
            && self.points == 1000;
        if paper_grid {
            Ok(FrequencyGrid::paper())
        } else if self.spacing == SpacingFile::Linear {
            FrequencyGrid::linear(self.f_min_hz, self.f_max_hz, self.points)
                .map_err(|e| ctx.model("model.grid", e))
        } else {
            FrequencyGrid::logarithmic(self.f_min_hz, self.f_max_hz, self.points)
                .map_err(|e| ctx.model("model.grid", e))
        }
    }
}

/// Builds the frequency-domain model (finds the blend's M once).
pub fn frequency_model(
    vehicle: Vehicle,
    road: Road,
    grid: FrequencyGrid,
    blend: Blend,
    ctx: &Ctx,
) -> Result<FrequencyModel, StudyError> {
    FrequencyModel::new(vehicle, road, grid, blend).map_err(|e| ctx.model("model", e))
}

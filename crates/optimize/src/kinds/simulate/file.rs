//! The study file as written: its keys (serde, schema) and their defaults.

use crate::study::designs::DesignFile;
use crate::study::element::{ElementFile, EndstopFile};
use crate::study::road::ProfileFile;
use crate::study::vehicle::VehicleFile;
use serde::Deserialize;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateFile {
    /// The quarter car (default: the paper's Table 1).
    #[serde(default)]
    pub(super) vehicle: VehicleFile,
    /// The road and its profile.
    #[serde(default)]
    pub(super) road: ProfileFile,
    /// The HVRS element (default: linear).
    #[serde(default)]
    pub(super) hvrs_element: ElementFile,
    /// An end-stop (absent: none).
    pub(super) endstop: Option<EndstopFile>,
    /// The integrator (default: RK4 at 1e-4 s).
    #[serde(default)]
    pub(super) integrator: IntegratorFile,
    /// Series and spectra to record (absent: none).
    pub(super) record: Option<RecordFile>,
    /// The designs (at least one).
    pub(super) designs: Vec<DesignFile>,
    /// Named cases (load, tyre, road, profile, element) every design is
    /// simulated in: one row per scenario and design, scenario by scenario.
    #[serde(default)]
    pub(super) scenarios: Vec<crate::study::scenario::ScenarioFile>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum IntegratorFile {
    Rk4 {
        #[serde(default = "default_dt")]
        dt_s: f64,
    },
    Adaptive {
        #[serde(default = "default_rtol")]
        rtol: f64,
        #[serde(default = "default_atol")]
        atol: f64,
        #[serde(default = "default_dt_max")]
        dt_max_s: f64,
    },
}

impl Default for IntegratorFile {
    fn default() -> Self {
        IntegratorFile::Rk4 { dt_s: default_dt() }
    }
}

fn default_dt() -> f64 {
    1e-4
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-9
}
fn default_dt_max() -> f64 {
    1e-3
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(super) struct RecordFile {
    pub(super) dt_s: f64,
    pub(super) welch_segment_s: f64,
    pub(super) series: bool,
}

impl Default for RecordFile {
    fn default() -> Self {
        Self {
            dt_s: 1e-3,
            welch_segment_s: 10.0,
            series: false,
        }
    }
}

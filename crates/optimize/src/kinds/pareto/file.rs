//! The pareto study file as written: its keys (serde) and their schema.

use crate::kinds::search::{
    ConfigurationFile, ConstraintFile, ExplorationFile, FeasibleInFile, FormatFile, FrontFile,
    RefinementFile, SearchModelFile, VariablesFile, default_feasible_in, default_seed,
};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::verify::VerifyFile;
use serde::Deserialize;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParetoFile {
    #[serde(default)]
    pub(super) vehicle: VehicleFile,
    #[serde(default)]
    pub(super) road: RoadFile,
    #[serde(default)]
    pub(super) model: SearchModelFile,
    #[serde(default)]
    pub(super) configuration: ConfigurationFile,
    #[serde(default)]
    pub(super) variables: VariablesFile,
    /// Two or three metric names, minimised.
    #[serde(default)]
    pub(super) objectives: Vec<String>,
    #[serde(default)]
    pub(super) constraints: Vec<ConstraintFile>,
    /// The models every constraint must hold in during the search: "model"
    /// (the study's, with its blend) and "linear" (unblended). Default both.
    #[serde(default = "default_feasible_in")]
    pub(super) feasible_in: Vec<FeasibleInFile>,
    /// Named cases (load, tyre, road) every design is judged in; the design
    /// is hardware on the study's vehicle (docs/study-format.md).
    #[serde(default)]
    pub(super) scenarios: Vec<crate::study::scenario::ScenarioFile>,
    /// How each objective is taken over the scenarios: "worst" (default) or
    /// "mean", or a list, one per objective.
    pub(super) aggregate: Option<crate::kinds::search::AggregateFile>,
    /// Sobol scrambling (`--seed` overrides).
    #[serde(default = "default_seed")]
    pub(super) seed: u64,
    #[serde(default)]
    pub(super) exploration: ExplorationFile,
    #[serde(default)]
    pub(super) refinement: RefinementFile,
    /// Points and spacing of the front.
    #[serde(default)]
    pub(super) front: FrontFile,
    /// One value per objective, SI (default: derived from the front).
    pub(super) hypervolume_reference: Option<Vec<f64>>,
    #[serde(default)]
    pub(super) verify: VerifyFile,
    /// "csv": also write the front as CSV.
    #[serde(default)]
    pub(super) format: FormatFile,
}

//! The `scenarios` block: named cases — load, tyre state, road — that a
//! design is judged in. A scenario changes the vehicle driven and the road,
//! never the hardware: a design's ratios become springs, dampers and a mass
//! once, on the study's own (nominal) vehicle.

use super::Ctx;
use super::road::{RoadChanges, RoadFile};
use super::vehicle::{VehicleChanges, VehicleFile};
use crate::error::StudyError;
use serde::Deserialize;
use suspension::{Road, Vehicle};

/// The most scenarios a study may list.
pub const MAX_SCENARIOS: usize = 64;

/// One scenario as written.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Its name, unique in the study (1 to 40 characters).
    name: String,
    /// Changes to the study's vehicle (`ms`, `mu`, `ks`, `ku`, `cu`).
    #[serde(default)]
    vehicle: VehicleChanges,
    /// Changes to the study's road (`class`, `speed_kmh`, `class_value`, `waviness`).
    #[serde(default)]
    road: RoadChanges,
    /// Its weight in a `"mean"` aggregate (> 0, default 1).
    weight: Option<f64>,
    /// `simulate` only: a measured profile for this scenario (a CSV of
    /// distance and elevation, relative to the study file).
    profile: Option<String>,
    /// `simulate` only: the HVRS element's settings in this scenario.
    hvrs_element: Option<super::element::ElementFile>,
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// The vehicle driven.
    pub vehicle: Vehicle,
    /// The road.
    pub road: Road,
    /// Its weight in a mean (–).
    pub weight: f64,
    /// `simulate`: a measured profile's file, if the scenario gives one.
    pub profile: Option<String>,
    /// `simulate`: the element's settings, if the scenario changes them.
    pub hvrs_element: Option<super::element::ElementFile>,
}

/// The validated scenarios (errors name `scenarios[i].<key>`); an empty list
/// is the study's own vehicle and road alone. `profile` and `hvrs_element`
/// are `simulate`'s: refused here.
pub fn resolve(
    files: &[ScenarioFile],
    vehicle: &VehicleFile,
    road: &RoadFile,
    ctx: &Ctx,
) -> Result<Vec<Scenario>, StudyError> {
    for (i, f) in files.iter().enumerate() {
        let prefix = format!("scenarios[{i}].");
        let at = ctx.within(&prefix);
        if let Some(p) = &f.profile {
            return Err(at.value(
                "profile",
                "a measured profile is driven by simulate studies only",
                &serde_json::Value::String(p.clone()),
            ));
        }
        if f.hvrs_element.is_some() {
            return Err(at.value(
                "hvrs_element",
                "the element's settings are simulate's only",
                &serde_json::Value::String("{…}".into()),
            ));
        }
    }
    resolve_with_simulation(files, vehicle, road, ctx)
}

/// [`resolve`] for `simulate`, which also takes each scenario's `profile`
/// and `hvrs_element` (resolved by the kind).
pub fn resolve_with_simulation(
    files: &[ScenarioFile],
    vehicle: &VehicleFile,
    road: &RoadFile,
    ctx: &Ctx,
) -> Result<Vec<Scenario>, StudyError> {
    if files.len() > MAX_SCENARIOS {
        return Err(ctx.value(
            "scenarios",
            &format!("may list at most {MAX_SCENARIOS} scenarios"),
            &serde_json::json!(files.len()),
        ));
    }
    let mut out: Vec<Scenario> = Vec::with_capacity(files.len());
    for (i, f) in files.iter().enumerate() {
        let prefix = format!("scenarios[{i}].");
        let at = ctx.within(&prefix);
        let name = f.name.trim();
        if name.is_empty() || name.chars().count() > 40 {
            return Err(at.value(
                "name",
                "must be 1 to 40 characters",
                &serde_json::Value::String(f.name.clone()),
            ));
        }
        if out.iter().any(|s| s.name == name) {
            return Err(at.value(
                "name",
                "is given to another scenario already; names must be unique",
                &serde_json::Value::String(f.name.clone()),
            ));
        }
        let weight = match f.weight {
            None => 1.0,
            Some(w) => at.positive("weight", w)?,
        };
        out.push(Scenario {
            name: name.to_string(),
            vehicle: vehicle.changed(&f.vehicle).resolve(&at)?,
            road: road.changed(&f.road).resolve(&at)?,
            weight,
            profile: f.profile.clone(),
            hvrs_element: f.hvrs_element.clone(),
        });
    }
    Ok(out)
}

/// A scenario as `evaluate` and `simulate` results report it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScenarioInfo {
    /// Its name.
    pub name: String,
    /// Its weight.
    pub weight: f64,
    /// The vehicle driven (the hardware is designed on the study's vehicle).
    pub vehicle: crate::report::VehicleReport,
    /// The road.
    pub road: crate::report::RoadReport,
}

impl Scenario {
    /// What a result says of it.
    pub fn info(&self) -> ScenarioInfo {
        ScenarioInfo {
            name: self.name.clone(),
            weight: self.weight,
            vehicle: crate::report::VehicleReport::of(&self.vehicle),
            road: crate::report::RoadReport::of(&self.road),
        }
    }
}

/// The models of a study's work: the study's own (no name) when it lists no
/// scenario, else each scenario's (the hardware on `model`'s design vehicle).
pub fn models(
    model: &suspension::FrequencyModel,
    scenarios: &[Scenario],
) -> Vec<(Option<String>, suspension::FrequencyModel)> {
    if scenarios.is_empty() {
        vec![(None, model.clone())]
    } else {
        scenarios
            .iter()
            .map(|s| (Some(s.name.clone()), model.scenario(s.vehicle, s.road)))
            .collect()
    }
}

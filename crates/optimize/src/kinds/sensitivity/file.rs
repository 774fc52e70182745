//! The sensitivity file's keys and their validation.

use super::Sensitivity;
use super::plan::{Method, Plan};
use crate::error::StudyError;
use crate::kinds::search::{
    ConfigurationFile, Inert, ObjectiveCount, SearchModelFile, SpaceFile, VariablesFile,
    default_feasible_in, default_seed,
};
use crate::sensitivity::morris::MorrisDesign;
use crate::sensitivity::sobol::SaltelliDesign;
use crate::sensitivity::{Bootstrap, SensitivityError};
use crate::study::metrics::MetricSet;
use crate::study::road::RoadFile;
use crate::study::scenario::ScenarioFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{All, Ctx};
use serde::Deserialize;
use serde_json::json;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityFile {
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: RoadFile,
    #[serde(default)]
    model: SearchModelFile,
    #[serde(default)]
    configuration: ConfigurationFile,
    /// The inputs: each variable given as a range is uniform over it; a
    /// fixed one is left out of the analysis (and listed).
    #[serde(default)]
    variables: VariablesFile,
    /// Named cases (load, tyre, road): indices of each metric's worst value
    /// over them, and per scenario.
    #[serde(default)]
    scenarios: Vec<ScenarioFile>,
    /// The metrics analysed, by name (default: every metric).
    metrics: Option<Vec<String>>,
    /// "sobol" (variance-based indices, default) or "morris" (elementary
    /// effects, a cheap screening).
    #[serde(default)]
    method: MethodFile,
    /// Sobol: base points N of the Saltelli design, a power of two
    /// (N·(d + 2) evaluations; default 1024).
    samples: Option<usize>,
    /// Sobol: also the second-order indices Sᵢⱼ (N·(2d + 2) evaluations;
    /// default false).
    second_order: Option<bool>,
    /// Morris: trajectories r (r·(d + 1) evaluations; default 64).
    trajectories: Option<usize>,
    /// Morris: levels p of the grid, even (default 4).
    levels: Option<usize>,
    /// Bootstrap resamples of the intervals (default 200).
    #[serde(default = "default_bootstrap")]
    bootstrap: usize,
    /// The intervals' confidence level (default 0.95).
    #[serde(default = "default_confidence")]
    confidence: f64,
    /// Seed of the sample's scrambling and the bootstrap (`--seed`
    /// overrides).
    #[serde(default = "default_seed")]
    seed: u64,
}

fn default_bootstrap() -> usize {
    200
}

fn default_confidence() -> f64 {
    0.95
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy, PartialEq, Default)]
#[serde(rename_all = "snake_case")]
enum MethodFile {
    #[default]
    Sobol,
    Morris,
}

/// Validates the file into the study.
pub(super) fn validate(f: SensitivityFile, ctx: &Ctx) -> Result<Sensitivity, StudyError> {
    let feasible_in = default_feasible_in();
    let space = SpaceFile {
        vehicle: &f.vehicle,
        road: &f.road,
        model: &f.model,
        configuration: f.configuration,
        variables: &f.variables,
        objectives: &[],
        constraints: &[],
        feasible_in: &feasible_in,
        scenarios: &f.scenarios,
        aggregate: None,
    }
    .resolve_with(
        ObjectiveCount {
            min: 0,
            max: 0,
            words: "no objectives",
        },
        Inert::Keep,
        ctx,
    );
    // The design is checked for at least one input (no input is said below).
    let dim = space.as_ref().map_or(1, |s| s.problem.dim()).max(1);
    let method = method(&f, dim, ctx);
    let bootstrap = bootstrap(&f, ctx);
    let metrics = MetricSet::resolve(f.metrics.as_deref(), "metrics", ctx);
    let (space, method, bootstrap, metrics) = (space, method, bootstrap, metrics).all()?;
    if space.problem.dim() == 0 {
        return Err(ctx.value(
            "variables",
            "needs at least one variable given as a range [min, max] (the inputs of the analysis)",
            &json!("every variable fixed"),
        ));
    }
    let plan = Plan::new(&space, &metrics, method, bootstrap, f.seed);
    Ok(Sensitivity {
        space,
        metrics,
        plan,
    })
}

/// The method's keys: those of the method chosen, the other's refused.
fn method(f: &SensitivityFile, dim: usize, ctx: &Ctx) -> Result<Method, StudyError> {
    let refuse = |key: &str, v: serde_json::Value, method: &str| {
        Err(ctx.value(
            key,
            &format!("is a key of \"method\": \"{method}\"; it does nothing here (remove it)"),
            &v,
        ))
    };
    match f.method {
        MethodFile::Sobol => {
            if let Some(t) = f.trajectories {
                return refuse("trajectories", json!(t), "morris");
            }
            if let Some(l) = f.levels {
                return refuse("levels", json!(l), "morris");
            }
            let n = f.samples.unwrap_or(1024);
            let second = f.second_order.unwrap_or(false);
            SaltelliDesign::new(dim, n, second)
                .map(|_| Method::Sobol {
                    samples: n,
                    second_order: second,
                })
                .map_err(|e| match e {
                    SensitivityError::Base(_) => ctx.value(
                        "samples",
                        "must be a power of two, at least 2 (Sobol' points balance only in such numbers)",
                        &json!(n),
                    ),
                    e => ctx.value("variables", &e.to_string(), &json!(dim)),
                })
        }
        MethodFile::Morris => {
            if let Some(n) = f.samples {
                return refuse("samples", json!(n), "sobol");
            }
            if let Some(s) = f.second_order {
                return refuse("second_order", json!(s), "sobol");
            }
            let (r, p) = (f.trajectories.unwrap_or(64), f.levels.unwrap_or(4));
            MorrisDesign::new(dim, r, p)
                .map(|_| Method::Morris {
                    trajectories: r,
                    levels: p,
                })
                .map_err(|e| match e {
                    SensitivityError::Trajectories(_) => ctx.value(
                        "trajectories",
                        "must be at least 2 (σ needs two elementary effects per variable)",
                        &json!(r),
                    ),
                    SensitivityError::Levels(_) => ctx.value(
                        "levels",
                        "must be an even number, at least 2 (only then is every level equally likely)",
                        &json!(p),
                    ),
                    e => ctx.value("variables", &e.to_string(), &json!(dim)),
                })
        }
    }
}

/// `bootstrap` and `confidence`.
fn bootstrap(f: &SensitivityFile, ctx: &Ctx) -> Result<Bootstrap, StudyError> {
    if f.bootstrap < 2 {
        return Err(ctx.value(
            "bootstrap",
            "must be at least 2 resamples (an interval is a spread of them)",
            &json!(f.bootstrap),
        ));
    }
    if !(f.confidence > 0.0 && f.confidence < 1.0) {
        return Err(ctx.value(
            "confidence",
            "must be between 0 and 1, both excluded (0.95 for 95 % intervals)",
            &json!(f.confidence),
        ));
    }
    Ok(Bootstrap {
        resamples: f.bootstrap,
        confidence: f.confidence,
        seed: f.seed,
    })
}

//! What the search kinds (`pareto`, `optimise`, `sweep`) share: the keys of
//! the design space (variables, objectives, constraints, model, spectrum,
//! configuration), their validation into a [`SuspensionProblem`], the
//! progress of a search, and the pieces of their results: `files.rs` the
//! keys as written (serde, schema), `resolve.rs` their validation into a
//! [`DesignSpace`] (`inert.rs` the variables no metric depends on),
//! `results.rs` the named values, constraint states and CSV, `robust.rs`
//! what a result with scenarios reports, `figures.rs` what their figures
//! of design variables share.

use crate::error::StudyError;
use crate::problem::{
    Aggregate, Case, Configuration, Constraint, Evaluator, ModelKind, SuspensionProblem, VARIABLES,
    Variable,
};
use crate::report::Conventions;
use crate::study::Ctx;
use crate::study::model::{BlendFile, GridFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::scenario::ScenarioFile;
use crate::study::vehicle::VehicleFile;
use serde::{Deserialize, Serialize};
use suspension::lyapunov::exact_metrics;
use suspension::{Design, FrequencyModel, Metric, Metrics, Road};

mod figures;
mod files;
mod inert;
mod resolve;
mod results;
mod robust;
pub use crate::named::Named;
pub use figures::{FreeVariable, model_words};
pub use files::*;
pub use inert::{Inert, inert_reason};
pub use results::*;
pub use robust::*;

/// The design-space keys of a search file, borrowed from the kind's own file.
pub struct SpaceFile<'a> {
    /// `vehicle`.
    pub vehicle: &'a VehicleFile,
    /// `road`.
    pub road: &'a RoadFile,
    /// `model`.
    pub model: &'a SearchModelFile,
    /// `configuration`.
    pub configuration: ConfigurationFile,
    /// `variables`.
    pub variables: &'a VariablesFile,
    /// `objectives`.
    pub objectives: &'a [String],
    /// `constraints`.
    pub constraints: &'a [ConstraintFile],
    /// `feasible_in`.
    pub feasible_in: &'a [FeasibleInFile],
    /// `scenarios`.
    pub scenarios: &'a [ScenarioFile],
    /// `aggregate`.
    pub aggregate: Option<&'a AggregateFile>,
}

/// How many objectives a kind takes.
#[derive(Debug, Clone, Copy)]
pub struct ObjectiveCount {
    /// At least.
    pub min: usize,
    /// At most.
    pub max: usize,
    /// How the error says it ("two or three objectives").
    pub words: &'static str,
}

/// A constraint as the study wrote it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintSpec {
    /// Metric name.
    pub metric: String,
    /// The `max` given.
    pub max: f64,
    /// "traditional_reference" when `max` is a factor on it.
    pub relative_to: Option<&'static str>,
    /// The limit in SI.
    pub max_si: f64,
}

/// The traditional reference of relative constraints: the traditional car
/// of the study's own vehicle at ξ = 0.25, in the study's model.
#[derive(Debug, Clone, Serialize)]
pub struct Reference {
    /// "traditional".
    pub configuration: &'static str,
    /// Its damping ratio ξ.
    pub xi: f64,
    /// Its shock absorber cs = 2ξ√(ks·ms), N·s/m.
    pub cs_n_s_m: f64,
    /// Its metrics (the base of every `relative_to` limit).
    pub metrics: Metrics,
}

/// A scenario of a search, as its results report it.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioReport {
    /// Its name.
    pub name: String,
    /// Its weight in a mean.
    pub weight: f64,
    /// The vehicle driven (the hardware is designed on the study's vehicle).
    pub vehicle: crate::report::VehicleReport,
    /// The road.
    pub road: crate::report::RoadReport,
    /// The traditional car in this scenario (the reference shock absorber
    /// on this vehicle and road): the base of its `relative_to` limits.
    pub reference: Metrics,
    /// Each constraint's limit in this scenario, SI, in the constraints' order.
    pub limits_si: Vec<f64>,
}

/// A validated design space.
#[derive(Debug, Clone)]
pub struct DesignSpace {
    /// The problem (variables, objectives, constraints, evaluator).
    pub problem: SuspensionProblem,
    /// The frequency-domain model (vehicle, road; verification uses them).
    pub model: FrequencyModel,
    /// Constraints as written, with their SI limits.
    pub constraints: Vec<ConstraintSpec>,
    /// The traditional reference (the base of relative constraints).
    pub reference: Reference,
    /// The models the study asked constraints to hold in.
    pub feasible_in: Vec<ModelKind>,
    /// Variables given as ranges that no objective or constraint depends on:
    /// fixed at the range's midpoint.
    pub inert: Vec<&'static str>,
    /// The scenarios (empty: the study's vehicle and road alone), with
    /// their frequency-domain models (the verification simulates in them).
    pub scenarios: Vec<(ScenarioReport, FrequencyModel)>,
}

impl DesignSpace {
    /// The conventions of a search's result.
    pub fn conventions(&self) -> Conventions {
        Conventions {
            spectrum: Some(self.problem.evaluator.name()),
            configuration: Some(self.problem.configuration),
            ..Conventions::of(&self.model)
        }
    }

    /// The models a result is simulated in: the study's, or each scenario's.
    pub fn verification_models(&self) -> Vec<&FrequencyModel> {
        if self.scenarios.is_empty() {
            vec![&self.model]
        } else {
            self.scenarios.iter().map(|(_, m)| m).collect()
        }
    }

    /// The scenarios as results report them.
    pub fn scenario_reports(&self) -> Vec<ScenarioReport> {
        self.scenarios.iter().map(|(r, _)| r.clone()).collect()
    }

    /// Each objective's aggregate by name (none without scenarios).
    pub fn aggregate_report(&self) -> Option<Named<&'static str>> {
        (!self.scenarios.is_empty()).then(|| {
            Named(
                self.problem
                    .objectives
                    .iter()
                    .zip(&self.problem.aggregate)
                    .map(|(m, a)| {
                        (
                            m.name(),
                            match a {
                                Aggregate::Worst => "worst",
                                Aggregate::Mean => "mean",
                            },
                        )
                    })
                    .collect(),
            )
        })
    }

    /// The objectives' names.
    pub fn objective_names(&self) -> Vec<&'static str> {
        self.problem.objectives.iter().map(|m| m.name()).collect()
    }

    /// Warnings for the terminal: inputs that cannot mean what they say.
    pub fn warnings(&self) -> Vec<String> {
        self.inert
            .iter()
            .map(|v| {
                format!(
                    "variables.{v}: no objective or constraint depends on it here ({}); fixed at its range's midpoint, listed in inert_variables",
                    inert::inert_reason(v, &self.problem)
                )
            })
            .collect()
    }
}

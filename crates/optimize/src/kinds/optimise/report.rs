//! The optimise kind's result: the optimum, its active constraints and
//! sensitivities, the start, and what the run was judged against.

use crate::kinds::search::{ConstraintSpec, ConstraintState, Named};
use crate::problem::ModelKind;
use crate::report::Conventions;
use crate::verdict::Verdict;
use crate::verify::TimeDomainCheck;
use serde::Serialize;
use suspension::{Design, Metrics};

/// An active constraint at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct ActiveConstraint {
    /// Metric name.
    pub metric: &'static str,
    /// The scenario that binds it (studies with scenarios).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// The model it is held in.
    pub model: ModelKind,
    /// Its value, SI.
    pub value: f64,
    /// Its limit, SI.
    pub max: f64,
    /// 1 − value/max.
    pub slack: f64,
    /// Change of the objective per unit relative change of the limit.
    pub multiplier: f64,
}

/// The SQP run that found the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct SqpReport {
    /// Iterations.
    pub iterations: usize,
    /// True when the SQP converged on its own.
    pub converged: bool,
    /// How the SQP iterations ended ([`pareto_search::Reason::code`]).
    pub status: pareto_search::Reason,
    /// The QP's failure, when the iterations ended on one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
    /// True when the Nelder–Mead polish replaced its last iterate.
    pub polished: bool,
}

/// The optimum.
#[derive(Debug, Clone, Serialize)]
pub struct Optimum {
    /// The design.
    pub design: Design,
    /// The objective by name.
    pub objective: Named,
    /// Every constraint holds.
    pub feasible: bool,
    /// Every constraint's state.
    pub constraints: Vec<ConstraintState>,
    /// Every metric in the study's model.
    pub metrics: Metrics,
    /// The unblended model's metrics.
    pub linear: Option<Metrics>,
    /// Constraints within 1e-4 of their limits.
    pub active_constraints: Vec<ActiveConstraint>,
    /// ∂f/∂v per free variable, SI per unit of the variable.
    pub sensitivities: Named,
    /// The SQP run.
    pub sqp: SqpReport,
    /// The time-domain simulation (when verification is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomainCheck>,
    /// Its constraints judged in each model, with the objective there
    /// (with scenarios: in every scenario, the objective aggregated).
    pub verdict: Verdict,
    /// With scenarios: each one's objective, metrics, simulation and verdict.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<crate::kinds::search::ScenarioPoint>,
    /// With scenarios: which one sets the objective and each constraint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_scenario: Option<crate::kinds::search::Binding>,
}

/// The start design's own figures.
// One per study: its size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum StartReport {
    /// Evaluated.
    Evaluated {
        /// The design.
        design: Design,
        /// Its objective value.
        objective: f64,
        /// Every constraint holds.
        feasible: bool,
        /// Every constraint's state.
        constraints: Vec<ConstraintState>,
        /// Every metric.
        metrics: Metrics,
        /// Its constraints judged in each model.
        verdict: Verdict,
        /// With scenarios: each one's figures and verdict.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        scenarios: Vec<crate::kinds::search::ScenarioPoint>,
    },
    /// It could not be evaluated.
    Failed {
        /// Why.
        error: String,
    },
}

/// The result.
#[derive(Debug, Serialize)]
pub struct OptimiseOutput {
    /// The SI unit of each metric, by name.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    /// The optimum (none when every start failed).
    pub optimum: Option<Optimum>,
    /// The start's figures.
    pub start: Option<StartReport>,
    /// The constraints as written.
    pub constraints: Vec<ConstraintSpec>,
    /// The models the constraints were held in during the search.
    pub feasible_in: Vec<ModelKind>,
    /// The traditional reference of relative constraints.
    pub reference: crate::kinds::search::Reference,
    /// The scenarios every design is judged in.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<crate::kinds::search::ScenarioReport>,
    /// How the objective is taken over the scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<Named<&'static str>>,
    /// Ranges that no objective or constraint depends on (fixed at their midpoints).
    pub inert_variables: Vec<&'static str>,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// What the summary warns of: the first refused designs, reported
    /// designs that kept the search's metrics.
    #[serde(skip)]
    pub(super) notes: Vec<String>,
}

//! The result's types: the front's points and their verification, the
//! hypervolume, the work per point, the spacing and why the refinement
//! stopped.

use crate::kinds::search::{ConstraintSpec, Named};
use crate::problem::ModelKind;
use crate::report::Conventions;
use crate::verdict::{Verdict, Verdicts};
use crate::verify::TimeDomainCheck;
use pareto_search::pareto::RefinementCounts;
use pareto_search::{Reason, front};
use serde::Serialize;
use suspension::{Design, Metrics};

/// How one front point was verified.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    /// The unblended linear model's metrics.
    pub linear: Option<Metrics>,
    /// The time-domain simulation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomainCheck>,
}

/// One front point.
#[derive(Debug, Clone, Serialize)]
pub struct FrontPoint {
    /// The design.
    pub design: Design,
    /// Its objectives by name.
    pub objectives: Named,
    /// Every metric in the study's model (with scenarios: each metric's
    /// largest value over them).
    pub metrics: Metrics,
    /// Its verification: the linear model's metrics and the simulation
    /// (with scenarios: the linear metrics' largest values; the simulations
    /// are each scenario's).
    pub verification: Verification,
    /// Its constraints judged in each model, with the objectives there
    /// (with scenarios: in every scenario, objectives aggregated).
    pub verdict: Verdict,
    /// With scenarios: each one's objectives, metrics, simulation and verdict.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<crate::kinds::search::ScenarioPoint>,
    /// With scenarios: which one sets each objective and each constraint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_scenario: Option<crate::kinds::search::Binding>,
}

impl FrontPoint {
    /// Objective `i`'s value, SI.
    pub fn objective(&self, i: usize) -> f64 {
        self.objectives.0[i].1
    }

    /// The objectives' values, SI, in the study's order.
    pub fn objective_values(&self) -> Vec<f64> {
        self.objectives.0.iter().map(|(_, v)| *v).collect()
    }

    /// What its CSV line reads.
    pub fn csv_point(&self) -> crate::kinds::search::CsvPoint<'_> {
        crate::kinds::search::CsvPoint {
            design: &self.design,
            objectives: self.objective_values(),
            metrics: &self.metrics,
            linear: self.verification.linear.as_ref(),
        }
    }
}

/// The hypervolume of a front.
#[derive(Debug, Clone, Serialize)]
pub struct Hypervolume {
    /// The dominated volume, in the objectives' units multiplied.
    pub value: f64,
    /// The reference point, SI.
    pub reference_point: Vec<f64>,
    /// True when the study gave it, false when derived from the front.
    pub reference_given: bool,
}

impl Hypervolume {
    /// The hypervolume of a front's objective vectors (none for an empty
    /// front): against `given`, or the reference derived from the front
    /// ([`pareto_search::pareto::derived_reference_of`]). A run and the merge
    /// of its shards both take it from here.
    pub fn of(front: &[Vec<f64>], given: Option<&[f64]>) -> Option<Self> {
        let k = front.first()?.len();
        let reference = given.map_or_else(
            || {
                let r: Vec<&[f64]> = front.iter().map(Vec::as_slice).collect();
                pareto_search::pareto::derived_reference_of(&r, k)
            },
            <[f64]>::to_vec,
        );
        Some(Self {
            value: front::hypervolume(front, &reference),
            reference_point: reference,
            reference_given: given.is_some(),
        })
    }
}

/// The search's work divided by the front's points (0 for an empty front).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerPoint {
    /// Model evaluations (the exploration's included).
    pub evaluations: f64,
    /// Evaluations taken by finite-difference gradients.
    pub gradient_evaluations: f64,
    /// SQP iterations.
    pub iterations: f64,
    /// QPs solved.
    pub qps: f64,
}

impl PerPoint {
    pub(super) fn of(evaluations: usize, r: &RefinementCounts, points: usize) -> Self {
        let per = |v: usize| {
            if points == 0 {
                0.0
            } else {
                v as f64 / points as f64
            }
        };
        Self {
            evaluations: per(evaluations),
            gradient_evaluations: per(r.gradient_evaluations),
            iterations: per(r.iterations),
            qps: per(r.qps),
        }
    }
}

/// The result.
#[derive(Debug, Serialize)]
pub struct ParetoOutput {
    /// The SI unit of each metric, by name.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    /// The front, sorted by the first objective.
    pub front: Vec<FrontPoint>,
    /// Its hypervolume (none for an empty front).
    pub hypervolume: Option<Hypervolume>,
    /// The objectives' names.
    pub objectives: Vec<&'static str>,
    /// The constraints as written, with their SI limits.
    pub constraints: Vec<ConstraintSpec>,
    /// The models the constraints were held in during the search.
    pub feasible_in: Vec<ModelKind>,
    /// How many front points hold every constraint, per model.
    pub verdicts: Verdicts,
    /// The traditional reference of relative constraints.
    pub reference: crate::kinds::search::Reference,
    /// The scenarios every point is judged in (none: the study's vehicle
    /// and road alone).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<crate::kinds::search::ScenarioReport>,
    /// How each objective is taken over the scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<Named<&'static str>>,
    /// Ranges that no objective or constraint depends on (fixed at their midpoints).
    pub inert_variables: Vec<&'static str>,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The refinement's work.
    pub refinement: RefinementCounts,
    /// Evaluations, gradient evaluations, SQP iterations and QPs per front point.
    pub per_point: PerPoint,
    /// The spacing reached, and why the refinement stopped.
    pub spacing: SpacingReport,
    /// Things the user should know about this front.
    pub warnings: Vec<String>,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// Points of the sampled front (feasible, non-dominated samples).
    pub sampled_front: usize,
    #[serde(skip)]
    pub(super) reason: Option<String>,
}

/// Why a front's refinement stopped: the engine's reason, or not refined
/// at all (a shard's piece of the sample). Serialised as its code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stopped {
    /// The engine's refinement stopped for this reason.
    Refinement(Reason),
    /// A piece of the sample, explored alone: no refinement.
    ExplorationOnly,
}

impl Stopped {
    /// The snake-case name the result spells.
    pub fn code(&self) -> &'static str {
        match self {
            Stopped::Refinement(r) => r.code(),
            Stopped::ExplorationOnly => "exploration_only",
        }
    }
}

impl Serialize for Stopped {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.code())
    }
}

/// The spacing of a front ([`pareto::Spacing`](pareto_search::pareto::Spacing), or none for a piece).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpacingReport {
    /// The spacing asked for (fraction of each objective's range).
    pub target: f64,
    /// The widest gap between neighbours, discontinuities aside (NaN for a
    /// piece or an empty front).
    pub achieved: f64,
    /// The points asked for.
    pub points_target: usize,
    /// Discontinuities of the front (first objective at the gap's ends).
    pub discontinuities: Vec<[f64; 2]>,
    /// Why the refinement stopped.
    pub stopped: Stopped,
}

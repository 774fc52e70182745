//! The sweep's result: a design as written (with its scenarios) and the
//! fields after the designs.

use super::figure::Drawn;
use super::tally::Tally;
use crate::kinds::search::{ConstraintSpec, ScenarioReport};
use crate::report::Conventions;
use crate::study::metrics::Selected;
use serde::Serialize;
use suspension::Design;

/// One design of the sweep, as written.
#[derive(Debug, Serialize)]
pub(super) struct SweepPoint<'a> {
    /// The design.
    pub(super) design: &'a Design,
    /// Every constraint holds in every model of `feasible_in`.
    pub(super) feasible: bool,
    /// Every constraint holds in the study's model.
    pub(super) feasible_model: bool,
    /// Every constraint holds in the linear model.
    pub(super) feasible_linear: bool,
    /// The reported metrics in the study's model.
    pub(super) metrics: Selected<'a>,
    /// The same in the linear model (when it is another).
    pub(super) linear: Option<Selected<'a>>,
    /// With scenarios: each one's metrics and feasibility (`metrics` and
    /// `linear` above are then each metric's largest value over them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) scenarios: Vec<SweepScenario<'a>>,
}

/// One scenario of a sweep's design.
#[derive(Debug, Serialize)]
pub(super) struct SweepScenario<'a> {
    /// The scenario's name.
    pub(super) name: &'a str,
    /// Every constraint holds in its study model.
    pub(super) feasible_model: bool,
    /// Every constraint holds in its linear model.
    pub(super) feasible_linear: bool,
    /// The reported metrics in its study model.
    pub(super) metrics: Selected<'a>,
    /// The same in its linear model (when it is another).
    pub(super) linear: Option<Selected<'a>>,
}

/// The result, after its designs (which the run writes as it goes, under
/// `"designs"`, before these fields: every design in sample order with its
/// feasibility, metrics and unblended metrics).
#[derive(Debug, Serialize)]
pub struct SweepOutput {
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The constraints as written.
    pub constraints: Vec<ConstraintSpec>,
    /// The scenarios every design is evaluated in.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<ScenarioReport>,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// Designs written.
    #[serde(skip)]
    pub written: usize,
    /// Designs written that hold every constraint.
    #[serde(skip)]
    pub feasible: usize,
    /// Sample points run (written or refused) and asked for.
    #[serde(skip)]
    pub run: (usize, usize),
    /// Ranges and best designs, for the summary.
    #[serde(skip)]
    pub tally: Tally,
    /// The designs its figure draws.
    #[serde(skip)]
    pub drawn: Drawn,
}

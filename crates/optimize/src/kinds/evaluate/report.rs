//! The evaluate kind's result: each row's metrics or why the model refused
//! the design, the fields after the rows, and a row as written (the
//! study's metrics only).

use crate::report::Conventions;
use crate::study::metrics::MetricSet;
use serde::Serialize;
use suspension::{Design, Metrics};

/// One design's metrics, or why the model could not evaluate it.
// Almost every entry is the large variant: boxing it would only add an
// allocation per design.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum DesignResult {
    /// Every metric of the three models.
    Evaluated {
        /// The scenario (studies with scenarios).
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: Option<String>,
        /// The design.
        design: Design,
        /// The traditional suspension at the same ξ.
        traditional: Metrics,
        /// The HVRS under the study's blend.
        hvrs: Metrics,
        /// The unblended HVRS.
        hvrs_linear: Metrics,
    },
    /// The model refused the design (never NaN).
    Infeasible {
        /// The scenario (studies with scenarios).
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: Option<String>,
        /// The design.
        design: Design,
        /// The model's reason.
        infeasible: String,
    },
}

/// The result, after its rows (which the run writes as it goes, under
/// `"results"`: one entry per design, in study order, with the study's
/// metrics of the three models or why the model refused it).
#[derive(Debug, Serialize)]
pub struct EvaluateOutput {
    /// The scenarios each design is evaluated in (rows: every design in
    /// each, design by design).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<crate::study::scenario::ScenarioInfo>,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// Designs evaluated.
    pub evaluations: usize,
    /// The first rows (for the summary).
    #[serde(skip)]
    pub first: Vec<DesignResult>,
    /// The study's index of the first design run (a shard's start).
    #[serde(skip)]
    pub start: usize,
    /// Designs this run was asked for.
    #[serde(skip)]
    pub asked: usize,
}

/// One design's row as written: the study's metrics only.
#[derive(Serialize)]
#[serde(untagged)]
pub(super) enum Row<'a> {
    Evaluated {
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: &'a Option<String>,
        design: &'a Design,
        traditional: crate::study::metrics::Selected<'a>,
        hvrs: crate::study::metrics::Selected<'a>,
        hvrs_linear: crate::study::metrics::Selected<'a>,
    },
    Infeasible {
        #[serde(skip_serializing_if = "Option::is_none")]
        scenario: &'a Option<String>,
        design: &'a Design,
        infeasible: &'a str,
    },
}

impl<'a> Row<'a> {
    /// The row of `r` as written: the metrics of `set`.
    pub(super) fn of(r: &'a DesignResult, set: &'a MetricSet) -> Self {
        match r {
            DesignResult::Evaluated {
                scenario,
                design,
                traditional,
                hvrs,
                hvrs_linear,
            } => Row::Evaluated {
                scenario,
                design,
                traditional: set.of(traditional),
                hvrs: set.of(hvrs),
                hvrs_linear: set.of(hvrs_linear),
            },
            DesignResult::Infeasible {
                scenario,
                design,
                infeasible,
            } => Row::Infeasible {
                scenario,
                design,
                infeasible,
            },
        }
    }
}

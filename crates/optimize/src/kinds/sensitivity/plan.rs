//! What an analysis needs besides the rows: the method and the design's
//! size, the bootstrap, the seed, the inputs' and outputs' names. Written
//! in the result as `"sample"`, so that `optimize merge` analyses merged
//! shards from their files exactly as one run analyses its rows.

use super::super::search::DesignSpace;
use crate::problem::VARIABLES;
use crate::sensitivity::Bootstrap;
use crate::sensitivity::morris::MorrisDesign;
use crate::sensitivity::sobol::SaltelliDesign;
use crate::study::metrics::MetricSet;
use serde::{Deserialize, Serialize};

/// The method and the size of its design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Method {
    /// Sobol' indices from a Saltelli design of `samples` base points.
    Sobol {
        /// Base points N (a power of two).
        samples: usize,
        /// Whether second-order indices are computed.
        second_order: bool,
    },
    /// Morris's elementary effects.
    Morris {
        /// Trajectories r.
        trajectories: usize,
        /// Grid levels p.
        levels: usize,
    },
}

/// A design of either method, for `dim` inputs.
#[derive(Debug, Clone, Copy)]
pub enum Design {
    /// Saltelli's.
    Sobol(SaltelliDesign),
    /// Morris's.
    Morris(MorrisDesign),
}

impl Design {
    /// Its rows (model evaluations).
    pub fn len(&self) -> usize {
        match self {
            Design::Sobol(d) => d.len(),
            Design::Morris(d) => d.len(),
        }
    }

    /// Rows `range` in the unit box.
    pub fn rows(&self, range: std::ops::Range<usize>, seed: u64) -> Vec<Vec<f64>> {
        match self {
            Design::Sobol(d) => d.rows(range, seed),
            Design::Morris(d) => d.rows(range, seed),
        }
    }
}

/// The analysis's settings and names (the result's `"sample"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The method and its design's size.
    #[serde(flatten)]
    pub method: Method,
    /// Rows of the design (model evaluations asked for).
    pub rows: usize,
    /// Bootstrap resamples of the intervals.
    pub bootstrap: usize,
    /// The intervals' confidence level.
    pub confidence: f64,
    /// Seed of the design's scrambling (Sobol) or trajectories (Morris),
    /// and of the bootstrap.
    pub seed: u64,
    /// The inputs, in the rows' order: the variables given as ranges.
    pub variables: Vec<String>,
    /// The outputs: the metrics analysed.
    pub metrics: Vec<String>,
    /// The models each metric is analysed in: "model" (the study's) and,
    /// under the paper's P(H) blend, "linear" (the physical linear model).
    pub models: Vec<String>,
    /// The scenarios analysed one by one (besides each metric's worst over
    /// them).
    pub scenarios: Vec<String>,
}

impl Plan {
    /// The plan of a validated study (`seed` the study's; a run may
    /// replace it, [`Plan::with_seed`]).
    pub fn new(
        space: &DesignSpace,
        metrics: &MetricSet,
        method: Method,
        bootstrap: Bootstrap,
        seed: u64,
    ) -> Self {
        let variables: Vec<String> = space
            .problem
            .free()
            .into_iter()
            .map(|i| VARIABLES[i].to_string())
            .collect();
        let mut plan = Self {
            method,
            rows: 0,
            bootstrap: bootstrap.resamples,
            confidence: bootstrap.confidence,
            seed,
            metrics: metrics.names().into_iter().map(String::from).collect(),
            models: if space.problem.has_separate_linear_model() {
                vec!["model".into(), "linear".into()]
            } else {
                vec!["model".into()]
            },
            scenarios: space
                .scenarios
                .iter()
                .map(|(r, _)| r.name.clone())
                .collect(),
            variables,
        };
        plan.rows = plan.design().map_or(0, |d| d.len());
        plan
    }

    /// The same plan with another seed.
    pub fn with_seed(&self, seed: u64) -> Self {
        Self {
            seed,
            ..self.clone()
        }
    }

    /// The design (checked again: a plan read from a shard's file may be
    /// anything).
    pub fn design(&self) -> Result<Design, crate::sensitivity::SensitivityError> {
        let dim = self.variables.len();
        Ok(match self.method {
            Method::Sobol {
                samples,
                second_order,
            } => Design::Sobol(SaltelliDesign::new(dim, samples, second_order)?),
            Method::Morris {
                trajectories,
                levels,
            } => Design::Morris(MorrisDesign::new(dim, trajectories, levels)?),
        })
    }

    /// The bootstrap's settings.
    pub fn bootstrap(&self) -> Bootstrap {
        Bootstrap {
            resamples: self.bootstrap,
            confidence: self.confidence,
            seed: self.seed,
        }
    }

    /// Whether the metrics are also analysed in the physical linear model.
    pub fn has_linear(&self) -> bool {
        self.models.iter().any(|m| m == "linear")
    }
}

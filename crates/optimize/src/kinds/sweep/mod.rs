//! `"kind": "sweep"`: every metric of a Sobol sample or a full-factorial
//! grid of the design space, as JSON and CSV, and its designs in parallel
//! coordinates.
//!
//! `run.rs` the run, `report.rs` the result's types, `tally.rs` the
//! summary's ranges and best designs, `summary.rs` the summary,
//! `figure.rs` the figure; here the study file, the study, its validation
//! and [`StudyKind`] impl.

mod figure;
mod report;
mod run;
mod summary;
mod tally;

pub use figure::Drawn;
pub use report::SweepOutput;
pub use tally::Tally;

use super::search::{
    ConfigurationFile, ConstraintFile, DesignSpace, FeasibleInFile, ObjectiveCount,
    SearchModelFile, VariablesFile, default_feasible_in, default_seed,
};
use crate::error::StudyError;
use crate::study::metrics::MetricSet;
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Sharding, StudyKind};
use pareto_search::sample;
use serde::Deserialize;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: RoadFile,
    #[serde(default)]
    model: SearchModelFile,
    #[serde(default)]
    configuration: ConfigurationFile,
    #[serde(default)]
    variables: VariablesFile,
    /// Ignored by sweeps (allowed so a pareto study can become a sweep).
    #[serde(default)]
    objectives: Vec<String>,
    /// Mark each design feasible or not.
    #[serde(default)]
    constraints: Vec<ConstraintFile>,
    /// The models every constraint must hold in during the search: "model"
    /// (the study's, with its blend) and "linear" (unblended). Default both.
    #[serde(default = "default_feasible_in")]
    feasible_in: Vec<FeasibleInFile>,
    /// Named cases (load, tyre, road) every design is evaluated in; the
    /// design is hardware on the study's vehicle (docs/study-format.md).
    #[serde(default)]
    scenarios: Vec<crate::study::scenario::ScenarioFile>,
    /// Sobol scrambling (`--seed` overrides).
    #[serde(default = "default_seed")]
    seed: u64,
    /// How the box is sampled.
    #[serde(default)]
    sweep: SweepSpecFile,
    /// The metrics to report, by name (default: every metric). Leaving out
    /// the average amplitudes (`*_avg`) saves a square root per frequency.
    metrics: Option<Vec<String>>,
    /// Sweeps always write CSV.
    #[serde(default)]
    #[allow(dead_code)]
    format: super::search::FormatFile,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct SweepSpecFile {
    method: SweepMethodFile,
    samples: usize,
    points_per_variable: usize,
}

impl Default for SweepSpecFile {
    fn default() -> Self {
        Self {
            method: SweepMethodFile::Sobol,
            samples: 1024,
            points_per_variable: 5,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum SweepMethodFile {
    Sobol,
    Grid,
}

/// How a sweep samples the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepMethod {
    /// Scrambled Sobol points.
    Sobol(usize),
    /// A full-factorial grid with this many points per free variable.
    Grid(usize),
}

/// The study.
#[derive(Debug)]
pub struct Sweep {
    /// The design space.
    pub space: DesignSpace,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// The sample.
    pub method: SweepMethod,
    /// The metrics reported.
    pub metrics: MetricSet,
    /// Objectives the file lists, which a sweep does not use.
    ignored_objectives: usize,
}

/// Designs per chunk: computed in parallel, then written in sample order
/// while the next is computed (an interruption stops between chunks;
/// memory is bounded by two chunks).
const CHUNK: usize = 1024;

impl Sweep {
    /// Points in the whole sample.
    fn len(&self) -> usize {
        match self.method {
            SweepMethod::Sobol(n) => n,
            SweepMethod::Grid(k) => k.pow(self.space.problem.dim() as u32),
        }
    }
}

impl StudyKind for Sweep {
    const NAME: &'static str = "sweep";
    const SEEDED: bool = true;
    const SHARDING: Sharding = Sharding::Rows("designs");
    type File = SweepFile;
    type Output = SweepOutput;

    fn validate(f: SweepFile, ctx: &Ctx) -> Result<Self, StudyError> {
        use crate::study::All;
        let space = super::search::space_file!(f, None).resolve(
            ObjectiveCount {
                min: 0,
                max: usize::MAX,
                words: "any number of objectives",
            },
            ctx,
        );
        // The grid's size needs the space (its free variables): checked
        // once the space is valid.
        let dim = space.as_ref().ok().map(|s| s.problem.dim());
        let method = (|| match f.sweep.method {
            SweepMethodFile::Sobol => {
                if f.sweep.samples == 0 {
                    return Err(ctx.value(
                        "sweep.samples",
                        "must be at least 1",
                        &serde_json::json!(0),
                    ));
                }
                if f.sweep.samples > sample::SOBOL_MAX {
                    return Err(ctx.value(
                        "sweep.samples",
                        &format!(
                            "must be at most {} (2^32, the Sobol index's range)",
                            sample::SOBOL_MAX
                        ),
                        &serde_json::json!(f.sweep.samples),
                    ));
                }
                Ok(SweepMethod::Sobol(f.sweep.samples))
            }
            SweepMethodFile::Grid => {
                let k = f.sweep.points_per_variable;
                let dim = dim.unwrap_or(0);
                if k == 0 || (k as f64).powi(dim as i32) > 1e7 {
                    return Err(ctx.value(
                        "sweep.points_per_variable",
                        &format!(
                            "must be at least 1 and give at most 1e7 designs over {dim} variables"
                        ),
                        &serde_json::json!(k),
                    ));
                }
                Ok(SweepMethod::Grid(k))
            }
        })();
        let metrics = MetricSet::resolve(f.metrics.as_deref(), "metrics", ctx);
        let (space, method, metrics) = (space, method, metrics).all()?;
        Ok(Self {
            space,
            seed: f.seed,
            method,
            metrics,
            ignored_objectives: f.objectives.len(),
        })
    }

    fn warnings(&self) -> Vec<String> {
        let mut w = self.space.warnings();
        if self.ignored_objectives > 0 {
            w.push(format!(
                "objectives: a sweep evaluates every metric and minimises none, so its {} objective(s) are ignored (remove \"objectives\", or make it a pareto study)",
                self.ignored_objectives
            ));
        }
        w
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.seed))
    }

    fn work_len(&self) -> usize {
        self.len()
    }

    fn run(&self, env: &Env) -> anyhow::Result<SweepOutput> {
        run::run(self, env)
    }

    fn evaluations(&self, out: &SweepOutput) -> usize {
        out.evaluations
    }

    fn done(&self, out: &SweepOutput) -> Option<String> {
        Some(format!(
            "{} of {} sample points run, {} designs written",
            out.run.0, out.run.1, out.written
        ))
    }

    fn summary(&self, out: &SweepOutput) -> String {
        summary::summary(self, out)
    }

    /// Its designs in parallel coordinates (`sweep-parallel.svg`): the free
    /// variables and the metrics one minimises, feasible designs coloured,
    /// infeasible ones grey (at most 1000 designs, every k-th).
    fn charts(&self, out: &SweepOutput) -> anyhow::Result<Vec<crate::study::Figure>> {
        Ok(self.figures(out))
    }

    fn no_figures(&self, _out: &SweepOutput) -> String {
        "no design was written, so there is nothing to draw".into()
    }
}

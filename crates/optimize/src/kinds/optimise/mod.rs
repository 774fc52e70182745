//! `"kind": "optimise"`: the optimum of one objective under the constraints,
//! with its active constraints, their multipliers and the sensitivities.
//! `mod.rs` holds the file as written, the study, its validation and its
//! `StudyKind` impl; `run.rs` the run, `report.rs` the result's types,
//! `summary.rs` the summary.

use super::search::{
    ConfigurationFile, ConstraintFile, DesignSpace, ExplorationFile, FeasibleInFile,
    ObjectiveCount, RefinementFile, SearchModelFile, VariablesFile, default_feasible_in,
    default_seed,
};
mod report;
mod run;
mod summary;

pub use report::{ActiveConstraint, OptimiseOutput, Optimum, SqpReport, StartReport};

use crate::error::StudyError;
use crate::study::designs::DesignFile;
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, StudyKind};
use crate::verify::{VerifyFile, VerifySpec};
use pareto_search::{Space, minimise};
use serde::Deserialize;
use suspension::Design;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimiseFile {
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
    /// Exactly one metric name, minimised.
    #[serde(default)]
    objectives: Vec<String>,
    #[serde(default)]
    constraints: Vec<ConstraintFile>,
    /// The models every constraint must hold in during the search: "model"
    /// (the study's, with its blend) and "linear" (unblended). Default both.
    #[serde(default = "default_feasible_in")]
    feasible_in: Vec<FeasibleInFile>,
    /// Named cases (load, tyre, road) every design is judged in; the design
    /// is hardware on the study's vehicle (docs/study-format.md).
    #[serde(default)]
    scenarios: Vec<crate::study::scenario::ScenarioFile>,
    /// How each objective is taken over the scenarios: "worst" (default) or
    /// "mean", or a list, one per objective.
    aggregate: Option<super::search::AggregateFile>,
    /// Sobol scrambling (`--seed` overrides).
    #[serde(default = "default_seed")]
    seed: u64,
    #[serde(default)]
    exploration: ExplorationFile,
    /// `starts` and `max_iterations` (`budget`, `max_evaluations` and
    /// `max_seconds` are pareto's: refused here).
    #[serde(default)]
    refinement: RefinementFile,
    /// Time-domain verification of the optimum and the start (as in `pareto`).
    #[serde(default)]
    verify: VerifyFile,
    /// A design to start from (reported with its own figures).
    start: Option<DesignFile>,
}

/// The study.
#[derive(Debug)]
pub struct Optimise {
    /// The design space.
    pub space: DesignSpace,
    /// The search's settings (validated; its seed the study's, which
    /// `--seed` overrides per run; the start is set per run).
    pub settings: minimise::Settings,
    /// Start design.
    pub start: Option<Design>,
    /// Time-domain verification (None: off).
    pub verify: Option<VerifySpec>,
}

impl StudyKind for Optimise {
    const NAME: &'static str = "optimise";
    const SEEDED: bool = true;
    type File = OptimiseFile;
    type Output = OptimiseOutput;

    fn validate(f: OptimiseFile, ctx: &Ctx) -> Result<Self, StudyError> {
        let space = super::search::space_file!(f, f.aggregate.as_ref()).resolve(
            ObjectiveCount {
                min: 1,
                max: 1,
                words: "exactly one objective",
            },
            ctx,
        )?;
        if space.problem.dim() == 0 {
            return Err(ctx.value(
                "variables",
                "needs at least one range to search",
                &serde_json::Value::Null,
            ));
        }
        for (field, set) in [
            ("refinement.budget", f.refinement.budget.is_some()),
            (
                "refinement.max_evaluations",
                f.refinement.max_evaluations.is_some(),
            ),
            ("refinement.max_seconds", f.refinement.max_seconds.is_some()),
        ] {
            if set {
                return Err(ctx.value(
                    field,
                    "applies to pareto studies only (an optimise study's budget is its starts and iterations)",
                    &serde_json::Value::Null,
                ));
            }
        }
        let settings = minimise::Settings::builder()
            .samples(f.exploration.samples)
            .seed(f.seed)
            .starts(f.refinement.starts)
            .sqp(f.refinement.sqp())
            .build()
            .map_err(|e| super::search::settings_error(ctx, e))?;
        let verify = f.verify.resolve(ctx)?;
        Ok(Self {
            verify,
            start: f.start.map(|d| d.resolve("start", ctx)).transpose()?,
            space,
            settings,
        })
    }

    fn warnings(&self) -> Vec<String> {
        self.space.warnings()
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.settings.seed))
    }

    fn run(&self, env: &Env) -> anyhow::Result<OptimiseOutput> {
        run::run(self, env)
    }

    fn evaluations(&self, out: &OptimiseOutput) -> usize {
        out.evaluations
    }

    fn reason(&self, out: &OptimiseOutput) -> Option<String> {
        out.optimum
            .is_none()
            .then(|| "no SQP run could evaluate its start".into())
    }

    fn summary(&self, out: &OptimiseOutput) -> String {
        summary::summary(self, out)
    }
}

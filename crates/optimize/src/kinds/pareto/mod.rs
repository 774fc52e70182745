//! `"kind": "pareto"`: the Pareto front of two or three objectives, each
//! point verified by the unblended model and in the time domain.
//!
//! One idea a file: `file.rs` the study file as written (serde, schema),
//! `validate.rs` its validation into [`Pareto`], `run.rs` the search and
//! the verification of its front, `report.rs` the result's types, `csv.rs`
//! the CSV beside it, `summary.rs` the terminal summary, `charts.rs` the
//! front's figures, `variables.rs` its design variables along it,
//! `parallel.rs` its parallel coordinates, `notes.rs` the words on them,
//! `merge.rs` how its shards' fronts merge; here the study and its
//! [`StudyKind`] impl.

mod charts;
mod csv;
mod file;
mod merge;
mod notes;
mod parallel;
mod report;
mod run;
mod summary;
mod validate;
mod variables;

pub use file::ParetoFile;
pub use report::{
    FrontPoint, Hypervolume, ParetoOutput, PerPoint, SpacingReport, Stopped, Verification,
};
pub use run::EXPLORATION_ONLY;

use super::search::DesignSpace;
use crate::error::StudyError;
use crate::study::{Ctx, Env, Extras, Figure, Keyed, Sharding, StudyKind};
use crate::verify::VerifySpec;
use pareto_search::pareto;

/// The study.
#[derive(Debug)]
pub struct Pareto {
    /// The design space.
    pub space: DesignSpace,
    /// Exploration (its seed: the study's; `--seed` overrides per run),
    /// front density, starts, budget, SQP.
    pub settings: pareto::Settings,
    /// Hypervolume reference point, if given.
    pub reference_point: Option<Vec<f64>>,
    /// Time-domain verification (None: off).
    pub verify: Option<VerifySpec>,
    /// Also write CSV.
    pub csv: bool,
}

impl Pareto {
    /// Parses and validates a pareto study's text (`path` only names the
    /// file in errors and resolves relative paths): the problem, settings and
    /// reference a peer optimiser needs to run on the same evaluator.
    pub fn from_text(text: &str, path: &std::path::Path) -> Result<Self, StudyError> {
        let ctx = Ctx::new(path).with_schema(super::schema);
        let keyed: Keyed<ParetoFile> = ctx.typed(text)?;
        if keyed.kind.as_deref() != Some(Self::NAME) {
            return Err(ctx.value(
                "kind",
                "must be \"pareto\" here",
                &keyed
                    .kind
                    .map_or(serde_json::Value::Null, serde_json::Value::String),
            ));
        }
        <Self as StudyKind>::validate(keyed.file, &ctx)
    }
}

impl StudyKind for Pareto {
    const NAME: &'static str = "pareto";
    const SHARDING: Sharding = Sharding::Front(&merge::FRONT);
    const SEEDED: bool = true;
    type File = ParetoFile;
    type Output = ParetoOutput;

    fn validate(f: ParetoFile, ctx: &Ctx) -> Result<Self, StudyError> {
        validate::validate(f, ctx)
    }

    fn warnings(&self) -> Vec<String> {
        self.space.warnings()
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.settings.seed))
    }

    fn run(&self, env: &Env) -> anyhow::Result<ParetoOutput> {
        self.run_front(env)
    }

    fn evaluations(&self, out: &ParetoOutput) -> usize {
        out.evaluations
    }

    fn reason(&self, out: &ParetoOutput) -> Option<String> {
        out.reason.clone()
    }

    fn work_len(&self) -> usize {
        self.settings.samples
    }

    fn summary(&self, out: &ParetoOutput) -> String {
        self.summary_text(out)
    }

    /// The front with the paper's design and the traditional reference: one
    /// figure for two objectives (`front.svg`), the three pairwise
    /// projections for three (`front-<i>-<j>.svg`, objectives numbered from 1);
    /// its design variables along it (`front-variables.svg`) and its
    /// parallel coordinates (`front-parallel.svg`).
    fn charts(&self, out: &ParetoOutput) -> anyhow::Result<Vec<Figure>> {
        self.front_charts(out)
    }

    fn no_figures(&self, _out: &ParetoOutput) -> String {
        "the front is empty".into()
    }

    fn extras(&self, out: &ParetoOutput, env: &Env) -> Extras {
        Extras {
            // A shard's piece of a front has no table: the merged front is
            // the result (its JSON).
            csv: ((self.csv || env.csv) && env.shard.is_none()).then(|| self.front_csv(out)),
            markdown: None,
        }
    }
}

//! `"kind": "sensitivity"`: which design variables drive each metric.
//! Sobol' indices (first order, total, optionally second order, with
//! bootstrap intervals) from a Saltelli design, or Morris's elementary
//! effects, of any metric, in the study's model and (under the paper's
//! blend) the physical linear model, over the search kinds' design space
//! (inputs uniform over their ranges). `file.rs` the keys, `run.rs` the
//! rows evaluated, `plan.rs` what an analysis needs (written in the result,
//! so that `optimize merge` analyses merged shards exactly as one run
//! does), `analysis.rs` the indices from the rows, `merge.rs` the shards
//! joined, `summary.rs`, `table.rs` (CSV) and `charts.rs` what the user
//! reads. The estimators themselves are [`crate::sensitivity`].

mod analysis;
mod charts;
mod file;
mod merge;
mod plan;
mod run;
mod summary;
mod table;

pub use analysis::Analysis;
pub use file::SensitivityFile;
pub use plan::{Method, Plan};
pub use run::{Row, SensitivityOutput};

use super::search::DesignSpace;
use crate::error::StudyError;
use crate::plot::Figure;
use crate::study::metrics::MetricSet;
use crate::study::{Ctx, Env, Extras, Sharding, StudyKind};

/// The study.
#[derive(Debug)]
pub struct Sensitivity {
    /// The design space: its free variables are the inputs.
    pub space: DesignSpace,
    /// The metrics analysed.
    pub metrics: MetricSet,
    /// The method, the design's size, the bootstrap, the seed.
    pub plan: Plan,
}

impl StudyKind for Sensitivity {
    const NAME: &'static str = "sensitivity";
    const SEEDED: bool = true;
    const SHARDING: Sharding = Sharding::Front(&merge::ROWS);
    type File = SensitivityFile;
    type Output = SensitivityOutput;

    fn validate(f: SensitivityFile, ctx: &Ctx) -> Result<Self, StudyError> {
        file::validate(f, ctx)
    }

    fn warnings(&self) -> Vec<String> {
        self.space
            .inert
            .iter()
            .map(|v| {
                format!(
                    "variables.{v}: no metric depends on it here ({}); kept in the sample, its indices are zero",
                    super::search::inert_reason(v, &self.space.problem)
                )
            })
            .collect()
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.plan.seed))
    }

    fn work_len(&self) -> usize {
        self.plan.rows
    }

    fn run(&self, env: &Env) -> anyhow::Result<SensitivityOutput> {
        run::run(self, env)
    }

    fn evaluations(&self, out: &SensitivityOutput) -> usize {
        out.evaluations
    }

    fn done(&self, out: &SensitivityOutput) -> Option<String> {
        Some(format!(
            "{} of {} sample rows evaluated",
            out.rows.len(),
            self.plan.rows
        ))
    }

    fn reason(&self, out: &SensitivityOutput) -> Option<String> {
        (!out.analysed).then(|| out.analysis.warnings.join("; "))
    }

    fn summary(&self, out: &SensitivityOutput) -> String {
        summary::summary(self, out)
    }

    fn charts(&self, out: &SensitivityOutput) -> anyhow::Result<Vec<Figure>> {
        Ok(charts::charts(self, out))
    }

    fn no_figures(&self, out: &SensitivityOutput) -> String {
        if !out.analysed {
            "a shard has no indices to draw (merge the shards)".into()
        } else {
            "no metric could be analysed".into()
        }
    }

    fn extras(&self, out: &SensitivityOutput, env: &Env) -> Extras {
        Extras {
            csv: env.csv.then(|| {
                let units = out
                    .units
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect();
                let labels = table::Labels {
                    units: &units,
                    blend: out.conventions.blend.unwrap_or("none"),
                };
                table::csv(&out.sample, &out.analysis, &labels)
            }),
            markdown: None,
        }
    }
}

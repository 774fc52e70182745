//! `"kind": "evaluate"`: every metric of each design, for the traditional
//! suspension at the same ξ, the HVRS under the study's blend, and the
//! unblended HVRS; only the metrics the study's `"metrics"` names (default:
//! all), computed in parallel and written in study order.

pub mod charts;
mod csv;
mod report;
pub mod responses;
mod summary;

pub use report::{DesignResult, EvaluateOutput};

use crate::error::StudyError;
use crate::output::row_text;
use crate::report::Conventions;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::metrics::MetricSet;
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Figure, Sharding, StudyKind};
use anyhow::Context;
use charts::{MAX_DESIGN_FIGURES, design_figures};
use rayon::prelude::*;
use report::Row;
use responses::Responses;
use serde::Deserialize;
use suspension::frequency::fast::Needs;
use suspension::{Design, FrequencyModel};

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateFile {
    /// The quarter car (default: the paper's Table 1).
    #[serde(default)]
    vehicle: VehicleFile,
    /// The road (default: class D at 60 km/h).
    #[serde(default)]
    road: RoadFile,
    /// Blend and grid (default: velocity blend, the paper's grid).
    #[serde(default)]
    model: ModelFile,
    /// The designs to evaluate, in file order (at least one).
    designs: Vec<DesignFile>,
    /// The metrics to report, by name (default: every metric). Leaving out
    /// the average amplitudes (`*_avg`) saves a square root per frequency.
    metrics: Option<Vec<String>>,
    /// Named cases (load, tyre, road) every design is evaluated in: one row
    /// per design and scenario; the design is hardware on the study's vehicle.
    #[serde(default)]
    scenarios: Vec<crate::study::scenario::ScenarioFile>,
}

/// The study.
#[derive(Debug)]
pub struct Evaluate {
    /// The frequency-domain model (vehicle, road, grid, blend).
    pub model: FrequencyModel,
    /// The designs to evaluate, in file order.
    pub designs: Vec<Design>,
    /// The metrics reported.
    pub metrics: MetricSet,
    /// The scenarios (empty: the study's vehicle and road alone).
    pub scenarios: Vec<crate::study::scenario::Scenario>,
    /// The model of each row of a design: the study's, or each scenario's.
    models: Vec<(Option<String>, FrequencyModel)>,
}

/// Rows of the summary table at most (the result file has every design).
const SUMMARY_ROWS: usize = 20;
/// Designs per parallel chunk (an interruption stops between chunks; a
/// chunk is written while the next is computed).
const CHUNK: usize = 1024;

impl Evaluate {
    /// Row `i` of the work list: design i / k in scenario i % k (k models).
    fn evaluate_row(&self, i: usize, needs: Needs) -> DesignResult {
        let k = self.models.len();
        let design = self.designs[i / k];
        let (scenario, model) = &self.models[i % k];
        let scenario = scenario.clone();
        match model.evaluate_with(&design, needs) {
            Ok(m) => DesignResult::Evaluated {
                scenario,
                design,
                traditional: m.traditional,
                hvrs: m.hvrs,
                hvrs_linear: m.hvrs_linear,
            },
            Err(e) => DesignResult::Infeasible {
                scenario,
                design,
                infeasible: e.to_string(),
            },
        }
    }
}

impl StudyKind for Evaluate {
    const NAME: &'static str = "evaluate";
    const SHARDING: Sharding = Sharding::Rows("results");
    type File = EvaluateFile;
    type Output = EvaluateOutput;

    fn validate(f: EvaluateFile, ctx: &Ctx) -> Result<Self, StudyError> {
        use crate::study::All;
        let (vehicle, road, grid, scenarios, designs, metrics) = (
            f.vehicle.resolve(ctx),
            f.road.resolve(ctx),
            f.model.grid.resolve(ctx),
            crate::study::scenario::resolve(&f.scenarios, &f.vehicle, &f.road, ctx),
            resolve_list(&f.designs, ctx),
            MetricSet::resolve(f.metrics.as_deref(), "metrics", ctx),
        )
            .all()?;
        let model = frequency_model(vehicle, road, grid, f.model.blend.blend(), ctx)?;
        Ok(Self {
            designs,
            metrics,
            models: crate::study::scenario::models(&model, &scenarios),
            scenarios,
            model,
        })
    }

    fn work_len(&self) -> usize {
        self.designs.len() * self.models.len()
    }

    fn run(&self, env: &Env) -> anyhow::Result<EvaluateOutput> {
        let observer = env.observer;
        let range = env.range(self.work_len());
        observer.stage("evaluate", range.len());
        let needs = self.metrics.needs();
        env.doc.fields(&self.metrics.reported())?;
        env.doc.begin_rows("results")?;
        // With --format csv, a table beside it, row for row (every shard
        // writes the header, so shards' tables merge).
        if env.csv {
            env.doc.csv(&self.csv_header())?;
        }
        let mut first = Vec::new();
        let mut written = 0;
        crate::output::pipeline::in_order(
            range.clone(),
            CHUNK,
            |chunk| {
                if observer.interrupted() {
                    return Ok(None);
                }
                chunk
                    .into_par_iter()
                    .map(|i| {
                        let r = self.evaluate_row(i, needs);
                        let text = row_text(&Row::of(&r, &self.metrics));
                        let csv = env.csv.then(|| self.csv_row(&r));
                        observer.advance(1);
                        text.map(|t| (t, csv, r))
                    })
                    .collect::<std::io::Result<Vec<_>>>()
                    .map(Some)
                    .context("writing a design's result")
            },
            |rows| {
                for (text, csv, r) in rows {
                    env.doc.row_raw(&text)?;
                    if let Some(line) = csv {
                        env.doc.csv(&line)?;
                    }
                    if first.len() < SUMMARY_ROWS {
                        first.push(r);
                    }
                    written += 1;
                }
                Ok(())
            },
        )?;
        env.doc.end_rows()?;
        observer.finish();
        Ok(EvaluateOutput {
            scenarios: self.scenarios.iter().map(|s| s.info()).collect(),
            evaluations: written,
            conventions: Conventions::of(&self.model),
            first,
            start: range.start,
            asked: range.len(),
        })
    }

    fn evaluations(&self, out: &EvaluateOutput) -> usize {
        out.evaluations
    }

    fn done(&self, out: &EvaluateOutput) -> Option<String> {
        Some(if self.scenarios.is_empty() {
            format!("{} of {} designs written", out.evaluations, out.asked)
        } else {
            format!(
                "{} of {} design-scenario rows written",
                out.evaluations, out.asked
            )
        })
    }

    fn summary(&self, out: &EvaluateOutput) -> String {
        summary::summary(self, out)
    }

    fn no_figures(&self, _out: &EvaluateOutput) -> String {
        "this run evaluated no design".into()
    }

    /// Each design's frequency responses and powers against speed, for the
    /// first [`MAX_DESIGN_FIGURES`] designs run (`response_accel.svg` for the
    /// first, `response_accel_<i>.svg` for design i after it, i the study's
    /// index).
    fn charts(&self, out: &EvaluateOutput) -> anyhow::Result<Vec<Figure>> {
        let mut figures = Vec::new();
        // Figures are the study's own model (the nominal vehicle and road).
        let k = self.models.len();
        let (first, last) = (out.start / k, (out.start + out.asked).div_ceil(k));
        let run = &self.designs[first..last];
        for (j, d) in run.iter().enumerate().take(MAX_DESIGN_FIGURES) {
            let i = first + j;
            let suffix = if i == 0 {
                String::new()
            } else {
                format!("_{i}")
            };
            figures.extend(design_figures(&Responses::of(&self.model, d)?, &suffix));
        }
        Ok(figures)
    }
}

//! `"kind": "evaluate"`: every metric of each design, for the traditional
//! suspension at the same ξ, the HVRS under the study's blend, and the
//! unblended HVRS; only the metrics the study's `"metrics"` names (default:
//! all), computed in parallel and written in study order.

use crate::error::StudyError;
use crate::output::row_text;
use crate::plot::{MAX_DESIGN_FIGURES, design_charts};
use crate::report::Conventions;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::metrics::MetricSet;
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Figure, Header, Sharding, StudyKind};
use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::frequency::fast::Needs;
use suspension::{Design, FrequencyModel, Metrics};

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateFile {
    #[allow(dead_code)]
    kind: String,
    /// Free text, copied to the result.
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    plots: Option<String>,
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
    header: Header,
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
/// Designs per parallel chunk (an interruption stops between chunks).
const CHUNK: usize = 4096;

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
enum Row<'a> {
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
    fn of(r: &'a DesignResult, set: &'a MetricSet) -> Self {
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

impl Evaluate {
    /// Row `i` of the work list: design i / k in scenario i % k (k models).
    fn one(&self, i: usize, needs: Needs) -> DesignResult {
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
            header: Header::new(f.description, f.plots),
        })
    }

    fn header(&self) -> &Header {
        &self.header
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
        let mut first = Vec::new();
        let mut written = 0;
        for start in range.clone().step_by(CHUNK) {
            if observer.interrupted() {
                break;
            }
            let chunk: Vec<usize> = (start..(start + CHUNK).min(range.end)).collect();
            let rows = chunk
                .par_iter()
                .map(|&i| {
                    let r = self.one(i, needs);
                    let text = row_text(&Row::of(&r, &self.metrics));
                    observer.advance(1);
                    text.map(|t| (t, r))
                })
                .collect::<std::io::Result<Vec<_>>>()
                .context("writing a design's result")?;
            for (text, r) in rows {
                env.doc.row_raw(&text)?;
                if first.len() < SUMMARY_ROWS {
                    first.push(r);
                }
                written += 1;
            }
        }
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
        // Up to three of the reported metrics, each in the three models.
        let shown: Vec<_> = self.metrics.metrics().iter().take(3).copied().collect();
        let sig = crate::report::sig5;
        let var = |v: f64| crate::report::sig(v, 4);
        let mut s = format!(
            "{:>5} {:>8} {:>8} {:>8} {:>8} {:>8}",
            "#", "delta", "chi", "varsigma", "u_h", "xi"
        );
        for m in &shown {
            s.push_str(&format!(
                " | {:<32}",
                format!("{} ({})", m.name(), m.unit())
            ));
        }
        s.push('\n');
        s.push_str(&format!("{:>50}", ""));
        for _ in &shown {
            s.push_str(&format!(
                " | {:>10} {:>10} {:>10}",
                "trad", "hvrs", "linear"
            ));
        }
        s.push('\n');
        for (i, r) in out.first.iter().enumerate() {
            let (DesignResult::Evaluated {
                design: d,
                scenario,
                ..
            }
            | DesignResult::Infeasible {
                design: d,
                scenario,
                ..
            }) = r;
            s.push_str(&format!(
                "{:>5} {:>8} {:>8} {:>8} {:>8} {:>8}",
                out.start + i,
                var(d.delta()),
                var(d.chi()),
                var(d.varsigma()),
                var(d.u_h()),
                var(d.xi())
            ));
            match r {
                DesignResult::Evaluated {
                    traditional,
                    hvrs,
                    hvrs_linear,
                    ..
                } => {
                    for m in &shown {
                        s.push_str(" |");
                        for v in [traditional, hvrs, hvrs_linear] {
                            s.push_str(&format!(" {:>10}", sig(m.get(v))));
                        }
                    }
                }
                DesignResult::Infeasible { infeasible, .. } => {
                    s.push_str(&format!(" | infeasible: {infeasible}"))
                }
            }
            if let Some(name) = scenario {
                s.push_str(&format!(" | {name}"));
            }
            s.push('\n');
        }
        let rows = if self.scenarios.is_empty() {
            "designs"
        } else {
            "design-scenario rows"
        };
        if out.evaluations > out.first.len() {
            s.push_str(&format!(
                "  ... {} more {rows} in the result file\n",
                out.evaluations - out.first.len()
            ));
        }
        if out.evaluations < out.asked {
            s.push_str(&format!(
                "  interrupted after {} of {} {rows}\n",
                out.evaluations, out.asked
            ));
        }
        if !self.scenarios.is_empty() {
            s.push_str(&format!(
                "  {} scenarios, one hardware per design (designed on the study's vehicle)\n",
                self.scenarios.len()
            ));
        }
        s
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
            figures.extend(design_charts(&self.model, d, &suffix)?);
        }
        Ok(figures)
    }
}

//! `"kind": "evaluate"`: every metric of each design, for the traditional
//! suspension at the same ξ, the HVRS under the study's blend, and the
//! unblended HVRS; only the metrics the study's `"metrics"` names (default:
//! all), computed in parallel and written in study order.

use super::search::{design_csv_header, design_csv_row};
use crate::error::StudyError;
use crate::output::row_text;
use crate::plot::{MAX_DESIGN_FIGURES, design_charts};
use crate::report::Conventions;
use crate::study::designs::{DesignFile, resolve_list};
use crate::study::metrics::MetricSet;
use crate::study::model::{ModelFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Figure, Sharding, StudyKind};
use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::frequency::fast::Needs;
use suspension::{Design, FrequencyModel, Metrics};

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
    /// The CSV's header line (with its newline): the scenario (studies
    /// with scenarios), the five variables, why the model refused the
    /// design (empty when it did not), then each reported metric of the
    /// traditional car, the HVRS in the study's model and the unblended
    /// HVRS, named as the JSON's keys with the unit (`hvrs_power_total_W`).
    fn csv_header(&self) -> String {
        let metrics: Vec<_> = self
            .metrics
            .metrics()
            .iter()
            .map(|m| (m.name(), m.unit()))
            .collect();
        design_csv_header(
            !self.scenarios.is_empty(),
            &["traditional", "hvrs", "hvrs_linear"],
            &metrics,
        )
    }

    /// One row's CSV line (with its newline), as [`Evaluate::csv_header`].
    fn csv_row(&self, r: &DesignResult) -> String {
        let metrics = self.metrics.metrics();
        let (d, scenario, values) = match r {
            DesignResult::Evaluated {
                design,
                scenario,
                traditional,
                hvrs,
                hvrs_linear,
            } => (
                design,
                scenario,
                Ok([traditional, hvrs, hvrs_linear]
                    .iter()
                    .flat_map(|v| metrics.iter().map(|m| m.get(v)))
                    .collect()),
            ),
            DesignResult::Infeasible {
                design,
                scenario,
                infeasible,
            } => (design, scenario, Err(infeasible.as_str())),
        };
        design_csv_row(
            (!self.scenarios.is_empty()).then_some(scenario.as_deref()),
            d,
            values,
            3 * metrics.len(),
        )
    }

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
                        let r = self.one(i, needs);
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
        // Up to three of the reported metrics, each in the three models, a
        // line per metric: at most 100 characters wide.
        let reported = self.metrics.metrics();
        let shown = &reported[..reported.len().min(3)];
        let sig = crate::report::sig5;
        let var = |v: f64| crate::report::sig(v, 4);
        let mut s =
            String::from("models: trad   = the traditional car at the design's ξ (no HVRS)\n");
        s.push_str(&format!(
            "        hvrs   = the HVRS in the study's model: {}{}\n",
            crate::report::blend_words(self.model.blend()),
            if self.model.blend() == suspension::Blend::None {
                " (so hvrs = linear)"
            } else {
                ""
            }
        ));
        s.push_str("        linear = the same HVRS in the physical linear model (no blend)\n");
        s.push_str(&format!(
            "{:>3} {:>8} {:>8} {:>8} {:>8} {:>8} | {:<19} {:>9} {:>9} {:>9}\n",
            "#", "delta", "chi", "varsigma", "u_h", "xi", "metric (unit)", "trad", "hvrs", "linear"
        ));
        let left = 48;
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
            let mut lines = vec![format!(
                "{:>3} {:>8} {:>8} {:>8} {:>8} {:>8}",
                out.start + i,
                var(d.delta()),
                var(d.chi()),
                var(d.varsigma()),
                var(d.u_h()),
                var(d.xi())
            )];
            if let Some(name) = scenario {
                let mut label = format!("    in scenario {name}");
                if label.chars().count() > left {
                    label = label.chars().take(left - 1).collect::<String>() + "…";
                }
                lines.push(label);
            }
            match r {
                DesignResult::Evaluated {
                    traditional,
                    hvrs,
                    hvrs_linear,
                    ..
                } => {
                    lines.resize(lines.len().max(shown.len()), String::new());
                    for (k, line) in lines.iter_mut().enumerate() {
                        let pad = left.saturating_sub(line.chars().count());
                        line.push_str(&" ".repeat(pad));
                        line.push_str(" |");
                        if let Some(m) = shown.get(k) {
                            line.push_str(&format!(
                                " {:<19} {:>9} {:>9} {:>9}",
                                format!("{} ({})", m.name(), crate::report::unit_words(m.unit())),
                                sig(m.get(traditional)),
                                sig(m.get(hvrs)),
                                sig(m.get(hvrs_linear))
                            ));
                        }
                    }
                }
                DesignResult::Infeasible { infeasible, .. } => {
                    lines[0].push_str(&format!(" | infeasible: {infeasible}"));
                }
            }
            for line in lines {
                s.push_str(line.trim_end());
                s.push('\n');
            }
        }
        let rows = if self.scenarios.is_empty() {
            "designs"
        } else {
            "design-scenario rows"
        };
        if reported.len() > shown.len() {
            s.push_str(&format!(
                "  {} of the {} metrics reported shown; the result file has every one\n",
                shown.len(),
                reported.len()
            ));
        }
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
            figures.extend(design_charts(&self.model, d, &suffix)?);
        }
        Ok(figures)
    }
}

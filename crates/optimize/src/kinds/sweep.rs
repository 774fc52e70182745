//! `"kind": "sweep"`: every metric of a Sobol sample or a full-factorial
//! grid of the design space, as JSON and CSV.

use super::search::{
    ConfigurationFile, ConstraintFile, ConstraintSpec, CsvColumns, FeasibleInFile, ObjectiveCount,
    SearchModelFile, Space, VariablesFile, csv_header, csv_row, default_feasible_in, default_seed,
};
use crate::error::StudyError;
use crate::output::row_text;
use crate::report::Conventions;
use crate::study::metrics::{MetricSet, Selected};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Sharding, StudyKind};
use crate::verdict::Verdict;
use anyhow::Context;
use pareto_search::{Space as SearchSpace, sample};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::{Design, Metric};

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
    pub space: Space,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// The sample.
    pub method: SweepMethod,
    /// The metrics reported.
    pub metrics: MetricSet,
    /// Objectives the file lists, which a sweep does not use.
    ignored_objectives: usize,
}

/// One design of the sweep, as written.
#[derive(Debug, Serialize)]
struct SweepPoint<'a> {
    design: &'a Design,
    /// Every constraint holds in every model of `feasible_in`.
    feasible: bool,
    /// Every constraint holds in the study's model.
    feasible_model: bool,
    /// Every constraint holds in the linear model.
    feasible_linear: bool,
    metrics: Selected<'a>,
    linear: Option<Selected<'a>>,
    /// With scenarios: each one's metrics and feasibility (`metrics` and
    /// `linear` above are then each metric's largest value over them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    scenarios: Vec<SweepScenario<'a>>,
}

/// One scenario of a sweep's design.
#[derive(Debug, Serialize)]
struct SweepScenario<'a> {
    name: &'a str,
    feasible_model: bool,
    feasible_linear: bool,
    metrics: Selected<'a>,
    linear: Option<Selected<'a>>,
}

/// The metrics a user minimises, for which the summary names the best
/// feasible design (the powers that only say where dissipation goes, the
/// HVRS's stroke, a limit rather than a goal, and the paper's average
/// amplitudes are left out).
const MINIMISED: [Metric; 5] = [
    Metric::PowerTotal,
    Metric::PowerDamper,
    Metric::AccelRms,
    Metric::DynLoadRms,
    Metric::DeflectionRms,
];

/// What the summary tells of the designs written: each reported metric's
/// range in the study's model and the linear model, and the best feasible
/// design for each minimised one.
#[derive(Debug, Default)]
pub struct Tally {
    /// Per reported metric: its smallest and largest finite value in the
    /// study's model, and in the linear model.
    ranges: Vec<[Option<(f64, f64)>; 2]>,
    /// Per reported metric of [`MINIMISED`]: the feasible design with its
    /// smallest value in the study's model, if any.
    best: Vec<(Metric, Option<Best>)>,
}

/// The best feasible design for one metric: the design, its value in the
/// study's model and in the linear model.
#[derive(Debug, Clone, Copy)]
struct Best(Design, f64, Option<f64>);

impl Tally {
    fn new(set: &MetricSet) -> Self {
        Self {
            ranges: vec![[None, None]; set.metrics().len()],
            best: set
                .metrics()
                .iter()
                .filter(|m| MINIMISED.contains(m))
                .map(|m| (*m, None))
                .collect(),
        }
    }

    fn add(&mut self, set: &MetricSet, q: &crate::problem::Point) {
        let widen = |r: &mut Option<(f64, f64)>, v: f64| {
            if v.is_finite() {
                *r = Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
            }
        };
        let e = &q.payload;
        for (r, m) in self.ranges.iter_mut().zip(set.metrics()) {
            widen(&mut r[0], m.get(&e.metrics));
            if let Some(l) = &e.linear {
                widen(&mut r[1], m.get(l));
            }
        }
        if q.feasible() {
            for (m, best) in &mut self.best {
                let v = m.get(&e.metrics);
                if v.is_finite() && best.as_ref().is_none_or(|b| v < b.1) {
                    *best = Some(Best(e.design, v, e.linear.as_ref().map(|l| m.get(l))));
                }
            }
        }
    }
}

/// Designs per chunk: computed in parallel, then written in sample order
/// while the next is computed (an interruption stops between chunks;
/// memory is bounded by two chunks).
const CHUNK: usize = 1024;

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
    pub scenarios: Vec<super::search::ScenarioReport>,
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
}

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
        let seed = env.seed.unwrap_or(self.seed);
        // What the reported metrics and the constraints need, nothing more.
        let mut problem = self.space.problem.clone();
        let asked = self.metrics.needs();
        problem.needs.means |= asked.means;
        let space = SearchSpace::new(&problem);
        // The sample is drawn a chunk at a time: memory does not grow with it.
        let points = |r: std::ops::Range<usize>| match self.method {
            SweepMethod::Sobol(_) => sample::sobol_range(r, space.dim(), seed),
            SweepMethod::Grid(k) => sample::grid_range(r, k, space.dim()),
        };
        let range = env.range(self.len());
        env.doc.fields(&self.metrics.reported())?;
        env.doc.begin_rows("designs")?;
        // With scenarios the metric columns hold the worst over them.
        let cols = CsvColumns {
            set: &self.metrics,
            objectives: &[],
            worst: !self.space.scenarios.is_empty(),
        };
        let header = csv_header(cols, false);
        env.doc.csv(&super::search::csv_append(
            &header,
            &super::search::scenario_csv_header(&self.space, false),
            &[],
        ))?;
        env.observer.stage("sweep", range.len());
        let (mut written, mut feasible, mut failed, mut run) = (0, 0, 0, 0);
        let mut tally = Tally::new(&self.metrics);
        crate::output::pipeline::in_order(
            range.clone(),
            CHUNK,
            |r| {
                if env.observer.interrupted() {
                    return Ok(None);
                }
                let chunk = points(r);
                let (points, refused) = space.evaluate_many(&chunk, env.observer);
                if env.observer.interrupted() {
                    // A chunk cut short is not written: the result ends at
                    // a chunk's end, in sample order.
                    return Ok(None);
                }
                let rows = points
                    .par_iter()
                    .map(|q| {
                        let (v, each) = if self.space.scenarios.is_empty() {
                            (
                                Verdict::of(&self.space.problem, &q.payload, None),
                                Vec::new(),
                            )
                        } else {
                            Verdict::over_scenarios(&self.space.problem, &q.payload, &[])
                        };
                        let scenarios = self
                            .space
                            .problem
                            .scenarios
                            .iter()
                            .zip(&q.payload.scenarios)
                            .zip(&each)
                            .map(|((c, m), v)| SweepScenario {
                                name: &c.name,
                                feasible_model: v.model.feasible,
                                feasible_linear: v.linear.feasible,
                                metrics: self.metrics.of(&m.metrics),
                                linear: m.linear.as_ref().map(|l| self.metrics.of(l)),
                            })
                            .collect();
                        let row = SweepPoint {
                            design: &q.payload.design,
                            feasible: q.feasible(),
                            feasible_model: v.model.feasible,
                            feasible_linear: v.linear.feasible,
                            metrics: self.metrics.of(&q.payload.metrics),
                            linear: q.payload.linear.as_ref().map(|l| self.metrics.of(l)),
                            scenarios,
                        };
                        Ok((
                            row_text(&row)?,
                            {
                                let mut line = csv_row(q, &v, cols, None);
                                if !each.is_empty() {
                                    line.pop();
                                    line.push_str(&super::search::scenario_csv_cells(
                                        &self.space,
                                        &q.payload,
                                        &each,
                                        false,
                                    ));
                                    line.push('\n');
                                }
                                line
                            },
                            q.feasible(),
                        ))
                    })
                    .collect::<std::io::Result<Vec<_>>>()
                    .context("writing a design of the sweep")?;
                anyhow::Ok(Some((rows, points, refused, chunk.len())))
            },
            |(rows, points, refused, len)| {
                for ((json, csv, ok), q) in rows.iter().zip(&points) {
                    env.doc.row_raw(json)?;
                    env.doc.csv(csv)?;
                    feasible += usize::from(*ok);
                    tally.add(&self.metrics, q);
                }
                written += rows.len();
                failed += refused.count;
                run += len;
                Ok(())
            },
        )?;
        env.doc.end_rows()?;
        env.observer.finish();
        Ok(SweepOutput {
            evaluations: written + failed,
            failed_evaluations: failed,
            constraints: self.space.constraints.clone(),
            scenarios: self.space.scenario_reports(),
            seed,
            conventions: self.space.conventions(),
            written,
            feasible,
            run: (run, range.len()),
            tally,
        })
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
        let (sig, var) = (crate::report::sig5, |v: f64| crate::report::sig(v, 4));
        let space = &self.space;
        let linear = space.problem.has_separate_linear_model();
        let mut s = format!(
            "{} designs evaluated, {} feasible, {} failed\n",
            out.written, out.feasible, out.failed_evaluations
        );
        s.push_str(&format!(
            "models: study model = {}{}\n",
            crate::report::blend_words(space.model.blend()),
            if linear {
                "; linear model = the physical linear model (no blend)"
            } else {
                " (the linear model itself)"
            }
        ));
        s.push_str(&if space.constraints.is_empty() {
            "feasible: no constraints, so every design\n".to_string()
        } else {
            format!(
                "feasible: every constraint holds in the {}\n",
                space
                    .feasible_in
                    .iter()
                    .map(|m| m.words())
                    .collect::<Vec<_>>()
                    .join(" and the ")
            )
        });
        if !space.scenarios.is_empty() {
            s.push_str(&format!(
                "metrics: each one's largest value over the {} scenarios (feasible in every one)\n",
                space.scenarios.len()
            ));
        }
        if out.written == 0 {
            return s;
        }
        let range = |r: Option<(f64, f64)>| {
            r.map_or("–".to_string(), |(lo, hi)| {
                format!("{} to {}", sig(lo), sig(hi))
            })
        };
        let label = |m: &Metric| format!("{} ({})", m.name(), crate::report::unit_words(m.unit()));
        s.push_str(&format!(
            "{:<22} {:>24}{}\n",
            "range over the designs",
            "study model",
            if linear {
                format!(" {:>24}", "linear model")
            } else {
                String::new()
            }
        ));
        for (m, r) in self.metrics.metrics().iter().zip(&out.tally.ranges) {
            s.push_str(&format!("{:<22} {:>24}", label(m), range(r[0])));
            if linear {
                s.push_str(&format!(" {:>24}", range(r[1])));
            }
            s.push('\n');
        }
        if out.tally.best.is_empty() {
            return s;
        }
        if out.feasible == 0 {
            s.push_str("no design is feasible: no best feasible design to name\n");
            return s;
        }
        s.push_str(&format!(
            "best feasible design for each metric one minimises (smallest in the study model{}):\n",
            if linear {
                "; the linear model's value beside it"
            } else {
                ""
            }
        ));
        for (m, best) in &out.tally.best {
            let Some(Best(d, v, l)) = best else { continue };
            s.push_str(&format!(
                "  {:<20} {}{} at delta {}, chi {}, varsigma {}, u_h {}, xi {}\n",
                label(m),
                sig(*v),
                match l {
                    Some(l) if linear => format!(" (linear {})", sig(*l)),
                    _ => String::new(),
                },
                var(d.delta()),
                var(d.chi()),
                var(d.varsigma()),
                var(d.u_h()),
                var(d.xi())
            ));
        }
        s
    }
}

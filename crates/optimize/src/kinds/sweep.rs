//! `"kind": "sweep"`: every metric of a Sobol sample or a full-factorial
//! grid of the design space, as JSON and CSV.

use super::search::{
    ConfigurationFile, ConstraintFile, ConstraintSpec, FeasibleInFile, ObjectiveCount,
    SearchModelFile, Space, SpaceFile, VariablesFile, csv_of, default_feasible_in, default_seed,
};
use crate::error::StudyError;
use crate::problem::Point;
use crate::report::Conventions;
use crate::search::{Space as SearchSpace, sample};
use crate::study::metrics::{MetricSet, Selected};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Extras, Header, StudyKind};
use crate::verdict::Verdict;
use serde::{Deserialize, Serialize};
use suspension::Design;

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    #[allow(dead_code)]
    kind: String,
    /// Free text, copied to the result.
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    plots: Option<String>,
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
    header: Header,
    /// The design space.
    pub space: Space,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// The sample.
    pub method: SweepMethod,
    /// The metrics reported.
    pub metrics: MetricSet,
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
}

/// The sweep's designs with their verdicts (model, linear), written as a list.
#[derive(Debug)]
pub struct SweepRows {
    /// The evaluated points, in sample order.
    pub points: Vec<Point>,
    /// Each point's constraints judged in the study's and the linear model.
    pub verdicts: Vec<Verdict>,
    /// The metrics written.
    pub set: MetricSet,
}

impl Serialize for SweepRows {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            self.points
                .iter()
                .zip(&self.verdicts)
                .map(|(q, v)| SweepPoint {
                    design: &q.payload.design,
                    feasible: q.feasible(),
                    feasible_model: v.model.feasible,
                    feasible_linear: v.linear.feasible,
                    metrics: self.set.of(&q.payload.metrics),
                    linear: q.payload.linear.as_ref().map(|l| self.set.of(l)),
                }),
        )
    }
}

/// The result.
#[derive(Debug, Serialize)]
pub struct SweepOutput {
    /// The metrics reported, by name, in result order.
    pub metrics: Vec<&'static str>,
    /// The SI unit of each metric reported.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    /// Every design, in sample order: design, feasibility, metrics, linear.
    pub designs: SweepRows,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The constraints as written.
    pub constraints: Vec<ConstraintSpec>,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
}

impl StudyKind for Sweep {
    const NAME: &'static str = "sweep";
    const SEEDED: bool = true;
    type File = SweepFile;
    type Output = SweepOutput;

    fn validate(f: SweepFile, ctx: &Ctx) -> Result<Self, StudyError> {
        let space = SpaceFile {
            vehicle: &f.vehicle,
            road: &f.road,
            model: &f.model,
            configuration: f.configuration,
            variables: &f.variables,
            objectives: &f.objectives,
            constraints: &f.constraints,
            feasible_in: &f.feasible_in,
        }
        .resolve(
            ObjectiveCount {
                min: 0,
                max: usize::MAX,
                words: "any number of objectives",
            },
            ctx,
        )?;
        let dim = space.problem.dim();
        let method = match f.sweep.method {
            SweepMethodFile::Sobol => {
                if f.sweep.samples == 0 {
                    return Err(ctx.value(
                        "sweep.samples",
                        "must be at least 1",
                        &serde_json::json!(0),
                    ));
                }
                SweepMethod::Sobol(f.sweep.samples)
            }
            SweepMethodFile::Grid => {
                let k = f.sweep.points_per_variable;
                if k == 0 || (k as f64).powi(dim as i32) > 1e7 {
                    return Err(ctx.value(
                        "sweep.points_per_variable",
                        &format!(
                            "must be at least 1 and give at most 1e7 designs over {dim} variables"
                        ),
                        &serde_json::json!(k),
                    ));
                }
                SweepMethod::Grid(k)
            }
        };
        Ok(Self {
            header: Header::new(f.description, f.plots),
            space,
            seed: f.seed,
            method,
            metrics: MetricSet::resolve(f.metrics.as_deref(), "metrics", ctx)?,
        })
    }

    fn header(&self) -> &Header {
        &self.header
    }

    fn warnings(&self) -> Vec<String> {
        self.space.warnings()
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.seed))
    }

    fn run(&self, env: &Env) -> anyhow::Result<SweepOutput> {
        let seed = env.seed.unwrap_or(self.seed);
        // What the reported metrics and the constraints need, nothing more.
        let mut problem = self.space.problem.clone();
        let asked = self.metrics.needs();
        problem.needs.means |= asked.means;
        let space = SearchSpace::new(&problem);
        let xs = match self.method {
            SweepMethod::Sobol(n) => sample::sobol(n, space.dim(), seed),
            SweepMethod::Grid(k) => sample::grid(k, space.dim()),
        };
        let (points, failed) = space.evaluate_all(&xs, env.observer, "sweep");
        env.observer.finish();
        let verdicts = points
            .iter()
            .map(|q| Verdict::of(&self.space, &q.payload, None))
            .collect();
        Ok(SweepOutput {
            metrics: self.metrics.names(),
            units: self.metrics.units(),
            designs: SweepRows {
                points,
                verdicts,
                set: self.metrics.clone(),
            },
            evaluations: space.evaluations(),
            failed_evaluations: failed,
            constraints: self.space.constraints.clone(),
            seed,
            conventions: self.space.conventions(),
        })
    }

    fn evaluations(&self, out: &SweepOutput) -> usize {
        out.evaluations
    }

    fn summary(&self, out: &SweepOutput) -> String {
        let feasible = out.designs.points.iter().filter(|q| q.feasible()).count();
        format!(
            "{} designs evaluated, {feasible} feasible, {} failed\n",
            out.designs.points.len(),
            out.failed_evaluations
        )
    }

    fn extras(&self, out: &SweepOutput, _env: &Env) -> Extras {
        Extras {
            csv: Some({
                csv_of(
                    &out.designs.points,
                    &out.designs.verdicts.iter().collect::<Vec<_>>(),
                    &self.metrics,
                    None,
                )
            }),
            markdown: None,
        }
    }
}

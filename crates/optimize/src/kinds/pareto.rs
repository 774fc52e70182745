//! `"kind": "pareto"`: the Pareto front of two or three objectives, each
//! point verified by the unblended model and in the time domain.

use super::search::{
    ConfigurationFile, ConstraintFile, ConstraintSpec, ExplorationFile, FeasibleInFile, FormatFile,
    FrontFile, Named, ObjectiveCount, RefinementFile, SearchModelFile, Space, SpaceFile,
    VariablesFile, csv_of, default_feasible_in, default_seed,
};
use crate::error::StudyError;
use crate::plot::{Chart, Look, Mark, Series, road_note, tick_label};
use crate::problem::ModelKind;
use crate::problem::Point;
use crate::report::Conventions;
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, Extras, Figure, Header, Sharding, StudyKind};
use crate::verdict::{Verdict, Verdicts};
use crate::verify::{TimeDomainCheck, VerifyFile, VerifySpec};
use pareto_search::pareto::{self, RefinementCounts};
use pareto_search::{Reason, Space as SearchSpace, front};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::{Design, Metrics};

/// The file.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParetoFile {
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
    /// Two or three metric names, minimised.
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
    #[serde(default)]
    refinement: RefinementFile,
    /// Points and spacing of the front.
    #[serde(default)]
    front: FrontFile,
    /// One value per objective, SI (default: derived from the front).
    hypervolume_reference: Option<Vec<f64>>,
    #[serde(default)]
    verify: VerifyFile,
    /// "csv": also write the front as CSV.
    #[serde(default)]
    format: FormatFile,
}

/// The study.
#[derive(Debug)]
pub struct Pareto {
    header: Header,
    /// The design space.
    pub space: Space,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// Exploration, front density, starts, budget, SQP.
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
        let file: ParetoFile = ctx.typed(text)?;
        if file.kind != Self::NAME {
            return Err(ctx.value(
                "kind",
                "must be \"pareto\" here",
                &serde_json::Value::String(file.kind.clone()),
            ));
        }
        <Self as StudyKind>::validate(file, &ctx)
    }
}

/// How one front point was verified.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    /// The unblended linear model's metrics.
    pub linear: Option<Metrics>,
    /// The time-domain simulation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomainCheck>,
}

/// One front point.
#[derive(Debug, Clone, Serialize)]
pub struct FrontPoint {
    /// The design.
    pub design: Design,
    /// Its objectives by name.
    pub objectives: Named,
    /// Every metric in the study's model (with scenarios: each metric's
    /// largest value over them).
    pub metrics: Metrics,
    /// Its verification: the linear model's metrics and the simulation
    /// (with scenarios: the linear metrics' largest values; the simulations
    /// are each scenario's).
    pub verification: Verification,
    /// Its constraints judged in each model, with the objectives there
    /// (with scenarios: in every scenario, objectives aggregated).
    pub verdict: Verdict,
    /// With scenarios: each one's objectives, metrics, simulation and verdict.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<super::search::ScenarioPoint>,
    /// With scenarios: which one sets each objective and each constraint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_scenario: Option<super::search::Binding>,
}

/// The hypervolume of a front.
#[derive(Debug, Clone, Serialize)]
pub struct Hypervolume {
    /// The dominated volume, in the objectives' units multiplied.
    pub value: f64,
    /// The reference point, SI.
    pub reference_point: Vec<f64>,
    /// True when the study gave it, false when derived from the front.
    pub reference_given: bool,
}

impl Hypervolume {
    /// The hypervolume of a front's objective vectors (none for an empty
    /// front): against `given`, or the reference derived from the front
    /// ([`pareto_search::pareto::derived_reference_of`]). A run and the merge
    /// of its shards both take it from here.
    pub fn of(front: &[Vec<f64>], given: Option<&[f64]>) -> Option<Self> {
        let k = front.first()?.len();
        let reference = given.map_or_else(
            || {
                let r: Vec<&[f64]> = front.iter().map(Vec::as_slice).collect();
                pareto_search::pareto::derived_reference_of(&r, k)
            },
            <[f64]>::to_vec,
        );
        Some(Self {
            value: front::hypervolume(front, &reference),
            reference_point: reference,
            reference_given: given.is_some(),
        })
    }
}

/// The search's work divided by the front's points (0 for an empty front).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerPoint {
    /// Model evaluations (the exploration's included).
    pub evaluations: f64,
    /// Evaluations taken by finite-difference gradients.
    pub gradient_evaluations: f64,
    /// SQP iterations.
    pub iterations: f64,
    /// QPs solved.
    pub qps: f64,
}

impl PerPoint {
    fn of(evaluations: usize, r: &RefinementCounts, points: usize) -> Self {
        let per = |v: usize| {
            if points == 0 {
                0.0
            } else {
                v as f64 / points as f64
            }
        };
        Self {
            evaluations: per(evaluations),
            gradient_evaluations: per(r.gradient_evaluations),
            iterations: per(r.iterations),
            qps: per(r.qps),
        }
    }
}

/// The result.
#[derive(Debug, Serialize)]
pub struct ParetoOutput {
    /// The SI unit of each metric, by name.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    /// The front, sorted by the first objective.
    pub front: Vec<FrontPoint>,
    /// Its hypervolume (none for an empty front).
    pub hypervolume: Option<Hypervolume>,
    /// The objectives' names.
    pub objectives: Vec<&'static str>,
    /// The constraints as written, with their SI limits.
    pub constraints: Vec<ConstraintSpec>,
    /// The models the constraints were held in during the search.
    pub feasible_in: Vec<ModelKind>,
    /// How many front points hold every constraint, per model.
    pub verdicts: Verdicts,
    /// The traditional reference of relative constraints.
    pub reference: super::search::Reference,
    /// The scenarios every point is judged in (none: the study's vehicle
    /// and road alone).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<super::search::ScenarioReport>,
    /// How each objective is taken over the scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<Named<&'static str>>,
    /// Ranges that no objective or constraint depends on (fixed at their midpoints).
    pub inert_variables: Vec<&'static str>,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The refinement's work.
    pub refinement: RefinementCounts,
    /// Evaluations, gradient evaluations, SQP iterations and QPs per front point.
    pub per_point: PerPoint,
    /// The spacing reached, and why the refinement stopped.
    pub spacing: SpacingReport,
    /// Things the user should know about this front.
    pub warnings: Vec<String>,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    #[serde(skip)]
    points: Vec<Point>,
    /// Points of the sampled front (feasible, non-dominated samples).
    pub sampled_front: usize,
    #[serde(skip)]
    reason: Option<String>,
}

/// Why a front's refinement stopped: the engine's reason, or not refined
/// at all (a shard's piece of the sample). Serialised as its code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stopped {
    /// The engine's refinement stopped for this reason.
    Refinement(Reason),
    /// A piece of the sample, explored alone: no refinement.
    ExplorationOnly,
}

impl Stopped {
    /// The snake-case name the result spells.
    pub fn code(&self) -> &'static str {
        match self {
            Stopped::Refinement(r) => r.code(),
            Stopped::ExplorationOnly => "exploration_only",
        }
    }
}

impl Serialize for Stopped {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.code())
    }
}

/// The spacing of a front ([`pareto::Spacing`], or none for a piece).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpacingReport {
    /// The spacing asked for (fraction of each objective's range).
    pub target: f64,
    /// The widest gap between neighbours, discontinuities aside (NaN for a
    /// piece or an empty front).
    pub achieved: f64,
    /// The points asked for.
    pub points_target: usize,
    /// Discontinuities of the front (first objective at the gap's ends).
    pub discontinuities: Vec<[f64; 2]>,
    /// Why the refinement stopped.
    pub stopped: Stopped,
}

/// What a search hands to its report: a whole run's front, or a shard's
/// piece of the sample.
struct Searched {
    front: Vec<Point>,
    sampled_front: usize,
    refinement: RefinementCounts,
    spacing: SpacingReport,
    evaluations: usize,
    refused: pareto_search::Refused,
    warnings: Vec<String>,
    termination: Reason,
    /// Why the front is empty, when it is.
    reason: Option<String>,
}

impl Searched {
    fn of_run(run: pareto::Run<crate::problem::Evaluated>) -> Self {
        let stopped = run.spacing.stopped;
        Self {
            reason: (run.front.is_empty()
                && matches!(stopped, Reason::NothingEvaluated | Reason::NoFeasiblePoint))
            .then(|| stopped.text().to_string()),
            front: run.front,
            sampled_front: run.sampled_front,
            refinement: run.refinement,
            spacing: SpacingReport {
                target: run.spacing.target,
                achieved: run.spacing.achieved,
                points_target: run.spacing.points_target,
                discontinuities: run.spacing.discontinuities,
                stopped: Stopped::Refinement(stopped),
            },
            evaluations: run.evaluations,
            refused: run.refused,
            warnings: run.warnings,
            termination: run.termination,
        }
    }
}

/// The words every explored piece and every merged front carries.
pub const EXPLORATION_ONLY: &str = "exploration only: the feasible samples no other sample dominates, \
     not refined by subproblems and not verified in the time domain";

impl Pareto {
    /// A shard's run: its piece of the exploration sample, as a front.
    fn explore_piece(
        &self,
        settings: &pareto::Settings,
        shard: crate::shard::Shard,
        obs: &dyn pareto_search::Observer,
    ) -> Result<Searched, pareto::Error> {
        let range = shard.range(settings.samples);
        let e = pareto::explore(&self.space.problem, settings, range.clone(), obs)?;
        Ok(Searched {
            sampled_front: e.front.len(),
            reason: e
                .front
                .is_empty()
                .then(|| "no feasible design in this piece of the sample".to_string()),
            front: e.front,
            refinement: Default::default(),
            spacing: SpacingReport {
                target: settings.spacing_target(self.space.problem.objectives.len()),
                achieved: f64::NAN,
                points_target: settings.points,
                discontinuities: Vec::new(),
                stopped: Stopped::ExplorationOnly,
            },
            evaluations: e.evaluations,
            refused: e.refused,
            warnings: vec![format!(
                "{EXPLORATION_ONLY}; samples {}..{} of {} (shard {shard}): `optimize merge` joins \
                 the shards' fronts into the whole sample's",
                range.start, range.end, settings.samples
            )],
            termination: e.termination,
        })
    }
}

/// The warning of an interrupted run: a front cut short (when the search
/// was), and how many of its points were not simulated (`checks`: each
/// point's simulations, one per model; `verify`: verification was asked).
fn interrupted_warning(
    searched: bool,
    verify: bool,
    checks: &[Vec<Option<TimeDomainCheck>>],
) -> String {
    let mut s = String::from("interrupted: ");
    if searched {
        s.push_str("the search stopped before the front's spacing target");
    } else {
        s.push_str("the search had finished");
    }
    let n = checks.len();
    let unverified = checks
        .iter()
        .filter(|c| {
            c.iter().any(
                |t| matches!(t, Some(TimeDomainCheck::Failed { error }) if error == "interrupted"),
            )
        })
        .count();
    if !verify {
        s.push_str("; its points were not verified in the time domain (this run verifies none)");
    } else if unverified == n {
        s.push_str(
            "; its points were not verified: none was simulated in the time domain \
             (each time-domain verdict says \"interrupted\")",
        );
    } else if unverified > 0 {
        s.push_str(&format!(
            "; {unverified} of its {n} points were not verified: not simulated in the time \
             domain (their time-domain verdicts say \"interrupted\")"
        ));
    } else {
        s.push_str("; every point was verified in the time domain");
    }
    s
}

impl StudyKind for Pareto {
    const NAME: &'static str = "pareto";
    const SHARDING: Sharding = Sharding::Front;
    const SEEDED: bool = true;
    type File = ParetoFile;
    type Output = ParetoOutput;

    fn validate(f: ParetoFile, ctx: &Ctx) -> Result<Self, StudyError> {
        let space = SpaceFile {
            vehicle: &f.vehicle,
            road: &f.road,
            model: &f.model,
            configuration: f.configuration,
            variables: &f.variables,
            objectives: &f.objectives,
            constraints: &f.constraints,
            feasible_in: &f.feasible_in,
            scenarios: &f.scenarios,
            aggregate: f.aggregate.as_ref(),
        }
        .resolve(
            ObjectiveCount {
                min: 2,
                max: 3,
                words: "two or three objectives",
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
        f.front.check(ctx)?;
        let settings = pareto::Settings::builder()
            .samples(f.exploration.samples)
            .seed(f.seed)
            .starts(f.refinement.starts)
            .points(f.front.points)
            .spacing(f.front.spacing)
            .budget(
                f.refinement
                    .budget
                    .unwrap_or(pareto::Settings::default().budget),
            )
            .max_evaluations(f.refinement.max_evaluations)
            .max_seconds(f.refinement.max_seconds)
            .sqp(f.refinement.sqp())
            .build()
            .map_err(|e| super::search::settings_error(ctx, e))?;
        if let Some(r) = &f.hypervolume_reference
            && (r.len() != space.problem.objectives.len() || r.iter().any(|v| !v.is_finite()))
        {
            return Err(ctx.value(
                "hypervolume_reference",
                &format!(
                    "needs {} finite values, one per objective",
                    space.problem.objectives.len()
                ),
                &serde_json::json!(r),
            ));
        }
        Ok(Self {
            header: Header::new(f.description, f.plots),
            settings,
            seed: f.seed,
            verify: f.verify.resolve(ctx)?,
            reference_point: f.hypervolume_reference,
            csv: f.format == FormatFile::Csv,
            space,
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

    fn run(&self, env: &Env) -> anyhow::Result<ParetoOutput> {
        let seed = env.seed.unwrap_or(self.seed);
        let settings = pareto::Settings {
            seed,
            ..self.settings
        };
        let obs = env.observer;
        let (mut run, verify) = match env.shard {
            None => (
                Searched::of_run(pareto::run(&self.space.problem, &settings, obs)?),
                &self.verify,
            ),
            // A shard explores its piece of the sample only; the merge of
            // every piece's front is the whole sample's (not refined, so
            // not verified either).
            Some(shard) => (self.explore_piece(&settings, shard, obs)?, &None),
        };
        let partial = self
            .space
            .problem
            .evaluate_fully(run.front.iter_mut().map(|q| &mut q.payload));
        run.warnings.extend(partial);
        let objectives: Vec<Vec<f64>> = run.front.iter().map(|q| q.objectives.clone()).collect();
        let hypervolume = Hypervolume::of(&objectives, self.reference_point.as_deref());
        // The models a point is simulated in: the study's, or each scenario's.
        let models = self.space.verification_models();
        let checks: Vec<Vec<Option<TimeDomainCheck>>> = match verify {
            None => vec![vec![None; models.len()]; run.front.len()],
            Some(spec) => {
                let roads: Vec<_> = models
                    .iter()
                    .map(|m| crate::verify::road(m, spec, seed))
                    .collect();
                obs.stage("verification", run.front.len() * models.len());
                // Batches of front points per model: a batch's linear
                // designs run one per SIMD lane (bitwise each one's own run,
                // so the checks do not depend on the batching or threads).
                let batch = suspension::time::LANES;
                let jobs: Vec<(usize, usize)> = (0..run.front.len())
                    .step_by(batch)
                    .flat_map(|q| (0..models.len()).map(move |i| (q, i)))
                    .collect();
                let done: Vec<Vec<TimeDomainCheck>> = jobs
                    .par_iter()
                    .map(|&(q, i)| {
                        let points = &run.front[q..(q + batch).min(run.front.len())];
                        let checks = if obs.interrupted() {
                            points
                                .iter()
                                .map(|_| TimeDomainCheck::Failed {
                                    error: "interrupted".into(),
                                })
                                .collect()
                        } else {
                            match &roads[i] {
                                Ok(r) => {
                                    let designs: Vec<_> =
                                        points.iter().map(|p| p.payload.design).collect();
                                    crate::verify::time_domain_many(
                                        models[i], spec, r, seed, &designs,
                                    )
                                }
                                Err(e) => points
                                    .iter()
                                    .map(|_| TimeDomainCheck::Failed {
                                        error: e.to_string(),
                                    })
                                    .collect(),
                            }
                        };
                        obs.advance(points.len());
                        checks
                    })
                    .collect();
                // Back to one row per point, one check per model.
                let mut flat: Vec<TimeDomainCheck> = Vec::with_capacity(jobs.len() * batch);
                for start in (0..done.len()).step_by(models.len().max(1)) {
                    let rows = &done[start..start + models.len()];
                    for k in 0..rows.first().map_or(0, |r| r.len()) {
                        flat.extend(rows.iter().map(|r| r[k].clone()));
                    }
                }
                obs.finish();
                flat.chunks(models.len().max(1))
                    .map(|c| c.iter().cloned().map(Some).collect())
                    .collect()
            }
        };
        let mut warnings = run.warnings.clone();
        warnings.extend(super::search::refused_warning(&self.space, &run.refused));
        if obs.interrupted() {
            warnings.push(interrupted_warning(
                run.termination == Reason::Interrupted,
                verify.is_some(),
                &checks,
            ));
        }
        let front: Vec<FrontPoint> = run
            .front
            .iter()
            .zip(checks)
            .map(|(q, times)| {
                let j = super::search::judge(&self.space, &q.payload, times);
                FrontPoint {
                    design: q.payload.design,
                    objectives: Named::objectives(&self.space, &q.objectives),
                    metrics: q.payload.metrics,
                    verdict: j.verdict,
                    verification: Verification {
                        linear: q.payload.linear,
                        time_domain: j.time_domain,
                    },
                    scenarios: j.scenarios,
                    binding_scenario: j.binding_scenario,
                }
            })
            .collect();
        let verdicts: Vec<Verdict> = front.iter().map(|p| p.verdict.clone()).collect();
        Ok(ParetoOutput {
            units: crate::study::metrics::MetricSet::all().units(),
            verdicts: Verdicts::of(&verdicts),
            front,
            hypervolume,
            objectives: self.space.objective_names(),
            constraints: self.space.constraints.clone(),
            feasible_in: self.space.feasible_in.clone(),
            reference: self.space.reference.clone(),
            scenarios: self.space.scenario_reports(),
            aggregate: self.space.aggregate_report(),
            inert_variables: self.space.inert.clone(),
            evaluations: run.evaluations,
            failed_evaluations: run.refused.count,
            refinement: run.refinement,
            per_point: PerPoint::of(run.evaluations, &run.refinement, run.front.len()),
            spacing: run.spacing,
            warnings,
            seed,
            conventions: self.space.conventions(),
            points: run.front,
            sampled_front: run.sampled_front,
            reason: run.reason,
        })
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
        let Some(hv) = &out.hypervolume else {
            return format!(
                "no feasible design among {} samples; front empty\n",
                self.settings.samples
            );
        };
        let names = &out.objectives;
        let r = &out.refinement;
        let mut s = format!(
            "front: {} points ({} subproblems, {} SQP runs: {} converged, {} polished by Nelder-Mead, {} ended without a feasible point)\n",
            out.points.len(),
            r.subproblems,
            r.runs,
            r.converged,
            r.polished,
            r.failed
        );
        let pp = &out.per_point;
        s.push_str(&format!(
            "work: {} evaluations ({} for finite-difference gradients), {} SQP iterations, {} QPs; per front point {:.1}, {:.1}, {:.1}, {:.1}\n",
            out.evaluations,
            r.gradient_evaluations,
            r.iterations,
            r.qps,
            pp.evaluations,
            pp.gradient_evaluations,
            pp.iterations,
            pp.qps
        ));
        let sp = &out.spacing;
        let stopped = sp.stopped.code();
        if sp.stopped == Stopped::ExplorationOnly {
            s.push_str("spacing: not refined (exploration only)\n");
        } else if names.len() == 2 {
            s.push_str(&format!(
                "spacing: widest gap {:.2} % of the range (target {:.2} %, {} points asked){}; stopped: {stopped}\n",
                100.0 * sp.achieved,
                100.0 * sp.target,
                sp.points_target,
                if sp.discontinuities.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", {}",
                        crate::report::count(
                            sp.discontinuities.len(),
                            "discontinuity",
                            "discontinuities"
                        )
                    )
                },
            ));
        } else {
            s.push_str(&format!(
                "spacing: widest distance to a nearest neighbour {:.2} % of the range ({} grid points asked); stopped: {stopped}\n",
                100.0 * sp.achieved,
                sp.points_target,
            ));
        }
        for w in &out.warnings {
            s.push_str(&format!("warning: {w}\n"));
        }
        let metrics: Vec<suspension::Metric> = self.space.problem.objectives.clone();
        let sig = crate::report::sig5;
        let var = |v: f64| crate::report::sig(v, 4);
        s.push_str(&format!(
            "hypervolume {} {} against the reference point ({}){}\n",
            sig(hv.value),
            crate::report::unit_product(metrics.iter().map(|m| m.unit())),
            metrics
                .iter()
                .zip(&hv.reference_point)
                .map(|(m, v)| {
                    let u = crate::report::unit_words(m.unit());
                    format!("{} {} {u}", m.name(), sig(*v))
                })
                .collect::<Vec<_>>()
                .join(", "),
            if hv.reference_given {
                ", as the study gives it"
            } else {
                ", the front's worst values + 10 % of its range"
            }
        ));
        // Objectives in the study's model, the design, and the verdict of the
        // physical models; the traditional reference first.
        let width = 16;
        s.push_str(&format!(
            "objectives in the study's model ({}); constraints judged in the physical models:\n",
            crate::report::blend_words(self.space.model.blend())
        ));
        s.push_str(&format!("{:>5} ", "#"));
        for m in &metrics {
            s.push_str(&format!(
                "{:>width$} ",
                format!("{} ({})", m.name(), crate::report::unit_words(m.unit()))
            ));
        }
        s.push_str(&format!(
            "{:>8} {:>8} {:>8} {:>8} {:>8}  {:<22} {}\n",
            "delta", "chi", "varsigma", "u_h", "xi", "linear model", "time domain"
        ));
        // The traditional car's objectives, aggregated over the scenarios
        // as the front's are.
        let r = &self.space.reference;
        s.push_str(&format!("{:>5} ", "ref"));
        for v in self.space.reference_objectives() {
            s.push_str(&format!("{:>width$} ", sig(v)));
        }
        s.push_str(&format!(
            "{:>8} {:>8} {:>8} {:>8} {:>8}  traditional car at ξ = {}{}\n",
            "–",
            "–",
            "–",
            "–",
            var(r.xi),
            var(r.xi),
            self.space
                .aggregate_words()
                .map_or(String::new(), |a| format!(", {a} over the scenarios"))
        ));
        // At most 40 rows, evenly spread over the front with both ends.
        let n = out.front.len();
        let rows: Vec<usize> = if n <= 40 {
            (0..n).collect()
        } else {
            let mut v: Vec<usize> = (0..40).map(|k| k * (n - 1) / 39).collect();
            v.dedup();
            v
        };
        for &i in &rows {
            let (q, f) = (&out.points[i], &out.front[i]);
            let d = &q.payload.design;
            s.push_str(&format!("{i:>5} "));
            for v in &q.objectives {
                s.push_str(&format!("{:>width$} ", sig(*v)));
            }
            let td = f
                .verdict
                .time_domain
                .as_ref()
                .map_or_else(|| "not simulated".to_string(), |t| t.cell());
            s.push_str(&format!(
                "{:>8} {:>8} {:>8} {:>8} {:>8}  {:<22} {}\n",
                var(d.delta()),
                var(d.chi()),
                var(d.varsigma()),
                var(d.u_h()),
                var(d.xi()),
                f.verdict.linear.cell(),
                td
            ));
        }
        if rows.len() < n {
            s.push_str(&format!(
                "  ({} of {n} points shown, evenly spread; the result file has every one)\n",
                rows.len()
            ));
        }
        s.push_str(&crate::verdict::objective_ranges(
            &self.space,
            out.front.iter().map(|p| (&p.objectives, &p.verdict)),
        ));
        s.push_str(
            &out.verdicts
                .summary("points", self.space.problem.has_separate_linear_model()),
        );
        s.push_str(&super::search::binding_summary(
            &self.space,
            out.front.iter().filter_map(|p| p.binding_scenario.as_ref()),
        ));
        s.push_str(&format!("{} evaluations\n", out.evaluations));
        s
    }

    /// The front with the paper's design and the traditional reference: one
    /// figure for two objectives (`front.svg`), the three pairwise
    /// projections for three (`front-<i>-<j>.svg`, objectives numbered from 1).
    fn charts(&self, out: &ParetoOutput) -> anyhow::Result<Vec<Figure>> {
        let p = &self.space.problem;
        if out.points.is_empty() {
            return Ok(Vec::new());
        }
        let k = p.objectives.len();
        let pairs: Vec<(usize, usize)> = if k == 2 {
            vec![(0, 1)]
        } else {
            vec![(0, 1), (0, 2), (1, 2)]
        };
        let space = SearchSpace::new(p);
        let paper = space
            .evaluate(&space.scaled(&p.free_values(&Design::paper())))
            .ok();
        let r = &self.space.reference;
        let scenarios = self.space.scenario_reports();
        // The traditional car's objectives, aggregated as the front's are.
        let reference: Vec<f64> = if scenarios.is_empty() {
            p.objectives.iter().map(|o| o.get(&r.metrics)).collect()
        } else {
            p.objectives
                .iter()
                .zip(&p.aggregate)
                .map(|(o, a)| p.aggregated(*a, |s| o.get(&scenarios[s].reference)))
                .collect()
        };
        use crate::plot::{Over, limit_words, metric_axis, metric_short};
        let blend = self.space.model.blend();
        let blended = blend != suspension::Blend::None;
        let n_scenarios = scenarios.len();
        let over = |i: usize| match (n_scenarios, p.aggregate.get(i)) {
            (0, _) | (_, None) => Over::One,
            (n, Some(crate::problem::Aggregate::Worst)) => Over::Worst(n),
            (n, Some(crate::problem::Aggregate::Mean)) => Over::Mean(n),
        };
        // Each scenario is drawn on the axes beside the aggregate.
        let axis = |i: usize| metric_axis(p.objectives[i], blend, over(i), n_scenarios > 0);
        let model_words = |m: ModelKind| match m {
            ModelKind::Model if blended => "the P(H)-blended model",
            ModelKind::Model | ModelKind::Linear => "the linear model",
            ModelKind::TimeDomain => "the time domain",
        };
        let problem = match (blended, p.feasible_in.contains(&ModelKind::Linear)) {
            (true, false) => "the paper's method (P(H)-blended model, limits held in it only)",
            (true, true) => {
                "the paper's problem held physically (P(H)-blended objectives, limits also in the linear model)"
            }
            (false, _) => "the physical problem (linear model)",
        };
        let road = self.space.model.road();
        let mut notes = vec![
            road_note(road),
            format!(
                "model: {}; constraints held in {}",
                crate::report::blend_words(blend),
                p.feasible_in
                    .iter()
                    .map(|m| model_words(*m))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
            if self.verify.is_some() {
                "holds physically: every limit holds in the linear model and in the time-domain simulation"
            } else {
                "holds physically: every limit holds in the linear model (not simulated: verify is off)"
            }
            .into(),
        ];
        if !scenarios.is_empty() {
            notes.push(format!(
                "{} scenarios; objectives {} over them; one hardware, designed on the nominal car; {}: each scenario at the front's designs",
                scenarios.len(),
                match self.space.aggregate_report() {
                    Some(a) if a.0.iter().all(|(_, x)| *x == "worst") => "the worst".to_string(),
                    Some(a) if a.0.iter().all(|(_, x)| *x == "mean") => "the mean".to_string(),
                    Some(a) => a
                        .0
                        .iter()
                        .map(|(n, x)| format!("{n} {x}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    None => String::new(),
                },
                if k == 2 {
                    "lines (broken at the front's discontinuities)"
                } else {
                    "rings"
                }
            ));
        }
        // A shard's piece of the sample: say so on the figure.
        let sampled = out.spacing.stopped == Stopped::ExplorationOnly;
        if sampled {
            notes.push(
                "exploration only: the feasible samples no other sample dominates, not refined \
                 by subproblems, not simulated"
                    .into(),
            );
        }
        let front_words = if sampled { "sampled front" } else { "front" };
        for (c, limit) in self.space.constraints.iter().zip(&p.constraints) {
            notes.push(format!(
                "limit: {}",
                limit_words(
                    limit.metric,
                    c.relative_to.map(|_| c.max),
                    c.max_si,
                    !scenarios.is_empty()
                )
            ));
        }
        // Which limits the paper's design breaks, by how much, in which
        // model (and scenario): those the search holds, and the linear
        // model's too where the search does not hold it.
        let paper_breaks: Vec<(suspension::Metric, &str, Option<usize>, f64)> = paper
            .as_ref()
            .map(|q| {
                let mut broken: Vec<_> = p
                    .constraint_rows()
                    .zip(&q.constraints)
                    .filter(|(_, g)| **g > pareto_search::FEASIBILITY_TOL)
                    .map(|(r, g)| (r.constraint.metric, model_words(r.model), r.case, *g))
                    .collect();
                if let (false, true, true, Some(linear)) = (
                    p.feasible_in.contains(&ModelKind::Linear),
                    p.has_separate_linear_model(),
                    scenarios.is_empty(),
                    q.payload.linear.as_ref(),
                ) {
                    for c in &p.constraints {
                        let g = c.metric.get(linear) / c.max - 1.0;
                        if g > pareto_search::FEASIBILITY_TOL {
                            broken.push((c.metric, model_words(ModelKind::Linear), None, g));
                        }
                    }
                }
                broken
            })
            .unwrap_or_default();
        let paper_name = {
            let mut metrics: Vec<&str> = Vec::new();
            let mut models: Vec<&str> = Vec::new();
            for (m, model, _, _) in &paper_breaks {
                if !metrics.contains(&metric_short(*m)) {
                    metrics.push(metric_short(*m));
                }
                if !models.contains(model) {
                    models.push(model);
                }
            }
            if paper_breaks.is_empty() {
                "paper's design".to_string()
            } else {
                format!(
                    "paper's design, breaks {} in {}",
                    metrics.join(" and "),
                    models.join(" and ")
                )
            }
        };
        if !paper_breaks.is_empty() {
            // By limit and model: the excess (its range over the scenarios
            // that break it, and which ones).
            // (limit, model, [(scenario, excess)]).
            type Group<'a> = (suspension::Metric, &'a str, Vec<(Option<usize>, f64)>);
            let mut groups: Vec<Group> = Vec::new();
            for &(m, model, case, g) in &paper_breaks {
                match groups
                    .iter_mut()
                    .find(|(gm, gmodel, _)| *gm == m && *gmodel == model)
                {
                    Some((_, _, v)) => v.push((case, g)),
                    None => groups.push((m, model, vec![(case, g)])),
                }
            }
            let pct = |g: f64| tick_label((1000.0 * g).round() / 10.0);
            let words: Vec<String> = groups
                .iter()
                .map(|(m, model, v)| {
                    let lo = v.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
                    let hi = v.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
                    let by = if v.len() > 1 {
                        format!("{}–{}", pct(lo), pct(hi))
                    } else {
                        pct(hi)
                    };
                    let cases = match (v.len(), v[0].0) {
                        (_, None) => String::new(),
                        (1, Some(c)) => format!(" ({})", scenarios[c].name),
                        (2, _) if scenarios.len() == 2 => " (both scenarios)".to_string(),
                        (n, _) if n == scenarios.len() => format!(" (all {n} scenarios)"),
                        (n, _) => format!(" ({n} of {} scenarios)", scenarios.len()),
                    };
                    format!("{} by {by} % in {model}{cases}", metric_short(*m))
                })
                .collect();
            notes.push(format!(
                "paper's design over its limits: {}",
                words.join(", ")
            ));
        }
        // Where the front jumps (two objectives): no line across.
        let jumps = &out.spacing.discontinuities;
        let jump = |a: f64, b: f64| {
            let near = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-300);
            jumps
                .iter()
                .any(|d| (near(d[0], a) && near(d[1], b)) || (near(d[0], b) && near(d[1], a)))
        };
        // The front's points in the first objective's order.
        let mut order: Vec<usize> = (0..out.points.len()).collect();
        order.sort_by(|&a, &b| out.points[a].objectives[0].total_cmp(&out.points[b].objectives[0]));
        let figures = pairs
            .into_iter()
            .map(|(i, j)| {
                // Three objectives: the third as colour.
                let third = (k == 3).then(|| 3 - i - j);
                let split = |holds: bool| -> (Vec<(f64, f64)>, Vec<f64>) {
                    out.points
                        .iter()
                        .zip(&out.front)
                        .filter(|(_, f)| f.verdict.holds_physically() == holds)
                        .map(|(q, _)| {
                            (
                                (q.objectives[i], q.objectives[j]),
                                third.map_or(f64::NAN, |c| q.objectives[c]),
                            )
                        })
                        .unzip()
                };
                let colour = |s: Series, values: Vec<f64>| match third {
                    Some(_) => s.coloured(values),
                    None => s,
                };
                // A series per verdict, only where it has points (a front
                // that fails everywhere shows no empty "front" entry).
                let mut list = Vec::new();
                let (holding, values) = split(true);
                if !holding.is_empty() {
                    list.push(colour(
                        Series::new(
                            Look::Front,
                            Mark::Circle,
                            &format!("{front_words}, holds physically"),
                            holding,
                        ),
                        values,
                    ));
                }
                let (failing, values) = split(false);
                if !failing.is_empty() {
                    list.push(colour(
                        Series::new(
                            Look::FrontFails,
                            Mark::Ring,
                            &format!("{front_words}, fails physically"),
                            failing,
                        ),
                        values,
                    ));
                }
                // Each scenario at the front's designs: the spread the
                // aggregate hides.
                for (s, sc) in scenarios.iter().enumerate() {
                    let at = |q: &Point| {
                        let m = &q.payload.scenarios.get(s)?.metrics;
                        Some((p.objectives[i].get(m), p.objectives[j].get(m)))
                    };
                    // Two objectives: a line along the front (in the first
                    // objective's order), broken where the front jumps; a
                    // projection of three would zigzag, so rings.
                    let pts: Vec<(f64, f64)> = if k == 2 {
                        let mut pts = Vec::new();
                        for (n, &o) in order.iter().enumerate() {
                            if n > 0 {
                                let prev = &out.points[order[n - 1]];
                                if jump(prev.objectives[0], out.points[o].objectives[0]) {
                                    pts.push((f64::NAN, f64::NAN));
                                }
                            }
                            pts.extend(at(&out.points[o]));
                        }
                        pts
                    } else {
                        out.points.iter().filter_map(at).collect()
                    };
                    let mark = match (k, s % 2) {
                        (2, 0) => Mark::Solid(2),
                        (2, _) => Mark::Dashed,
                        _ => Mark::Ring,
                    };
                    list.push(Series::new(Look::Scenario(s), mark, &sc.name, pts));
                }
                if let Some(q) = &paper {
                    list.push(Series::new(
                        Look::Paper,
                        Mark::Triangle,
                        &paper_name,
                        vec![(q.objectives[i], q.objectives[j])],
                    ));
                }
                list.push(Series::new(
                    Look::Traditional,
                    Mark::Square,
                    if scenarios.is_empty() {
                        "traditional reference (ξ\u{a0}0.25)"
                    } else {
                        "traditional reference (ξ\u{a0}0.25), aggregated as the front"
                    },
                    vec![(reference[i], reference[j])],
                ));
                let front = if sampled {
                    "Sampled Pareto front (a piece of the exploration sample)".to_string()
                } else if !scenarios.is_empty() {
                    format!("Robust Pareto front over {} scenarios", scenarios.len())
                } else {
                    "Pareto front".to_string()
                };
                let of = if k == 3 { " of 3 objectives" } else { "" };
                let shown = format!(
                    "{} against {}",
                    metric_short(p.objectives[j]),
                    metric_short(p.objectives[i])
                );
                let shown = match third {
                    Some(c) => format!("{shown}, colour: {}", metric_short(p.objectives[c])),
                    None => shown,
                };
                Figure {
                    file: if k == 2 {
                        "front.svg".into()
                    } else {
                        format!("front-{}-{}.svg", i + 1, j + 1)
                    },
                    chart: Chart {
                        notes: notes.clone(),
                        title: format!("{front}{of}, {problem}: {shown}"),
                        x_label: axis(i),
                        y_label: axis(j),
                        x_log: false,
                        y_log: false,
                        series: list,
                        lower: None,
                        colour_bar: third
                            .map(|c| metric_axis(p.objectives[c], blend, over(c), false)),
                    },
                }
            })
            .collect();
        Ok(figures)
    }

    fn no_figures(&self, _out: &ParetoOutput) -> String {
        "the front is empty".into()
    }

    fn extras(&self, out: &ParetoOutput, env: &Env) -> Extras {
        Extras {
            // A shard's piece of a front has no table: the merged front is
            // the result (its JSON).
            csv: ((self.csv || env.csv) && env.shard.is_none()).then(|| {
                let v: Vec<&Verdict> = out.front.iter().map(|p| &p.verdict).collect();
                // The searched configuration's simulation, where verified.
                let traditional =
                    self.space.problem.configuration == crate::problem::Configuration::Traditional;
                let time: Vec<Option<&suspension::TimeMetrics>> = out
                    .front
                    .iter()
                    .map(|f| match &f.verification.time_domain {
                        Some(TimeDomainCheck::Simulated {
                            traditional: t,
                            hvrs,
                            ..
                        }) => Some(if traditional { t } else { hvrs }),
                        _ => None,
                    })
                    .collect();
                let robust = !self.space.scenarios.is_empty();
                let all = crate::study::metrics::MetricSet::all();
                let csv = csv_of(
                    &out.points,
                    &v,
                    super::search::CsvColumns {
                        set: &all,
                        objectives: &self.space.problem.objectives,
                        worst: robust,
                    },
                    // With scenarios each is simulated: their columns follow.
                    (self.verify.is_some() && !robust).then_some(time.as_slice()),
                );
                if !robust {
                    return csv;
                }
                let timed = self.verify.is_some();
                let rows: Vec<String> = out
                    .points
                    .iter()
                    .zip(&out.front)
                    .map(|(q, f)| {
                        let each: Vec<Verdict> =
                            f.scenarios.iter().map(|s| s.verdict.clone()).collect();
                        super::search::scenario_csv_cells(&self.space, &q.payload, &each, timed)
                    })
                    .collect();
                super::search::csv_append(
                    &csv,
                    &super::search::scenario_csv_header(&self.space, timed),
                    &rows,
                )
            }),
            markdown: None,
        }
    }
}

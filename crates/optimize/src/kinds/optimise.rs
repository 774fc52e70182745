//! `"kind": "optimise"`: the optimum of one objective under the constraints,
//! with its active constraints, their multipliers and the sensitivities.

use super::search::{
    ConfigurationFile, ConstraintFile, ConstraintSpec, ConstraintState, ExplorationFile,
    FeasibleInFile, Named, ObjectiveCount, RefinementFile, SearchModelFile, Space, VariablesFile,
    default_feasible_in, default_seed,
};
use crate::error::StudyError;
use crate::problem::{Evaluated, ModelKind};
use crate::problem::{Point, VARIABLES};
use crate::report::Conventions;
use crate::study::designs::DesignFile;
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, StudyKind};
use crate::verdict::Verdict;
use crate::verify::{TimeDomainCheck, VerifyFile, VerifySpec};
use pareto_search::{Space as SearchSpace, minimise};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use suspension::{Design, Metrics};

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
    pub space: Space,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// The search's settings (validated; the seed and start are set per
    /// run).
    pub settings: minimise::Settings,
    /// Start design.
    pub start: Option<Design>,
    /// Time-domain verification (None: off).
    pub verify: Option<VerifySpec>,
}

/// An active constraint at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct ActiveConstraint {
    /// Metric name.
    pub metric: &'static str,
    /// The scenario that binds it (studies with scenarios).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// The model it is held in.
    pub model: ModelKind,
    /// Its value, SI.
    pub value: f64,
    /// Its limit, SI.
    pub max: f64,
    /// 1 − value/max.
    pub slack: f64,
    /// Change of the objective per unit relative change of the limit.
    pub multiplier: f64,
}

/// The SQP run that found the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct SqpReport {
    /// Iterations.
    pub iterations: usize,
    /// True when the SQP converged on its own.
    pub converged: bool,
    /// How the SQP iterations ended ([`pareto_search::Reason::code`]).
    pub status: pareto_search::Reason,
    /// The QP's failure, when the iterations ended on one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
    /// True when the Nelder–Mead polish replaced its last iterate.
    pub polished: bool,
}

/// The optimum.
#[derive(Debug, Clone, Serialize)]
pub struct Optimum {
    /// The design.
    pub design: Design,
    /// The objective by name.
    pub objective: Named,
    /// Every constraint holds.
    pub feasible: bool,
    /// Every constraint's state.
    pub constraints: Vec<ConstraintState>,
    /// Every metric in the study's model.
    pub metrics: Metrics,
    /// The unblended model's metrics.
    pub linear: Option<Metrics>,
    /// Constraints within 1e-4 of their limits.
    pub active_constraints: Vec<ActiveConstraint>,
    /// ∂f/∂v per free variable, SI per unit of the variable.
    pub sensitivities: Named,
    /// The SQP run.
    pub sqp: SqpReport,
    /// The time-domain simulation (when verification is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomainCheck>,
    /// Its constraints judged in each model, with the objective there
    /// (with scenarios: in every scenario, the objective aggregated).
    pub verdict: Verdict,
    /// With scenarios: each one's objective, metrics, simulation and verdict.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<super::search::ScenarioPoint>,
    /// With scenarios: which one sets the objective and each constraint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_scenario: Option<super::search::Binding>,
}

/// The start design's own figures.
// One per study: its size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum StartReport {
    /// Evaluated.
    Evaluated {
        /// The design.
        design: Design,
        /// Its objective value.
        objective: f64,
        /// Every constraint holds.
        feasible: bool,
        /// Every constraint's state.
        constraints: Vec<ConstraintState>,
        /// Every metric.
        metrics: Metrics,
        /// Its constraints judged in each model.
        verdict: Verdict,
        /// With scenarios: each one's figures and verdict.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        scenarios: Vec<super::search::ScenarioPoint>,
    },
    /// It could not be evaluated.
    Failed {
        /// Why.
        error: String,
    },
}

/// The result.
#[derive(Debug, Serialize)]
pub struct OptimiseOutput {
    /// The SI unit of each metric, by name.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
    /// The optimum (none when every start failed).
    pub optimum: Option<Optimum>,
    /// The start's figures.
    pub start: Option<StartReport>,
    /// The constraints as written.
    pub constraints: Vec<ConstraintSpec>,
    /// The models the constraints were held in during the search.
    pub feasible_in: Vec<ModelKind>,
    /// The traditional reference of relative constraints.
    pub reference: super::search::Reference,
    /// The scenarios every design is judged in.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<super::search::ScenarioReport>,
    /// How the objective is taken over the scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<Named<&'static str>>,
    /// Ranges that no objective or constraint depends on (fixed at their midpoints).
    pub inert_variables: Vec<&'static str>,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The seed used.
    pub seed: u64,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// What the summary warns of: the first refused designs, reported
    /// designs that kept the search's metrics.
    #[serde(skip)]
    notes: Vec<String>,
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
            seed: f.seed,
            settings,
        })
    }

    fn warnings(&self) -> Vec<String> {
        self.space.warnings()
    }

    fn seed(&self, env: &Env) -> Option<u64> {
        Some(env.seed.unwrap_or(self.seed))
    }

    fn run(&self, env: &Env) -> anyhow::Result<OptimiseOutput> {
        let seed = env.seed.unwrap_or(self.seed);
        let p = &self.space.problem;
        let scaled = SearchSpace::new(p);
        let settings = minimise::Settings {
            seed,
            start: self.start.map(|d| scaled.scaled(&p.free_values(&d))),
            ..self.settings.clone()
        };
        let mut m = minimise::run(p, &settings, env.observer)?;
        let partial = p.evaluate_fully(
            m.best
                .iter_mut()
                .map(|b| &mut b.point.payload)
                .chain(m.start.iter_mut().flatten().map(|s| &mut s.payload)),
        );
        // The time-domain checks of a result, when verification is on: in
        // the study's model, or in each scenario's.
        let models = self.space.verification_models();
        let roads: Vec<_> = models
            .iter()
            .map(|m| {
                self.verify
                    .map(|spec| (spec, crate::verify::road(m, &spec, seed)))
            })
            .collect();
        let simulate_all = |e: &Evaluated| -> Vec<Option<TimeDomainCheck>> {
            models
                .par_iter()
                .zip(&roads)
                .map(|(m, road)| {
                    let (spec, road) = road.as_ref()?;
                    Some(match road {
                        Ok(r) => crate::verify::time_domain(m, spec, r, seed, &e.design),
                        Err(err) => TimeDomainCheck::Failed {
                            error: err.to_string(),
                        },
                    })
                })
                .collect()
        };
        let judged = |e: &Evaluated| super::search::judge(&self.space, e, simulate_all(e));
        let start = m.start.as_ref().map(|r| match r {
            Ok(sp) => {
                let j = judged(&sp.payload);
                StartReport::Evaluated {
                    design: sp.payload.design,
                    objective: sp.objectives[0],
                    feasible: sp.feasible(),
                    constraints: ConstraintState::all(&self.space, &sp.payload, &sp.constraints),
                    metrics: sp.payload.metrics,
                    verdict: j.verdict,
                    scenarios: j.scenarios,
                }
            }
            Err(e) => StartReport::Failed { error: e.clone() },
        });
        let optimum = m.best.as_ref().map(|best| {
            let q: &Point = &best.point;
            let j = judged(&q.payload);
            let scale = m.scale;
            let sensitivities = Named(
                p.free()
                    .iter()
                    .enumerate()
                    .map(|(k, &i)| {
                        (
                            VARIABLES[i],
                            best.gradient.get(k).copied().unwrap_or(f64::NAN) * scale
                                / scaled.width(k),
                        )
                    })
                    .collect(),
            );
            let active = p
                .constraint_rows()
                .zip(&q.constraints)
                .zip(best.multipliers.iter().chain(std::iter::repeat(&0.0)))
                .filter(|((_, g), _)| g.abs() < 1e-4)
                .map(|((r, g), l)| ActiveConstraint {
                    metric: r.constraint.metric.name(),
                    scenario: r.case.map(|i| p.scenarios[i].name.clone()),
                    model: r.model,
                    value: super::search::row_value(&q.payload, &r),
                    max: r.constraint.max,
                    slack: -g,
                    multiplier: l * scale,
                })
                .collect();
            Optimum {
                design: q.payload.design,
                objective: Named::objectives(&self.space, &q.objectives),
                feasible: q.feasible(),
                constraints: ConstraintState::all(&self.space, &q.payload, &q.constraints),
                metrics: q.payload.metrics,
                linear: q.payload.linear,
                active_constraints: active,
                sensitivities,
                sqp: SqpReport {
                    iterations: best.iterations,
                    converged: best.converged(),
                    status: best.status,
                    detail: best.status.qp_error().map(|e| e.to_string()),
                    polished: best.polished,
                },
                verdict: j.verdict,
                time_domain: j.time_domain,
                scenarios: j.scenarios,
                binding_scenario: j.binding_scenario,
            }
        });
        Ok(OptimiseOutput {
            units: crate::study::metrics::MetricSet::all().units(),
            optimum,
            start,
            constraints: self.space.constraints.clone(),
            feasible_in: self.space.feasible_in.clone(),
            reference: self.space.reference.clone(),
            scenarios: self.space.scenario_reports(),
            aggregate: self.space.aggregate_report(),
            inert_variables: self.space.inert.clone(),
            evaluations: m.evaluations,
            failed_evaluations: m.refused.count,
            notes: super::search::refused_warning(&self.space, &m.refused)
                .into_iter()
                .chain(partial)
                .collect(),
            seed,
            conventions: self.space.conventions(),
        })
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
        let refused: String = out
            .notes
            .iter()
            .map(|w| format!("warning: {w}\n"))
            .collect();
        let Some(o) = &out.optimum else {
            return format!("no optimum: every start failed\n{refused}");
        };
        let metric = self.space.problem.objectives[0];
        let (name, unit) = (metric.name(), crate::report::unit_words(metric.unit()));
        let (sig, var) = (crate::report::sig5, |v: f64| crate::report::sig(v, 4));
        let d = &o.design;
        let mut s = format!(
            "optimum {name} = {} {unit} ({}) at delta {}, chi {}, varsigma {}, u_h {}, xi {}\n",
            sig(o.objective.0[0].1),
            if o.feasible {
                "holds every constraint"
            } else {
                "breaks a constraint"
            },
            var(d.delta()),
            var(d.chi()),
            var(d.varsigma()),
            var(d.u_h()),
            var(d.xi())
        );
        for a in &o.active_constraints {
            let m = suspension::Metric::from_name(a.metric);
            let unit = match m.map_or("", |m| m.unit()) {
                "1" => String::new(),
                u => format!(" {u}"),
            };
            s.push_str(&format!(
                "  active: {} = {}{unit} at its limit {}{unit} in the {} model{}; relaxing the limit by 1 % changes {name} by {} {}\n",
                a.metric,
                sig(a.value),
                sig(a.max),
                a.model.name(),
                a.scenario
                    .as_ref()
                    .map_or(String::new(), |n| format!(", scenario {n}")),
                sig(-0.01 * a.multiplier),
                unit
            ));
        }
        if let Some(b) = &o.binding_scenario {
            for x in &b.objectives {
                s.push_str(&match x.share {
                    Some(share) => format!(
                        "  {} (weighted mean): scenario {} contributes most, {:.1} % of it\n",
                        x.objective,
                        x.scenario,
                        100.0 * share
                    ),
                    None => format!(
                        "  {} (worst) is set by scenario {}\n",
                        x.objective, x.scenario
                    ),
                });
            }
        }
        s.push_str(&o.verdict.lines("  optimum"));
        if let Some(StartReport::Evaluated {
            objective,
            feasible,
            verdict,
            ..
        }) = &out.start
        {
            s.push_str(&format!(
                "  start: {name} = {} {unit}, {}\n",
                sig(*objective),
                if *feasible {
                    "holds every constraint"
                } else {
                    "breaks a constraint (below)"
                }
            ));
            s.push_str(&verdict.lines("  start"));
        }
        s.push_str(&format!("{} evaluations\n", out.evaluations));
        s.push_str(&refused);
        s
    }
}

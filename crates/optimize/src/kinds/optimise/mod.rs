//! `"kind": "optimise"`: the optimum of one objective under the constraints,
//! with its active constraints, their multipliers and the sensitivities.

use super::search::{
    ConfigurationFile, ConstraintFile, ConstraintState, ExplorationFile, FeasibleInFile, Named,
    ObjectiveCount, RefinementFile, SearchModelFile, Space, VariablesFile, default_feasible_in,
    default_seed,
};
mod report;

pub use report::{ActiveConstraint, OptimiseOutput, Optimum, SqpReport, StartReport};

use crate::error::StudyError;
use crate::problem::Evaluated;
use crate::problem::{Point, VARIABLES};
use crate::study::designs::DesignFile;
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use crate::study::{Ctx, Env, StudyKind};
use crate::verify::{TimeDomainCheck, VerifyFile, VerifySpec};
use pareto_search::{Space as SearchSpace, minimise};
use rayon::prelude::*;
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

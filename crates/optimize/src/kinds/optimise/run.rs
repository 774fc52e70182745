//! An optimise study's run: the multistart SQP search, the time-domain
//! checks of its optimum and start, and the result's figures (active
//! constraints with their multipliers, sensitivities).

use super::report::{ActiveConstraint, OptimiseOutput, Optimum, SqpReport, StartReport};
use super::{Optimise, Space};
use crate::kinds::search::{ConstraintState, DesignSpace, Named};
use crate::problem::{Evaluated, Point, SuspensionProblem, VARIABLES};
use crate::study::Env;
use crate::verify::{TimeDomainCheck, VerifySpec};
use pareto_search::{minimise, sqp};
use rayon::prelude::*;
use suspension::time::RoadSamples;

/// Runs the study.
pub(super) fn run(study: &Optimise, env: &Env) -> anyhow::Result<OptimiseOutput> {
    let seed = env.seed.unwrap_or(study.settings.seed);
    let space = &study.space;
    let p = &space.problem;
    let scaled = Space::new(p);
    let settings = minimise::Settings {
        seed,
        start: study.start.map(|d| scaled.scaled(&p.free_values(&d))),
        ..study.settings.clone()
    };
    let mut m = minimise::run(p, &settings, env.observer)?;
    let partial = p.evaluate_fully(
        m.best
            .iter_mut()
            .map(|b| &mut b.point.payload)
            .chain(m.start.iter_mut().flatten().map(|s| &mut s.payload)),
    );
    let checks = Checks::new(space, study.verify, seed);
    let start = m.start.as_ref().map(|r| match r {
        Ok(sp) => start_report(space, sp, &checks),
        Err(e) => StartReport::Failed { error: e.clone() },
    });
    let optimum = m
        .best
        .as_ref()
        .map(|best| optimum_report(space, best, m.scale, &scaled, &checks));
    Ok(OptimiseOutput {
        units: crate::study::metrics::MetricSet::all().units(),
        optimum,
        start,
        constraints: space.constraints.clone(),
        feasible_in: space.feasible_in.clone(),
        reference: space.reference.clone(),
        scenarios: space.scenario_reports(),
        aggregate: space.aggregate_report(),
        inert_variables: space.inert.clone(),
        evaluations: m.evaluations,
        failed_evaluations: m.refused.count,
        notes: crate::kinds::search::refused_warning(space, &m.refused)
            .into_iter()
            .chain(partial)
            .collect(),
        seed,
        conventions: space.conventions(),
    })
}

/// The time-domain checks of a result, when verification is on: in the
/// study's model, or in each scenario's, each on its own road.
struct Checks<'a> {
    space: &'a DesignSpace,
    models: Vec<&'a suspension::FrequencyModel>,
    roads: Vec<Option<(VerifySpec, Result<RoadSamples, suspension::ModelError>)>>,
    seed: u64,
}

impl<'a> Checks<'a> {
    fn new(space: &'a DesignSpace, verify: Option<VerifySpec>, seed: u64) -> Self {
        let models = space.verification_models();
        let roads = models
            .iter()
            .map(|m| verify.map(|spec| (spec, crate::verify::road(m, &spec, seed))))
            .collect();
        Checks {
            space,
            models,
            roads,
            seed,
        }
    }

    /// Result `e` simulated in every model and judged.
    fn judge(&self, e: &Evaluated) -> crate::kinds::search::Judged {
        let times: Vec<Option<TimeDomainCheck>> = self
            .models
            .par_iter()
            .zip(&self.roads)
            .map(|(m, road)| {
                let (spec, road) = road.as_ref()?;
                Some(match road {
                    Ok(r) => crate::verify::time_domain(m, spec, r, self.seed, &e.design),
                    Err(err) => TimeDomainCheck::Failed {
                        error: err.to_string(),
                    },
                })
            })
            .collect();
        crate::kinds::search::judge(self.space, e, times)
    }
}

/// The start design as the result reports it.
fn start_report(space: &DesignSpace, sp: &Point, checks: &Checks) -> StartReport {
    let j = checks.judge(&sp.payload);
    StartReport::Evaluated {
        design: sp.payload.design,
        objective: sp.objectives[0],
        feasible: sp.feasible(),
        constraints: ConstraintState::all(space, &sp.payload, &sp.constraints),
        metrics: sp.payload.metrics,
        verdict: j.verdict,
        scenarios: j.scenarios,
    }
}

/// The optimum as the result reports it; `scale` the objective's scaling in
/// the search (gradients and multipliers are reported unscaled).
fn optimum_report(
    space: &DesignSpace,
    best: &sqp::Outcome<Evaluated>,
    scale: f64,
    scaled: &Space<SuspensionProblem>,
    checks: &Checks,
) -> Optimum {
    let p = &space.problem;
    let q: &Point = &best.point;
    let j = checks.judge(&q.payload);
    let sensitivities = Named(
        p.free()
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                (
                    VARIABLES[i],
                    best.gradient.get(k).copied().unwrap_or(f64::NAN) * scale / scaled.width(k),
                )
            })
            .collect(),
    );
    Optimum {
        design: q.payload.design,
        objective: Named::objectives(space, &q.objectives),
        feasible: q.feasible(),
        constraints: ConstraintState::all(space, &q.payload, &q.constraints),
        metrics: q.payload.metrics,
        linear: q.payload.linear,
        active_constraints: active_constraints(p, best, scale),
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
}

/// The constraints within 1e-4 of their limits at the optimum, with their
/// multipliers (unscaled: the objective's change per unit of the limit).
fn active_constraints(
    p: &SuspensionProblem,
    best: &sqp::Outcome<Evaluated>,
    scale: f64,
) -> Vec<ActiveConstraint> {
    let q: &Point = &best.point;
    p.constraint_rows()
        .zip(&q.constraints)
        .zip(best.multipliers.iter().chain(std::iter::repeat(&0.0)))
        .filter(|((_, g), _)| g.abs() < 1e-4)
        .map(|((r, g), l)| ActiveConstraint {
            metric: r.constraint.metric.name(),
            scenario: r.case.map(|i| p.scenarios[i].name.clone()),
            model: r.model,
            value: crate::kinds::search::row_value(&q.payload, &r),
            max: r.constraint.max,
            slack: -g,
            multiplier: l * scale,
        })
        .collect()
}

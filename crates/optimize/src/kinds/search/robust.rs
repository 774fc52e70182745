//! What a search with scenarios reports per result: each scenario's
//! metrics, simulation and verdict, and the scenario that binds each
//! aggregated objective and each constraint.

use super::*;
use crate::problem::{Aggregate, Evaluated};
use crate::verdict::Verdict;
use crate::verify::TimeDomainCheck;

/// One scenario at one result.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioPoint {
    /// The scenario's name.
    pub name: String,
    /// The objectives in this scenario (study model), by name.
    pub objectives: Named,
    /// Every metric in the study's model.
    pub metrics: Metrics,
    /// The unblended linear model's metrics.
    pub linear: Option<Metrics>,
    /// The time-domain simulation in this scenario (when verification is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomainCheck>,
    /// Its constraints (this scenario's limits) judged in each model.
    pub verdict: Verdict,
}

/// The scenario that sets an aggregated objective.
#[derive(Debug, Clone, Serialize)]
pub struct BindingObjective {
    /// Objective name.
    pub objective: &'static str,
    /// How it is aggregated.
    pub aggregate: Aggregate,
    /// The scenario with its largest value (for a mean, the one that
    /// contributes most: the largest weight × value).
    pub scenario: String,
    /// Its value there, SI.
    pub value: f64,
    /// For a mean: that scenario's part of it, weight × value over the sum
    /// of weight × value (0 to 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub share: Option<f64>,
}

/// The scenario and model closest to (or furthest over) a constraint's limit.
#[derive(Debug, Clone, Serialize)]
pub struct BindingConstraint {
    /// Metric name.
    pub metric: &'static str,
    /// The scenario.
    pub scenario: String,
    /// The model (of the search's `feasible_in`).
    pub model: ModelKind,
    /// Value over that scenario's limit (1: on the limit).
    pub ratio: f64,
    /// Within 1e-4 of the limit: an active constraint.
    pub active: bool,
}

/// Which scenario binds what at one result.
#[derive(Debug, Clone, Serialize)]
pub struct Binding {
    /// Per objective.
    pub objectives: Vec<BindingObjective>,
    /// Per constraint.
    pub constraints: Vec<BindingConstraint>,
}

/// A result judged: its verdict, its simulation (without scenarios), and
/// with scenarios each one's figures and the binding ones.
#[derive(Debug, Clone)]
pub struct Judged {
    /// The verdict (over every scenario, with scenarios).
    pub verdict: Verdict,
    /// The simulation in the study's model (none with scenarios).
    pub time_domain: Option<TimeDomainCheck>,
    /// Each scenario's figures, simulation and verdict.
    pub scenarios: Vec<ScenarioPoint>,
    /// Which scenario binds what (with scenarios).
    pub binding_scenario: Option<Binding>,
}

impl DesignSpace {
    /// The traditional reference's objectives: in the study's model, or
    /// with scenarios each scenario's traditional car aggregated as the
    /// objectives are (what a front's values are compared with).
    pub fn reference_objectives(&self) -> Vec<f64> {
        let p = &self.problem;
        if self.scenarios.is_empty() {
            return p
                .objectives
                .iter()
                .map(|o| o.get(&self.reference.metrics))
                .collect();
        }
        p.objectives
            .iter()
            .zip(&p.aggregate)
            .map(|(o, a)| p.aggregated(*a, |i| o.get(&self.scenarios[i].0.reference)))
            .collect()
    }

    /// How the objectives are taken over the scenarios, in words: `worst`,
    /// `mean`, or each objective's (`power_damper mean, accel_rms worst`);
    /// none without scenarios.
    pub fn aggregate_words(&self) -> Option<String> {
        let a = self.aggregate_report()?;
        Some(if a.0.iter().all(|(_, x)| *x == "worst") {
            "worst".into()
        } else if a.0.iter().all(|(_, x)| *x == "mean") {
            "mean".into()
        } else {
            a.0.iter()
                .map(|(n, x)| format!("{n} {x}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
    }
}

/// Judges a result from its simulations `times`, one per model of
/// [`DesignSpace::verification_models`] (each `None` without verification).
pub fn judge(
    space: &DesignSpace,
    e: &Evaluated,
    mut times: Vec<Option<TimeDomainCheck>>,
) -> Judged {
    if space.scenarios.is_empty() {
        let time_domain = times.pop().flatten();
        return Judged {
            verdict: Verdict::of(&space.problem, e, time_domain.as_ref()),
            time_domain,
            scenarios: Vec::new(),
            binding_scenario: None,
        };
    }
    let (verdict, scenarios, binding) = scenario_results(space, e, times);
    Judged {
        verdict,
        time_domain: None,
        scenarios,
        binding_scenario: Some(binding),
    }
}

/// A result's scenarios, binding scenarios and verdict (over every
/// scenario), with `times[i]` the simulation in scenario i, if any.
pub fn scenario_results(
    space: &DesignSpace,
    e: &Evaluated,
    times: Vec<Option<TimeDomainCheck>>,
) -> (Verdict, Vec<ScenarioPoint>, Binding) {
    let p = &space.problem;
    let (verdict, each) = Verdict::over_scenarios(&space.problem, e, &times);
    let objective = |j: usize, i: usize| p.objectives[j].get(&e.scenarios[i].metrics);
    let points = p
        .scenarios
        .iter()
        .zip(&e.scenarios)
        .zip(each)
        .zip(times)
        .enumerate()
        .map(|(i, (((case, m), verdict), time_domain))| ScenarioPoint {
            name: case.name.clone(),
            objectives: Named(
                p.objectives
                    .iter()
                    .enumerate()
                    .map(|(j, o)| (o.name(), objective(j, i)))
                    .collect(),
            ),
            metrics: m.metrics,
            linear: m.linear,
            time_domain,
            verdict,
        })
        .collect();
    let binding = Binding {
        objectives: binding_objectives(p, e),
        constraints: binding_constraints(p, e),
    };
    (verdict, points, binding)
}

/// The scenario that sets each aggregated objective at result `e`.
fn binding_objectives(p: &SuspensionProblem, e: &Evaluated) -> Vec<BindingObjective> {
    let objective = |j: usize, i: usize| p.objectives[j].get(&e.scenarios[i].metrics);
    p.objectives
        .iter()
        .zip(&p.aggregate)
        .enumerate()
        .filter_map(|(j, (o, a))| {
            let part = |i: usize| p.scenarios[i].weight * objective(j, i);
            let (i, share) = match a {
                Aggregate::Worst => (p.binding(|i| objective(j, i))?, None),
                Aggregate::Mean => {
                    let i = p.binding(part)?;
                    let total: f64 = (0..p.scenarios.len()).map(part).sum();
                    (i, Some(part(i) / total))
                }
            };
            Some(BindingObjective {
                objective: o.name(),
                aggregate: *a,
                scenario: p.scenarios[i].name.clone(),
                value: objective(j, i),
                share,
            })
        })
        .collect()
}

/// Each constraint's scenario and model closest to (or furthest over) its
/// limit at result `e`.
fn binding_constraints(p: &SuspensionProblem, e: &Evaluated) -> Vec<BindingConstraint> {
    let mut constraints: Vec<BindingConstraint> = Vec::new();
    for (j, c) in p.constraints.iter().enumerate() {
        let mut best: Option<BindingConstraint> = None;
        for r in p.constraint_rows() {
            let Some(i) = r.case else { continue };
            if !std::ptr::eq(r.constraint, &p.scenarios[i].constraints[j]) {
                continue;
            }
            let ratio = row_value(e, &r) / r.constraint.max;
            if best
                .as_ref()
                .is_none_or(|b| ratio.total_cmp(&b.ratio).is_gt())
            {
                best = Some(BindingConstraint {
                    metric: c.metric.name(),
                    scenario: p.scenarios[i].name.clone(),
                    model: r.model,
                    ratio,
                    active: (ratio - 1.0).abs() < 1e-4,
                });
            }
        }
        constraints.extend(best);
    }
    constraints
}

/// The summary's lines on scenarios: which sets each objective, and which
/// binds each constraint, at how many of the results.
pub fn binding_summary<'a>(
    space: &DesignSpace,
    bindings: impl Iterator<Item = &'a Binding>,
) -> String {
    use std::collections::BTreeMap;
    let mut objectives: Vec<BTreeMap<&str, usize>> = Vec::new();
    let mut active: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut n = 0;
    for b in bindings {
        n += 1;
        objectives.resize(b.objectives.len(), BTreeMap::new());
        for (j, o) in b.objectives.iter().enumerate() {
            *objectives[j].entry(o.scenario.as_str()).or_default() += 1;
        }
        for c in b.constraints.iter().filter(|c| c.active) {
            *active.entry((c.metric, c.scenario.as_str())).or_default() += 1;
        }
    }
    if n == 0 {
        return String::new();
    }
    let names: Vec<&str> = space
        .scenarios
        .iter()
        .map(|(r, _)| r.name.as_str())
        .collect();
    let mut s = format!(
        "scenarios: {} ({}); one hardware, designed on the study's vehicle\n",
        names.len(),
        names.join(", ")
    );
    let counted = |m: &BTreeMap<&str, usize>| {
        let mut v: Vec<(&str, usize)> = m.iter().map(|(k, c)| (*k, *c)).collect();
        v.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        v.iter()
            .map(|(k, c)| format!("{k} at {c}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (j, m) in objectives.iter().enumerate() {
        let name = space.problem.objectives[j].name();
        s.push_str(&match space.problem.aggregate[j] {
            Aggregate::Worst => format!("{name} (worst) is set by {} of {n} points\n", counted(m)),
            Aggregate::Mean => format!(
                "{name} (weighted mean): the scenario contributing most is {} of {n} points\n",
                counted(m)
            ),
        });
    }
    if active.is_empty() {
        s.push_str("no constraint is active in any scenario\n");
    } else {
        let lines: Vec<String> = active
            .iter()
            .map(|((metric, scenario), c)| format!("{metric} in {scenario} at {c}"))
            .collect();
        s.push_str(&format!("active constraints: {}\n", lines.join(", ")));
    }
    s
}

//! Verdicts: every search result judged against the study's constraints in
//! each model, the study's own (with its blend: the paper's method), the
//! unblended linear model and the time-domain simulation, with the objective
//! values each model gives. A result that holds only under the blend says so
//! here, in the summary, the CSV and the front figure.

mod count;
mod ranges;
mod read;

pub use count::{ModelCount, Verdicts, Worst};
pub use ranges::objective_ranges;

use crate::named::Named;
use crate::problem::{Case, CaseMetrics, Configuration, Evaluated, ModelKind, SuspensionProblem};
use crate::report::sig;
use crate::verify::{TIME_DOMAIN_TOLERANCE, TimeDomainCheck};
use pareto_search::FEASIBILITY_TOL;
use serde::{Deserialize, Serialize};
use suspension::{Metric, Metrics, TimeMetrics};

/// A constraint broken in one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// Metric name.
    pub metric: &'static str,
    /// The scenario it is broken in (studies with scenarios).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// Its value in that model, SI.
    pub value: f64,
    /// The constraint's limit, SI.
    pub limit: f64,
    /// value / limit.
    pub ratio: f64,
}

/// The judgement of one result in one model (read back by `optimize merge`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelVerdict {
    /// Every constraint holds (to 1e-9, or to `tolerance` in the time domain).
    pub feasible: bool,
    /// The constraints broken, with their values and ratios to the limits.
    pub violations: Vec<Violation>,
    /// The objectives' values in this model (not given for the study's own
    /// model: they are the result's `objectives`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objectives: Option<Named>,
    /// Relative excess allowed for the finite simulated road (time domain).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Constraint metrics this model does not have (the `*_avg` amplitudes
    /// in the time domain): not judged.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_checked: Vec<&'static str>,
    /// Why the model could not judge the result (a failed simulation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// A result judged in every model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Verdict {
    /// The study's own model.
    pub model: ModelVerdict,
    /// The unblended linear model.
    pub linear: ModelVerdict,
    /// The time-domain simulation (when verification is on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<ModelVerdict>,
}

impl ModelVerdict {
    /// A terminal table's cell: `holds`, or the worst broken constraint and
    /// its value over its limit (`dyn_load_rms 1.28×`).
    pub fn cell(&self) -> String {
        if self.feasible {
            return "holds".into();
        }
        match self
            .violations
            .iter()
            .max_by(|a, b| a.ratio.total_cmp(&b.ratio))
        {
            Some(v) => format!("{} {:.3}×", v.metric, v.ratio),
            None => "not judged".into(),
        }
    }
}

fn judge(
    problem: &SuspensionProblem,
    get: impl Fn(Metric) -> Option<f64>,
    tolerance: f64,
    with_objectives: bool,
) -> ModelVerdict {
    judge_in(
        problem,
        &problem.constraints,
        None,
        get,
        tolerance,
        with_objectives,
    )
}

/// Judges against `constraints` (a scenario's limits), naming `scenario`.
fn judge_in(
    problem: &SuspensionProblem,
    constraints: &[crate::problem::Constraint],
    scenario: Option<&str>,
    get: impl Fn(Metric) -> Option<f64>,
    tolerance: f64,
    with_objectives: bool,
) -> ModelVerdict {
    let mut violations = Vec::new();
    let mut not_checked = Vec::new();
    for c in constraints {
        match get(c.metric) {
            Some(value) => {
                let ratio = value / c.max;
                // NaN counts as broken.
                let holds = ratio - 1.0 <= tolerance;
                if !holds {
                    violations.push(Violation {
                        metric: c.metric.name(),
                        scenario: scenario.map(str::to_string),
                        value,
                        limit: c.max,
                        ratio,
                    });
                }
            }
            None => not_checked.push(c.metric.name()),
        }
    }
    let objectives = with_objectives.then(|| {
        Named(
            problem
                .objectives
                .iter()
                .map(|m| (m.name(), get(*m).unwrap_or(f64::NAN)))
                .collect(),
        )
    });
    ModelVerdict {
        feasible: violations.is_empty(),
        violations,
        objectives,
        tolerance: None,
        not_checked,
        error: None,
    }
}

/// The time-domain judgement of a simulation against `constraints` (a
/// scenario's, named `scenario`): the searched configuration's metrics
/// within the time domain's tolerance, or why it could not be simulated.
fn time_verdict(
    problem: &SuspensionProblem,
    constraints: &[crate::problem::Constraint],
    scenario: Option<&str>,
    t: &TimeDomainCheck,
) -> ModelVerdict {
    match t {
        TimeDomainCheck::Simulated {
            traditional, hvrs, ..
        } => {
            let sim = match problem.configuration {
                Configuration::Hvrs => hvrs,
                Configuration::Traditional => traditional,
            };
            ModelVerdict {
                tolerance: Some(TIME_DOMAIN_TOLERANCE),
                ..judge_in(
                    problem,
                    constraints,
                    scenario,
                    |m| time_metric(sim, m),
                    TIME_DOMAIN_TOLERANCE,
                    true,
                )
            }
        }
        TimeDomainCheck::Failed { error } => ModelVerdict {
            feasible: false,
            violations: Vec::new(),
            objectives: None,
            tolerance: Some(TIME_DOMAIN_TOLERANCE),
            not_checked: Vec::new(),
            error: Some(scenario.map_or_else(|| error.clone(), |n| format!("{n}: {error}"))),
        },
    }
}

/// The time-domain metric measuring the same quantity, if the time domain
/// has one (`Metric::in_time_domain`, declared with the metric).
fn time_metric(m: &TimeMetrics, metric: Metric) -> Option<f64> {
    metric.in_time_domain().map(|t| t.get(m))
}

impl Verdict {
    /// Judges a result: its metrics in the study's model and the linear
    /// model, and its simulation when there is one.
    pub fn of(problem: &SuspensionProblem, e: &Evaluated, time: Option<&TimeDomainCheck>) -> Self {
        let linear: &Metrics = e.linear.as_ref().unwrap_or(&e.metrics);
        let time_domain = time.map(|t| time_verdict(problem, &problem.constraints, None, t));
        Self {
            model: judge(problem, |m| Some(m.get(&e.metrics)), FEASIBILITY_TOL, false),
            linear: judge(problem, |m| Some(m.get(linear)), FEASIBILITY_TOL, true),
            time_domain,
        }
    }

    /// Judges a result of a study with scenarios in each scenario (its own
    /// limits, its simulation `times[i]` when there is one): each scenario's
    /// verdict, and the result's, which holds where every scenario holds,
    /// lists every scenario's violations and gives the objectives aggregated
    /// over the scenarios in the linear model and the time domain.
    pub fn over_scenarios(
        problem: &SuspensionProblem,
        e: &Evaluated,
        times: &[Option<TimeDomainCheck>],
    ) -> (Self, Vec<Self>) {
        let each: Vec<Verdict> = problem
            .scenarios
            .iter()
            .zip(&e.scenarios)
            .enumerate()
            .map(|(i, (case, m))| {
                let time = times.get(i).and_then(Option::as_ref);
                Self::in_scenario(problem, case, m, time)
            })
            .collect();
        let model = combined(problem, &each, &|v| Some(&v.model), false);
        let linear = combined(problem, &each, &|v| Some(&v.linear), true);
        let time_domain = combined(problem, &each, &|v| v.time_domain.as_ref(), true);
        let fallback = || judge(problem, |k| Some(k.get(&e.metrics)), FEASIBILITY_TOL, false);
        (
            Verdict {
                model: model.unwrap_or_else(fallback),
                linear: linear.unwrap_or_else(fallback),
                time_domain,
            },
            each,
        )
    }

    /// One scenario's verdict: its metrics `m` against its own limits.
    fn in_scenario(
        problem: &SuspensionProblem,
        case: &Case,
        m: &CaseMetrics,
        time: Option<&TimeDomainCheck>,
    ) -> Self {
        let name = Some(case.name.as_str());
        let linear = m.linear.as_ref().unwrap_or(&m.metrics);
        let judged = |metrics: &Metrics| {
            judge_in(
                problem,
                &case.constraints,
                name,
                |k| Some(k.get(metrics)),
                FEASIBILITY_TOL,
                true,
            )
        };
        Verdict {
            model: judged(&m.metrics),
            linear: judged(linear),
            time_domain: time.map(|t| time_verdict(problem, &case.constraints, name, t)),
        }
    }

    /// The verdict in one model.
    pub fn get(&self, kind: ModelKind) -> Option<&ModelVerdict> {
        match kind {
            ModelKind::Model => Some(&self.model),
            ModelKind::Linear => Some(&self.linear),
            ModelKind::TimeDomain => self.time_domain.as_ref(),
        }
    }

    /// One line per model: `"<what>, linear model: breaks dyn_load_rms (1.557 × its limit)"`.
    pub fn lines(&self, what: &str) -> String {
        let mut s = String::new();
        for kind in [ModelKind::Model, ModelKind::Linear, ModelKind::TimeDomain] {
            let Some(v) = self.get(kind) else { continue };
            s.push_str(&format!("{what}, {}: ", kind.words()));
            if let Some(e) = &v.error {
                s.push_str(&format!("not judged ({e})"));
            } else if v.feasible {
                s.push_str("holds every constraint");
            } else {
                let broken: Vec<String> = v
                    .violations
                    .iter()
                    .map(|x| match &x.scenario {
                        Some(n) => format!("{} {:.3} × its limit ({n})", x.metric, x.ratio),
                        None => format!("{} {:.3} × its limit", x.metric, x.ratio),
                    })
                    .collect();
                s.push_str(&format!("breaks {}", broken.join(", ")));
            }
            if let Some(o) = &v.objectives {
                let vals: Vec<String> =
                    o.0.iter()
                        .map(|(n, x)| format!("{n} {}", sig(*x, 5)))
                        .collect();
                s.push_str(&format!(" ({})", vals.join(", ")));
            }
            s.push('\n');
        }
        s
    }

    /// Feasible in the linear model and (when simulated) in the time domain.
    pub fn holds_physically(&self) -> bool {
        self.linear.feasible && self.time_domain.as_ref().is_none_or(|t| t.feasible)
    }
}

/// The verdict in one model over every scenario's (`get` picks the model;
/// None when no scenario was judged in it): it holds where every scenario was
/// judged and holds, lists every scenario's violations and errors, and gives
/// the objectives aggregated over the scenarios when `objectives`.
fn combined(
    p: &SuspensionProblem,
    each: &[Verdict],
    get: &dyn Fn(&Verdict) -> Option<&ModelVerdict>,
    objectives: bool,
) -> Option<ModelVerdict> {
    let parts: Vec<&ModelVerdict> = each.iter().filter_map(get).collect();
    let first = parts.first()?;
    let errors: Vec<String> = parts.iter().filter_map(|v| v.error.clone()).collect();
    let mut not_checked: Vec<&'static str> = Vec::new();
    for n in parts.iter().flat_map(|v| &v.not_checked) {
        if !not_checked.contains(n) {
            not_checked.push(n);
        }
    }
    let aggregated = |j: usize, a| {
        let value = |i: usize| {
            get(&each[i])
                .and_then(|v| v.objectives.as_ref())
                .map_or(f64::NAN, |o| o.0[j].1)
        };
        p.aggregated(a, value)
    };
    Some(ModelVerdict {
        feasible: parts.len() == each.len() && parts.iter().all(|v| v.feasible),
        violations: parts.iter().flat_map(|v| v.violations.clone()).collect(),
        objectives: objectives.then(|| {
            Named(
                p.objectives
                    .iter()
                    .zip(&p.aggregate)
                    .enumerate()
                    .map(|(j, (m, a))| (m.name(), aggregated(j, *a)))
                    .collect(),
            )
        }),
        tolerance: first.tolerance,
        not_checked,
        error: (!errors.is_empty()).then(|| errors.join("; ")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Needs;
    use crate::problem::{Aggregate, Constraint, Evaluator, Variable};
    use suspension::{Design, FrequencyModel};

    fn problem(constraints: Vec<Constraint>, scenarios: Vec<Case>) -> SuspensionProblem {
        SuspensionProblem {
            variables: [Variable::Fixed(1.0); 5],
            objectives: vec![Metric::PowerDamper],
            constraints,
            feasible_in: vec![ModelKind::Model],
            configuration: Configuration::Hvrs,
            evaluator: Evaluator::Band(FrequencyModel::paper().unwrap()),
            needs: Needs::ALL,
            aggregate: vec![Aggregate::Worst],
            scenarios,
        }
    }

    fn limit(metric: Metric, max: f64) -> Constraint {
        Constraint { metric, max }
    }

    fn metrics(power_damper: f64, accel_rms: f64) -> Metrics {
        Metrics {
            power_damper,
            accel_rms,
            ..Metrics::default()
        }
    }

    fn evaluated(m: Metrics, linear: Metrics, scenarios: Vec<CaseMetrics>) -> Evaluated {
        Evaluated {
            design: Design::paper(),
            metrics: m,
            linear: Some(linear),
            scenarios,
        }
    }

    #[test]
    fn a_constraint_holds_to_the_feasibility_tolerance_and_nan_breaks_it() {
        let p = problem(vec![limit(Metric::AccelRms, 2.0)], Vec::new());
        let within = 2.0 * (1.0 + 0.5 * FEASIBILITY_TOL);
        let v = Verdict::of(
            &p,
            &evaluated(metrics(1.0, within), metrics(1.0, 2.2), vec![]),
            None,
        );
        assert!(v.model.feasible, "{v:?}");
        // The linear model's value is its own: 10 % over.
        assert!(!v.linear.feasible);
        let x = &v.linear.violations[0];
        assert_eq!((x.metric, x.value, x.limit), ("accel_rms", 2.2, 2.0));
        assert!((x.ratio - 1.1).abs() < 1e-15);
        // The linear model gives the objectives; the study model's are the result's own.
        assert_eq!(v.model.objectives, None);
        assert_eq!(
            v.linear.objectives,
            Some(Named(vec![("power_damper", 1.0)]))
        );
        assert!(!v.holds_physically());
        let nan = Verdict::of(
            &p,
            &evaluated(metrics(1.0, f64::NAN), metrics(1.0, 1.0), vec![]),
            None,
        );
        assert!(!nan.model.feasible, "NaN counts as broken");
        assert!(nan.linear.feasible && nan.holds_physically());
    }

    fn simulated(power_damper: f64, accel_rms: f64) -> TimeDomainCheck {
        let hvrs = TimeMetrics {
            power_damper,
            accel_rms,
            ..TimeMetrics::default()
        };
        TimeDomainCheck::Simulated {
            traditional: TimeMetrics::default(),
            hvrs,
            dt_s: 1e-3,
            rk4_substeps: 1,
            duration_s: 10.0,
            warnings: Vec::new(),
        }
    }

    #[test]
    fn the_time_domain_judges_within_its_tolerance_and_only_what_it_measures() {
        let p = problem(
            vec![limit(Metric::AccelRms, 2.0), limit(Metric::AccelAvg, 1.0)],
            Vec::new(),
        );
        let e = evaluated(metrics(1.0, 1.0), metrics(1.0, 1.0), vec![]);
        let near = simulated(3.0, 2.0 * (1.0 + 0.5 * TIME_DOMAIN_TOLERANCE));
        let t = Verdict::of(&p, &e, Some(&near)).time_domain.unwrap();
        assert!(t.feasible, "{t:?}");
        assert_eq!(t.tolerance, Some(TIME_DOMAIN_TOLERANCE));
        // The average amplitude has no time-domain counterpart: named, not judged.
        assert_eq!(t.not_checked, vec!["accel_avg"]);
        // The searched configuration's (the HVRS's) simulated objective.
        assert_eq!(t.objectives, Some(Named(vec![("power_damper", 3.0)])));
        let over = simulated(3.0, 2.0 * (1.0 + 2.0 * TIME_DOMAIN_TOLERANCE));
        assert!(
            !Verdict::of(&p, &e, Some(&over))
                .time_domain
                .unwrap()
                .feasible
        );
        let failed = TimeDomainCheck::Failed {
            error: "unstable".into(),
        };
        let f = Verdict::of(&p, &e, Some(&failed)).time_domain.unwrap();
        assert!(!f.feasible && f.error.as_deref() == Some("unstable"));
    }

    #[test]
    fn over_scenarios_a_result_holds_where_every_scenario_holds() {
        let case = |name: &str, max: f64| Case {
            name: name.into(),
            evaluator: Evaluator::Band(FrequencyModel::paper().unwrap()),
            constraints: vec![limit(Metric::AccelRms, max)],
            weight: 1.0,
        };
        let p = problem(
            vec![limit(Metric::AccelRms, 2.0)],
            vec![case("nominal", 2.0), case("laden", 1.5)],
        );
        let each = |power, accel| CaseMetrics {
            metrics: metrics(power, accel),
            linear: Some(metrics(power, accel)),
        };
        let e = evaluated(
            metrics(5.0, 1.8),
            metrics(5.0, 1.8),
            vec![each(4.0, 1.8), each(5.0, 1.6)],
        );
        let (whole, per) = Verdict::over_scenarios(&p, &e, &[None, None]);
        assert!(per[0].linear.feasible && !per[1].linear.feasible);
        assert!(!whole.linear.feasible);
        let x = &whole.linear.violations[0];
        assert_eq!(
            (x.metric, x.scenario.as_deref()),
            ("accel_rms", Some("laden"))
        );
        // The objective is aggregated as the study asks: the worst, 5 W.
        assert_eq!(
            whole.linear.objectives,
            Some(Named(vec![("power_damper", 5.0)]))
        );
        // A time domain judged in one scenario only does not hold for the result.
        let (whole, _) = Verdict::over_scenarios(&p, &e, &[Some(simulated(4.0, 1.0)), None]);
        let t = whole.time_domain.unwrap();
        assert!(!t.feasible && t.violations.is_empty(), "{t:?}");
    }
}

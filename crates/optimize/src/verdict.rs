//! Verdicts: every search result judged against the study's constraints in
//! each model, the study's own (with its blend: the paper's method), the
//! unblended linear model and the time-domain simulation, with the objective
//! values each model gives. A result that holds only under the blend says so
//! here, in the summary, the CSV and the front figure.

use crate::named::Named;
use crate::problem::{Configuration, Evaluated, ModelKind, SuspensionProblem};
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

/// A [`Violation`] as a result spells it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViolationRead {
    metric: String,
    #[serde(default)]
    scenario: Option<String>,
    value: f64,
    limit: f64,
    ratio: f64,
}

impl TryFrom<ViolationRead> for Violation {
    type Error = String;
    fn try_from(v: ViolationRead) -> Result<Self, String> {
        Ok(Self {
            metric: crate::named::known_metric(&v.metric)?,
            scenario: v.scenario,
            value: v.value,
            limit: v.limit,
            ratio: v.ratio,
        })
    }
}

/// A [`ModelVerdict`] as a result spells it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelVerdictRead {
    feasible: bool,
    violations: Vec<Violation>,
    #[serde(default)]
    objectives: Option<Named>,
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    not_checked: Vec<String>,
    #[serde(default)]
    error: Option<String>,
}

impl TryFrom<ModelVerdictRead> for ModelVerdict {
    type Error = String;
    fn try_from(v: ModelVerdictRead) -> Result<Self, String> {
        Ok(Self {
            feasible: v.feasible,
            violations: v.violations,
            objectives: v.objectives,
            tolerance: v.tolerance,
            not_checked: v
                .not_checked
                .iter()
                .map(|m| crate::named::known_metric(m))
                .collect::<Result<_, _>>()?,
            error: v.error,
        })
    }
}

impl<'de> Deserialize<'de> for Violation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Self::try_from(ViolationRead::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl<'de> Deserialize<'de> for ModelVerdict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Self::try_from(ModelVerdictRead::deserialize(d)?).map_err(serde::de::Error::custom)
    }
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
        let p = problem;
        let each: Vec<Verdict> = p
            .scenarios
            .iter()
            .zip(&e.scenarios)
            .enumerate()
            .map(|(i, (case, m))| {
                let name = Some(case.name.as_str());
                let linear = m.linear.as_ref().unwrap_or(&m.metrics);
                let time_domain = times
                    .get(i)
                    .and_then(Option::as_ref)
                    .map(|t| time_verdict(problem, &case.constraints, name, t));
                Verdict {
                    model: judge_in(
                        problem,
                        &case.constraints,
                        name,
                        |k| Some(k.get(&m.metrics)),
                        FEASIBILITY_TOL,
                        true,
                    ),
                    linear: judge_in(
                        problem,
                        &case.constraints,
                        name,
                        |k| Some(k.get(linear)),
                        FEASIBILITY_TOL,
                        true,
                    ),
                    time_domain,
                }
            })
            .collect();
        let combine = |get: &dyn Fn(&Verdict) -> Option<&ModelVerdict>, objectives: bool| {
            let parts: Vec<&ModelVerdict> = each.iter().filter_map(get).collect();
            (!parts.is_empty()).then(|| {
                let errors: Vec<String> = parts.iter().filter_map(|v| v.error.clone()).collect();
                let mut not_checked: Vec<&'static str> = Vec::new();
                for v in &parts {
                    for n in &v.not_checked {
                        if !not_checked.contains(n) {
                            not_checked.push(n);
                        }
                    }
                }
                ModelVerdict {
                    feasible: parts.len() == each.len() && parts.iter().all(|v| v.feasible),
                    violations: parts.iter().flat_map(|v| v.violations.clone()).collect(),
                    objectives: objectives.then(|| {
                        Named(
                            p.objectives
                                .iter()
                                .zip(&p.aggregate)
                                .enumerate()
                                .map(|(j, (m, a))| {
                                    let value = |i: usize| {
                                        get(&each[i])
                                            .and_then(|v| v.objectives.as_ref())
                                            .map_or(f64::NAN, |o| o.0[j].1)
                                    };
                                    (m.name(), p.aggregated(*a, value))
                                })
                                .collect(),
                        )
                    }),
                    tolerance: parts[0].tolerance,
                    not_checked,
                    error: (!errors.is_empty()).then(|| errors.join("; ")),
                }
            })
        };
        let model = combine(&|v| Some(&v.model), false);
        let linear = combine(&|v| Some(&v.linear), true);
        let time_domain = combine(&|v| v.time_domain.as_ref(), true);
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

    /// The verdict in one model.
    pub fn get(&self, kind: ModelKind) -> Option<&ModelVerdict> {
        match kind {
            ModelKind::Model => Some(&self.model),
            ModelKind::Linear => Some(&self.linear),
            ModelKind::TimeDomain => self.time_domain.as_ref(),
        }
    }

    /// One line per model: "<what>, linear model: breaks dyn_load_rms (1.557 × its limit)".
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

/// The worst violation over a set of results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// Metric name.
    pub metric: &'static str,
    /// value / limit.
    pub ratio: f64,
}

/// How many results hold in one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelCount {
    /// Results that hold every constraint.
    pub feasible: usize,
    /// Results judged.
    pub points: usize,
    /// The largest ratio of a broken constraint to its limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub worst: Option<Worst>,
    /// Results the model could not judge (failed simulations).
    #[serde(skip_serializing_if = "is_zero")]
    pub unchecked: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Counts per model over a set of results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdicts {
    /// The study's own model.
    pub model: ModelCount,
    /// The linear model.
    pub linear: ModelCount,
    /// The time domain (when verification is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<ModelCount>,
    /// Results that break a constraint in the linear model or the time
    /// domain ([`Verdict::holds_physically`] false).
    #[serde(skip)]
    pub fails_physically: usize,
}

fn count<'a>(verdicts: impl Iterator<Item = &'a ModelVerdict>) -> ModelCount {
    let mut c = ModelCount {
        feasible: 0,
        points: 0,
        worst: None,
        unchecked: 0,
    };
    for v in verdicts {
        c.points += 1;
        c.feasible += usize::from(v.feasible);
        c.unchecked += usize::from(v.error.is_some());
        for x in &v.violations {
            if c.worst.as_ref().is_none_or(|w| x.ratio > w.ratio) {
                c.worst = Some(Worst {
                    metric: x.metric,
                    ratio: x.ratio,
                });
            }
        }
    }
    c
}

impl Verdicts {
    /// Counts the verdicts of a set of results.
    pub fn of(verdicts: &[Verdict]) -> Self {
        let simulated = verdicts.iter().any(|v| v.time_domain.is_some());
        Self {
            model: count(verdicts.iter().map(|v| &v.model)),
            linear: count(verdicts.iter().map(|v| &v.linear)),
            time_domain: simulated
                .then(|| count(verdicts.iter().filter_map(|v| v.time_domain.as_ref()))),
            fails_physically: verdicts.iter().filter(|v| !v.holds_physically()).count(),
        }
    }

    /// One line per model, and a plain warning when results fail physically
    /// (`blended`: the study's model is the paper's P(H) blend, not the
    /// linear model).
    pub fn summary(&self, what: &str, blended: bool) -> String {
        let mut s = String::new();
        let mut line = |kind: ModelKind, c: &ModelCount| {
            s.push_str(&format!(
                "{}: {} of {} {what} hold every constraint",
                kind.words(),
                c.feasible,
                c.points
            ));
            if let Some(w) = &c.worst {
                s.push_str(&format!(" (worst {} {:.3} × its limit)", w.metric, w.ratio));
            }
            if c.unchecked > 0 {
                s.push_str(&format!(", {} could not be simulated", c.unchecked));
            }
            s.push('\n');
        };
        line(ModelKind::Model, &self.model);
        line(ModelKind::Linear, &self.linear);
        if let Some(t) = &self.time_domain {
            line(ModelKind::TimeDomain, t);
        }
        let (failing, of) = (self.fails_physically, self.linear.points);
        if failing > 0 {
            let (who, verb, they) = match (failing, of) {
                (1, 1) => ("the only one of the".to_string(), "breaks", "it holds"),
                (f, n) if f == n => (format!("all {n}"), "break", "they hold"),
                (1, n) => (format!("1 of {n}"), "breaks", "it holds"),
                (f, n) => (format!("{f} of {n}"), "break", "they hold"),
            };
            // Where they hold, when every one holds in the study's model.
            let held = if self.model.feasible < self.model.points {
                String::new()
            } else if blended {
                format!(": {they} only in the study's model (the paper's P(H) blend)")
            } else {
                format!(": {they} in the linear model, not in the time domain")
            };
            s.push_str(&format!(
                "warning: {who} {what} {verb} the constraints physically{held}\n"
            ));
        }
        s
    }
}

/// `v` with `digits` significant digits, without exponent for everyday
/// magnitudes.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..=6).contains(&magnitude) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// One line per objective: its range over the results in each model, so
/// the user sees what the blend promised beside what the physics gives.
pub fn objective_ranges<'a>(
    problem: &SuspensionProblem,
    results: impl Iterator<Item = (&'a Named, &'a Verdict)>,
) -> String {
    let results: Vec<(&Named, &Verdict)> = results.collect();
    if results.is_empty() {
        return String::new();
    }
    let range = |vals: Vec<f64>| -> Option<String> {
        let vals: Vec<f64> = vals.into_iter().filter(|v| v.is_finite()).collect();
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo <= hi).then(|| format!("{}–{}", sig(lo, 5), sig(hi, 5)))
    };
    let mut s = String::new();
    for (j, m) in problem.objectives.iter().enumerate() {
        let model = range(results.iter().map(|(o, _)| o.0[j].1).collect());
        let of = |kind: ModelKind| {
            range(
                results
                    .iter()
                    .filter_map(|(_, v)| v.get(kind)?.objectives.as_ref().map(|o| o.0[j].1))
                    .collect(),
            )
        };
        s.push_str(&format!(
            "{} ({}): study model {}",
            m.name(),
            crate::report::unit_words(m.unit()),
            model.unwrap_or_default()
        ));
        if problem.has_separate_linear_model()
            && let Some(r) = of(ModelKind::Linear)
        {
            s.push_str(&format!(", linear model {r}"));
        }
        if let Some(r) = of(ModelKind::TimeDomain) {
            s.push_str(&format!(", time domain {r}"));
        }
        s.push('\n');
    }
    if problem.has_separate_linear_model() {
        s.push_str(
            "note: the study model applies the paper's P(H) blend of two systems' magnitudes; the linear model and the time domain are the physical figures (docs/model.md)\n",
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verdict() -> Verdict {
        let broken = ModelVerdict {
            feasible: false,
            violations: vec![Violation {
                metric: "dyn_load_rms",
                scenario: Some("laden".into()),
                value: 1280.0,
                limit: 1000.0,
                ratio: 1.28,
            }],
            objectives: Some(Named(vec![("power_total", 3057.2), ("accel_rms", 2.86)])),
            tolerance: Some(0.05),
            not_checked: vec!["accel_avg"],
            error: None,
        };
        Verdict {
            model: ModelVerdict {
                feasible: true,
                violations: Vec::new(),
                objectives: None,
                tolerance: None,
                not_checked: Vec::new(),
                error: None,
            },
            linear: broken.clone(),
            time_domain: Some(ModelVerdict {
                error: Some("interrupted".into()),
                ..broken
            }),
        }
    }

    #[test]
    fn a_verdict_reads_back_as_it_was_written() {
        let v = verdict();
        let text = serde_json::to_string(&v).unwrap();
        let back: Verdict = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v);
        // And its counts are the counts of the verdict written.
        assert_eq!(Verdicts::of(&[back]), Verdicts::of(&[v]));
    }

    #[test]
    fn an_unknown_metric_or_field_is_refused() {
        let text = serde_json::to_string(&verdict()).unwrap();
        for bad in [
            text.replace("\"dyn_load_rms\"", "\"dyn_load_rmss\""),
            text.replace("\"accel_avg\"", "\"accel_avgg\""),
            text.replace("\"power_total\"", "\"power_totall\""),
            text.replace("\"ratio\"", "\"ratios\""),
        ] {
            let e = serde_json::from_str::<Verdict>(&bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains("unknown"), "{e}");
        }
    }
}

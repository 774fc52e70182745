//! A problem with scenarios: each design evaluated in every scenario, the
//! objectives aggregated over them (the worst, or a weighted mean), the
//! constraints held in each with its own limits.

use super::{Constraint, Evaluated, Evaluator, ModelKind, SuspensionProblem};
use suspension::{Design, Metric, Metrics, ModelError};

/// How an objective is taken over the scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The largest value over the scenarios (every objective is minimised).
    Worst,
    /// The weighted mean Σ wᵢvᵢ / Σ wᵢ.
    Mean,
}

/// One scenario of a robust problem: its model (the vehicle driven and the
/// road; the hardware designed on the nominal vehicle) and its constraint
/// limits (relative ones taken on the traditional car of this scenario).
#[derive(Debug, Clone)]
pub struct Case {
    /// The scenario's name.
    pub name: String,
    /// How its metrics are computed.
    pub evaluator: Evaluator,
    /// The constraints with this scenario's limits, in the problem's order.
    pub constraints: Vec<Constraint>,
    /// Weight in a mean (–).
    pub weight: f64,
}

/// A scenario's metrics at one design.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseMetrics {
    /// Every metric in the study's model.
    pub metrics: Metrics,
    /// The unblended linear model's (band evaluator only).
    pub linear: Option<Metrics>,
}

impl SuspensionProblem {
    /// [`SuspensionProblem::evaluate_design`] with scenarios: every
    /// scenario's metrics, the objectives aggregated, the constraint rows in
    /// each scenario, and each metric's worst value over them.
    pub(super) fn evaluate_in_scenarios(
        &self,
        design: &Design,
        needs: super::Needs,
    ) -> Result<(Vec<f64>, Vec<f64>, Evaluated), ModelError> {
        let cases = self
            .scenarios
            .iter()
            .map(|c| {
                let (metrics, linear) = self.metrics_in(&c.evaluator, design, needs)?;
                Ok(CaseMetrics { metrics, linear })
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        let objectives = self
            .objectives
            .iter()
            .zip(&self.aggregate)
            .map(|(m, a)| self.aggregated(*a, |i| m.get(&cases[i].metrics)))
            .collect();
        let constraints = self
            .constraint_rows()
            .map(|r| {
                let c = &cases[r.case.unwrap_or(0)];
                let src = match r.model {
                    ModelKind::Linear => c.linear.as_ref().unwrap_or(&c.metrics),
                    _ => &c.metrics,
                };
                r.constraint.metric.get(src) / r.constraint.max - 1.0
            })
            .collect();
        let worst = |get: &dyn Fn(&CaseMetrics) -> Option<Metrics>| -> Option<Metrics> {
            let all: Vec<Metrics> = cases.iter().filter_map(get).collect();
            (all.len() == cases.len()).then(|| worst_of(&all))
        };
        let metrics = worst(&|c| Some(c.metrics)).unwrap_or(cases[0].metrics);
        let linear = worst(&|c| c.linear);
        Ok((
            objectives,
            constraints,
            Evaluated {
                design: *design,
                metrics,
                linear,
                scenarios: cases,
            },
        ))
    }

    /// An objective's aggregate over the scenarios from each one's value.
    pub fn aggregated(&self, a: Aggregate, value: impl Fn(usize) -> f64) -> f64 {
        let n = self.scenarios.len();
        match a {
            Aggregate::Worst => (0..n).map(&value).fold(f64::NEG_INFINITY, |m, v| {
                // NaN wins: a scenario the model cannot judge is the worst.
                if v.is_nan() || m.is_nan() {
                    f64::NAN
                } else {
                    m.max(v)
                }
            }),
            Aggregate::Mean => {
                let total: f64 = self.scenarios.iter().map(|c| c.weight).sum();
                (0..n)
                    .map(|i| self.scenarios[i].weight * value(i))
                    .sum::<f64>()
                    / total
            }
        }
    }

    /// The scenario that sets an aggregated objective: the one with the
    /// largest value (for a mean, the one that raises it most).
    pub fn binding(&self, value: impl Fn(usize) -> f64) -> Option<usize> {
        (0..self.scenarios.len()).max_by(|&a, &b| value(a).total_cmp(&value(b)))
    }
}

/// Every metric's largest value over a set (NaN where any is NaN).
fn worst_of(all: &[Metrics]) -> Metrics {
    let mut out = all[0];
    for m in &all[1..] {
        for k in Metric::ALL {
            let (a, b) = (k.get(&out), k.get(m));
            k.set(
                &mut out,
                if a.is_nan() || b.is_nan() {
                    f64::NAN
                } else {
                    a.max(b)
                },
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::tests::problem;
    use suspension::FrequencyModel;

    fn case(name: &str, weight: f64, dyn_load_max: f64) -> Case {
        Case {
            name: name.into(),
            evaluator: Evaluator::Band(FrequencyModel::paper().unwrap()),
            constraints: vec![
                Constraint {
                    metric: Metric::DynLoadRms,
                    max: dyn_load_max,
                },
                Constraint {
                    metric: Metric::DeflectionRms,
                    max: 0.01,
                },
            ],
            weight,
        }
    }

    #[test]
    fn the_worst_lets_nan_win_and_the_mean_is_weighted() {
        let p = problem(
            vec![ModelKind::Model],
            vec![case("a", 1.0, 0.5), case("b", 3.0, 0.4)],
        );
        let values = [2.0, 6.0];
        assert_eq!(p.aggregated(Aggregate::Worst, |i| values[i]), 6.0);
        assert_eq!(p.aggregated(Aggregate::Mean, |i| values[i]), 5.0);
        let nan = [f64::NAN, 6.0];
        assert!(p.aggregated(Aggregate::Worst, |i| nan[i]).is_nan());
        assert_eq!(p.binding(|i| values[i]), Some(1));
        let a = Metrics {
            power_damper: 1.0,
            accel_rms: f64::NAN,
            ..Metrics::default()
        };
        let b = Metrics {
            power_damper: 3.0,
            accel_rms: 1.0,
            ..Metrics::default()
        };
        let w = worst_of(&[a, b]);
        assert_eq!(w.power_damper, 3.0);
        assert!(w.accel_rms.is_nan());
    }

    #[test]
    fn each_scenario_holds_its_own_limits_scenarios_outermost() {
        let p = problem(
            vec![ModelKind::Model, ModelKind::Linear],
            vec![case("a", 1.0, 0.5), case("b", 3.0, 0.4)],
        );
        let rows: Vec<(Option<usize>, ModelKind, f64)> = p
            .constraint_rows()
            .map(|r| (r.case, r.model, r.constraint.max))
            .collect();
        use ModelKind::{Linear, Model};
        assert_eq!(
            rows,
            vec![
                (Some(0), Model, 0.5),
                (Some(0), Model, 0.01),
                (Some(0), Linear, 0.5),
                (Some(0), Linear, 0.01),
                (Some(1), Model, 0.4),
                (Some(1), Model, 0.01),
                (Some(1), Linear, 0.4),
                (Some(1), Linear, 0.01),
            ]
        );
        let d = p.design(&[2.5, 0.3]).unwrap();
        let (objectives, constraints, e) = p.evaluate_design(&d, p.needs).unwrap();
        // Both scenarios drive the same car here: the mean of equal values
        // is that value, and scenario b's rows differ by its limit only.
        let m = &e.scenarios[0].metrics;
        assert_eq!(objectives, vec![m.power_damper, m.accel_rms]);
        assert_eq!(constraints[0], m.dyn_load_rms / 0.5 - 1.0);
        assert_eq!(constraints[4], m.dyn_load_rms / 0.4 - 1.0);
        assert_eq!(e.metrics, *m);
    }
}

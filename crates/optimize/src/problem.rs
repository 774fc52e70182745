//! The suspension as a [`pareto_search::Problem`](pareto_search::Problem): the five
//! design variables (each a range to search or a fixed value), objectives and
//! constraints by metric name, evaluated by the frequency-domain model.

pub use suspension::frequency::fast::Needs;
use suspension::lyapunov::exact_metrics;
use suspension::{Design, FrequencyModel, Metric, Metrics, ModelError, Network, Road, Vehicle};

/// The design variables, in this order everywhere.
pub const VARIABLES: [&str; 5] = ["delta", "chi", "varsigma", "u_h", "xi"];

/// One design variable: a range to search or a fixed value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Variable {
    /// Searched within [lower, upper].
    Range(f64, f64),
    /// Held at this value.
    Fixed(f64),
}

/// Which suspension the metrics describe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Configuration {
    /// The HVRS 3-DOF suspension (under the study's blend).
    Hvrs,
    /// The traditional 2-DOF suspension (only ξ matters).
    Traditional,
}

/// How the metrics are computed.
// One per scenario, few per study: boxing the model would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Evaluator {
    /// Band metrics on a grid (the paper's method, with its blend).
    Band(FrequencyModel),
    /// Exact infinite-band white-noise metrics (Lyapunov); averages undefined.
    Exact {
        /// The vehicle driven.
        vehicle: Vehicle,
        /// The vehicle the hardware is designed on.
        design_vehicle: Vehicle,
        /// The road (its white velocity PSD).
        road: Road,
    },
}

impl Evaluator {
    /// "band" or "exact", as in study files.
    pub fn name(&self) -> &'static str {
        match self {
            Evaluator::Band(_) => "band",
            Evaluator::Exact { .. } => "exact",
        }
    }
}

/// A constraint `metric ≤ max` (absolute, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// The constrained metric.
    pub metric: Metric,
    /// Its upper limit, SI.
    pub max: f64,
}

/// A model in which results are judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The study's own model (with its blend): the paper's method.
    Model,
    /// The unblended linear frequency-domain model: the physical one.
    Linear,
    /// The time-domain simulation of the verification.
    TimeDomain,
}

impl ModelKind {
    /// The name in study files and results.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Model => "model",
            ModelKind::Linear => "linear",
            ModelKind::TimeDomain => "time_domain",
        }
    }

    /// How the summary calls it.
    pub fn words(self) -> &'static str {
        match self {
            ModelKind::Model => "study model",
            ModelKind::Linear => "linear model",
            ModelKind::TimeDomain => "time domain",
        }
    }
}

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

/// One row of the constraint vector.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// The scenario (index into [`SuspensionProblem::scenarios`]), none
    /// without scenarios.
    pub case: Option<usize>,
    /// The model it is held in.
    pub model: ModelKind,
    /// The constraint, with that scenario's limit.
    pub constraint: &'a Constraint,
}

/// The suspension design problem.
#[derive(Debug, Clone)]
pub struct SuspensionProblem {
    /// The five variables, in [`VARIABLES`] order.
    pub variables: [Variable; 5],
    /// Objectives, minimised.
    pub objectives: Vec<Metric>,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// The models every constraint is held in during the search (the study
    /// model, the linear model, or both; the linear model only where it
    /// differs from the study's).
    pub feasible_in: Vec<ModelKind>,
    /// Which suspension.
    pub configuration: Configuration,
    /// How to compute metrics.
    pub evaluator: Evaluator,
    /// What the search computes per design: the average amplitudes only
    /// when an objective or constraint is one (results re-evaluate their
    /// points with everything, [`SuspensionProblem::evaluated`]).
    pub needs: Needs,
    /// The scenarios a design is judged in; empty: the study's own vehicle
    /// and road alone (`evaluator`, `constraints`).
    pub scenarios: Vec<Case>,
    /// How each objective is taken over the scenarios.
    pub aggregate: Vec<Aggregate>,
}

/// What an evaluation keeps besides objectives and constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// The design.
    pub design: Design,
    /// Every metric of the configuration under the study's model.
    pub metrics: Metrics,
    /// The unblended linear model's metrics (band evaluator only).
    pub linear: Option<Metrics>,
    /// With scenarios, each one's metrics (then `metrics` and `linear` hold
    /// every metric's worst value over them, the objectives their aggregate).
    pub scenarios: Vec<CaseMetrics>,
}

/// A point of the suspension problem.
pub type Point = pareto_search::Point<Evaluated>;

impl SuspensionProblem {
    /// Indices (into [`VARIABLES`]) of the free variables.
    pub fn free(&self) -> Vec<usize> {
        (0..5)
            .filter(|&i| matches!(self.variables[i], Variable::Range(..)))
            .collect()
    }

    /// Number of free variables.
    pub fn dim(&self) -> usize {
        self.free().len()
    }

    /// The free variables' values of a design, in order (for
    /// [`pareto_search::Space::scaled`]).
    pub fn free_values(&self, d: &Design) -> Vec<f64> {
        let v = [d.delta(), d.chi(), d.varsigma(), d.u_h(), d.xi()];
        self.free().into_iter().map(|i| v[i]).collect()
    }

    /// The design at the free variables' physical values `x`.
    pub fn design(&self, x: &[f64]) -> Result<Design, ModelError> {
        let mut k = 0;
        let mut v = [0.0; 5];
        for (i, var) in self.variables.iter().enumerate() {
            v[i] = match *var {
                Variable::Fixed(f) => f,
                Variable::Range(..) => {
                    k += 1;
                    x[k - 1]
                }
            };
        }
        Design::new(v[0], v[1], v[2], v[3], v[4])
    }

    /// The metrics a search needs to decide, from what is on the
    /// problem's [`Needs`].
    pub fn metrics(&self, d: &Design) -> Result<(Metrics, Option<Metrics>), ModelError> {
        self.metrics_with(d, self.needs)
    }

    /// Every metric of a point, for reporting it (the search may have left
    /// out the average amplitudes); the model's error when it cannot (the
    /// caller keeps the search's metrics and says so).
    pub fn evaluated(&self, e: &Evaluated) -> Result<Evaluated, ModelError> {
        if self.needs == Needs::ALL {
            return Ok(e.clone());
        }
        self.evaluate_design(&e.design, Needs::ALL)
            .map(|(_, _, full)| full)
    }

    /// [`SuspensionProblem::evaluated`] for each payload in place: those
    /// the model cannot evaluate again keep the search's metrics, and the
    /// warning says how many and why (none when every one was).
    pub fn evaluate_fully<'a>(
        &self,
        payloads: impl Iterator<Item = &'a mut Evaluated>,
    ) -> Option<String> {
        let (mut failed, mut first) = (0usize, None);
        for p in payloads {
            match self.evaluated(p) {
                Ok(full) => *p = full,
                Err(e) => {
                    failed += 1;
                    first.get_or_insert_with(|| e.to_string());
                }
            }
        }
        first.map(|e| {
            format!(
                "{failed} reported design(s) could not be evaluated again with every metric \
                 (the first: {e}): they carry the metrics the search computed, the average \
                 amplitudes missing (null)"
            )
        })
    }

    /// Objectives, constraint values and what to keep of a design, computing
    /// what `needs` asks: the study's model alone, or every scenario's.
    pub fn evaluate_design(
        &self,
        design: &Design,
        needs: Needs,
    ) -> Result<(Vec<f64>, Vec<f64>, Evaluated), ModelError> {
        if self.scenarios.is_empty() {
            let (metrics, linear) = self.metrics_with(design, needs)?;
            return Ok((
                self.objectives.iter().map(|m| m.get(&metrics)).collect(),
                self.constraint_values(&metrics, linear.as_ref()),
                Evaluated {
                    design: *design,
                    metrics,
                    linear,
                    scenarios: Vec::new(),
                },
            ));
        }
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

    /// The needs of a search of `configuration` with these objectives and
    /// constraints: the average amplitudes only when one is used, the
    /// traditional car's own sums only when it is the configuration searched
    /// (constraints relative to it use the stored reference).
    pub fn needs_for(
        configuration: Configuration,
        objectives: &[Metric],
        constraints: &[Constraint],
    ) -> Needs {
        let avg = objectives
            .iter()
            .chain(constraints.iter().map(|c| &c.metric))
            .any(|m| m.is_average());
        Needs {
            means: avg,
            blend: true,
            traditional: configuration == Configuration::Traditional,
        }
    }

    /// Every metric of a design for this problem's configuration and model,
    /// and the unblended model's (band evaluator), computing what `needs` asks.
    pub fn metrics_with(
        &self,
        d: &Design,
        needs: Needs,
    ) -> Result<(Metrics, Option<Metrics>), ModelError> {
        self.metrics_in(&self.evaluator, d, needs)
    }

    /// [`SuspensionProblem::metrics_with`] in one evaluator (a scenario's).
    pub fn metrics_in(
        &self,
        evaluator: &Evaluator,
        d: &Design,
        needs: Needs,
    ) -> Result<(Metrics, Option<Metrics>), ModelError> {
        match evaluator {
            Evaluator::Band(model) => {
                let m = model.evaluate_with(d, needs)?;
                Ok(match self.configuration {
                    Configuration::Hvrs => (m.hvrs, Some(m.hvrs_linear)),
                    Configuration::Traditional => (m.traditional, Some(m.traditional)),
                })
            }
            Evaluator::Exact {
                vehicle,
                design_vehicle,
                road,
            } => {
                let e = d.physical(design_vehicle);
                let net = match self.configuration {
                    Configuration::Hvrs => Network::hvrs(vehicle, &e),
                    Configuration::Traditional => Network::traditional(vehicle, e.cs),
                }?;
                Ok((exact_metrics(&net, road.velocity_psd())?, None))
            }
        }
    }

    /// The rows of the constraint vector: each constraint in each model of
    /// [`SuspensionProblem::feasible_in`], models outermost; with scenarios,
    /// all that in every scenario, scenarios outermost.
    pub fn constraint_rows(&self) -> impl Iterator<Item = Row<'_>> {
        let plain = self
            .scenarios
            .is_empty()
            .then_some((None, &self.constraints));
        let cases = self
            .scenarios
            .iter()
            .enumerate()
            .map(|(i, c)| (Some(i), &c.constraints));
        plain.into_iter().chain(cases).flat_map(move |(case, cs)| {
            self.feasible_in.iter().flat_map(move |&model| {
                cs.iter().map(move |constraint| Row {
                    case,
                    model,
                    constraint,
                })
            })
        })
    }

    /// The constraint values gᵢ = valueᵢ/maxᵢ − 1, row by row: the study
    /// model's metrics `m`, the linear model's `linear` (the study model's
    /// when there is no separate linear model).
    pub fn constraint_values(&self, m: &Metrics, linear: Option<&Metrics>) -> Vec<f64> {
        self.constraint_rows()
            .map(|r| {
                let src = match r.model {
                    ModelKind::Linear => linear.unwrap_or(m),
                    _ => m,
                };
                r.constraint.metric.get(src) / r.constraint.max - 1.0
            })
            .collect()
    }

    /// True when the linear model differs from the study's (a blend on the
    /// HVRS with the band spectrum).
    pub fn has_separate_linear_model(&self) -> bool {
        match &self.evaluator {
            Evaluator::Band(m) => {
                m.blend() != suspension::Blend::None && self.configuration == Configuration::Hvrs
            }
            Evaluator::Exact { .. } => false,
        }
    }
}

impl pareto_search::Problem for SuspensionProblem {
    type Payload = Evaluated;
    type Error = ModelError;

    fn bounds(&self) -> Vec<(f64, f64)> {
        self.variables
            .iter()
            .filter_map(|v| match *v {
                Variable::Range(lo, hi) => Some((lo, hi)),
                Variable::Fixed(_) => None,
            })
            .collect()
    }

    fn objectives(&self) -> usize {
        self.objectives.len()
    }

    fn evaluate(&self, x: &[f64]) -> Result<pareto_search::Evaluation<Evaluated>, ModelError> {
        let design = self.design(x)?;
        let (objectives, constraints, payload) = self.evaluate_design(&design, self.needs)?;
        Ok(pareto_search::Evaluation {
            objectives,
            constraints,
            payload,
        })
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

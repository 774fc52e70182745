//! The suspension as a [`pareto_search::Problem`]: the five
//! design variables (each a range to search or a fixed value), objectives and
//! constraints by metric name, evaluated by the frequency-domain model.

mod scenarios;

pub use scenarios::{Aggregate, Case, CaseMetrics};
pub use suspension::frequency::fast::Needs;
use suspension::lyapunov::exact_metrics_with;
use suspension::metrics::Measure;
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
        self.evaluate_in_scenarios(design, needs)
    }

    /// The needs of a search of `configuration` with these objectives and
    /// constraints: the average amplitudes and the comfort-weighted
    /// acceleration only when one is used, the
    /// traditional car's own sums only when it is the configuration searched
    /// (constraints relative to it use the stored reference).
    pub fn needs_for(
        configuration: Configuration,
        objectives: &[Metric],
        constraints: &[Constraint],
    ) -> Needs {
        let used = || {
            objectives
                .iter()
                .chain(constraints.iter().map(|c| &c.metric))
        };
        Needs {
            means: used().any(|m| m.is_average()),
            blend: true,
            traditional: configuration == Configuration::Traditional,
            comfort: used().any(|m| m.measure() == Measure::ComfortRms),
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
                Ok((
                    exact_metrics_with(&net, road.velocity_psd(), needs.comfort)?,
                    None,
                ))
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use pareto_search::Problem;

    /// A problem on the paper's band model, searching δ and u_h.
    pub(crate) fn problem(feasible_in: Vec<ModelKind>, scenarios: Vec<Case>) -> SuspensionProblem {
        let d = Design::paper();
        SuspensionProblem {
            variables: [
                Variable::Range(0.5, 5.0),
                Variable::Fixed(d.chi()),
                Variable::Fixed(d.varsigma()),
                Variable::Range(0.05, 0.5),
                Variable::Fixed(d.xi()),
            ],
            objectives: vec![Metric::PowerDamper, Metric::AccelRms],
            constraints: vec![
                Constraint {
                    metric: Metric::DynLoadRms,
                    max: 0.5,
                },
                Constraint {
                    metric: Metric::DeflectionRms,
                    max: 0.01,
                },
            ],
            feasible_in,
            configuration: Configuration::Hvrs,
            evaluator: Evaluator::Band(FrequencyModel::paper().unwrap()),
            needs: Needs::ALL,
            aggregate: vec![Aggregate::Worst, Aggregate::Mean],
            scenarios,
        }
    }

    #[test]
    fn the_free_variables_fill_the_design_in_order() {
        let p = problem(vec![ModelKind::Model], Vec::new());
        assert_eq!(p.free(), vec![0, 3]);
        assert_eq!(p.bounds(), vec![(0.5, 5.0), (0.05, 0.5)]);
        let d = p.design(&[2.5, 0.3]).unwrap();
        let paper = Design::paper();
        assert_eq!(
            [d.delta(), d.chi(), d.varsigma(), d.u_h(), d.xi()],
            [2.5, paper.chi(), paper.varsigma(), 0.3, paper.xi()]
        );
        assert_eq!(p.free_values(&d), vec![2.5, 0.3]);
        // A value the design refuses is the model's error, not a panic.
        assert!(p.design(&[-1.0, 0.3]).is_err());
    }

    #[test]
    fn the_engine_sees_the_configuration_searched_and_every_row() {
        let p = problem(vec![ModelKind::Model, ModelKind::Linear], Vec::new());
        let e = p.evaluate(&[2.5, 0.06]).unwrap();
        let d = p.design(&[2.5, 0.06]).unwrap();
        let m = FrequencyModel::paper().unwrap().evaluate(&d).unwrap();
        // A small u_h: the blend acts, so the two models differ.
        assert_ne!(m.hvrs.dyn_load_rms, m.hvrs_linear.dyn_load_rms);
        // The HVRS under the blend for the objectives and the study model's
        // rows, the unblended HVRS for the linear model's rows.
        assert_eq!(e.objectives, vec![m.hvrs.power_damper, m.hvrs.accel_rms]);
        assert_eq!(
            e.constraints,
            vec![
                m.hvrs.dyn_load_rms / 0.5 - 1.0,
                m.hvrs.deflection_rms / 0.01 - 1.0,
                m.hvrs_linear.dyn_load_rms / 0.5 - 1.0,
                m.hvrs_linear.deflection_rms / 0.01 - 1.0,
            ]
        );
        assert_eq!(e.payload.linear, Some(m.hvrs_linear));
        assert!(p.has_separate_linear_model());
        let t = SuspensionProblem {
            configuration: Configuration::Traditional,
            ..p
        };
        let e = t.evaluate(&[2.5, 0.06]).unwrap();
        assert_eq!(
            e.objectives,
            vec![m.traditional.power_damper, m.traditional.accel_rms]
        );
        assert!(!t.has_separate_linear_model());
    }

    #[test]
    fn averages_are_computed_only_when_a_study_uses_one() {
        let c = |metric| Constraint { metric, max: 1.0 };
        let needs = SuspensionProblem::needs_for(
            Configuration::Hvrs,
            &[Metric::PowerDamper],
            &[c(Metric::AccelRms)],
        );
        assert!(!needs.means && !needs.traditional);
        let needs = SuspensionProblem::needs_for(
            Configuration::Traditional,
            &[Metric::PowerDamper],
            &[c(Metric::DeflectionAvg)],
        );
        assert!(needs.means && needs.traditional);
    }
}

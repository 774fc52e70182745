//! The suspension as a [`search::Problem`](crate::search::Problem): the five
//! design variables (each a range to search or a fixed value), objectives and
//! constraints by metric name, evaluated by the frequency-domain model.

use crate::search;
pub use suspension::frequency::fast::Needs;
use suspension::{
    Design, FrequencyModel, Metric, Metrics, ModelError, Network, OutputKind, Road, Vehicle,
    WhiteNoiseResponse,
};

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
#[derive(Debug, Clone)]
pub enum Evaluator {
    /// Band metrics on a grid (the paper's method, with its blend).
    Band(FrequencyModel),
    /// Exact infinite-band white-noise metrics (Lyapunov); averages undefined.
    Exact {
        /// The vehicle.
        vehicle: Vehicle,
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
}

/// A point of the suspension problem.
pub type Point = search::Point<Evaluated>;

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
    /// [`search::Space::scaled`]).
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
    /// out the average amplitudes).
    pub fn evaluated(&self, e: &Evaluated) -> Evaluated {
        if self.needs == Needs::ALL {
            return e.clone();
        }
        match self.metrics_with(&e.design, Needs::ALL) {
            Ok((metrics, linear)) => Evaluated {
                design: e.design,
                metrics,
                linear,
            },
            Err(_) => e.clone(),
        }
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
        match &self.evaluator {
            Evaluator::Band(model) => {
                let m = model.evaluate_with(d, needs)?;
                Ok(match self.configuration {
                    Configuration::Hvrs => (m.hvrs, Some(m.hvrs_linear)),
                    Configuration::Traditional => (m.traditional, Some(m.traditional)),
                })
            }
            Evaluator::Exact { vehicle, road } => {
                let e = d.physical(vehicle);
                let net = match self.configuration {
                    Configuration::Hvrs => Network::hvrs(vehicle, &e),
                    Configuration::Traditional => Network::traditional(vehicle, e.cs),
                }?;
                Ok((exact_metrics(&net, road.velocity_psd())?, None))
            }
        }
    }

    /// The rows of the constraint vector: each constraint in each model of
    /// [`SuspensionProblem::feasible_in`], models outermost.
    pub fn constraint_rows(&self) -> impl Iterator<Item = (ModelKind, &Constraint)> {
        self.feasible_in
            .iter()
            .flat_map(move |&k| self.constraints.iter().map(move |c| (k, c)))
    }

    /// The constraint values gᵢ = valueᵢ/maxᵢ − 1, row by row: the study
    /// model's metrics `m`, the linear model's `linear` (the study model's
    /// when there is no separate linear model).
    pub fn constraint_values(&self, m: &Metrics, linear: Option<&Metrics>) -> Vec<f64> {
        self.constraint_rows()
            .map(|(k, c)| {
                let src = match k {
                    ModelKind::Linear => linear.unwrap_or(m),
                    _ => m,
                };
                c.metric.get(src) / c.max - 1.0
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

impl search::Problem for SuspensionProblem {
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

    fn evaluate(&self, x: &[f64]) -> Result<search::Evaluation<Evaluated>, ModelError> {
        let design = self.design(x)?;
        let (metrics, linear) = self.metrics(&design)?;
        Ok(search::Evaluation {
            objectives: self.objectives.iter().map(|m| m.get(&metrics)).collect(),
            constraints: self.constraint_values(&metrics, linear.as_ref()),
            payload: Evaluated {
                design,
                metrics,
                linear,
            },
        })
    }
}

/// Infinite-band white-noise metrics of a network (Lyapunov). Outputs with a
/// road-velocity feed-through (tyre load and power when cu > 0) are infinite;
/// the averages of |H| have no infinite-band meaning and are NaN.
pub fn exact_metrics(net: &Network, gv: f64) -> suspension::Result<Metrics> {
    let w = WhiteNoiseResponse::new(net, gv)?;
    let ms = |k: OutputKind| -> f64 {
        match net.output(k) {
            Ok(o) => w.mean_square(&o).unwrap_or(f64::INFINITY),
            Err(_) => 0.0,
        }
    };
    let power = |role: suspension::network::Role| -> f64 {
        net.dampers()
            .iter()
            .enumerate()
            .filter(|(_, l)| l.role == role)
            .map(|(i, _)| w.damper_power(i).unwrap_or(f64::INFINITY))
            .sum()
    };
    use suspension::network::Role;
    let (pd, pt, ph) = (
        power(Role::Suspension),
        power(Role::Tyre),
        power(Role::Hvrs),
    );
    Ok(Metrics {
        power_total: pd + pt + ph,
        power_damper: pd,
        power_tyre: pt,
        power_hvrs: ph,
        accel_rms: ms(OutputKind::SprungAcceleration).sqrt(),
        dyn_load_rms: ms(OutputKind::RelativeDynamicLoad).sqrt(),
        deflection_rms: ms(OutputKind::Deflection).sqrt(),
        accel_avg: f64::NAN,
        dyn_load_avg: f64::NAN,
        deflection_avg: f64::NAN,
        hvrs_stroke_rms: ms(OutputKind::HvrsDeformation).sqrt(),
    })
}

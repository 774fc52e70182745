//! The optimisation problem: free and fixed variables, objectives and
//! constraints as functions of a design, evaluated by the model. Counts its
//! evaluations (thread-safe), after argmin's problem wrappers.

use std::sync::atomic::{AtomicUsize, Ordering};
use suspension::{
    Design, FrequencyModel, Metric, Metrics, Network, OutputKind, Road, Vehicle, WhiteNoiseResponse,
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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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

/// A constraint `metric ≤ max` (absolute, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// The constrained metric.
    pub metric: Metric,
    /// Its upper limit, SI.
    pub max: f64,
}

/// The problem.
#[derive(Debug)]
pub struct Problem {
    /// The five variables.
    pub variables: [Variable; 5],
    /// Objectives, minimised.
    pub objectives: Vec<Metric>,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// Which suspension.
    pub configuration: Configuration,
    /// How to compute metrics.
    pub evaluator: Evaluator,
    evaluations: AtomicUsize,
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Scaled free variables in [0, 1].
    pub x: Vec<f64>,
    /// The design.
    pub design: Design,
    /// Objective values, SI.
    pub objectives: Vec<f64>,
    /// Constraint values gᵢ = valueᵢ/maxᵢ − 1 (feasible when ≤ 0).
    pub constraints: Vec<f64>,
    /// Every metric of the configuration under the study's model.
    pub metrics: Metrics,
    /// The unblended linear model's metrics (band evaluator only).
    pub linear: Option<Metrics>,
}

/// Tolerance on gᵢ for feasibility.
pub const FEASIBILITY_TOL: f64 = 1e-9;

impl Point {
    /// All constraints hold (to [`FEASIBILITY_TOL`]).
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(|g| *g <= FEASIBILITY_TOL)
    }
    /// Σ max(0, gᵢ).
    pub fn violation(&self) -> f64 {
        self.constraints.iter().map(|g| g.max(0.0)).sum()
    }
}

impl Problem {
    /// Builds a problem (the study parser has validated every part).
    pub fn new(
        variables: [Variable; 5],
        objectives: Vec<Metric>,
        constraints: Vec<Constraint>,
        configuration: Configuration,
        evaluator: Evaluator,
    ) -> Self {
        Self {
            variables,
            objectives,
            constraints,
            configuration,
            evaluator,
            evaluations: AtomicUsize::new(0),
        }
    }

    /// Indices of the free variables.
    pub fn free(&self) -> Vec<usize> {
        (0..5)
            .filter(|&i| matches!(self.variables[i], Variable::Range(..)))
            .collect()
    }

    /// Number of free variables.
    pub fn dim(&self) -> usize {
        self.free().len()
    }

    /// Model evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// The physical values of the five variables at scaled `x`.
    pub fn values(&self, x: &[f64]) -> [f64; 5] {
        let mut k = 0;
        let mut out = [0.0; 5];
        for (i, v) in self.variables.iter().enumerate() {
            out[i] = match *v {
                Variable::Fixed(f) => f,
                Variable::Range(lo, hi) => {
                    let xi = x[k].clamp(0.0, 1.0);
                    k += 1;
                    lo + xi * (hi - lo)
                }
            };
        }
        out
    }

    /// Scaled coordinates of a design's free variables.
    pub fn scaled(&self, d: &Design) -> Vec<f64> {
        let v = [d.delta(), d.chi(), d.varsigma(), d.u_h(), d.xi()];
        self.variables
            .iter()
            .zip(v)
            .filter_map(|(var, value)| match *var {
                Variable::Range(lo, hi) => Some(((value - lo) / (hi - lo)).clamp(0.0, 1.0)),
                Variable::Fixed(_) => None,
            })
            .collect()
    }

    /// Width of free variable k (physical units per scaled unit).
    pub fn width(&self, k: usize) -> f64 {
        match self.variables[self.free()[k]] {
            Variable::Range(lo, hi) => hi - lo,
            Variable::Fixed(_) => 0.0,
        }
    }

    /// Every metric of a design for this problem's configuration and model.
    pub fn metrics(&self, d: &Design) -> Result<(Metrics, Option<Metrics>), String> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        match &self.evaluator {
            Evaluator::Band(model) => {
                let m = model.evaluate(d).map_err(|e| e.to_string())?;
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
                }
                .map_err(|e| e.to_string())?;
                exact_metrics(&net, road.velocity_psd())
                    .map(|m| (m, None))
                    .map_err(|e| e.to_string())
            }
        }
    }

    /// Evaluates scaled `x`: objectives, constraint values, metrics.
    pub fn evaluate(&self, x: &[f64]) -> Result<Point, String> {
        let v = self.values(x);
        let design = Design::new(v[0], v[1], v[2], v[3], v[4]).map_err(|e| e.to_string())?;
        let (metrics, linear) = self.metrics(&design)?;
        let objectives: Vec<f64> = self.objectives.iter().map(|m| m.get(&metrics)).collect();
        let constraints: Vec<f64> = self
            .constraints
            .iter()
            .map(|c| c.metric.get(&metrics) / c.max - 1.0)
            .collect();
        if let Some(bad) = objectives
            .iter()
            .chain(&constraints)
            .find(|v| !v.is_finite())
        {
            return Err(format!("a metric the study uses is not finite ({bad})"));
        }
        Ok(Point {
            x: x.iter().map(|v| v.clamp(0.0, 1.0)).collect(),
            design,
            objectives,
            constraints,
            metrics,
            linear,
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

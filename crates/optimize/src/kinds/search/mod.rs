//! What the search kinds (`pareto`, `optimise`, `sweep`) share: the keys of
//! the design space (variables, objectives, constraints, model, spectrum,
//! configuration), their validation into a [`SuspensionProblem`], the
//! progress of a search, and the pieces of their results: `files.rs` the
//! keys as written (serde, schema), `mod.rs` their validation into a
//! [`Space`], `results.rs` the named values, constraint states and CSV.

use crate::error::StudyError;
use crate::problem::{
    Aggregate, Case, Configuration, Constraint, Evaluator, ModelKind, SuspensionProblem, VARIABLES,
    Variable,
};
use crate::report::Conventions;
use crate::study::Ctx;
use crate::study::model::{BlendFile, GridFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::scenario::ScenarioFile;
use crate::study::vehicle::VehicleFile;
use serde::{Deserialize, Serialize};
use suspension::lyapunov::exact_metrics;
use suspension::{Design, FrequencyModel, Metric, Metrics};

mod files;
mod results;
mod robust;
pub use crate::named::Named;
pub use files::*;
pub use results::*;
pub use robust::*;

/// The design-space keys of a search file, borrowed from the kind's own file.
pub struct SpaceFile<'a> {
    /// `vehicle`.
    pub vehicle: &'a VehicleFile,
    /// `road`.
    pub road: &'a RoadFile,
    /// `model`.
    pub model: &'a SearchModelFile,
    /// `configuration`.
    pub configuration: ConfigurationFile,
    /// `variables`.
    pub variables: &'a VariablesFile,
    /// `objectives`.
    pub objectives: &'a [String],
    /// `constraints`.
    pub constraints: &'a [ConstraintFile],
    /// `feasible_in`.
    pub feasible_in: &'a [FeasibleInFile],
    /// `scenarios`.
    pub scenarios: &'a [ScenarioFile],
    /// `aggregate`.
    pub aggregate: Option<&'a AggregateFile>,
}

/// How many objectives a kind takes.
#[derive(Debug, Clone, Copy)]
pub struct ObjectiveCount {
    /// At least.
    pub min: usize,
    /// At most.
    pub max: usize,
    /// How the error says it ("two or three objectives").
    pub words: &'static str,
}

/// A constraint as the study wrote it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintSpec {
    /// Metric name.
    pub metric: String,
    /// The `max` given.
    pub max: f64,
    /// "traditional_reference" when `max` is a factor on it.
    pub relative_to: Option<&'static str>,
    /// The limit in SI.
    pub max_si: f64,
}

/// The traditional reference of relative constraints: the traditional car
/// of the study's own vehicle at ξ = 0.25, in the study's model.
#[derive(Debug, Clone, Serialize)]
pub struct Reference {
    /// "traditional".
    pub configuration: &'static str,
    /// Its damping ratio ξ.
    pub xi: f64,
    /// Its shock absorber cs = 2ξ√(ks·ms), N·s/m.
    pub cs_n_s_m: f64,
    /// Its metrics (the base of every `relative_to` limit).
    pub metrics: Metrics,
}

/// A scenario of a search, as its results report it.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioReport {
    /// Its name.
    pub name: String,
    /// Its weight in a mean.
    pub weight: f64,
    /// The vehicle driven (the hardware is designed on the study's vehicle).
    pub vehicle: crate::report::VehicleReport,
    /// The road.
    pub road: crate::report::RoadReport,
    /// The traditional car in this scenario (the reference shock absorber
    /// on this vehicle and road): the base of its `relative_to` limits.
    pub reference: Metrics,
    /// Each constraint's limit in this scenario, SI, in the constraints' order.
    pub limits_si: Vec<f64>,
}

/// A validated design space.
#[derive(Debug, Clone)]
pub struct Space {
    /// The problem (variables, objectives, constraints, evaluator).
    pub problem: SuspensionProblem,
    /// The frequency-domain model (vehicle, road; verification uses them).
    pub model: FrequencyModel,
    /// Constraints as written, with their SI limits.
    pub constraints: Vec<ConstraintSpec>,
    /// The traditional reference (the base of relative constraints).
    pub reference: Reference,
    /// The models the study asked constraints to hold in.
    pub feasible_in: Vec<ModelKind>,
    /// Variables given as ranges that no objective or constraint depends on:
    /// fixed at the range's midpoint.
    pub inert: Vec<&'static str>,
    /// The scenarios (empty: the study's vehicle and road alone), with
    /// their frequency-domain models (the verification simulates in them).
    pub scenarios: Vec<(ScenarioReport, FrequencyModel)>,
}

impl Space {
    /// The conventions of a search's result.
    pub fn conventions(&self) -> Conventions {
        Conventions {
            spectrum: Some(self.problem.evaluator.name()),
            configuration: Some(self.problem.configuration),
            ..Conventions::of(&self.model)
        }
    }

    /// The models a result is simulated in: the study's, or each scenario's.
    pub fn verification_models(&self) -> Vec<&FrequencyModel> {
        if self.scenarios.is_empty() {
            vec![&self.model]
        } else {
            self.scenarios.iter().map(|(_, m)| m).collect()
        }
    }

    /// The scenarios as results report them.
    pub fn scenario_reports(&self) -> Vec<ScenarioReport> {
        self.scenarios.iter().map(|(r, _)| r.clone()).collect()
    }

    /// Each objective's aggregate by name (none without scenarios).
    pub fn aggregate_report(&self) -> Option<Named<&'static str>> {
        (!self.scenarios.is_empty()).then(|| {
            Named(
                self.problem
                    .objectives
                    .iter()
                    .zip(&self.problem.aggregate)
                    .map(|(m, a)| {
                        (
                            m.name(),
                            match a {
                                Aggregate::Worst => "worst",
                                Aggregate::Mean => "mean",
                            },
                        )
                    })
                    .collect(),
            )
        })
    }

    /// The objectives' names.
    pub fn objective_names(&self) -> Vec<&'static str> {
        self.problem.objectives.iter().map(|m| m.name()).collect()
    }

    /// Warnings for the terminal: inputs that cannot mean what they say.
    pub fn warnings(&self) -> Vec<String> {
        self.inert
            .iter()
            .map(|v| {
                format!(
                    "variables.{v}: no objective or constraint depends on it here ({}); fixed at its range's midpoint, listed in inert_variables",
                    inert_reason(v, &self.problem)
                )
            })
            .collect()
    }
}

fn inert_reason(v: &str, p: &SuspensionProblem) -> &'static str {
    if p.configuration == Configuration::Traditional {
        "the traditional configuration has no HVRS"
    } else if v == "chi" {
        "the tyre has no damping, so ch = chi·cu = 0"
    } else {
        "u_h enters only the paper's P(H) blend, and the blend is off"
    }
}

/// The variables no metric of the problem depends on (by the model's
/// structure): everything but ξ for the traditional car, u_h without the
/// blend, χ with an undamped tyre.
fn inert_variables(
    configuration: Configuration,
    blend: suspension::Blend,
    exact: bool,
    cu: f64,
) -> Vec<&'static str> {
    if configuration == Configuration::Traditional {
        return vec!["delta", "chi", "varsigma", "u_h"];
    }
    let mut out = Vec::new();
    if cu == 0.0 {
        out.push("chi");
    }
    if exact || blend == suspension::Blend::None {
        out.push("u_h");
    }
    out
}

impl SpaceFile<'_> {
    /// Validates the design space.
    pub fn resolve(&self, count: ObjectiveCount, ctx: &Ctx) -> Result<Space, StudyError> {
        let exact = self.model.spectrum == SpectrumFile::Exact;
        let blend = match (self.model.blend, exact) {
            (Some(BlendFile::None) | None, true) => BlendFile::None,
            (Some(b), true) => {
                let name = match b {
                    BlendFile::Velocity => "velocity",
                    BlendFile::Displacement => "displacement",
                    BlendFile::None => "none",
                };
                return Err(ctx.value(
                    "model.blend",
                    "the exact spectrum has no P(H) blend; use \"none\"",
                    &serde_json::Value::String(name.into()),
                ));
            }
            (Some(b), false) => b,
            (None, false) => BlendFile::Velocity,
        };
        use crate::study::All;
        let (vehicle, road, scenarios, grid, mut variables) = (
            self.vehicle.resolve(ctx),
            self.road.resolve(ctx),
            crate::study::scenario::resolve(self.scenarios, self.vehicle, self.road, ctx),
            self.model.grid.resolve(ctx),
            self.variables.resolve(ctx),
        )
            .all()?;
        let aggregate = aggregates(self.aggregate, self.objectives.len(), scenarios.len(), ctx)?;
        let roads = std::iter::once(("".to_string(), road)).chain(
            scenarios
                .iter()
                .enumerate()
                .map(|(i, s)| (format!("scenarios[{i}]."), s.road)),
        );
        if let Some((prefix, road)) = roads.into_iter().find(|(_, r)| exact && !r.is_white()) {
            let (a, b) = road.waviness();
            return Err(ctx.within(&prefix).value(
                "road.waviness",
                "must be 2 with the exact spectrum (its closed form is for white road velocity); use \"spectrum\": \"band\"",
                &if a == b {
                    serde_json::json!(a)
                } else {
                    serde_json::json!([a, b])
                },
            ));
        }
        let model = frequency_model(vehicle, road, grid, blend.blend(), ctx)?;
        let configuration = match self.configuration {
            ConfigurationFile::Hvrs => Configuration::Hvrs,
            ConfigurationFile::Traditional => Configuration::Traditional,
        };
        let mut inert = Vec::new();
        for name in inert_variables(configuration, model.blend(), exact, vehicle.cu()) {
            let i = VARIABLES.iter().position(|v| *v == name).unwrap_or(0);
            if let Variable::Range(lo, hi) = variables[i] {
                variables[i] = Variable::Fixed(0.5 * (lo + hi));
                inert.push(VARIABLES[i]);
            }
        }
        let evaluator_of = |m: &FrequencyModel| {
            if exact {
                Evaluator::Exact {
                    vehicle: *m.vehicle(),
                    design_vehicle: *m.design_vehicle(),
                    road: *m.road(),
                }
            } else {
                Evaluator::Band(m.clone())
            }
        };
        let evaluator = evaluator_of(&model);
        let tyre_damping = scenarios
            .iter()
            .map(|s| s.vehicle.cu())
            .fold(vehicle.cu(), f64::max);
        let metric = |name: &str, field: &str| -> Result<Metric, StudyError> {
            let m = crate::study::metrics::named(name, field, ctx)?;
            if exact && m.is_average() {
                return Err(ctx.value(
                    field,
                    "average amplitudes are defined on a grid only, not with the exact spectrum",
                    &serde_json::Value::String(name.into()),
                ));
            }
            let feed_through = matches!(
                m,
                Metric::PowerTyre | Metric::PowerTotal | Metric::DynLoadRms
            );
            if exact && feed_through && tyre_damping > 0.0 {
                return Err(ctx.value(
                    field,
                    &format!(
                        "is infinite with the exact spectrum: the tyre damping (cu = {} N·s/m) passes white road velocity straight through; use \"spectrum\": \"band\" or a tyre with cu = 0",
                        tyre_damping
                    ),
                    &serde_json::Value::String(name.into()),
                ));
            }
            Ok(m)
        };
        let named = crate::study::each(
            self.objectives
                .iter()
                .enumerate()
                .map(|(i, name)| metric(name, &format!("objectives[{i}]"))),
        )?;
        let mut objectives = Vec::new();
        for (i, (m, name)) in named.into_iter().zip(self.objectives).enumerate() {
            if objectives.contains(&m) {
                return Err(ctx.value(
                    &format!("objectives[{i}]"),
                    "duplicate objective",
                    &serde_json::Value::String(name.clone()),
                ));
            }
            objectives.push(m);
        }
        if objectives.len() < count.min || objectives.len() > count.max {
            return Err(ctx.value(
                "objectives",
                &format!("needs {}", count.words),
                &serde_json::json!(self.objectives),
            ));
        }
        // The traditional reference: the study's own vehicle at ξ = 0.25, in
        // the study's evaluator (one definition for the band and the exact one).
        let xi = suspension::frequency::blend::REFERENCE_XI;
        let cs = vehicle.shock_absorber_for(xi);
        // In a scenario: the same shock absorber on that vehicle and road.
        let reference_in = |m: &FrequencyModel, ctx: &Ctx| -> Result<Metrics, StudyError> {
            if exact {
                let net = suspension::Network::traditional(m.vehicle(), cs)
                    .map_err(|e| ctx.model("vehicle", e))?;
                exact_metrics(&net, m.road().velocity_psd()).map_err(|e| ctx.model("model", e))
            } else {
                let d = Design::new(1.0, 1.0, 0.01, 0.1, xi).map_err(|e| ctx.model("model", e))?;
                Ok(m.evaluate(&d)
                    .map_err(|e| ctx.model("model", e))?
                    .traditional)
            }
        };
        let reference = reference_in(&model, ctx)?;
        let mut cases = Vec::with_capacity(scenarios.len());
        for (i, s) in scenarios.iter().enumerate() {
            let prefix = format!("scenarios[{i}].");
            let m = model.scenario(s.vehicle, s.road);
            let r = reference_in(&m, &ctx.within(&prefix))?;
            cases.push((s, m, r));
        }
        let mut constraints = Vec::new();
        // Each scenario's limits, in the constraints' order.
        let mut case_limits: Vec<Vec<Constraint>> = vec![Vec::new(); cases.len()];
        let mut specs = Vec::new();
        for (i, c) in self.constraints.iter().enumerate() {
            let m = metric(&c.metric, &format!("constraints[{i}].metric"))?;
            ctx.positive(&format!("constraints[{i}].max"), c.max)?;
            let relative = c.relative_to.is_some();
            let max = if relative {
                c.max * m.get(&reference)
            } else {
                c.max
            };
            if !(max.is_finite() && max > 0.0) {
                return Err(ctx.value(
                    &format!("constraints[{i}].relative_to"),
                    &format!(
                        "the reference's {} is {}, so the limit is not positive",
                        c.metric,
                        m.get(&reference)
                    ),
                    &serde_json::Value::String("traditional_reference".into()),
                ));
            }
            for (j, (_, _, r)) in cases.iter().enumerate() {
                let limit = if relative { c.max * m.get(r) } else { c.max };
                if !(limit.is_finite() && limit > 0.0) {
                    return Err(ctx.within(&format!("scenarios[{j}].")).value(
                        "name",
                        &format!(
                            "its traditional car's {} is {}, so the limit of constraints[{i}] is not positive",
                            c.metric,
                            m.get(r)
                        ),
                        &serde_json::Value::String(scenarios[j].name.clone()),
                    ));
                }
                case_limits[j].push(Constraint {
                    metric: m,
                    max: limit,
                });
            }
            constraints.push(Constraint { metric: m, max });
            specs.push(ConstraintSpec {
                metric: c.metric.clone(),
                max: c.max,
                relative_to: relative.then_some("traditional_reference"),
                max_si: max,
            });
        }
        let mut asked = Vec::new();
        for (i, m) in self.feasible_in.iter().enumerate() {
            let kind = match m {
                FeasibleInFile::Model => ModelKind::Model,
                FeasibleInFile::Linear => ModelKind::Linear,
            };
            if asked.contains(&kind) {
                return Err(ctx.value(
                    &format!("feasible_in[{i}]"),
                    "duplicate model",
                    &serde_json::Value::String(kind.name().into()),
                ));
            }
            asked.push(kind);
        }
        if asked.is_empty() {
            return Err(ctx.value(
                "feasible_in",
                "needs at least one model: \"model\" (the study's, with its blend), \"linear\" (unblended)",
                &serde_json::json!([]),
            ));
        }
        let needs = SuspensionProblem::needs_for(configuration, &objectives, &constraints);
        let (problem_cases, reports): (Vec<Case>, Vec<(ScenarioReport, FrequencyModel)>) = cases
            .into_iter()
            .zip(case_limits)
            .map(|((s, m, r), limits)| {
                let report = ScenarioReport {
                    name: s.name.clone(),
                    weight: s.weight,
                    vehicle: crate::report::VehicleReport::of(&s.vehicle),
                    road: crate::report::RoadReport::of(&s.road),
                    reference: r,
                    limits_si: limits.iter().map(|c| c.max).collect(),
                };
                let case = Case {
                    name: s.name.clone(),
                    evaluator: evaluator_of(&m),
                    constraints: limits,
                    weight: s.weight,
                };
                (case, (report, m))
            })
            .unzip();
        let mut problem = SuspensionProblem {
            variables,
            objectives,
            constraints,
            feasible_in: Vec::new(),
            configuration,
            evaluator,
            needs,
            scenarios: problem_cases,
            aggregate,
        };
        // The linear model is a separate row only where it differs.
        problem.feasible_in = if problem.has_separate_linear_model() {
            asked.clone()
        } else {
            vec![ModelKind::Model]
        };
        Ok(Space {
            problem,
            model,
            constraints: specs,
            reference: Reference {
                configuration: "traditional",
                xi,
                cs_n_s_m: cs,
                metrics: reference,
            },
            feasible_in: asked,
            inert,
            scenarios: reports,
        })
    }
}

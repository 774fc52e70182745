//! A search file's design-space keys validated into a [`DesignSpace`]: the
//! model and its blend, the metrics the exact spectrum allows, the
//! objectives, the traditional reference (in the study and in each
//! scenario), the constraints' limits and the models they must hold in.
//! Errors come in the order the keys are checked.

use super::inert::fix_inert;
use super::*;
use crate::study::scenario::Scenario;

/// A scenario being resolved: its file entry, its frequency-domain model
/// and its traditional car's metrics.
type Resolved<'s> = (&'s Scenario, FrequencyModel, Metrics);

impl SpaceFile<'_> {
    /// Validates the design space (inert variables fixed at their
    /// ranges' midpoints).
    pub fn resolve(&self, count: ObjectiveCount, ctx: &Ctx) -> Result<DesignSpace, StudyError> {
        self.resolve_with(count, Inert::Fix, ctx)
    }

    /// Validates the design space, doing `inert` with inert variables.
    pub fn resolve_with(
        &self,
        count: ObjectiveCount,
        inert: Inert,
        ctx: &Ctx,
    ) -> Result<DesignSpace, StudyError> {
        let exact = self.model.spectrum == SpectrumFile::Exact;
        let blend = self.blend(exact, ctx)?;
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
        if exact {
            white_roads_only(road, &scenarios, ctx)?;
        }
        let model = frequency_model(vehicle, road, grid, blend.blend(), ctx)?;
        let configuration = match self.configuration {
            ConfigurationFile::Hvrs => Configuration::Hvrs,
            ConfigurationFile::Traditional => Configuration::Traditional,
        };
        let inert = fix_inert(
            &mut variables,
            inert,
            configuration,
            model.blend(),
            exact,
            vehicle.cu(),
        );
        let rules = MetricRules {
            exact,
            tyre_damping: scenarios
                .iter()
                .map(|s| s.vehicle.cu())
                .fold(vehicle.cu(), f64::max),
        };
        let objectives = self.objectives(&rules, count, ctx)?;
        let traditional = TraditionalCar::of(&vehicle, exact);
        let reference = traditional.metrics_in(&model, ctx)?;
        let cases = traditional.in_scenarios(&model, &scenarios, ctx)?;
        let limits = self.limits(&rules, &reference, &cases, ctx)?;
        let asked = self.feasible_in(ctx)?;
        let needs = SuspensionProblem::needs_for(configuration, &objectives, &limits.nominal);
        let (problem_cases, reports) = cases
            .into_iter()
            .zip(limits.per_scenario)
            .map(|(case, limits)| scenario_case(case, limits, exact))
            .unzip();
        let mut problem = SuspensionProblem {
            variables,
            objectives,
            constraints: limits.nominal,
            feasible_in: Vec::new(),
            configuration,
            evaluator: evaluator_of(&model, exact),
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
        Ok(DesignSpace {
            problem,
            model,
            constraints: limits.specs,
            reference: Reference {
                configuration: "traditional",
                xi: traditional.xi,
                cs_n_s_m: traditional.cs,
                metrics: reference,
            },
            feasible_in: asked,
            inert,
            scenarios: reports,
        })
    }

    /// `model.blend`: the band model's (velocity when not given); the exact
    /// spectrum has none.
    fn blend(&self, exact: bool, ctx: &Ctx) -> Result<BlendFile, StudyError> {
        Ok(match (self.model.blend, exact) {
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
        })
    }

    /// `objectives`: known metrics the model allows, none twice, as many as
    /// the kind takes.
    fn objectives(
        &self,
        rules: &MetricRules,
        count: ObjectiveCount,
        ctx: &Ctx,
    ) -> Result<Vec<Metric>, StudyError> {
        let named = crate::study::each(
            self.objectives
                .iter()
                .enumerate()
                .map(|(i, name)| rules.metric(name, &format!("objectives[{i}]"), ctx)),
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
        Ok(objectives)
    }

    /// `constraints`: each limit in SI, in the study and in every scenario
    /// (a `relative_to` limit a factor on that scenario's traditional car).
    fn limits(
        &self,
        rules: &MetricRules,
        reference: &Metrics,
        cases: &[Resolved],
        ctx: &Ctx,
    ) -> Result<Limits, StudyError> {
        let mut limits = Limits {
            nominal: Vec::new(),
            per_scenario: vec![Vec::new(); cases.len()],
            specs: Vec::new(),
        };
        for (i, c) in self.constraints.iter().enumerate() {
            let m = rules.metric(&c.metric, &format!("constraints[{i}].metric"), ctx)?;
            ctx.positive(&format!("constraints[{i}].max"), c.max)?;
            let relative = c.relative_to.is_some();
            let max = if relative {
                c.max * m.get(reference)
            } else {
                c.max
            };
            if !(max.is_finite() && max > 0.0) {
                return Err(ctx.value(
                    &format!("constraints[{i}].relative_to"),
                    &format!(
                        "the reference's {} is {}, so the limit is not positive",
                        c.metric,
                        m.get(reference)
                    ),
                    &serde_json::Value::String("traditional_reference".into()),
                ));
            }
            for (j, (s, _, r)) in cases.iter().enumerate() {
                let limit = if relative { c.max * m.get(r) } else { c.max };
                if !(limit.is_finite() && limit > 0.0) {
                    return Err(ctx.within(&format!("scenarios[{j}].")).value(
                        "name",
                        &format!(
                            "its traditional car's {} is {}, so the limit of constraints[{i}] is not positive",
                            c.metric,
                            m.get(r)
                        ),
                        &serde_json::Value::String(s.name.clone()),
                    ));
                }
                limits.per_scenario[j].push(Constraint {
                    metric: m,
                    max: limit,
                });
            }
            limits.nominal.push(Constraint { metric: m, max });
            limits.specs.push(ConstraintSpec {
                metric: c.metric.clone(),
                max: c.max,
                relative_to: relative.then_some("traditional_reference"),
                max_si: max,
            });
        }
        Ok(limits)
    }

    /// `feasible_in`: at least one model, none twice.
    fn feasible_in(&self, ctx: &Ctx) -> Result<Vec<ModelKind>, StudyError> {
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
        Ok(asked)
    }
}

/// The exact spectrum's closed form is for white road velocity: the study's
/// road and every scenario's must have waviness 2.
fn white_roads_only(road: Road, scenarios: &[Scenario], ctx: &Ctx) -> Result<(), StudyError> {
    let roads = std::iter::once(("".to_string(), road)).chain(
        scenarios
            .iter()
            .enumerate()
            .map(|(i, s)| (format!("scenarios[{i}]."), s.road)),
    );
    if let Some((prefix, road)) = roads.into_iter().find(|(_, r)| !r.is_white()) {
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
    Ok(())
}

/// How a model's metrics are computed: on its grid, or exactly.
fn evaluator_of(m: &FrequencyModel, exact: bool) -> Evaluator {
    if exact {
        Evaluator::Exact {
            vehicle: *m.vehicle(),
            design_vehicle: *m.design_vehicle(),
            road: *m.road(),
        }
    } else {
        Evaluator::Band(m.clone())
    }
}

/// A resolved scenario as the problem evaluates it and as results report it.
fn scenario_case(
    (s, m, r): Resolved,
    limits: Vec<Constraint>,
    exact: bool,
) -> (Case, (ScenarioReport, FrequencyModel)) {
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
        evaluator: evaluator_of(&m, exact),
        constraints: limits,
        weight: s.weight,
    };
    (case, (report, m))
}

/// The metrics a study's model can compute (objectives and constraints).
struct MetricRules {
    /// The exact spectrum (no grid, white road velocity).
    exact: bool,
    /// The largest tyre damping of the study's and the scenarios' vehicles, N·s/m.
    tyre_damping: f64,
}

impl MetricRules {
    /// Metric `name` at `field`, if the model can compute it.
    fn metric(&self, name: &str, field: &str, ctx: &Ctx) -> Result<Metric, StudyError> {
        let m = crate::study::metrics::named(name, field, ctx)?;
        if self.exact && m.is_average() {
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
        if self.exact && feed_through && self.tyre_damping > 0.0 {
            return Err(ctx.value(
                field,
                &format!(
                    "is infinite with the exact spectrum: the tyre damping (cu = {} N·s/m) passes white road velocity straight through; use \"spectrum\": \"band\" or a tyre with cu = 0",
                    self.tyre_damping
                ),
                &serde_json::Value::String(name.into()),
            ));
        }
        Ok(m)
    }
}

/// The traditional reference of relative constraints: the study's own
/// vehicle at ξ = 0.25, in the study's evaluator (one definition for the
/// band and the exact one); in a scenario, the same shock absorber on that
/// vehicle and road.
struct TraditionalCar {
    /// Its damping ratio ξ.
    xi: f64,
    /// Its shock absorber, N·s/m.
    cs: f64,
    /// Computed exactly (the Lyapunov equation) rather than on the grid.
    exact: bool,
}

impl TraditionalCar {
    fn of(vehicle: &suspension::Vehicle, exact: bool) -> Self {
        let xi = suspension::frequency::blend::REFERENCE_XI;
        TraditionalCar {
            xi,
            cs: vehicle.shock_absorber_for(xi),
            exact,
        }
    }

    /// Each scenario with its model and this car's metrics in it.
    fn in_scenarios<'s>(
        &self,
        model: &FrequencyModel,
        scenarios: &'s [Scenario],
        ctx: &Ctx,
    ) -> Result<Vec<Resolved<'s>>, StudyError> {
        let mut cases = Vec::with_capacity(scenarios.len());
        for (i, s) in scenarios.iter().enumerate() {
            let prefix = format!("scenarios[{i}].");
            let m = model.scenario(s.vehicle, s.road);
            let r = self.metrics_in(&m, &ctx.within(&prefix))?;
            cases.push((s, m, r));
        }
        Ok(cases)
    }

    /// Its metrics in model `m`.
    fn metrics_in(&self, m: &FrequencyModel, ctx: &Ctx) -> Result<Metrics, StudyError> {
        if self.exact {
            let net = suspension::Network::traditional(m.vehicle(), self.cs)
                .map_err(|e| ctx.model("vehicle", e))?;
            exact_metrics(&net, m.road().velocity_psd()).map_err(|e| ctx.model("model", e))
        } else {
            let d = Design::new(1.0, 1.0, 0.01, 0.1, self.xi).map_err(|e| ctx.model("model", e))?;
            Ok(m.evaluate(&d)
                .map_err(|e| ctx.model("model", e))?
                .traditional)
        }
    }
}

/// The constraints' limits: in the study's own vehicle and road, in each
/// scenario, and as written.
struct Limits {
    nominal: Vec<Constraint>,
    per_scenario: Vec<Vec<Constraint>>,
    specs: Vec<ConstraintSpec>,
}

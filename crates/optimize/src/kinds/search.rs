//! What the search kinds (`pareto`, `optimise`, `sweep`) share: the keys of
//! the design space (variables, objectives, constraints, model, spectrum,
//! configuration), their validation into a [`SuspensionProblem`], the
//! progress of a search, and the pieces of their results.

use crate::error::StudyError;
use crate::problem::{
    Configuration, Constraint, Evaluator, ModelKind, SuspensionProblem, VARIABLES, Variable,
    exact_metrics,
};
use crate::report::Conventions;
use crate::study::Ctx;
use crate::study::model::{BlendFile, GridFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::vehicle::VehicleFile;
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};
use suspension::{Design, FrequencyModel, Metric, Metrics};

/// The seed of a search when the study gives none.
pub fn default_seed() -> u64 {
    1
}

/// The model block of a search: the blend, the grid and the spectrum.
#[derive(Debug, Clone, Default, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchModelFile {
    /// The paper's P(H) blend (default "velocity"; "none" with the exact spectrum).
    blend: Option<BlendFile>,
    /// The frequency grid.
    grid: GridFile,
    /// "band" (default): the grid's band; "exact": infinite-band white noise.
    spectrum: SpectrumFile,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
enum SpectrumFile {
    #[default]
    Band,
    Exact,
}

/// `"configuration"`: which suspension the metrics describe.
#[derive(Debug, Clone, Copy, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConfigurationFile {
    /// The HVRS suspension.
    #[default]
    Hvrs,
    /// The traditional suspension (only ξ matters).
    Traditional,
}

#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(untagged)]
enum VariableFile {
    Fixed(f64),
    Range([f64; 2]),
}

/// `"variables"`: each a `[lower, upper]` range or a fixed number.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VariablesFile {
    delta: VariableFile,
    chi: VariableFile,
    varsigma: VariableFile,
    u_h: VariableFile,
    xi: VariableFile,
}

impl Default for VariablesFile {
    fn default() -> Self {
        let d = Design::paper();
        Self {
            delta: VariableFile::Fixed(d.delta()),
            chi: VariableFile::Fixed(d.chi()),
            varsigma: VariableFile::Fixed(d.varsigma()),
            u_h: VariableFile::Fixed(d.u_h()),
            xi: VariableFile::Fixed(d.xi()),
        }
    }
}

/// One constraint as written.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintFile {
    /// A metric name.
    metric: String,
    /// Its limit: SI, or a factor with `relative_to`.
    max: f64,
    /// "traditional_reference": `max` is a factor on the traditional suspension.
    relative_to: Option<RelativeFile>,
}

#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
enum RelativeFile {
    TraditionalReference,
}

/// `"exploration"`: the Sobol sample.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExplorationFile {
    /// Sobol points evaluated first (≥ 1).
    pub samples: usize,
}

impl Default for ExplorationFile {
    fn default() -> Self {
        Self { samples: 16384 }
    }
}

impl ExplorationFile {
    /// The validated sample size.
    pub fn resolve(&self, ctx: &Ctx) -> Result<usize, StudyError> {
        if self.samples == 0 {
            return Err(ctx.value(
                "exploration.samples",
                "must be at least 1",
                &serde_json::json!(0),
            ));
        }
        Ok(self.samples)
    }
}

/// `"refinement"`: the subproblems' starts and the SQP.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefinementFile {
    /// Sampled starts per subproblem, besides the neighbours (≥ 1).
    pub starts: usize,
    /// SQP iterations (≥ 1).
    pub max_iterations: usize,
    /// Most subproblems, as a multiple of `front.points` (≥ 1).
    pub budget: usize,
}

impl Default for RefinementFile {
    fn default() -> Self {
        Self {
            starts: 2,
            max_iterations: 40,
            budget: 4,
        }
    }
}

impl RefinementFile {
    /// Checks the values.
    pub fn check(&self, ctx: &Ctx) -> Result<(), StudyError> {
        for (field, v) in [
            ("refinement.starts", self.starts),
            ("refinement.max_iterations", self.max_iterations),
            ("refinement.budget", self.budget),
        ] {
            if v == 0 {
                return Err(ctx.value(field, "must be at least 1", &serde_json::json!(v)));
            }
        }
        Ok(())
    }

    /// The SQP settings.
    pub fn sqp(&self) -> crate::search::sqp::Settings {
        crate::search::sqp::Settings {
            max_iterations: self.max_iterations,
            ..crate::search::sqp::Settings::default()
        }
    }
}

/// `"front"`: how dense and even the front is.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrontFile {
    /// Front points aimed at (≥ 3).
    pub points: usize,
    /// Largest gap between neighbours, as a fraction of the front's range in
    /// each objective (0 < spacing < 1; two objectives).
    pub spacing: f64,
}

impl Default for FrontFile {
    fn default() -> Self {
        Self {
            points: 100,
            spacing: 0.01,
        }
    }
}

impl FrontFile {
    /// Checks the values.
    pub fn check(&self, ctx: &Ctx) -> Result<(), StudyError> {
        if self.points < 3 || self.points > 100_000 {
            return Err(ctx.value(
                "front.points",
                "must be a whole number from 3 to 100000",
                &serde_json::json!(self.points),
            ));
        }
        if !(self.spacing > 0.0 && self.spacing < 1.0) {
            return Err(ctx.value(
                "front.spacing",
                "must be above 0 and below 1 (a fraction of each objective's range)",
                &serde_json::json!(self.spacing),
            ));
        }
        Ok(())
    }
}

/// A model named in `feasible_in`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FeasibleInFile {
    /// The study's own model, with its blend (the paper's method).
    Model,
    /// The unblended linear model (the physical one).
    Linear,
}

/// The default of `feasible_in`: both models.
pub fn default_feasible_in() -> Vec<FeasibleInFile> {
    vec![FeasibleInFile::Model, FeasibleInFile::Linear]
}

/// `"format"`: extra output formats.
#[derive(Debug, Clone, Copy, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormatFile {
    /// JSON only.
    #[default]
    Json,
    /// JSON and CSV.
    Csv,
}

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
        let vehicle = self.vehicle.resolve(ctx)?;
        let road = self.road.resolve(ctx)?;
        let grid = self.model.grid.resolve(ctx)?;
        let model = frequency_model(vehicle, road, grid, blend.blend(), ctx)?;
        let mut variables = self.variables.resolve(ctx)?;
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
        let evaluator = if exact {
            Evaluator::Exact {
                vehicle: *model.vehicle(),
                road: *model.road(),
            }
        } else {
            Evaluator::Band(model.clone())
        };
        let metric = |name: &str, field: &str| -> Result<Metric, StudyError> {
            let m = Metric::from_name(name).ok_or_else(|| {
                let names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
                ctx.value(
                    field,
                    &format!("unknown metric; one of {}", names.join(", ")),
                    &serde_json::Value::String(name.into()),
                )
            })?;
            if exact && name.ends_with("_avg") {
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
            if exact && feed_through && vehicle.cu() > 0.0 {
                return Err(ctx.value(
                    field,
                    &format!(
                        "is infinite with the exact spectrum: the tyre damping (cu = {} N·s/m) passes white road velocity straight through; use \"spectrum\": \"band\" or a tyre with cu = 0",
                        vehicle.cu()
                    ),
                    &serde_json::Value::String(name.into()),
                ));
            }
            Ok(m)
        };
        let mut objectives = Vec::new();
        for (i, name) in self.objectives.iter().enumerate() {
            let m = metric(name, &format!("objectives[{i}]"))?;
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
        let reference = if exact {
            let net = suspension::Network::traditional(&vehicle, cs)
                .map_err(|e| ctx.model("vehicle", e))?;
            exact_metrics(&net, model.road().velocity_psd()).map_err(|e| ctx.model("model", e))?
        } else {
            let d = Design::new(1.0, 1.0, 0.01, 0.1, xi).map_err(|e| ctx.model("model", e))?;
            model
                .evaluate(&d)
                .map_err(|e| ctx.model("model", e))?
                .traditional
        };
        let mut constraints = Vec::new();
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
        let needs = SuspensionProblem::needs_for(&objectives, &constraints);
        let mut problem = SuspensionProblem {
            variables,
            objectives,
            constraints,
            feasible_in: Vec::new(),
            configuration,
            evaluator,
            needs,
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
        })
    }
}

impl VariablesFile {
    fn resolve(&self, ctx: &Ctx) -> Result<[Variable; 5], StudyError> {
        let files = [self.delta, self.chi, self.varsigma, self.u_h, self.xi];
        let mut variables = [Variable::Fixed(0.0); 5];
        for (i, (name, v)) in VARIABLES.iter().zip(files).enumerate() {
            let field = format!("variables.{name}");
            variables[i] = match v {
                VariableFile::Fixed(x) => {
                    ctx.positive(&field, x)?;
                    Variable::Fixed(x)
                }
                VariableFile::Range([lo, hi]) => {
                    if !(lo.is_finite() && lo > 0.0) {
                        return Err(ctx.value(
                            &format!("{field}[0]"),
                            "lower bound must be finite and positive",
                            &serde_json::json!(lo),
                        ));
                    }
                    if !(hi.is_finite() && hi > lo) {
                        return Err(ctx.value(
                            &format!("{field}[1]"),
                            &format!("upper bound must be finite and above the lower bound {lo}"),
                            &serde_json::json!(hi),
                        ));
                    }
                    Variable::Range(lo, hi)
                }
            };
        }
        Ok(variables)
    }
}

/// Named values serialised as a JSON object in their order
/// (`{"power_total": 3057.2, "accel_rms": 2.86}`).
#[derive(Debug, Clone, PartialEq)]
pub struct Named(pub Vec<(&'static str, f64)>);

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl Named {
    /// The objectives of a point by name.
    pub fn objectives(space: &Space, values: &[f64]) -> Self {
        Self(
            space
                .problem
                .objectives
                .iter()
                .zip(values)
                .map(|(m, v)| (m.name(), *v))
                .collect(),
        )
    }
}

/// A constraint's state at a point.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintState {
    /// Metric name.
    pub metric: &'static str,
    /// The model it is evaluated in.
    pub model: ModelKind,
    /// Its value, SI.
    pub value: f64,
    /// Its limit, SI.
    pub max: f64,
    /// value ≤ max (to the feasibility tolerance).
    pub satisfied: bool,
}

impl ConstraintState {
    /// Every constraint of `space` at a point with constraint values `g`.
    pub fn all(space: &Space, metrics: &Metrics, linear: Option<&Metrics>, g: &[f64]) -> Vec<Self> {
        space
            .problem
            .constraint_rows()
            .zip(g)
            .map(|((k, c), g)| Self {
                metric: c.metric.name(),
                model: k,
                value: c.metric.get(match k {
                    ModelKind::Linear => linear.unwrap_or(metrics),
                    _ => metrics,
                }),
                max: c.max,
                satisfied: *g <= crate::search::FEASIBILITY_TOL,
            })
            .collect()
    }
}

/// The CSV of evaluated points: the five variables, whether every
/// constraint holds in the study's model, the linear model and the time
/// domain (empty when not simulated), every metric, and every metric of the
/// unblended model prefixed `linear_`.
pub fn csv_of(points: &[crate::problem::Point], verdicts: &[&crate::verdict::Verdict]) -> String {
    let mut out = String::from(
        "delta,chi,varsigma,u_h,xi,feasible_model,feasible_linear,feasible_time_domain",
    );
    for m in Metric::ALL {
        out.push(',');
        out.push_str(m.name());
    }
    for m in Metric::ALL {
        out.push_str(",linear_");
        out.push_str(m.name());
    }
    out.push('\n');
    for (p, v) in points.iter().zip(verdicts) {
        let d = &p.payload.design;
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{}",
            d.delta(),
            d.chi(),
            d.varsigma(),
            d.u_h(),
            d.xi(),
            v.model.feasible,
            v.linear.feasible,
            v.time_domain
                .as_ref()
                .map_or(String::new(), |t| t.feasible.to_string())
        ));
        for m in Metric::ALL {
            out.push_str(&format!(",{}", m.get(&p.payload.metrics)));
        }
        for m in Metric::ALL {
            match &p.payload.linear {
                Some(l) => out.push_str(&format!(",{}", m.get(l))),
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}

//! Study files: serde types (unknown keys are errors), defaults (the paper's
//! vehicle, road and model), and validation into model types with field paths.

use crate::error::StudyError;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use suspension::time::{GasSpring, Generator, Integrator, ProfileSpec, SimulationConfig};
use suspension::{
    Blend, ClassValue, Design, FrequencyGrid, FrequencyModel, ModelError, Road, RoadClass, Vehicle,
};

/// The study kinds this version knows.
pub const KINDS: &[&str] = &[
    "reproduce",
    "evaluate",
    "simulate",
    "pareto",
    "optimise",
    "sweep",
];

/// A parsed and validated study.
#[derive(Debug)]
pub enum Study {
    /// Reproduce the paper's tables with the paper's vehicle, road and grid.
    Reproduce(ReproduceStudy),
    /// Evaluate a list of designs.
    Evaluate(Box<EvaluateStudy>),
    /// Simulate a list of designs in the time domain.
    Simulate(Box<SimulateStudy>),
    /// Search: a Pareto front, one optimum, or a sweep.
    Search(Box<SearchStudy>),
}

/// What a search study produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchKind {
    /// A Pareto front of two or three objectives.
    Pareto,
    /// The optimum of one objective.
    Optimise,
    /// Every metric of a sample of designs.
    Sweep,
}

/// How a sweep samples the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepMethod {
    /// Scrambled Sobol points.
    Sobol(usize),
    /// A full-factorial grid with this many points per free variable.
    Grid(usize),
}

/// Time-domain verification of front points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifySpec {
    /// The HVRS element simulated.
    pub element: ElementChoice,
    /// Road length (one period), s.
    pub duration_s: f64,
}

/// A constraint as the study wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintSpec {
    /// Metric name.
    pub metric: String,
    /// The `max` given.
    pub max: f64,
    /// Relative to the traditional reference (ξ = 0.25, cs = 9613 N·s/m).
    pub relative: bool,
}

/// `"kind": "pareto" | "optimise" | "sweep"`.
#[derive(Debug)]
pub struct SearchStudy {
    /// Which search.
    pub kind: SearchKind,
    /// Free text.
    pub description: Option<String>,
    /// The problem (variables, objectives, absolute constraints, evaluator).
    pub problem: crate::search::problem::Problem,
    /// The frequency-domain model (vehicle, road; verification uses them).
    pub model: FrequencyModel,
    /// Constraints as written.
    pub constraint_specs: Vec<ConstraintSpec>,
    /// The traditional reference's metrics (the base of relative constraints).
    pub reference: suspension::Metrics,
    /// Seed of the Sobol scrambling.
    pub seed: u64,
    /// Exploration sample size.
    pub samples: usize,
    /// ε levels per ε-constrained objective.
    pub levels: usize,
    /// SQP starts per level.
    pub starts: usize,
    /// SQP iteration limit.
    pub max_iterations: usize,
    /// Hypervolume reference point, if given.
    pub reference_point: Option<Vec<f64>>,
    /// Time-domain verification (None: off).
    pub verify: Option<VerifySpec>,
    /// Start design (optimise).
    pub start: Option<Design>,
    /// Sweep sampling.
    pub sweep: SweepMethod,
    /// Also write CSV.
    pub csv: bool,
}

/// The HVRS element of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ElementChoice {
    /// kh and ch of the design, symmetric.
    Linear,
    /// The gas spring with a one-way valve of this return ratio.
    GasSpring {
        /// The accumulator.
        gas: GasSpring,
        /// Return-stroke damping / ch.
        return_ratio: f64,
    },
}

/// The end-stop of a simulation (values as given; defaults resolved per design).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndstopChoice {
    /// Suspension stroke Ls, m; the HVRS limit is u_h·Ls. None: three RMS
    /// deflections of the traditional reference (ξ = 0.25) on the study's road.
    pub suspension_stroke_m: Option<f64>,
    /// Stop stiffness, N/m. None: ten times the HVRS spring's stiffness at rest.
    pub stiffness_n_m: Option<f64>,
}

/// `"kind": "simulate"`.
#[derive(Debug, Clone)]
pub struct SimulateStudy {
    /// Free text from the study file.
    pub description: Option<String>,
    /// Vehicle and road (the road's frequency-domain model gives defaults such
    /// as the suspension stroke).
    pub model: FrequencyModel,
    /// The road profile to generate.
    pub profile: ProfileSpec,
    /// The HVRS element.
    pub element: ElementChoice,
    /// The end-stop, if any.
    pub endstop: Option<EndstopChoice>,
    /// Integrator, warm-up, recording.
    pub config: SimulationConfig,
    /// Export the recorded time series (large) besides their PSDs.
    pub export_series: bool,
    /// The designs.
    pub designs: Vec<Design>,
}

/// `"kind": "reproduce"`.
#[derive(Debug, Clone)]
pub struct ReproduceStudy {
    /// Free text from the study file.
    pub description: Option<String>,
}

/// `"kind": "evaluate"`.
#[derive(Debug, Clone)]
pub struct EvaluateStudy {
    /// Free text from the study file.
    pub description: Option<String>,
    /// The frequency-domain model (vehicle, road, grid, blend).
    pub model: FrequencyModel,
    /// The designs to evaluate, in file order.
    pub designs: Vec<Design>,
}

impl Study {
    /// The study's kind, as written in the file.
    pub fn kind(&self) -> &'static str {
        match self {
            Study::Reproduce(_) => "reproduce",
            Study::Evaluate(_) => "evaluate",
            Study::Simulate(_) => "simulate",
            Study::Search(s) => match s.kind {
                SearchKind::Pareto => "pareto",
                SearchKind::Optimise => "optimise",
                SearchKind::Sweep => "sweep",
            },
        }
    }
}

// ---- serde types: the file format ------------------------------------------

#[derive(schemars::JsonSchema, Deserialize)]
struct KindOnly {
    kind: Option<serde_json::Value>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReproduceFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    #[allow(dead_code)]
    plots: Option<String>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct EvaluateFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    #[allow(dead_code)]
    plots: Option<String>,
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: RoadFile,
    #[serde(default)]
    model: ModelFile,
    designs: Vec<DesignFile>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulateFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    #[allow(dead_code)]
    plots: Option<String>,
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: TimeRoadFile,
    #[serde(default)]
    hvrs_element: ElementFile,
    endstop: Option<EndstopFile>,
    #[serde(default)]
    integrator: IntegratorFile,
    record: Option<RecordFile>,
    designs: Vec<DesignFile>,
}

/// The road block of a simulation: the frequency-domain keys plus the profile's.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TimeRoadFile {
    class: String,
    speed_kmh: f64,
    class_value: ClassValueFile,
    generator: GeneratorFile,
    band_hz: [f64; 2],
    duration_s: f64,
    warmup_s: f64,
    seed: u64,
}

impl Default for TimeRoadFile {
    fn default() -> Self {
        let r = RoadFile::default();
        Self {
            class: r.class,
            speed_kmh: r.speed_kmh,
            class_value: r.class_value,
            generator: GeneratorFile::Harmonic,
            band_hz: [0.1, 100.0],
            duration_s: 100.0,
            warmup_s: 10.0,
            seed: 1,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum GeneratorFile {
    Harmonic,
    FilteredNoise,
}

#[derive(schemars::JsonSchema, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum ElementFile {
    #[default]
    Linear,
    GasSpring {
        #[serde(default = "default_return_ratio")]
        return_ratio: f64,
        #[serde(default = "default_gas_m")]
        m: f64,
        #[serde(default = "default_gas_p0")]
        p0_pa: f64,
        #[serde(default = "default_gas_l0")]
        l0_m: f64,
        #[serde(default = "default_gas_d")]
        d_m: f64,
    },
}

fn default_return_ratio() -> f64 {
    0.1
}
fn default_gas_m() -> f64 {
    GasSpring::paper().m
}
fn default_gas_p0() -> f64 {
    GasSpring::paper().p0
}
fn default_gas_l0() -> f64 {
    GasSpring::paper().l0
}
fn default_gas_d() -> f64 {
    GasSpring::paper().d
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct EndstopFile {
    suspension_stroke_m: Option<f64>,
    stiffness_n_m: Option<f64>,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
enum IntegratorFile {
    Rk4 {
        #[serde(default = "default_dt")]
        dt_s: f64,
    },
    Adaptive {
        #[serde(default = "default_rtol")]
        rtol: f64,
        #[serde(default = "default_atol")]
        atol: f64,
        #[serde(default = "default_dt_max")]
        dt_max_s: f64,
    },
}

impl Default for IntegratorFile {
    fn default() -> Self {
        IntegratorFile::Rk4 { dt_s: default_dt() }
    }
}

fn default_dt() -> f64 {
    1e-4
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-9
}
fn default_dt_max() -> f64 {
    1e-3
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RecordFile {
    dt_s: f64,
    welch_segment_s: f64,
    series: bool,
}

impl Default for RecordFile {
    fn default() -> Self {
        Self {
            dt_s: 1e-3,
            welch_segment_s: 10.0,
            series: false,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    #[allow(dead_code)]
    plots: Option<String>,
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: RoadFile,
    #[serde(default)]
    model: SearchModelFile,
    #[serde(default)]
    configuration: ConfigurationFile,
    #[serde(default)]
    variables: VariablesFile,
    #[serde(default)]
    objectives: Vec<String>,
    #[serde(default)]
    constraints: Vec<ConstraintFile>,
    #[serde(default = "default_seed")]
    seed: u64,
    #[serde(default)]
    exploration: ExplorationFile,
    #[serde(default)]
    refinement: RefinementFile,
    hypervolume_reference: Option<Vec<f64>>,
    #[serde(default)]
    verify: VerifyFile,
    start: Option<DesignFile>,
    #[serde(default)]
    sweep: SweepFile,
    #[serde(default)]
    format: FormatFile,
}

fn default_seed() -> u64 {
    1
}

#[derive(schemars::JsonSchema, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
struct SearchModelFile {
    blend: Option<BlendFile>,
    grid: GridFile,
    spectrum: SpectrumFile,
}

#[derive(schemars::JsonSchema, Deserialize, Default, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum SpectrumFile {
    #[default]
    Band,
    Exact,
}

#[derive(schemars::JsonSchema, Deserialize, Default, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum ConfigurationFile {
    #[default]
    Hvrs,
    Traditional,
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy)]
#[serde(untagged)]
enum VariableFile {
    Fixed(f64),
    Range([f64; 2]),
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct VariablesFile {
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

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintFile {
    metric: String,
    max: f64,
    relative_to: Option<RelativeFile>,
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RelativeFile {
    TraditionalReference,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct ExplorationFile {
    samples: usize,
}

impl Default for ExplorationFile {
    fn default() -> Self {
        Self { samples: 16384 }
    }
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RefinementFile {
    levels: usize,
    starts: usize,
    max_iterations: usize,
}

impl Default for RefinementFile {
    fn default() -> Self {
        Self {
            levels: 24,
            starts: 2,
            max_iterations: 40,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(untagged)]
enum VerifyFile {
    Switch(bool),
    Spec(VerifySpecFile),
}

impl Default for VerifyFile {
    fn default() -> Self {
        VerifyFile::Switch(true)
    }
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
struct VerifySpecFile {
    #[serde(default)]
    hvrs_element: ElementFile,
    #[serde(default = "default_verify_duration")]
    duration_s: f64,
}

fn default_verify_duration() -> f64 {
    20.0
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct SweepFile {
    method: SweepMethodFile,
    samples: usize,
    points_per_variable: usize,
}

impl Default for SweepFile {
    fn default() -> Self {
        Self {
            method: SweepMethodFile::Sobol,
            samples: 1024,
            points_per_variable: 5,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum SweepMethodFile {
    Sobol,
    Grid,
}

#[derive(schemars::JsonSchema, Deserialize, Default, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum FormatFile {
    #[default]
    Json,
    Csv,
}

/// The vehicle block; every key defaults to the paper's Table 1 (SI units).
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct VehicleFile {
    ms: f64,
    mu: f64,
    ks: f64,
    ku: f64,
    cu: f64,
    g: f64,
}

impl Default for VehicleFile {
    fn default() -> Self {
        let v = Vehicle::paper();
        Self {
            ms: v.ms(),
            mu: v.mu(),
            ks: v.ks(),
            ku: v.ku(),
            cu: v.cu(),
            g: v.g(),
        }
    }
}

/// The road block: ISO 8608 class and speed.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct RoadFile {
    class: String,
    speed_kmh: f64,
    class_value: ClassValueFile,
}

impl Default for RoadFile {
    fn default() -> Self {
        Self {
            class: "D".into(),
            speed_kmh: 60.0,
            class_value: ClassValueFile::GeometricMean,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum ClassValueFile {
    GeometricMean,
    UpperLimit,
}

/// The model block: the blend and the frequency grid.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct ModelFile {
    blend: BlendFile,
    grid: GridFile,
}

impl Default for ModelFile {
    fn default() -> Self {
        Self {
            blend: BlendFile::Velocity,
            grid: GridFile::default(),
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum BlendFile {
    None,
    Velocity,
    Displacement,
}

#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct GridFile {
    f_min_hz: f64,
    f_max_hz: f64,
    points: usize,
    spacing: SpacingFile,
}

impl Default for GridFile {
    fn default() -> Self {
        Self {
            f_min_hz: 0.1,
            f_max_hz: 100.0,
            points: 1000,
            spacing: SpacingFile::Linear,
        }
    }
}

#[derive(schemars::JsonSchema, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum SpacingFile {
    Linear,
    Log,
}

/// One design: the five dimensionless variables, all required.
#[derive(schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DesignFile {
    delta: f64,
    chi: f64,
    varsigma: f64,
    u_h: f64,
    xi: f64,
}

// ---- parsing and validation --------------------------------------------------

/// Reads, parses and validates a study file.
pub fn load(path: &Path) -> Result<Study, StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and validates study text; `path` is used in messages only.
pub fn parse(text: &str, path: &Path) -> Result<Study, StudyError> {
    let ctx = Ctx { path };
    let top: serde_json::Value =
        serde_json::from_str(text).map_err(|e| ctx.syntax(String::new(), e))?;
    if !top.is_object() {
        return Err(ctx.value("(top level)", "a study must be a JSON object", &top));
    }
    let kind = typed::<KindOnly>(text, &ctx)?.kind;
    let kind_str = match &kind {
        Some(serde_json::Value::String(s)) => s.as_str(),
        Some(other) => return Err(ctx.value("kind", "must be a string", other)),
        None => {
            return Err(ctx.value(
                "kind",
                &format!("missing; one of {}", KINDS.join(", ")),
                &serde_json::Value::Null,
            ));
        }
    };
    match kind_str {
        "reproduce" => {
            let f: ReproduceFile = typed(text, &ctx)?;
            Ok(Study::Reproduce(ReproduceStudy {
                description: f.description,
            }))
        }
        "evaluate" => {
            let f: EvaluateFile = typed(text, &ctx)?;
            let model = frequency_model(&f.vehicle, &f.road, &f.model, &ctx)?;
            if f.designs.is_empty() {
                return Err(ctx.value(
                    "designs",
                    "needs at least one design",
                    &serde_json::json!([]),
                ));
            }
            let designs = f
                .designs
                .iter()
                .enumerate()
                .map(|(i, d)| design(d, &format!("designs[{i}]"), &ctx))
                .collect::<Result<_, _>>()?;
            Ok(Study::Evaluate(Box::new(EvaluateStudy {
                description: f.description,
                model,
                designs,
            })))
        }
        "simulate" => {
            let f: SimulateFile = typed(text, &ctx)?;
            Ok(Study::Simulate(Box::new(simulate_study(f, &ctx)?)))
        }
        "pareto" | "optimise" | "sweep" => {
            let f: SearchFile = typed(text, &ctx)?;
            let kind = match kind_str {
                "pareto" => SearchKind::Pareto,
                "optimise" => SearchKind::Optimise,
                _ => SearchKind::Sweep,
            };
            Ok(Study::Search(Box::new(search_study(kind, f, &ctx)?)))
        }
        other => Err(ctx.value(
            "kind",
            &format!("unknown study kind; one of {}", KINDS.join(", ")),
            &serde_json::Value::String(other.into()),
        )),
    }
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    /// Checks that `value` at `field` is finite and positive.
    fn positive(&self, field: &str, value: f64) -> Result<f64, StudyError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.value(
                field,
                "must be finite and positive",
                &serde_json::json!(value),
            ))
        }
    }

    fn file(&self) -> PathBuf {
        self.path.to_path_buf()
    }

    fn syntax(&self, field: String, e: serde_json::Error) -> StudyError {
        let msg = e.to_string();
        // serde_json appends " at line L column C"; keep the message without it.
        let message = msg
            .rsplit_once(" at line ")
            .map_or(msg.clone(), |(m, _)| m.to_string());
        StudyError::Syntax {
            path: self.file(),
            field,
            message,
            line: e.line(),
            column: e.column(),
        }
    }

    fn value(&self, field: &str, message: &str, got: &serde_json::Value) -> StudyError {
        StudyError::Value {
            path: self.file(),
            field: field.into(),
            message: message.into(),
            got: got.to_string(),
        }
    }

    /// Maps a model error about `field` (a name such as `xi`) under `prefix`.
    fn model(&self, prefix: &str, e: ModelError) -> StudyError {
        let (field, value, message) = match &e {
            ModelError::NotPositive { field, value } => {
                (*field, *value, "must be finite and positive")
            }
            ModelError::Negative { field, value } => {
                (*field, *value, "must be finite and non-negative")
            }
            _ => {
                return StudyError::Value {
                    path: self.file(),
                    field: prefix.into(),
                    message: e.to_string(),
                    got: "-".into(),
                };
            }
        };
        StudyError::Value {
            path: self.file(),
            field: if prefix.is_empty() {
                field.into()
            } else {
                format!("{prefix}.{field}")
            },
            message: message.into(),
            got: json_number(value),
        }
    }
}

/// A number as JSON would write it (NaN and infinities cannot come from JSON,
/// but derived values may be non-finite).
fn json_number(v: f64) -> String {
    serde_json::Number::from_f64(v).map_or_else(|| v.to_string(), |n| n.to_string())
}

/// Deserialises `text` into `T`, reporting the JSON path of a failing field.
fn typed<T: serde::de::DeserializeOwned>(text: &str, ctx: &Ctx) -> Result<T, StudyError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        ctx.syntax(
            if field == "." { String::new() } else { field },
            e.into_inner(),
        )
    })
}

fn frequency_model(
    v: &VehicleFile,
    r: &RoadFile,
    m: &ModelFile,
    ctx: &Ctx,
) -> Result<FrequencyModel, StudyError> {
    let vehicle =
        Vehicle::new(v.ms, v.mu, v.ks, v.ku, v.cu, v.g).map_err(|e| ctx.model("vehicle", e))?;
    let class = RoadClass::from_letter(&r.class).map_err(|_| {
        ctx.value(
            "road.class",
            "must be an ISO 8608 class A, B, C, D, E, F, G or H",
            &serde_json::Value::String(r.class.clone()),
        )
    })?;
    let road = Road::from_kmh(class, r.speed_kmh)
        .map_err(|e| ctx.model("road", e))?
        .with_class_value(match r.class_value {
            ClassValueFile::GeometricMean => ClassValue::GeometricMean,
            ClassValueFile::UpperLimit => ClassValue::UpperLimit,
        });
    let g = &m.grid;
    ctx.positive("model.grid.f_min_hz", g.f_min_hz)?;
    if !(g.f_max_hz.is_finite() && g.f_max_hz > g.f_min_hz) {
        return Err(ctx.value(
            "model.grid.f_max_hz",
            &format!("must be finite and above f_min_hz = {}", g.f_min_hz),
            &serde_json::json!(g.f_max_hz),
        ));
    }
    if g.points < 2 {
        return Err(ctx.value(
            "model.grid.points",
            "needs at least 2 points",
            &serde_json::json!(g.points),
        ));
    }
    let paper_grid = g.spacing == SpacingFile::Linear
        && g.f_min_hz == 0.1
        && g.f_max_hz == 100.0
        && g.points == 1000;
    let grid = if paper_grid {
        FrequencyGrid::paper()
    } else if g.spacing == SpacingFile::Linear {
        FrequencyGrid::linear(g.f_min_hz, g.f_max_hz, g.points)
            .map_err(|e| ctx.model("model.grid", e))?
    } else {
        FrequencyGrid::logarithmic(g.f_min_hz, g.f_max_hz, g.points)
            .map_err(|e| ctx.model("model.grid", e))?
    };
    let blend = match m.blend {
        BlendFile::None => Blend::None,
        BlendFile::Velocity => Blend::Velocity,
        BlendFile::Displacement => Blend::Displacement,
    };
    FrequencyModel::new(vehicle, road, grid, blend).map_err(|e| ctx.model("model", e))
}

fn design(d: &DesignFile, prefix: &str, ctx: &Ctx) -> Result<Design, StudyError> {
    Design::new(d.delta, d.chi, d.varsigma, d.u_h, d.xi).map_err(|e| ctx.model(prefix, e))
}

/// Sample spacing of the road for the adaptive integrator, s.
pub const ADAPTIVE_ROAD_SPACING: f64 = 5e-5;

fn simulate_study(f: SimulateFile, ctx: &Ctx) -> Result<SimulateStudy, StudyError> {
    let r = &f.road;
    let road_file = RoadFile {
        class: r.class.clone(),
        speed_kmh: r.speed_kmh,
        class_value: r.class_value,
    };
    let model = frequency_model(&f.vehicle, &road_file, &ModelFile::default(), ctx)?;
    let num = |field: &str, v: f64, msg: &str| ctx.value(field, msg, &serde_json::json!(v));
    let [lo, hi] = r.band_hz;
    ctx.positive("road.band_hz[0]", lo)?;
    if !(hi.is_finite() && hi > lo) {
        return Err(num(
            "road.band_hz[1]",
            hi,
            &format!("must be finite and above band_hz[0] = {lo}"),
        ));
    }
    ctx.positive("road.duration_s", r.duration_s)?;
    if !(r.warmup_s.is_finite() && r.warmup_s >= 0.0) {
        return Err(num(
            "road.warmup_s",
            r.warmup_s,
            "must be finite and non-negative",
        ));
    }
    if r.duration_s * lo < 1.0 {
        return Err(num(
            "road.duration_s",
            r.duration_s,
            &format!(
                "must hold at least one period of the lowest band frequency ({} s)",
                1.0 / lo
            ),
        ));
    }
    let profile = ProfileSpec {
        road: *model.road(),
        generator: match r.generator {
            GeneratorFile::Harmonic => Generator::Harmonic,
            GeneratorFile::FilteredNoise => Generator::FilteredNoise,
        },
        band_hz: (lo, hi),
        duration_s: r.duration_s,
        seed: r.seed,
    };
    let element = match f.hvrs_element {
        ElementFile::Linear => ElementChoice::Linear,
        ElementFile::GasSpring {
            return_ratio,
            m,
            p0_pa,
            l0_m,
            d_m,
        } => {
            if !(return_ratio.is_finite() && return_ratio >= 0.0) {
                return Err(num(
                    "hvrs_element.return_ratio",
                    return_ratio,
                    "must be finite and non-negative",
                ));
            }
            let gas = GasSpring::new(m, p0_pa, l0_m, d_m).map_err(|e| ctx.model("", e))?;
            ElementChoice::GasSpring { gas, return_ratio }
        }
    };
    let endstop = match f.endstop {
        None => None,
        Some(e) => {
            for (field, v) in [
                ("endstop.suspension_stroke_m", e.suspension_stroke_m),
                ("endstop.stiffness_n_m", e.stiffness_n_m),
            ] {
                if let Some(v) = v {
                    ctx.positive(field, v)?;
                }
            }
            Some(EndstopChoice {
                suspension_stroke_m: e.suspension_stroke_m,
                stiffness_n_m: e.stiffness_n_m,
            })
        }
    };
    let integrator = match f.integrator {
        IntegratorFile::Rk4 { dt_s } => {
            ctx.positive("integrator.dt_s", dt_s)?;
            if 0.5 / hi <= dt_s / 2.0 {
                return Err(num(
                    "integrator.dt_s",
                    dt_s,
                    &format!(
                        "the road sampled at dt/2 must resolve the band edge {hi} Hz: dt < {} s",
                        1.0 / hi
                    ),
                ));
            }
            let steps = r.duration_s / dt_s;
            if (steps - steps.round()).abs() > 1e-6 * steps {
                return Err(num(
                    "integrator.dt_s",
                    dt_s,
                    &format!("must divide road.duration_s = {} s", r.duration_s),
                ));
            }
            Integrator::Rk4 { dt: dt_s }
        }
        IntegratorFile::Adaptive {
            rtol,
            atol,
            dt_max_s,
        } => {
            for (field, v) in [
                ("integrator.rtol", rtol),
                ("integrator.atol", atol),
                ("integrator.dt_max_s", dt_max_s),
            ] {
                ctx.positive(field, v)?;
            }
            Integrator::Adaptive {
                rtol,
                atol,
                dt_max: dt_max_s,
            }
        }
    };
    let (record_dt, welch_segment_s, export_series) = match &f.record {
        None => (None, 10.0, false),
        Some(rec) => {
            if !(rec.dt_s.is_finite() && rec.dt_s > 0.0 && rec.dt_s < 0.5 / hi) {
                return Err(num(
                    "record.dt_s",
                    rec.dt_s,
                    &format!("must be positive and below 1/(2·{hi} Hz)"),
                ));
            }
            if !(rec.welch_segment_s.is_finite()
                && rec.welch_segment_s > 0.0
                && rec.welch_segment_s <= r.duration_s)
            {
                return Err(num(
                    "record.welch_segment_s",
                    rec.welch_segment_s,
                    "must be positive and at most road.duration_s",
                ));
            }
            (Some(rec.dt_s), rec.welch_segment_s, rec.series)
        }
    };
    if f.designs.is_empty() {
        return Err(ctx.value(
            "designs",
            "needs at least one design",
            &serde_json::json!([]),
        ));
    }
    let designs = f
        .designs
        .iter()
        .enumerate()
        .map(|(i, d)| design(d, &format!("designs[{i}]"), ctx))
        .collect::<Result<_, _>>()?;
    Ok(SimulateStudy {
        description: f.description,
        model,
        profile,
        element,
        endstop,
        config: SimulationConfig {
            integrator,
            warmup_s: r.warmup_s,
            record_dt,
            welch_segment_s,
        },
        export_series,
        designs,
    })
}

fn element_choice(f: &ElementFile, prefix: &str, ctx: &Ctx) -> Result<ElementChoice, StudyError> {
    Ok(match *f {
        ElementFile::Linear => ElementChoice::Linear,
        ElementFile::GasSpring {
            return_ratio,
            m,
            p0_pa,
            l0_m,
            d_m,
        } => {
            if !(return_ratio.is_finite() && return_ratio >= 0.0) {
                return Err(ctx.value(
                    &format!("{prefix}.return_ratio"),
                    "must be finite and non-negative",
                    &serde_json::json!(return_ratio),
                ));
            }
            let gas = GasSpring::new(m, p0_pa, l0_m, d_m).map_err(|e| ctx.model("", e))?;
            ElementChoice::GasSpring { gas, return_ratio }
        }
    })
}

fn search_study(kind: SearchKind, f: SearchFile, ctx: &Ctx) -> Result<SearchStudy, StudyError> {
    use crate::search::problem::{
        Configuration, Constraint, Evaluator, Problem, Variable, exact_metrics,
    };
    let exact = f.model.spectrum == SpectrumFile::Exact;
    let blend = match (f.model.blend, exact) {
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
    let model_file = ModelFile {
        blend,
        grid: f.model.grid,
    };
    let model = frequency_model(&f.vehicle, &f.road, &model_file, ctx)?;
    // Variables.
    let files = [
        f.variables.delta,
        f.variables.chi,
        f.variables.varsigma,
        f.variables.u_h,
        f.variables.xi,
    ];
    let mut variables = [Variable::Fixed(0.0); 5];
    for (i, (name, v)) in crate::search::problem::VARIABLES
        .iter()
        .zip(files)
        .enumerate()
    {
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
    let configuration = match f.configuration {
        ConfigurationFile::Hvrs => Configuration::Hvrs,
        ConfigurationFile::Traditional => Configuration::Traditional,
    };
    let evaluator = if exact {
        Evaluator::Exact {
            vehicle: *model.vehicle(),
            road: *model.road(),
        }
    } else {
        Evaluator::Band(model.clone())
    };
    // Objectives.
    let metric = |name: &str, field: &str| -> Result<suspension::Metric, StudyError> {
        let m = suspension::Metric::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = suspension::Metric::ALL.iter().map(|m| m.name()).collect();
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
        Ok(m)
    };
    let mut objectives = Vec::new();
    for (i, name) in f.objectives.iter().enumerate() {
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
    let (lo, hi) = match kind {
        SearchKind::Pareto => (2, 3),
        SearchKind::Optimise => (1, 1),
        SearchKind::Sweep => (0, usize::MAX),
    };
    if objectives.len() < lo || objectives.len() > hi {
        let need = match kind {
            SearchKind::Pareto => "two or three objectives",
            _ => "exactly one objective",
        };
        return Err(ctx.value(
            "objectives",
            &format!("needs {need}"),
            &serde_json::json!(f.objectives),
        ));
    }
    // The traditional reference: ξ = 0.25 with cs = 9613 N·s/m (the paper's design).
    let reference = if exact {
        let net = suspension::Network::traditional(model.vehicle(), suspension::design::PAPER_CS)
            .map_err(|e| ctx.model("vehicle", e))?;
        exact_metrics(&net, model.road().velocity_psd()).map_err(|e| ctx.model("model", e))?
    } else {
        model
            .evaluate(&Design::paper())
            .map_err(|e| ctx.model("model", e))?
            .traditional
    };
    let mut constraints = Vec::new();
    let mut constraint_specs = Vec::new();
    for (i, c) in f.constraints.iter().enumerate() {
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
        constraint_specs.push(ConstraintSpec {
            metric: c.metric.clone(),
            max: c.max,
            relative,
        });
    }
    let problem = Problem::new(variables, objectives, constraints, configuration, evaluator);
    let dim = problem.dim();
    if dim == 0 && kind != SearchKind::Sweep {
        return Err(ctx.value(
            "variables",
            "needs at least one range to search",
            &serde_json::Value::Null,
        ));
    }
    if f.exploration.samples == 0 {
        return Err(ctx.value(
            "exploration.samples",
            "must be at least 1",
            &serde_json::json!(0),
        ));
    }
    if f.refinement.levels < 2 || f.refinement.starts == 0 || f.refinement.max_iterations == 0 {
        return Err(ctx.value(
            "refinement",
            "levels ≥ 2, starts ≥ 1 and max_iterations ≥ 1",
            &serde_json::json!([
                f.refinement.levels,
                f.refinement.starts,
                f.refinement.max_iterations
            ]),
        ));
    }
    if let Some(r) = &f.hypervolume_reference
        && (r.len() != problem.objectives.len() || r.iter().any(|v| !v.is_finite()))
    {
        return Err(ctx.value(
            "hypervolume_reference",
            &format!(
                "needs {} finite values, one per objective",
                problem.objectives.len()
            ),
            &serde_json::json!(r),
        ));
    }
    let verify = match &f.verify {
        VerifyFile::Switch(false) => None,
        VerifyFile::Switch(true) => Some(VerifySpec {
            element: ElementChoice::Linear,
            duration_s: default_verify_duration(),
        }),
        VerifyFile::Spec(v) => {
            if !(v.duration_s.is_finite() && v.duration_s >= 10.0) {
                return Err(ctx.value(
                    "verify.duration_s",
                    "must be at least 10 s (one period of 0.1 Hz)",
                    &serde_json::json!(v.duration_s),
                ));
            }
            Some(VerifySpec {
                element: element_choice(&v.hvrs_element, "verify.hvrs_element", ctx)?,
                duration_s: v.duration_s,
            })
        }
    };
    let start = match &f.start {
        Some(d) => Some(design(d, "start", ctx)?),
        None => None,
    };
    let sweep = match f.sweep.method {
        SweepMethodFile::Sobol => {
            if f.sweep.samples == 0 {
                return Err(ctx.value(
                    "sweep.samples",
                    "must be at least 1",
                    &serde_json::json!(0),
                ));
            }
            SweepMethod::Sobol(f.sweep.samples)
        }
        SweepMethodFile::Grid => {
            let k = f.sweep.points_per_variable;
            if k == 0 || (k as f64).powi(dim as i32) > 1e7 {
                return Err(ctx.value(
                    "sweep.points_per_variable",
                    &format!(
                        "must be at least 1 and give at most 1e7 designs over {dim} variables"
                    ),
                    &serde_json::json!(k),
                ));
            }
            SweepMethod::Grid(k)
        }
    };
    Ok(SearchStudy {
        kind,
        description: f.description,
        problem,
        model,
        constraint_specs,
        reference,
        seed: f.seed,
        samples: f.exploration.samples,
        levels: f.refinement.levels,
        starts: f.refinement.starts,
        max_iterations: f.refinement.max_iterations,
        reference_point: f.hypervolume_reference,
        verify,
        start,
        sweep,
        csv: f.format == FormatFile::Csv,
    })
}

/// The JSON Schema of study files: one alternative per kind, each with its
/// `kind` fixed, unknown keys forbidden (as the parser does).
pub fn schema() -> serde_json::Value {
    fn of<T: schemars::JsonSchema>(kinds: &[&str]) -> serde_json::Value {
        let mut v = serde_json::to_value(schemars::schema_for!(T)).unwrap_or_default();
        v["properties"]["kind"] = if kinds.len() == 1 {
            serde_json::json!({"const": kinds[0]})
        } else {
            serde_json::json!({"enum": kinds})
        };
        v
    }
    let alternatives = [
        of::<ReproduceFile>(&["reproduce"]),
        of::<EvaluateFile>(&["evaluate"]),
        of::<SimulateFile>(&["simulate"]),
        of::<SearchFile>(&["pareto", "optimise", "sweep"]),
    ];
    let mut defs = serde_json::Map::new();
    let mut one_of = Vec::new();
    for mut a in alternatives {
        if let Some(serde_json::Value::Object(d)) =
            a.as_object_mut().and_then(|o| o.remove("$defs"))
        {
            defs.extend(d);
        }
        if let Some(o) = a.as_object_mut() {
            o.remove("$schema");
        }
        one_of.push(a);
    }
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "optimize study file",
        "description": "A study for the optimize tool: its kind selects the job; docs/study-format.md explains every key with units and defaults.",
        "oneOf": one_of,
        "$defs": defs,
    })
}

/// The study's `"plots"` directory, if it names one (the parser has checked
/// that it is a string).
pub fn plots_key(text: &str) -> Option<PathBuf> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("plots")?.as_str().map(PathBuf::from)
}

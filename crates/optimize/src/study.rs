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
pub const KINDS: &[&str] = &["reproduce", "evaluate", "simulate"];

/// A parsed and validated study.
#[derive(Debug, Clone)]
pub enum Study {
    /// Reproduce the paper's tables with the paper's vehicle, road and grid.
    Reproduce(ReproduceStudy),
    /// Evaluate a list of designs.
    Evaluate(Box<EvaluateStudy>),
    /// Simulate a list of designs in the time domain.
    Simulate(Box<SimulateStudy>),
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
        }
    }
}

// ---- serde types: the file format ------------------------------------------

#[derive(Deserialize)]
struct KindOnly {
    kind: Option<serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReproduceFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EvaluateFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
    #[serde(default)]
    vehicle: VehicleFile,
    #[serde(default)]
    road: RoadFile,
    #[serde(default)]
    model: ModelFile,
    designs: Vec<DesignFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulateFile {
    #[allow(dead_code)]
    kind: String,
    description: Option<String>,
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
#[derive(Deserialize)]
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

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum GeneratorFile {
    Harmonic,
    FilteredNoise,
}

#[derive(Deserialize, Default)]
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EndstopFile {
    suspension_stroke_m: Option<f64>,
    stiffness_n_m: Option<f64>,
}

#[derive(Deserialize)]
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

#[derive(Deserialize)]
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

/// The vehicle block; every key defaults to the paper's Table 1 (SI units).
#[derive(Deserialize)]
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
#[derive(Deserialize)]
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

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum ClassValueFile {
    GeometricMean,
    UpperLimit,
}

/// The model block: the blend and the frequency grid.
#[derive(Deserialize)]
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

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum BlendFile {
    None,
    Velocity,
    Displacement,
}

#[derive(Deserialize)]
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

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum SpacingFile {
    Linear,
    Log,
}

/// One design: the five dimensionless variables, all required.
#[derive(Deserialize)]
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
    if !(g.f_min_hz.is_finite() && g.f_min_hz > 0.0) {
        return Err(ctx.value(
            "model.grid.f_min_hz",
            "must be finite and positive",
            &serde_json::json!(g.f_min_hz),
        ));
    }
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
    if !(lo.is_finite() && lo > 0.0) {
        return Err(num("road.band_hz[0]", lo, "must be finite and positive"));
    }
    if !(hi.is_finite() && hi > lo) {
        return Err(num(
            "road.band_hz[1]",
            hi,
            &format!("must be finite and above band_hz[0] = {lo}"),
        ));
    }
    if !(r.duration_s.is_finite() && r.duration_s > 0.0) {
        return Err(num(
            "road.duration_s",
            r.duration_s,
            "must be finite and positive",
        ));
    }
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
                if let Some(v) = v
                    && !(v.is_finite() && v > 0.0)
                {
                    return Err(num(field, v, "must be finite and positive"));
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
            if !(dt_s.is_finite() && dt_s > 0.0) {
                return Err(num("integrator.dt_s", dt_s, "must be finite and positive"));
            }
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
                if !(v.is_finite() && v > 0.0) {
                    return Err(num(field, v, "must be finite and positive"));
                }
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

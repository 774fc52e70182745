//! The library for callers that hold designs as arrays rather than study
//! files (the `hvrs` Python module, `crates/python`): a batch of designs
//! evaluated as the `evaluate` kind evaluates a study's ([`Batch`]), a
//! search study's problem evaluated at many points ([`SearchProblem`]: what
//! a peer optimiser such as pymoo needs), and a study run into memory with
//! a caller's stop flag in place of the process's Ctrl-C handler
//! ([`run_stoppable`]).
//!
//! Every number is the CLI's: a [`Batch`] computes each row with the
//! evaluate kind's model, needs and order of operations (so its metrics
//! equal the `evaluate` kind's bit for bit), a [`SearchProblem`] is the
//! search kinds' [`SuspensionProblem`], and [`run_stoppable`] writes the
//! document [`crate::run`] writes. Bad input is a [`StudyError`] naming the
//! field, in the words of the CLI's messages.

use crate::error::StudyError;
use crate::output::Target;
use crate::problem::SuspensionProblem;
use crate::report::Conventions;
use crate::study::designs::DesignFile;
use crate::study::metrics::MetricSet;
use crate::study::model::{BlendFile, GridFile, frequency_model};
use crate::study::road::RoadFile;
use crate::study::scenario::{Scenario, ScenarioFile, ScenarioInfo};
use crate::study::vehicle::VehicleFile;
use crate::study::{All, Ctx, Keyed, Study, StudyKind};
use crate::{Outcome, RunOptions};
use rayon::prelude::*;
use serde::Deserialize;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use suspension::frequency::fast::Needs;
use suspension::{Design, FrequencyModel, Metric, Metrics};

/// Rows computed between two looks at the stop flag (the evaluate kind's
/// chunk).
pub const CHUNK: usize = 1024;

/// The names of the design variables, in the order of a design's five
/// numbers everywhere (δ, χ, ς, u_h, ξ).
pub const VARIABLES: [&str; 5] = crate::problem::VARIABLES;

/// What a batch is evaluated in: the keys of an `evaluate` study besides its
/// designs, each with the study file's default.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchFile {
    /// The quarter car (default: the paper's Table 1).
    #[serde(default)]
    vehicle: VehicleFile,
    /// The road (default: ISO 8608 class D at 60 km/h).
    #[serde(default)]
    road: RoadFile,
    /// The paper's P(H) blend: "velocity" (default), "displacement" or "none".
    #[serde(default = "velocity")]
    blend: BlendFile,
    /// The band the metrics are integrated over: an evaluate study's
    /// `model.grid` (default: the paper's 1000 points, 0.1–100 Hz).
    #[serde(default)]
    spectrum: GridFile,
    /// The metrics reported, by name (default: every metric).
    metrics: Option<Vec<String>>,
    /// Named cases every design is evaluated in (the design is hardware on
    /// the batch's vehicle).
    #[serde(default)]
    scenarios: Vec<ScenarioFile>,
}

fn velocity() -> BlendFile {
    BlendFile::Velocity
}

/// A validated batch: the evaluate kind's model, metrics and scenarios.
#[derive(Debug)]
pub struct Batch {
    model: FrequencyModel,
    metrics: MetricSet,
    scenarios: Vec<Scenario>,
    /// The model of each scenario (one, the batch's own, without any).
    models: Vec<(Option<String>, FrequencyModel)>,
}

/// Why a batch stopped before its last row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("stopped before every design was evaluated")]
pub struct Stopped;

/// One section of a batch's result (`traditional`, `hvrs`, `hvrs_linear`):
/// each reported metric's value at every row, NaN where the row failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The section's name, as in an evaluate result.
    pub name: &'static str,
    /// Each reported metric (SI, [`Metric::unit`]) and its values, row by
    /// row (design by design, the scenarios of a design side by side).
    pub values: Vec<(Metric, Vec<f64>)>,
}

/// A batch's numbers: rows are design × scenario, design-major (row
/// `i·k + j` is design i in scenario j of k; k = 1 without scenarios).
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// Designs.
    pub designs: usize,
    /// Scenarios per design (1 without scenarios).
    pub per_design: usize,
    /// The traditional suspension at the same ξ, the HVRS under the blend,
    /// the unblended HVRS.
    pub sections: [Section; 3],
    /// True where the row could not be evaluated (its metrics are NaN).
    pub failed: Vec<bool>,
    /// Why, for each failed row: its index and the reason (the CLI's
    /// `infeasible` text, or the design's error naming `designs[i]`).
    pub reasons: Vec<(usize, String)>,
}

/// The three sections of a result, with what each means.
pub const SECTIONS: [(&str, &str); 3] = [
    (
        "traditional",
        "the traditional 2-DOF suspension with the same shock absorber (only xi matters): the reference",
    ),
    (
        "hvrs",
        "the HVRS 3-DOF suspension under the study's P(H) blend: the paper's method (with blend none, the linear model)",
    ),
    (
        "hvrs_linear",
        "the HVRS 3-DOF suspension in the unblended linear model: the physical one (what a real HVRS would dissipate)",
    ),
];

impl Batch {
    /// Parses and validates a batch's keys (`text` a JSON object of
    /// [`BatchFile`]); `path` names the caller in messages.
    pub fn from_text(text: &str, path: &Path) -> Result<Self, StudyError> {
        let ctx = Ctx::new(path).with_schema(crate::kinds::schema);
        let f: BatchFile = ctx.typed(text)?;
        Self::validate(f, &ctx)
    }

    fn validate(f: BatchFile, ctx: &Ctx) -> Result<Self, StudyError> {
        let (vehicle, road, grid, scenarios, metrics) = (
            f.vehicle.resolve(ctx),
            f.road.resolve(ctx),
            f.spectrum.resolve(ctx),
            crate::study::scenario::resolve(&f.scenarios, &f.vehicle, &f.road, ctx),
            MetricSet::resolve(f.metrics.as_deref(), "metrics", ctx),
        )
            .all()
            .map_err(|e| renamed(e, "model.grid", "spectrum"))?;
        let model = frequency_model(vehicle, road, grid, f.blend.blend(), ctx)?;
        Ok(Self {
            metrics,
            models: crate::study::scenario::models(&model, &scenarios),
            scenarios,
            model,
        })
    }

    /// The metrics reported, in result order.
    pub fn metrics(&self) -> &MetricSet {
        &self.metrics
    }

    /// Scenarios each design is evaluated in (1 without scenarios).
    pub fn per_design(&self) -> usize {
        self.models.len()
    }

    /// The scenarios as an evaluate result reports them (empty without).
    pub fn scenarios(&self) -> Vec<ScenarioInfo> {
        self.scenarios.iter().map(|s| s.info()).collect()
    }

    /// The conventions the numbers depend on (grid, road, blend and its M,
    /// vehicle), as in an evaluate result.
    pub fn conventions(&self) -> Conventions {
        Conventions::of(&self.model)
    }

    /// Evaluates `n` designs, design `i` given by `design(i)` (its five
    /// numbers in [`VARIABLES`] order), in parallel on the current rayon
    /// pool, `CHUNK` rows at a time; stops between chunks once `stop` is
    /// set. A design the study format refuses (not finite and positive,
    /// implausible, or refused by the model) fails in every scenario with
    /// the CLI's message for `designs[i]`; a row the model cannot evaluate
    /// fails with its reason. Failed rows are NaN in every section.
    pub fn evaluate(
        &self,
        n: usize,
        design: impl Fn(usize) -> [f64; 5] + Sync,
        stop: &AtomicBool,
    ) -> Result<Evaluated, Stopped> {
        let k = self.per_design();
        let rows = n * k;
        let needs = self.metrics.needs();
        let chosen = self.metrics.metrics();
        let mut sections = SECTIONS.map(|(name, _)| Section {
            name,
            values: chosen.iter().map(|&m| (m, vec![f64::NAN; rows])).collect(),
        });
        let mut failed = vec![false; rows];
        let mut reasons = Vec::new();
        let mut start = 0;
        while start < n {
            if stop.load(Ordering::Relaxed) {
                return Err(Stopped);
            }
            let end = (start + CHUNK.div_ceil(k)).min(n);
            let chunk: Vec<Row> = (start * k..end * k)
                .into_par_iter()
                .map(|r| self.row(r / k, &self.models[r % k].1, &design, needs))
                .collect();
            for (j, row) in chunk.into_iter().enumerate() {
                let r = start * k + j;
                match row {
                    Ok(pair) => {
                        for (s, m) in sections.iter_mut().zip(pair.iter()) {
                            for (metric, values) in &mut s.values {
                                values[r] = metric.get(m);
                            }
                        }
                    }
                    Err(reason) => {
                        failed[r] = true;
                        reasons.push((r, reason));
                    }
                }
            }
            start = end;
        }
        Ok(Evaluated {
            designs: n,
            per_design: k,
            sections,
            failed,
            reasons,
        })
    }

    /// Design `i` in one model: the three sections' metrics, or why not.
    fn row(
        &self,
        i: usize,
        model: &FrequencyModel,
        design: &(impl Fn(usize) -> [f64; 5] + Sync),
        needs: Needs,
    ) -> Row {
        let d = checked_design(i, design(i))?;
        let m = model.evaluate_with(&d, needs).map_err(|e| e.to_string())?;
        Ok([m.traditional, m.hvrs, m.hvrs_linear])
    }
}

type Row = Result<[Metrics; 3], String>;

/// Design `i` as an evaluate study's `designs[i]` would be resolved: the
/// same checks, in the same words (without the study file's name).
pub fn checked_design(i: usize, v: [f64; 5]) -> Result<Design, String> {
    let good = VARIABLES
        .iter()
        .zip(v)
        .all(|(name, x)| x.is_finite() && x > 0.0 && crate::study::plausible::within(name, x));
    if good && let Ok(d) = Design::new(v[0], v[1], v[2], v[3], v[4]) {
        return Ok(d);
    }
    // The slow path, for a message only: a value JSON cannot hold is said
    // here; any other goes through the study format's own checks.
    let field = format!("designs[{i}]");
    if let Some((name, x)) = VARIABLES.iter().zip(v).find(|(_, x)| !x.is_finite()) {
        return Err(format!(
            "{field}.{name}: must be finite and positive (got {x})"
        ));
    }
    let object: serde_json::Map<String, serde_json::Value> = VARIABLES
        .iter()
        .zip(v)
        .map(|(name, x)| (name.to_string(), serde_json::json!(x)))
        .collect();
    let ctx = Ctx::new(Path::new(""));
    serde_json::from_value::<DesignFile>(serde_json::Value::Object(object))
        .map_err(|e| format!("{field}: {e}"))
        .and_then(|f| f.resolve(&field, &ctx).map_err(|e| without_path(&e)))
}

/// A study error's lines without the file's name before each (`field:
/// message (got value)`), joined by "; ".
pub fn without_path(e: &StudyError) -> String {
    fn one(e: &StudyError) -> String {
        match e {
            StudyError::Value {
                field,
                message,
                got,
                ..
            } => format!("{field}: {message} (got {got})"),
            StudyError::Syntax { field, message, .. } if !field.is_empty() => {
                format!("{field}: {message}")
            }
            StudyError::Syntax { message, .. } => message.clone(),
            StudyError::Read { path, .. } => format!("{}: cannot read", path.display()),
            StudyError::Many(v) => v.iter().map(one).collect::<Vec<_>>().join("; "),
        }
    }
    one(e)
}

/// The fields an error names, in order (every one of a [`StudyError::Many`]).
pub fn fields(e: &StudyError) -> Vec<String> {
    match e {
        StudyError::Value { field, .. } | StudyError::Syntax { field, .. } => vec![field.clone()],
        StudyError::Read { .. } => Vec::new(),
        StudyError::Many(v) => v.iter().flat_map(fields).collect(),
    }
}

/// `e` with a field's leading name `from` said as `to` (a batch's
/// `spectrum` is an evaluate study's `model.grid`).
fn renamed(e: StudyError, from: &str, to: &str) -> StudyError {
    let swap = |field: String| match field.strip_prefix(from) {
        Some(rest) => format!("{to}{rest}"),
        None => field,
    };
    match e {
        StudyError::Value {
            path,
            field,
            message,
            got,
        } => StudyError::Value {
            path,
            field: swap(field),
            message,
            got,
        },
        StudyError::Many(v) => {
            StudyError::Many(v.into_iter().map(|e| renamed(e, from, to)).collect())
        }
        other => other,
    }
}

/// A search study's problem (`pareto` or `optimise`), as a peer optimiser
/// sees it: the free variables and their bounds, the objectives (minimised)
/// and the constraint rows g ≤ 0, evaluated by the study's own
/// [`SuspensionProblem`] (its model, blend, spectrum, scenarios and
/// aggregates, and every constraint in every model of `feasible_in`).
#[derive(Debug, Clone)]
pub struct SearchProblem {
    /// The study's kind.
    pub kind: &'static str,
    /// The design space the study resolved (its reference, constraint
    /// limits, inert variables).
    pub space: crate::kinds::search::DesignSpace,
}

/// One row of a search problem's constraint vector, g = value / max − 1.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Limit {
    /// The constrained metric.
    #[serde(serialize_with = "metric_name")]
    pub metric: Metric,
    /// Its limit, SI ([`Metric::unit`]).
    pub max: f64,
    /// The model it is held in: the study's (`model`, with its blend) or
    /// the unblended linear one (`linear`).
    pub model: crate::problem::ModelKind,
    /// The scenario it is held in (none without scenarios).
    pub scenario: Option<String>,
}

fn metric_name<S: serde::Serializer>(m: &Metric, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(m.name())
}

/// Parses and validates a `pareto` or `optimise` study's text into its
/// problem; `path` names the study in messages.
pub fn search_problem(text: &str, path: &Path) -> Result<SearchProblem, StudyError> {
    use crate::kinds::{optimise::Optimise, pareto::Pareto};
    let ctx = Ctx::new(path).with_schema(crate::kinds::schema);
    #[derive(Deserialize)]
    struct KindOnly {
        kind: Option<serde_json::Value>,
    }
    let kind = ctx.typed::<KindOnly>(text)?.kind;
    let space = match kind.as_ref().and_then(|k| k.as_str()) {
        Some(Pareto::NAME) => Pareto::from_text(text, path)?.space,
        Some(Optimise::NAME) => {
            let keyed: Keyed<<Optimise as StudyKind>::File> = ctx.typed(text)?;
            Optimise::validate(keyed.file, &ctx)?.space
        }
        _ => {
            return Err(ctx.value(
                "kind",
                "a search problem comes from a pareto or optimise study",
                &kind.unwrap_or(serde_json::Value::Null),
            ));
        }
    };
    Ok(SearchProblem {
        kind: match kind.as_ref().and_then(|k| k.as_str()) {
            Some(Pareto::NAME) => Pareto::NAME,
            _ => Optimise::NAME,
        },
        space,
    })
}

impl SearchProblem {
    /// The problem the search runs.
    pub fn problem(&self) -> &SuspensionProblem {
        &self.space.problem
    }

    /// The free variables' names, in order (a study's ranges, less any
    /// inert one, which the study fixes at its midpoint).
    pub fn variables(&self) -> Vec<&'static str> {
        self.problem()
            .free()
            .into_iter()
            .map(|i| VARIABLES[i])
            .collect()
    }

    /// The constraint rows, in the order of the constraint vector: each
    /// row's metric, SI limit, model and scenario.
    pub fn limits(&self) -> Vec<Limit> {
        let p = self.problem();
        p.constraint_rows()
            .map(|r| Limit {
                metric: r.constraint.metric,
                max: r.constraint.max,
                model: r.model,
                scenario: r.case.map(|i| p.scenarios[i].name.clone()),
            })
            .collect()
    }

    /// Each constraint row in words: `metric <= limit unit in the model`,
    /// and the scenario with scenarios (the order of the constraint vector).
    pub fn constraint_rows(&self) -> Vec<String> {
        self.limits()
            .into_iter()
            .map(|l| {
                let scenario = l
                    .scenario
                    .map(|s| format!(" in scenario {s}"))
                    .unwrap_or_default();
                format!(
                    "{} <= {} {} in the {}{scenario}",
                    l.metric.name(),
                    l.max,
                    l.metric.unit(),
                    l.model.words()
                )
            })
            .collect()
    }

    /// Objectives and constraint values of `n` points, point `i` given by
    /// `x(i)` (the free variables' values), in parallel on the current
    /// rayon pool: `f` (n × objectives) and `g` (n × rows), row-major. A
    /// point the model cannot evaluate is +∞ in both (worse than any, and
    /// infeasible); its reason is returned with its index.
    pub fn evaluate(
        &self,
        n: usize,
        x: impl Fn(usize) -> Vec<f64> + Sync,
        f: &mut [f64],
        g: &mut [f64],
        stop: &AtomicBool,
    ) -> Result<Vec<(usize, String)>, Stopped> {
        use pareto_search::Problem;
        let p = self.problem();
        let (no, ng) = (p.objectives(), p.constraint_rows().count());
        let mut reasons = Vec::new();
        let mut start = 0;
        while start < n {
            if stop.load(Ordering::Relaxed) {
                return Err(Stopped);
            }
            let end = (start + CHUNK).min(n);
            let chunk: Vec<_> = (start..end)
                .into_par_iter()
                .map(|i| p.evaluate(&x(i)).map_err(|e| e.to_string()))
                .collect();
            for (j, e) in chunk.into_iter().enumerate() {
                let i = start + j;
                let (fi, gi) = (&mut f[i * no..(i + 1) * no], &mut g[i * ng..(i + 1) * ng]);
                match e {
                    Ok(e) => {
                        fi.copy_from_slice(&e.objectives);
                        gi.copy_from_slice(&e.constraints);
                    }
                    Err(reason) => {
                        fi.fill(f64::INFINITY);
                        gi.fill(f64::INFINITY);
                        reasons.push((i, reason));
                    }
                }
            }
            start = end;
        }
        Ok(reasons)
    }

    /// The five design variables of a point (`x` the free variables'
    /// values), the fixed ones filled in, in [`VARIABLES`] order.
    pub fn design(&self, x: &[f64]) -> [f64; 5] {
        let mut free = x.iter();
        self.problem().variables.map(|v| match v {
            crate::problem::Variable::Fixed(f) => f,
            crate::problem::Variable::Range(..) => free.next().copied().unwrap_or(f64::NAN),
        })
    }
}

/// The engine's observer for [`run_stoppable`]: the run's progress bars,
/// and the caller's flag in place of the process's Ctrl-C.
struct Stoppable<'a> {
    progress: crate::progress::Progress,
    stop: &'a AtomicBool,
}

impl pareto_search::Observer for Stoppable<'_> {
    fn stage(&self, name: &str, total: usize) {
        self.progress.stage(name, total);
    }
    fn advance(&self, n: usize) {
        self.progress.advance(n);
    }
    fn interrupted(&self) -> bool {
        self.stop.load(Ordering::Relaxed) || self.progress.interrupted()
    }
    fn finish(&self) {
        self.progress.finish();
    }
}

/// [`crate::run`] with `stop` asking the run to stop (as Ctrl-C does the
/// CLI's): the same document, into memory; once `stop` is set the run
/// returns what it has, marked `"complete": false` with the reason an
/// interrupted CLI run gives.
pub fn run_stoppable<'a>(
    study: &'a dyn Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
    stop: &AtomicBool,
) -> anyhow::Result<Outcome<'a>> {
    let observer = Stoppable {
        progress: crate::progress::Progress::new(opts.quiet),
        stop,
    };
    let stopped = || stop.load(Ordering::Relaxed);
    crate::run_observed(
        study,
        study_text,
        path,
        opts,
        Target::Memory,
        &observer,
        &stopped,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(text: &str) -> Result<Batch, StudyError> {
        Batch::from_text(text, Path::new("batch"))
    }

    #[test]
    fn a_batch_is_the_evaluate_kind_row_for_row() {
        let b = batch(r#"{"metrics": ["power_damper", "accel_rms"]}"#).unwrap();
        let designs = [
            [1.5, 5.0, 0.01, 0.1, 0.25],
            [2.0, 8.0, 0.02, 0.3, 0.4],
            [1.5, 5.0, -0.01, 0.1, 0.25],
        ];
        let out = b
            .evaluate(designs.len(), |i| designs[i], &AtomicBool::new(false))
            .unwrap();
        let model = FrequencyModel::paper().unwrap();
        for (i, v) in designs.iter().take(2).enumerate() {
            let d = Design::new(v[0], v[1], v[2], v[3], v[4]).unwrap();
            let m = model.evaluate_with(&d, b.metrics().needs()).unwrap();
            for (s, want) in out
                .sections
                .iter()
                .zip([m.traditional, m.hvrs, m.hvrs_linear])
            {
                assert_eq!(s.values[0].1[i], want.power_damper, "{}", s.name);
                assert_eq!(s.values[1].1[i], want.accel_rms, "{}", s.name);
            }
        }
        assert_eq!(out.failed, [false, false, true]);
        assert!(out.sections[1].values[0].1[2].is_nan());
        assert_eq!(
            out.reasons,
            [(
                2,
                "designs[2].varsigma: must be finite and positive (got -0.01)".to_string()
            )]
        );
    }

    #[test]
    fn scenarios_are_side_by_side_and_a_stop_is_an_error() {
        let b =
            batch(r#"{"scenarios": [{"name": "a"}, {"name": "laden", "vehicle": {"ms": 2800}}]}"#)
                .unwrap();
        assert_eq!(b.per_design(), 2);
        let d = [1.5, 5.0, 0.01, 0.1, 0.25];
        let out = b.evaluate(3, |_| d, &AtomicBool::new(false)).unwrap();
        let power = &out.sections[2].values[0].1;
        assert_eq!(power.len(), 6);
        assert_eq!(power[0], power[2]);
        assert_ne!(power[0], power[1]);
        assert_eq!(b.evaluate(3, |_| d, &AtomicBool::new(true)), Err(Stopped));
    }

    #[test]
    fn bad_keys_name_the_field_as_a_caller_writes_it() {
        let e = batch(r#"{"road": {"speed_kmh": -1}, "spectrum": {"points": 1}}"#).unwrap_err();
        assert_eq!(fields(&e), ["road.speed_kmh", "spectrum.points"]);
        let e = batch(r#"{"blend": "paper"}"#).unwrap_err().to_string();
        assert!(e.contains("blend") && e.contains("velocity"), "{e}");
        let e = batch(r#"{"metrics": ["power_totl"]}"#).unwrap_err();
        assert!(
            without_path(&e).starts_with("metrics[0]: unknown metric"),
            "{e}"
        );
        assert!(
            checked_design(4, [1.0, 1.0, 0.01, f64::NAN, 0.3])
                .unwrap_err()
                .starts_with("designs[4].u_h: must be finite")
        );
        assert!(
            checked_design(0, [1.0, 1.0, 0.01, 0.1, 1e6])
                .unwrap_err()
                .contains("not plausible")
        );
    }

    #[test]
    fn a_search_problem_is_the_study_s() {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/shock-absorber.json"),
        )
        .unwrap();
        let s = search_problem(&text, Path::new("shock-absorber.json")).unwrap();
        let p = s.problem();
        assert_eq!(s.variables().len(), p.dim());
        assert_eq!(s.constraint_rows().len(), p.constraint_rows().count());
        let x: Vec<f64> = pareto_search::Problem::bounds(p)
            .iter()
            .map(|(lo, hi)| 0.5 * (lo + hi))
            .collect();
        let (no, ng) = (p.objectives.len(), p.constraint_rows().count());
        let (mut f, mut g) = (vec![0.0; 2 * no], vec![0.0; 2 * ng]);
        let reasons = s
            .evaluate(2, |_| x.clone(), &mut f, &mut g, &AtomicBool::new(false))
            .unwrap();
        assert!(reasons.is_empty());
        let e = pareto_search::Problem::evaluate(p, &x).unwrap();
        assert_eq!(f[no..], e.objectives[..]);
        assert_eq!(g[ng..], e.constraints[..]);
        let d = s.design(&x);
        assert_eq!(
            p.free_values(&Design::new(d[0], d[1], d[2], d[3], d[4]).unwrap()),
            x
        );
        let e = search_problem(r#"{"kind": "evaluate", "designs": []}"#, Path::new("s"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("kind: a search problem comes from a pareto or optimise"),
            "{e}"
        );
    }

    /// The figures of docs/python.md: 20 000 designs, four metrics, through
    /// the evaluate kind in this process (parsed study, result into memory)
    /// and through a batch (`cargo test --release -p optimize --lib
    /// batch::tests::timing -- --ignored --nocapture`).
    #[test]
    #[ignore = "a timing, not a check: run by hand"]
    fn timing() {
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut u = |lo: f64, hi: f64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            lo + (hi - lo) * (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let designs: Vec<[f64; 5]> = (0..20_000)
            .map(|_| {
                [
                    u(0.5, 5.0),
                    u(1.0, 20.0),
                    u(0.005, 0.05),
                    u(0.05, 0.5),
                    u(0.15, 0.5),
                ]
            })
            .collect();
        let four = r#"["power_damper", "accel_rms", "dyn_load_rms", "deflection_rms"]"#;
        let rows: Vec<serde_json::Value> = designs
            .iter()
            .map(|d| serde_json::json!({"delta": d[0], "chi": d[1], "varsigma": d[2], "u_h": d[3], "xi": d[4]}))
            .collect();
        let text = format!(
            r#"{{"kind": "evaluate", "metrics": {four}, "designs": {}}}"#,
            serde_json::Value::Array(rows)
        );
        let best = |f: &mut dyn FnMut()| {
            (0..5)
                .map(|_| {
                    let t = std::time::Instant::now();
                    f();
                    t.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let study = crate::kinds::parse(&text, Path::new("t.json")).unwrap();
        let opts = RunOptions {
            quiet: true,
            ..RunOptions::default()
        };
        let kind = best(&mut || {
            crate::run(study.as_ref(), &text, Path::new("t.json"), opts).unwrap();
        });
        let b = Batch::from_text(&format!(r#"{{"metrics": {four}}}"#), Path::new("b")).unwrap();
        let stop = AtomicBool::new(false);
        let batch = best(&mut || {
            b.evaluate(designs.len(), |i| designs[i], &stop).unwrap();
        });
        println!(
            "20000 designs, 4 metrics, {} threads, fastest of 5: evaluate kind in process {:.1} ms, batch {:.1} ms",
            rayon::current_num_threads(),
            1e3 * kind,
            1e3 * batch
        );
    }
}

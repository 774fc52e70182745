//! The search kinds' keys as written: serde types with their JSON Schema
//! and the checks of their values.

use super::*;
/// The seed of a search when the study gives none.
pub fn default_seed() -> u64 {
    1
}

/// The model block of a search: the blend, the grid and the spectrum.
#[derive(Debug, Clone, Default, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchModelFile {
    /// The paper's P(H) blend (default "velocity"; "none" with the exact spectrum).
    pub(super) blend: Option<BlendFile>,
    /// The frequency grid.
    pub(super) grid: GridFile,
    /// "band" (default): the grid's band; "exact": infinite-band white noise.
    pub(super) spectrum: SpectrumFile,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum SpectrumFile {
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

#[derive(Debug, Clone, Copy, schemars::JsonSchema)]
#[serde(untagged)]
pub(super) enum VariableFile {
    Fixed(f64),
    Range([f64; 2]),
}

impl<'de> Deserialize<'de> for VariableFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use crate::study::ctx::{form, one_of};
        one_of(d, "VariableFile", |v| {
            form(v, VariableFile::Fixed).or_else(|| form(v, VariableFile::Range))
        })
    }
}

/// `"variables"`: each a `[lower, upper]` range or a fixed number.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VariablesFile {
    pub(super) delta: VariableFile,
    pub(super) chi: VariableFile,
    pub(super) varsigma: VariableFile,
    pub(super) u_h: VariableFile,
    pub(super) xi: VariableFile,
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
    pub(super) metric: String,
    /// Its limit: SI, or a factor with `relative_to`.
    pub(super) max: f64,
    /// "traditional_reference": `max` is a factor on the traditional suspension.
    pub(super) relative_to: Option<RelativeFile>,
}

#[derive(Debug, Clone, Copy, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum RelativeFile {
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

/// The study's error for a setting the engine refuses: its key in the
/// study file (`exploration.samples` for the engine's `samples`), the value
/// and the engine's words.
pub fn settings_error(ctx: &Ctx, e: pareto_search::SettingsError) -> StudyError {
    let path = e.path();
    let key = match path.as_str() {
        "samples" => "exploration.samples",
        "starts" => "refinement.starts",
        "budget" => "refinement.budget",
        "max_evaluations" => "refinement.max_evaluations",
        "max_seconds" => "refinement.max_seconds",
        "sqp.max_iterations" => "refinement.max_iterations",
        "points" => "front.points",
        "spacing" => "front.spacing",
        other => other,
    };
    let got = match e.value {
        pareto_search::settings::Value::Count(n) => serde_json::json!(n),
        pareto_search::settings::Value::Number(x) => serde_json::json!(x),
    };
    ctx.value(key, e.allowed, &got)
}

/// `"refinement"`: the subproblems' starts and the SQP.
#[derive(Debug, Clone, schemars::JsonSchema, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefinementFile {
    /// Sampled starts per subproblem, besides the neighbours (≥ 1).
    pub starts: usize,
    /// SQP iterations (≥ 1).
    pub max_iterations: usize,
    /// Most subproblems, as a multiple of `front.points` (≥ 1; pareto
    /// studies, default 4).
    pub budget: Option<usize>,
    /// Most evaluations of the model, the exploration's included (≥ 2;
    /// pareto studies). Checked between batches of subproblems, so that the
    /// run stays the same whatever the thread count; the exploration takes
    /// at most half of it.
    pub max_evaluations: Option<usize>,
    /// Most wall time of the search, s (> 0; pareto studies). A run cut by
    /// it is not reproducible.
    pub max_seconds: Option<f64>,
}

impl Default for RefinementFile {
    fn default() -> Self {
        Self {
            starts: 2,
            max_iterations: 40,
            budget: None,
            max_evaluations: None,
            max_seconds: None,
        }
    }
}

impl RefinementFile {
    /// The SQP settings.
    pub fn sqp(&self) -> pareto_search::sqp::Settings {
        pareto_search::sqp::Settings {
            max_iterations: self.max_iterations,
            ..pareto_search::sqp::Settings::default()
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
    /// each objective (0 < spacing < 1). Two objectives: along the front
    /// (default 0.01). Three: between the solutions of neighbouring
    /// reference points of the grid (default twice the grid's own spacing,
    /// so that only holes are filled).
    pub spacing: Option<f64>,
}

impl Default for FrontFile {
    fn default() -> Self {
        Self {
            points: 100,
            spacing: None,
        }
    }
}

impl FrontFile {
    /// Checks the study's own range of `points` (the engine checks the rest).
    pub fn check(&self, ctx: &Ctx) -> Result<(), StudyError> {
        if self.points < 3 || self.points > 100_000 {
            return Err(ctx.value(
                "front.points",
                "must be a whole number from 3 to 100000",
                &serde_json::json!(self.points),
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

impl VariablesFile {
    pub(super) fn resolve(&self, ctx: &Ctx) -> Result<[Variable; 5], StudyError> {
        let files = [self.delta, self.chi, self.varsigma, self.u_h, self.xi];
        // Each variable on its own, so that every bad one is reported.
        let each = crate::study::each(VARIABLES.iter().zip(files).map(|(name, v)| {
            let field = format!("variables.{name}");
            Ok(match v {
                VariableFile::Fixed(x) => {
                    ctx.positive(&field, x)?;
                    crate::study::plausible::check(ctx, &field, name, x)?;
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
                    crate::study::plausible::check(ctx, &format!("{field}[1]"), name, hi)?;
                    Variable::Range(lo, hi)
                }
            })
        }))?;
        let mut variables = [Variable::Fixed(0.0); 5];
        for (slot, v) in variables.iter_mut().zip(each) {
            *slot = v;
        }
        Ok(variables)
    }
}

/// `"aggregate"`: how each objective is taken over the scenarios.
#[derive(Debug, Clone, schemars::JsonSchema)]
#[serde(untagged)]
pub enum AggregateFile {
    /// The same for every objective.
    One(AggregateName),
    /// One per objective, in their order.
    Each(Vec<AggregateName>),
}

impl<'de> Deserialize<'de> for AggregateFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use crate::study::ctx::{form, one_of};
        one_of(d, "AggregateFile", |v| {
            form(v, AggregateFile::One).or_else(|| form(v, AggregateFile::Each))
        })
    }
}

/// One aggregate by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, schemars::JsonSchema, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AggregateName {
    /// The largest value over the scenarios.
    Worst,
    /// The mean over the scenarios, weighted by their `weight`.
    Mean,
}

impl AggregateName {
    fn resolve(self) -> Aggregate {
        match self {
            AggregateName::Worst => Aggregate::Worst,
            AggregateName::Mean => Aggregate::Mean,
        }
    }
}

/// The aggregate of each of `objectives` objectives (default: worst).
pub(super) fn aggregates(
    file: Option<&AggregateFile>,
    objectives: usize,
    scenarios: usize,
    ctx: &Ctx,
) -> Result<Vec<Aggregate>, StudyError> {
    let Some(file) = file else {
        return Ok(vec![Aggregate::Worst; objectives]);
    };
    if scenarios == 0 {
        return Err(ctx.value(
            "aggregate",
            "is taken over the scenarios, and this study lists none (add \"scenarios\" or remove \"aggregate\")",
            &serde_json::json!(match file {
                AggregateFile::One(_) => 1,
                AggregateFile::Each(v) => v.len(),
            }),
        ));
    }
    match file {
        AggregateFile::One(a) => Ok(vec![a.resolve(); objectives]),
        AggregateFile::Each(v) if v.len() == objectives => {
            Ok(v.iter().map(|a| a.resolve()).collect())
        }
        AggregateFile::Each(v) => Err(ctx.value(
            "aggregate",
            &format!("needs one entry per objective ({objectives}), or one string for all"),
            &serde_json::json!(v.len()),
        )),
    }
}

/// The design-space keys of search file `f` as a [`super::SpaceFile`] (`f` has
/// its fields by the same names; `aggregate` is an
/// `Option<&AggregateFile>`, `None` for a kind without the key): the one way
/// the search kinds build theirs.
macro_rules! space_file {
    ($f:expr, $aggregate:expr) => {
        $crate::kinds::search::SpaceFile {
            vehicle: &$f.vehicle,
            road: &$f.road,
            model: &$f.model,
            configuration: $f.configuration,
            variables: &$f.variables,
            objectives: &$f.objectives,
            constraints: &$f.constraints,
            feasible_in: &$f.feasible_in,
            scenarios: &$f.scenarios,
            aggregate: $aggregate,
        }
    };
}
pub(crate) use space_file;

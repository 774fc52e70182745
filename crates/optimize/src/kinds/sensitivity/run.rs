//! The sensitivity run: the design's rows (or a shard's piece of them)
//! evaluated in parallel, a chunk at a time, then analysed when the run
//! holds every row.

use super::Sensitivity;
use super::analysis::{self, Analysis};
use super::plan::Plan;
use crate::kinds::search::ScenarioReport;
use crate::named::Named;
use crate::problem::{VARIABLES, Variable};
use crate::report::Conventions;
use crate::study::Env;
use pareto_search::Space;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use suspension::{Metric, Metrics};

/// Rows per chunk: computed in parallel; an interruption stops between
/// chunks.
const CHUNK: usize = 2048;

/// One row of the design, evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The inputs' values, in `sample.variables`' order (the variables'
    /// own units: ratios, ξ).
    pub x: Vec<f64>,
    /// Each metric of `sample.metrics`, in its order, in the study's model
    /// (with scenarios, its worst over them); null where the model could
    /// not evaluate the design.
    pub model: Vec<Option<f64>>,
    /// The same in the physical linear model, when it is another.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear: Option<Vec<Option<f64>>>,
    /// With scenarios, each one's (in `sample.scenarios`' order).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<ScenarioRow>,
    /// Why the model could not evaluate the design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failed: Option<String>,
}

/// One scenario's metrics of a row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioRow {
    /// In its study model.
    pub model: Vec<Option<f64>>,
    /// In its physical linear model, when it is another.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear: Option<Vec<Option<f64>>>,
}

/// The result.
#[derive(Debug, Serialize)]
pub struct SensitivityOutput {
    /// The method, the design's size, the bootstrap, the names.
    pub sample: Plan,
    /// Each input's range (uniform over it).
    pub bounds: Named<[f64; 2]>,
    /// The variables left out of the analysis, at their fixed values.
    pub fixed: Named<f64>,
    /// Inputs no metric depends on here (kept: their indices are zero).
    pub inert_variables: Vec<&'static str>,
    /// The SI unit of each metric.
    pub units: BTreeMap<&'static str, &'static str>,
    /// The scenarios every design is evaluated in.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scenarios: Vec<ScenarioReport>,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// Model evaluations.
    pub evaluations: usize,
    /// Designs the model refused.
    pub failed_evaluations: usize,
    /// The rows of the design this run evaluated, in the design's order.
    pub rows: Vec<Row>,
    /// The indices (all null in a shard's result: the merge computes them).
    #[serde(flatten)]
    pub analysis: Analysis,
    /// Whether the run held every row, so that `analysis` holds indices.
    #[serde(skip)]
    pub analysed: bool,
}

/// The metrics of `set` in `m`, in order (NaN, which JSON writes null,
/// where the evaluator left one out).
fn values(metrics: &[Metric], m: &Metrics) -> Vec<Option<f64>> {
    metrics
        .iter()
        .map(|k| Some(k.get(m)).filter(|v| v.is_finite()))
        .collect()
}

/// Runs the study's piece `env.range` of the design.
pub(super) fn run(study: &Sensitivity, env: &Env) -> anyhow::Result<SensitivityOutput> {
    let plan = study.plan.with_seed(env.seed.unwrap_or(study.plan.seed));
    let design = plan.design()?;
    let mut problem = study.space.problem.clone();
    let asked = study.metrics.needs();
    problem.needs.means |= asked.means;
    problem.needs.comfort |= asked.comfort;
    let space = Space::new(&problem);
    let linear = plan.has_linear();
    let metrics = study.metrics.metrics();
    let range = env.range(design.len());
    env.observer.stage("sensitivity", range.len());
    let mut rows: Vec<Row> = Vec::with_capacity(range.len());
    let mut start = range.start;
    while start < range.end && !env.observer.interrupted() {
        let end = (start + CHUNK).min(range.end);
        let unit = design.rows(start..end, plan.seed);
        let chunk: Vec<Option<Row>> = unit
            .par_iter()
            .map(|u| {
                if env.observer.interrupted() {
                    return None;
                }
                let x = space.physical(u);
                let row = match space.evaluate(u) {
                    Ok(p) => {
                        let e = &p.payload;
                        let lin = |l: &Option<Metrics>| {
                            l.as_ref().filter(|_| linear).map(|l| values(metrics, l))
                        };
                        Row {
                            x,
                            model: values(metrics, &e.metrics),
                            linear: lin(&e.linear),
                            scenarios: e
                                .scenarios
                                .iter()
                                .map(|c| ScenarioRow {
                                    model: values(metrics, &c.metrics),
                                    linear: lin(&c.linear),
                                })
                                .collect(),
                            failed: None,
                        }
                    }
                    Err(e) => Row {
                        x,
                        model: vec![None; metrics.len()],
                        linear: linear.then(|| vec![None; metrics.len()]),
                        scenarios: Vec::new(),
                        failed: Some(e.to_string()),
                    },
                };
                env.observer.advance(1);
                Some(row)
            })
            .collect();
        if chunk.iter().any(Option::is_none) {
            break;
        }
        rows.extend(chunk.into_iter().flatten());
        start = end;
    }
    env.observer.finish();
    let whole = rows.len() == design.len();
    // The analysis reads the rows as written (JSON's shortest round-trip
    // text, parsed back), as a merge of shards reads them from files: the
    // two give the same bits.
    let analysis = if whole {
        let text = serde_json::to_string(&rows)?;
        let read: Vec<Row> = serde_json::from_str(&text)?;
        analysis::analyse(&plan, &read)
    } else {
        analysis::pending(
            &plan,
            if env.shard.is_some() && !env.observer.interrupted() {
                "a shard of the sample: its indices are null; `optimize merge` of every shard computes them"
            } else {
                "the run was interrupted before every row was evaluated: no indices"
            },
        )
    };
    let mut out = output(study, plan, rows, analysis);
    out.analysed = whole;
    Ok(out)
}

/// The result of a run's rows and analysis.
fn output(
    study: &Sensitivity,
    plan: Plan,
    rows: Vec<Row>,
    analysis: Analysis,
) -> SensitivityOutput {
    let p = &study.space.problem;
    let failed = rows.iter().filter(|r| r.failed.is_some()).count();
    let (mut bounds, mut fixed) = (Vec::new(), Vec::new());
    for (name, v) in VARIABLES.iter().zip(&p.variables) {
        match *v {
            Variable::Range(lo, hi) => bounds.push((*name, [lo, hi])),
            Variable::Fixed(x) => fixed.push((*name, x)),
        }
    }
    SensitivityOutput {
        sample: plan,
        bounds: Named(bounds),
        fixed: Named(fixed),
        inert_variables: study.space.inert.clone(),
        units: study.metrics.units(),
        scenarios: study.space.scenario_reports(),
        conventions: study.space.conventions(),
        evaluations: rows.len(),
        failed_evaluations: failed,
        rows,
        analysis,
        analysed: false,
    }
}

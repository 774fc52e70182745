//! The indices of every metric, in every model and scenario, from the
//! evaluated rows and the plan (the same function for one run and for a
//! merge of shards), with the warnings an analyst needs: intervals wider
//! than their index, first-order indices summing beyond one, metrics that
//! could not be analysed.

use super::plan::{Design, Plan};
use super::run::Row;
use crate::report::sig;
use crate::sensitivity::{self, morris, sobol};
use serde::{Serialize, Serializer};

/// A list of (name, value) written as a JSON object in its order.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyed<T>(pub Vec<(String, T)>);

impl<T: Serialize> Serialize for Keyed<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<T> Keyed<T> {
    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&T> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

/// One variable's Sobol' indices for one metric.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolEntry {
    /// First-order index: the share of the metric's variance this variable
    /// explains on its own.
    #[serde(rename = "S1")]
    pub s1: f64,
    /// Half-width of its bootstrap interval.
    #[serde(rename = "S1_conf")]
    pub s1_conf: f64,
    /// Total index: its share with every interaction it takes part in.
    #[serde(rename = "ST")]
    pub st: f64,
    /// Half-width of its bootstrap interval.
    #[serde(rename = "ST_conf")]
    pub st_conf: f64,
    /// Second-order indices with each other variable (when asked).
    #[serde(rename = "S2", skip_serializing_if = "Option::is_none")]
    pub s2: Option<Keyed<f64>>,
    /// Half-widths of their intervals.
    #[serde(rename = "S2_conf", skip_serializing_if = "Option::is_none")]
    pub s2_conf: Option<Keyed<f64>>,
}

/// One variable's Morris measures for one metric (effects per unit of the
/// variable normalised to its range, in the metric's unit).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MorrisEntry {
    /// μ: the mean elementary effect.
    pub mu: f64,
    /// μ*: the mean absolute elementary effect.
    pub mu_star: f64,
    /// Half-width of μ*'s bootstrap interval.
    pub mu_star_conf: f64,
    /// σ: the effects' spread (nonlinearity or interaction).
    pub sigma: f64,
}

/// Per metric (null where it could not be analysed), per variable.
pub type ByMetric<T> = Keyed<Option<Keyed<T>>>;

/// A field of the analysis: not part of this study's result, not computed
/// yet (a shard's result, written null), or computed.
#[derive(Debug, Clone, PartialEq)]
pub enum Slot<T> {
    /// Not a field of this result.
    Absent,
    /// Written null: a shard's result, merged later.
    Pending,
    /// Computed.
    Ready(T),
}

impl<T> Slot<T> {
    fn is_absent(&self) -> bool {
        matches!(self, Slot::Absent)
    }

    /// The value, when computed.
    pub fn ready(&self) -> Option<&T> {
        match self {
            Slot::Ready(t) => Some(t),
            _ => None,
        }
    }
}

impl<T: Serialize> Serialize for Slot<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Slot::Ready(t) => t.serialize(s),
            _ => s.serialize_none(),
        }
    }
}

/// The indices of one model (and, per scenario, of each).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioIndices {
    /// In the scenario's study model.
    #[serde(skip_serializing_if = "Slot::is_absent")]
    pub indices: Slot<ByMetric<SobolEntry>>,
    /// In its physical linear model.
    #[serde(skip_serializing_if = "Slot::is_absent")]
    pub indices_linear: Slot<ByMetric<SobolEntry>>,
    /// Morris, in its study model.
    #[serde(skip_serializing_if = "Slot::is_absent")]
    pub morris: Slot<ByMetric<MorrisEntry>>,
    /// Morris, in its physical linear model.
    #[serde(skip_serializing_if = "Slot::is_absent")]
    pub morris_linear: Slot<ByMetric<MorrisEntry>>,
}

/// The analysis: the result's fields after the rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Each metric's indices in the study's model (with scenarios, of its
    /// worst value over them), and in the linear model.
    #[serde(flatten)]
    pub main: ScenarioIndices,
    /// The same in each scenario, by name.
    #[serde(skip_serializing_if = "Slot::is_absent")]
    pub per_scenario: Slot<Keyed<ScenarioIndices>>,
    /// What an analyst must know about these numbers.
    pub warnings: Vec<String>,
}

/// The fields a merge writes anew (the shards' rows and analysis).
pub const OWN: &[&str] = &[
    "rows",
    "indices",
    "indices_linear",
    "morris",
    "morris_linear",
    "per_scenario",
    "warnings",
];

/// Which column of the rows a set of indices reads.
#[derive(Clone, Copy)]
struct Column {
    /// None: the aggregate; Some(i): scenario i.
    scenario: Option<usize>,
    linear: bool,
}

impl Column {
    fn values(self, rows: &[Row], metric: usize) -> Vec<Option<f64>> {
        rows.iter()
            .map(|r| {
                let v = match self.scenario {
                    None => Some((&r.model, &r.linear)),
                    Some(s) => r.scenarios.get(s).map(|c| (&c.model, &c.linear)),
                };
                v.and_then(|(m, l)| if self.linear { l.as_ref() } else { Some(m) })
                    .and_then(|v| v.get(metric).copied().flatten())
            })
            .collect()
    }

    fn words(self, plan: &Plan) -> String {
        let model = if self.linear {
            "the linear model"
        } else {
            "the study's model"
        };
        match self.scenario {
            None => model.into(),
            Some(s) => format!("{model}, scenario {}", plan.scenarios[s]),
        }
    }
}

/// The analysis of a run without every row (every index null): a shard,
/// whose merge computes them, or an interrupted run (`why` says which).
pub fn pending(plan: &Plan, why: &str) -> Analysis {
    let slots = |_: Column| ScenarioIndices::of(plan, |_| Slot::Pending, |_| Slot::Pending);
    assemble(plan, slots, vec![why.into()])
}

impl ScenarioIndices {
    fn of(
        plan: &Plan,
        sobol: impl Fn(bool) -> Slot<ByMetric<SobolEntry>>,
        morris: impl Fn(bool) -> Slot<ByMetric<MorrisEntry>>,
    ) -> Self {
        let is_sobol = matches!(plan.method, super::Method::Sobol { .. });
        let lin = plan.has_linear();
        ScenarioIndices {
            indices: if is_sobol { sobol(false) } else { Slot::Absent },
            indices_linear: if is_sobol && lin {
                sobol(true)
            } else {
                Slot::Absent
            },
            morris: if is_sobol {
                Slot::Absent
            } else {
                morris(false)
            },
            morris_linear: if !is_sobol && lin {
                morris(true)
            } else {
                Slot::Absent
            },
        }
    }
}

/// The analysis from the slots of each column.
fn assemble(
    plan: &Plan,
    slots: impl Fn(Column) -> ScenarioIndices,
    warnings: Vec<String>,
) -> Analysis {
    let main = slots(Column {
        scenario: None,
        linear: false,
    });
    let per_scenario = if plan.scenarios.is_empty() {
        Slot::Absent
    } else {
        Slot::Ready(Keyed(
            plan.scenarios
                .iter()
                .enumerate()
                .map(|(i, name)| {
                    (
                        name.clone(),
                        slots(Column {
                            scenario: Some(i),
                            linear: false,
                        }),
                    )
                })
                .collect(),
        ))
    };
    Analysis {
        main,
        per_scenario,
        warnings,
    }
}

/// The analysis of every row of the design (`rows` in the design's order,
/// as many as [`Plan::rows`]).
pub fn analyse(plan: &Plan, rows: &[Row]) -> Analysis {
    let design = match plan.design() {
        Ok(d) if d.len() == rows.len() => d,
        Ok(d) => {
            return with_warning(
                plan,
                format!("{} rows for a design of {}", rows.len(), d.len()),
            );
        }
        Err(e) => return with_warning(plan, e.to_string()),
    };
    let warnings = std::cell::RefCell::new(Vec::new());
    let x: Vec<Vec<f64>> = rows.iter().map(|r| r.x.clone()).collect();
    let slots = |col: Column| {
        let col_lin = |linear| Column { linear, ..col };
        ScenarioIndices::of(
            plan,
            |linear| match design {
                Design::Sobol(d) => {
                    Slot::Ready(sobol_by_metric(plan, &d, rows, col_lin(linear), &warnings))
                }
                Design::Morris(_) => Slot::Absent,
            },
            |linear| match design {
                Design::Morris(d) => Slot::Ready(morris_by_metric(
                    plan,
                    &d,
                    &x,
                    rows,
                    col_lin(linear),
                    &warnings,
                )),
                Design::Sobol(_) => Slot::Absent,
            },
        )
    };
    let mut a = assemble(plan, slots, Vec::new());
    a.warnings = warnings.into_inner();
    a
}

/// An analysis that could not be made: every index null, and why.
fn with_warning(plan: &Plan, why: String) -> Analysis {
    pending(plan, &format!("no indices: {why}"))
}

/// The outputs of metric `k` in column `col`, or the warning why they
/// cannot be analysed.
fn outputs(plan: &Plan, rows: &[Row], k: usize, col: Column) -> Result<Vec<f64>, String> {
    let v = col.values(rows, k);
    let missing = v.iter().filter(|v| v.is_none()).count();
    if missing > 0 {
        return Err(format!(
            "{} in {}: {missing} of {} rows have no finite value (designs the model refused, or a metric infinite in this model); its indices are null",
            plan.metrics[k],
            col.words(plan),
            v.len()
        ));
    }
    Ok(v.into_iter().flatten().collect())
}

fn sobol_by_metric(
    plan: &Plan,
    d: &sobol::SaltelliDesign,
    rows: &[Row],
    col: Column,
    warnings: &std::cell::RefCell<Vec<String>>,
) -> ByMetric<SobolEntry> {
    let boot = plan.bootstrap();
    Keyed(
        (0..plan.metrics.len())
            .map(|k| {
                let name = plan.metrics[k].clone();
                let s = outputs(plan, rows, k, col)
                    .and_then(|y| sobol::analyse(d, &y, &boot).map_err(|e| e.to_string()));
                match s {
                    Ok(s) => {
                        warnings
                            .borrow_mut()
                            .extend(sobol_warnings(plan, &name, &s, col));
                        (name, Some(sobol_entries(plan, &s)))
                    }
                    Err(w) => {
                        warnings.borrow_mut().push(w);
                        (name, None)
                    }
                }
            })
            .collect(),
    )
}

/// Each variable's entry of one metric's indices.
fn sobol_entries(plan: &Plan, s: &sobol::SobolIndices) -> Keyed<SobolEntry> {
    let d = plan.variables.len();
    let pair = |i: usize, j: usize| {
        let (a, b) = (i.min(j), i.max(j));
        sobol::pairs(d).position(|p| p == (a, b)).unwrap_or(0)
    };
    let others = |i: usize, v: &[f64]| {
        Keyed(
            (0..d)
                .filter(|&j| j != i)
                .map(|j| (plan.variables[j].clone(), v[pair(i, j)]))
                .collect(),
        )
    };
    Keyed(
        (0..d)
            .map(|i| {
                (
                    plan.variables[i].clone(),
                    SobolEntry {
                        s1: s.s1[i],
                        s1_conf: s.s1_conf[i],
                        st: s.st[i],
                        st_conf: s.st_conf[i],
                        s2: s.s2.as_ref().map(|v| others(i, v)),
                        s2_conf: s.s2_conf.as_ref().map(|v| others(i, v)),
                    },
                )
            })
            .collect(),
    )
}

/// Intervals wider than their index (too few samples to tell it from
/// zero) unless they keep it under 1 % of the variance, and first-order indices summing beyond one by more than their
/// intervals allow.
fn sobol_warnings(plan: &Plan, metric: &str, s: &sobol::SobolIndices, col: Column) -> Vec<String> {
    let mut w = Vec::new();
    let wide: Vec<String> = (0..plan.variables.len())
        .flat_map(|i| {
            let v = &plan.variables[i];
            [("S1", s.s1[i], s.s1_conf[i]), ("ST", s.st[i], s.st_conf[i])]
                .into_iter()
                // An interval that keeps the index under 1 % of the
                // variance has answered (negligible), however wide.
                .filter(|(_, x, c)| *c > x.abs() && x.abs() + c >= 0.01)
                .map(move |(n, x, c)| format!("{n}({v}) = {} ± {}", sig(x, 2), sig(c, 2)))
        })
        .collect();
    if !wide.is_empty() {
        w.push(format!(
            "{metric} in {}: intervals wider than their index, {} (these indices cannot be told from zero at N = {}; a larger \"samples\" narrows them as 1/√N)",
            col.words(plan),
            wide.join(", "),
            match plan.method {
                super::Method::Sobol { samples, .. } => samples,
                super::Method::Morris { .. } => 0,
            }
        ));
    }
    let sum: f64 = s.s1.iter().sum();
    let half: f64 = s.s1_conf.iter().map(|c| c * c).sum::<f64>().sqrt();
    if sum > 1.0 + half {
        w.push(format!(
            "{metric} in {}: the first-order indices sum to {}, beyond 1 by more than their interval (±{}): the estimates are not converged",
            col.words(plan),
            sig(sum, 3),
            sig(half, 2)
        ));
    }
    w
}

fn morris_by_metric(
    plan: &Plan,
    d: &morris::MorrisDesign,
    x: &[Vec<f64>],
    rows: &[Row],
    col: Column,
    warnings: &std::cell::RefCell<Vec<String>>,
) -> ByMetric<MorrisEntry> {
    let boot: sensitivity::Bootstrap = plan.bootstrap();
    Keyed(
        (0..plan.metrics.len())
            .map(|k| {
                let name = plan.metrics[k].clone();
                let m = outputs(plan, rows, k, col)
                    .and_then(|y| morris::analyse(d, x, &y, &boot).map_err(|e| e.to_string()));
                match m {
                    Ok(m) => {
                        let entries = (0..plan.variables.len())
                            .map(|i| {
                                (
                                    plan.variables[i].clone(),
                                    MorrisEntry {
                                        mu: m.mu[i],
                                        mu_star: m.mu_star[i],
                                        mu_star_conf: m.mu_star_conf[i],
                                        sigma: m.sigma[i],
                                    },
                                )
                            })
                            .collect();
                        (name, Some(Keyed(entries)))
                    }
                    Err(w) => {
                        warnings.borrow_mut().push(w);
                        (name, None)
                    }
                }
            })
            .collect(),
    )
}

//! The CSV table: one row per model, scenario, metric and variable.

use super::analysis::{Analysis, ByMetric, MorrisEntry, ScenarioIndices, SobolEntry};
use super::plan::{Method, Plan};
use crate::kinds::search::csv_cell;
use std::collections::BTreeMap;

/// What the table reads besides the analysis: each metric's unit, the
/// study model's blend by name.
pub(super) struct Labels<'a> {
    pub(super) units: &'a BTreeMap<String, String>,
    pub(super) blend: &'a str,
}

/// The table (a header alone for a shard's result, whose indices the
/// merge computes).
pub(super) fn csv(plan: &Plan, a: &Analysis, labels: &Labels) -> String {
    let sobol = matches!(plan.method, Method::Sobol { .. });
    let mut s = String::from(if sobol {
        "model,blend,scenario,metric,unit,variable,S1,S1_conf,ST,ST_conf\n"
    } else {
        "model,blend,scenario,metric,unit,variable,mu,mu_star,mu_star_conf,sigma\n"
    });
    let blend = labels.blend;
    let mut block = |scenario: &str, ix: &ScenarioIndices| {
        let models = [
            ("model", blend, ix.indices.ready(), ix.morris.ready()),
            (
                "linear",
                "none",
                ix.indices_linear.ready(),
                ix.morris_linear.ready(),
            ),
        ];
        for (model, blend, sob, mor) in models {
            if let Some(t) = sob {
                s.push_str(&sobol_rows(&[model, blend, scenario], t, labels));
            }
            if let Some(t) = mor {
                s.push_str(&morris_rows(&[model, blend, scenario], t, labels));
            }
        }
    };
    block("", &a.main);
    if let Some(per) = a.per_scenario.ready() {
        for (name, ix) in &per.0 {
            block(name, ix);
        }
    }
    s
}

fn unit<'a>(labels: &'a Labels, metric: &str) -> &'a str {
    labels.units.get(metric).map_or("", String::as_str)
}

/// A row per metric and variable of `t`: the `lead` cells, the metric, its
/// unit, the variable, then the entry's four `values`.
fn rows<E>(
    lead: &[&str],
    t: &ByMetric<E>,
    labels: &Labels,
    values: impl Fn(&E) -> [f64; 4],
) -> String {
    let mut s = String::new();
    for (metric, vars) in &t.0 {
        for (v, e) in vars.iter().flat_map(|k| &k.0) {
            let cells: Vec<String> = lead
                .iter()
                .map(|c| csv_cell(c))
                .chain([metric.clone(), unit(labels, metric).into(), v.clone()])
                .chain(values(e).map(|x| x.to_string()))
                .collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
    }
    s
}

fn sobol_rows(lead: &[&str], t: &ByMetric<SobolEntry>, labels: &Labels) -> String {
    rows(lead, t, labels, |e| [e.s1, e.s1_conf, e.st, e.st_conf])
}

fn morris_rows(lead: &[&str], t: &ByMetric<MorrisEntry>, labels: &Labels) -> String {
    rows(lead, t, labels, |e| {
        [e.mu, e.mu_star, e.mu_star_conf, e.sigma]
    })
}

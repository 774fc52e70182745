//! The terminal summary: what was sampled, which model is which, then per
//! metric the variables ranked (by S_T for Sobol', by μ* for Morris) with
//! their intervals, in words.

use super::Sensitivity;
use super::analysis::{ByMetric, MorrisEntry, SobolEntry};
use super::plan::Method;
use super::run::SensitivityOutput;
use crate::report::{blend_words, sig, unit_words};

/// The summary of `out`.
pub(super) fn summary(study: &Sensitivity, out: &SensitivityOutput) -> String {
    let mut s = head(study, out);
    let a = &out.analysis.main;
    let blend = study.space.model.blend();
    let model = format!("in the study's model ({})", blend_words(blend));
    let linear = "in the physical linear model (no blend)";
    if let Some(t) = a.indices.ready() {
        s.push_str(&sobol_block(t, out, &model, false));
    }
    if let Some(t) = a.indices_linear.ready() {
        s.push_str(&sobol_block(t, out, linear, true));
    }
    if let Some(t) = a.morris.ready() {
        s.push_str(&morris_block(t, out, &model, false));
    }
    if let Some(t) = a.morris_linear.ready() {
        s.push_str(&morris_block(t, out, linear, true));
    }
    if a.indices_linear.ready().is_some() || a.morris_linear.ready().is_some() {
        s.push_str(
            "the study's model is the paper's P(H) blend of two systems' magnitudes: its indices describe the blend's numbers; the linear model's are the physical ones\n",
        );
    }
    if out.analysis.per_scenario.ready().is_some() {
        s.push_str("each scenario's indices: per_scenario in the JSON (and the CSV)\n");
    }
    for w in &out.analysis.warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    s
}

/// What was sampled.
fn head(study: &Sensitivity, out: &SensitivityOutput) -> String {
    let p = &out.sample;
    let what = match p.method {
        Method::Sobol {
            samples,
            second_order,
        } => format!(
            "Sobol' indices (first order{}, total) from a Saltelli design of {samples} base points",
            if second_order { ", second order" } else { "" }
        ),
        Method::Morris {
            trajectories,
            levels,
        } => format!(
            "Morris's elementary effects on {trajectories} trajectories of a {levels}-level grid"
        ),
    };
    let mut s = format!(
        "{what}: {} of {} rows evaluated ({} failed), {} intervals from {} bootstrap resamples, seed {}\n",
        out.rows.len(),
        p.rows,
        out.failed_evaluations,
        pct_sig(p.confidence, 3).replace(".0 %", " %"),
        p.bootstrap,
        p.seed
    );
    s.push_str(&format!(
        "inputs, uniform over their ranges: {}{}\n",
        out.bounds
            .0
            .iter()
            .map(|(v, [lo, hi])| format!("{v} [{}, {}]", sig(*lo, 4), sig(*hi, 4)))
            .collect::<Vec<_>>()
            .join(", "),
        if out.fixed.0.is_empty() {
            String::new()
        } else {
            format!(
                "; fixed: {}",
                out.fixed
                    .0
                    .iter()
                    .map(|(v, x)| format!("{v} = {}", sig(*x, 4)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    ));
    for v in &study.space.inert {
        s.push_str(&format!(
            "{v}: no metric depends on it here ({}), so its indices are zero\n",
            super::super::search::inert_reason(v, &study.space.problem)
        ));
    }
    if !out.scenarios.is_empty() {
        s.push_str("with scenarios: each metric's worst value over them\n");
    }
    s
}

/// How much metric `metric` moves over the rows, in words: an index is a
/// share of this variance, so a large index of a metric that hardly moves
/// (the physical total power, fixed by the tyre) means little.
fn spread(out: &SensitivityOutput, metric: &str, linear: bool, unit: &str) -> String {
    let Some(k) = out.sample.metrics.iter().position(|m| m == metric) else {
        return String::new();
    };
    let v: Vec<f64> = out
        .rows
        .iter()
        .filter_map(|r| {
            if linear {
                r.linear.as_ref()
            } else {
                Some(&r.model)
            }
        })
        .filter_map(|v| v.get(k).copied().flatten())
        .collect();
    if v.is_empty() {
        return String::new();
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    let rel = if mean != 0.0 {
        format!(" ({} of the mean)", pct_sig(sd / mean.abs(), 2))
    } else {
        String::new()
    };
    // A dimensionless metric's values stand without a unit after them.
    let unit = if unit == "–" {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        ", mean {}{unit}, sd {}{unit}{rel}",
        sig(mean, 4),
        sig(sd, 2)
    )
}

/// A fraction in per cent, to `n` significant digits.
fn pct_sig(v: f64, n: usize) -> String {
    format!("{} %", sig(100.0 * v, n))
}

/// A share in per cent, to two significant digits.
fn pct(v: f64) -> String {
    pct_sig(v, 2)
}

/// The line that opens a metric's block: the metric, its unit, the model,
/// its spread and how the variables below are ranked, or that it was not
/// analysed.
fn metric_line(
    out: &SensitivityOutput,
    metric: &str,
    model: &str,
    linear: bool,
    analysed: bool,
    ranking: &str,
) -> String {
    let unit = unit_words(out.units.get(metric).copied().unwrap_or(""));
    if !analysed {
        return format!("{metric} ({unit}) {model}: not analysed (see the warnings)\n");
    }
    let spread = spread(out, metric, linear, unit);
    format!("{metric} ({unit}) {model}{spread}{ranking}:\n")
}

fn sobol_block(
    t: &ByMetric<SobolEntry>,
    out: &SensitivityOutput,
    model: &str,
    linear: bool,
) -> String {
    let mut s = String::new();
    for (metric, vars) in &t.0 {
        let ranking = ", ranked by total index";
        s.push_str(&metric_line(
            out,
            metric,
            model,
            linear,
            vars.is_some(),
            ranking,
        ));
        let Some(vars) = vars else { continue };
        let mut ranked: Vec<&(String, SobolEntry)> = vars.0.iter().collect();
        ranked.sort_by(|a, b| b.1.st.total_cmp(&a.1.st));
        for (i, (v, e)) in ranked.iter().enumerate() {
            s.push_str(&format!(
                "  {v:<9} ST {:>6} ± {:<6} S1 {:>6} ± {:<6} {}\n",
                sig(e.st, 2),
                sig(e.st_conf, 1),
                sig(e.s1, 2),
                sig(e.s1_conf, 1),
                sobol_words(v, metric, e, i == 0)
            ));
        }
    }
    s
}

/// What a variable's indices say.
fn sobol_words(v: &str, metric: &str, e: &SobolEntry, first: bool) -> String {
    let alone = e.s1.max(0.0);
    let through = (e.st - alone).max(0.0);
    if e.st == 0.0 && e.st_conf == 0.0 {
        return "none: the metric does not depend on it".into();
    }
    if e.st <= e.st_conf {
        return "no effect the sample can tell from zero".into();
    }
    if e.st < 0.005 {
        return "negligible (under 0.5 % of the variance)".into();
    }
    let mut w = if first {
        format!(
            "{v} explains {} of the variance of {metric} on its own",
            pct(alone)
        )
    } else {
        format!("{} on its own", pct(alone))
    };
    if through > e.st_conf.max(0.02) {
        if through > alone {
            w = format!(
                "acts mostly through interactions: {w}, {} more with others",
                pct(through)
            );
        } else {
            w.push_str(&format!(", {} more through interactions", pct(through)));
        }
    }
    w
}

fn morris_block(
    t: &ByMetric<MorrisEntry>,
    out: &SensitivityOutput,
    model: &str,
    linear: bool,
) -> String {
    let mut s = String::new();
    for (metric, vars) in &t.0 {
        let ranking = "; effects per range of each variable, ranked by mu*";
        s.push_str(&metric_line(
            out,
            metric,
            model,
            linear,
            vars.is_some(),
            ranking,
        ));
        let Some(vars) = vars else { continue };
        let mut ranked: Vec<&(String, MorrisEntry)> = vars.0.iter().collect();
        ranked.sort_by(|a, b| b.1.mu_star.total_cmp(&a.1.mu_star));
        let top = ranked.first().map_or(0.0, |(_, e)| e.mu_star);
        for (v, e) in ranked {
            let words = if e.mu_star == 0.0 && e.sigma == 0.0 {
                "none: the metric does not depend on it"
            } else if e.mu_star <= 0.01 * top {
                "negligible"
            } else if e.sigma > 0.5 * e.mu_star {
                "nonlinear or interacting (σ > μ*/2)"
            } else if e.mu.abs() > 0.9 * e.mu_star {
                "close to linear, one sign"
            } else {
                "changes sign over the box"
            };
            s.push_str(&format!(
                "  {v:<9} mu* {:>9} ± {:<8} mu {:>9}  sigma {:>9}  {words}\n",
                sig(e.mu_star, 3),
                sig(e.mu_star_conf, 2),
                sig(e.mu, 3),
                sig(e.sigma, 3)
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(s1: f64, s1_conf: f64, st: f64, st_conf: f64) -> SobolEntry {
        SobolEntry {
            s1,
            s1_conf,
            st,
            st_conf,
            s2: None,
            s2_conf: None,
        }
    }

    #[test]
    fn sobol_words_tell_none_noise_negligible_alone_and_interactions_apart() {
        let w = |e| sobol_words("chi", "accel_rms", &e, false);
        assert_eq!(
            w(entry(0.0, 0.0, 0.0, 0.0)),
            "none: the metric does not depend on it"
        );
        assert_eq!(
            w(entry(1e-4, 4e-4, 2e-5, 3e-5)),
            "no effect the sample can tell from zero"
        );
        assert_eq!(
            w(entry(1e-4, 4e-4, 2.4e-5, 9e-6)),
            "negligible (under 0.5 % of the variance)"
        );
        assert_eq!(w(entry(0.31, 0.05, 0.32, 0.03)), "31 % on its own");
        assert_eq!(
            w(entry(0.21, 0.05, 0.33, 0.04)),
            "21 % on its own, 12 % more through interactions"
        );
        assert_eq!(
            w(entry(0.057, 0.03, 0.15, 0.02)),
            "acts mostly through interactions: 5.7 % on its own, 9.3 % more with others"
        );
        assert_eq!(
            sobol_words(
                "delta",
                "power_damper",
                &entry(0.36, 0.06, 0.47, 0.06),
                true
            ),
            "delta explains 36 % of the variance of power_damper on its own, 11 % more through interactions"
        );
    }
}

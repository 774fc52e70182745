//! The figures: per metric, S1 and S_T as bars with their intervals'
//! whiskers (Sobol'), or μ* against σ (Morris), in the study's model and,
//! under the paper's blend, the physical linear model.

use super::Sensitivity;
use super::analysis::{ByMetric, MorrisEntry, SobolEntry};
use super::run::SensitivityOutput;
use crate::plot::{Chart, Figure, Look, Mark, Series, VARIABLE_SYMBOLS, tick_label, unit_words};
use crate::problem::VARIABLES;
use crate::report::blend_words;

/// The figures of a run with indices.
pub(super) fn charts(study: &Sensitivity, out: &SensitivityOutput) -> Vec<Figure> {
    let a = &out.analysis.main;
    let model = format!("study model: {}", blend_words(study.space.model.blend()));
    let linear = "physical linear model (no blend)";
    let mut figs = Vec::new();
    for (t, words, tag) in [
        (a.indices.ready(), model.as_str(), ""),
        (a.indices_linear.ready(), linear, "_linear"),
    ] {
        if let Some(t) = t {
            figs.extend(sobol_figures(t, out, words, tag));
        }
    }
    for (t, words, tag) in [
        (a.morris.ready(), model.as_str(), ""),
        (a.morris_linear.ready(), linear, "_linear"),
    ] {
        if let Some(t) = t {
            figs.extend(morris_figures(t, out, words, tag));
        }
    }
    figs
}

/// The index of design variable `v` in [`VARIABLES`] (its symbol and its
/// colour in every figure).
fn index(v: &str) -> usize {
    VARIABLES.iter().position(|n| *n == v).unwrap_or(0)
}

/// A variable's symbol, as every figure names it.
fn symbol(v: &str) -> &'static str {
    VARIABLE_SYMBOLS[index(v)]
}

/// A metric in a figure's words (its identifier never appears on one).
fn words(metric: &str) -> &str {
    suspension::Metric::from_name(metric).map_or(metric, |m| m.words())
}

/// The model in a title's words.
fn short(model: &str) -> &'static str {
    if model.contains("P(H)") {
        "the paper's P(H) blend"
    } else {
        "linear model"
    }
}

/// The notes every figure carries: the model, the sample.
fn notes(out: &SensitivityOutput, model: &str) -> Vec<String> {
    let mut n = vec![format!(
        "{model}; inputs uniform over their ranges: {}",
        out.bounds
            .0
            .iter()
            .map(|(v, [lo, hi])| format!(
                "{}\u{a0}{}–{}",
                symbol(v),
                tick_label(*lo),
                tick_label(*hi)
            ))
            .collect::<Vec<_>>()
            .join(", ")
    )];
    n.push(format!(
        "{} rows, {} % intervals from {} bootstrap resamples, seed {}",
        out.sample.rows,
        100.0 * out.sample.confidence,
        out.sample.bootstrap,
        out.sample.seed
    ));
    if !out.inert_variables.is_empty() {
        n.push(format!(
            "inert here (indices zero by the model's structure): {}",
            out.inert_variables
                .iter()
                .map(|v| symbol(v))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    n
}

/// S1 and S_T of each variable as bars (x: the variables in order, each
/// named by its symbol under its pair of bars), each
/// with its interval's whisker.
fn sobol_figures(
    t: &ByMetric<SobolEntry>,
    out: &SensitivityOutput,
    model: &str,
    tag: &str,
) -> Vec<Figure> {
    t.0.iter()
        .filter_map(|(metric, vars)| {
            let vars = vars.as_ref()?;
            let bar = |i: usize, off: f64, v: f64| {
                vec![
                    (i as f64 + off, 0.0),
                    (i as f64 + off, v),
                    (f64::NAN, f64::NAN),
                ]
            };
            let whisker = |i: usize, off: f64, v: f64, c: f64| {
                let x = i as f64 + off;
                vec![
                    (x, v - c),
                    (x, v + c),
                    (f64::NAN, f64::NAN),
                    (x - 0.06, v - c),
                    (x + 0.06, v - c),
                    (f64::NAN, f64::NAN),
                    (x - 0.06, v + c),
                    (x + 0.06, v + c),
                    (f64::NAN, f64::NAN),
                ]
            };
            let mut s1 = Vec::new();
            let mut st = Vec::new();
            let mut w = Vec::new();
            for (i, (_, e)) in vars.0.iter().enumerate() {
                s1.extend(bar(i, -0.15, e.s1));
                st.extend(bar(i, 0.15, e.st));
                w.extend(whisker(i, -0.15, e.s1, e.s1_conf));
                w.extend(whisker(i, 0.15, e.st, e.st_conf));
            }
            let notes = notes(out, model);
            let ticks = vars
                .0
                .iter()
                .enumerate()
                .map(|(i, (v, _))| (i as f64, symbol(v).to_string()))
                .collect();
            Some(Figure {
                file: format!("sobol_{metric}{tag}.svg"),
                chart: Chart {
                    title: format!("Sobol' indices of {}, {}", words(metric), short(model)),
                    x_label: "design variable".into(),
                    y_label: "share of the variance of the metric (–)".into(),
                    series: vec![
                        Series::new(
                            Look::HvrsLinear,
                            Mark::Solid(16),
                            "S1, first order (alone)",
                            s1,
                        ),
                        Series::new(
                            Look::Paper,
                            Mark::Solid(16),
                            "ST, total (with interactions)",
                            st,
                        ),
                        Series::new(Look::Reference, Mark::Solid(2), "bootstrap interval", w),
                    ],
                    notes,
                    x_ticks: Some(ticks),
                    ..Chart::default()
                },
            })
        })
        .collect()
}

/// How to read a Morris figure (its first note).
const MORRIS_READING: &str = "σ ≫ μ*: the effect depends on where the other variables are \
     (nonlinear or interacting); effects per range of each variable";

/// μ* against σ, one marker per variable.
fn morris_figures(
    t: &ByMetric<MorrisEntry>,
    out: &SensitivityOutput,
    model: &str,
    tag: &str,
) -> Vec<Figure> {
    t.0.iter()
        .filter_map(|(metric, vars)| {
            let vars = vars.as_ref()?;
            let unit = unit_words(out.units.get(metric.as_str()).copied().unwrap_or(""));
            let mut series: Vec<Series> = vars
                .0
                .iter()
                .map(|(v, e)| {
                    let point = vec![(e.mu_star, e.sigma)];
                    Series::new(Look::Variable(index(v)), Mark::Circle, symbol(v), point)
                })
                .collect();
            // μ*'s intervals, and the lines σ = μ* and σ = μ*/2 from the
            // origin (the usual reading: above σ = μ*/2 an effect depends
            // on the other variables).
            let whiskers: Vec<(f64, f64)> = vars
                .0
                .iter()
                .flat_map(|(_, e)| {
                    let (lo, hi) = (e.mu_star - e.mu_star_conf, e.mu_star + e.mu_star_conf);
                    [(lo, e.sigma), (hi, e.sigma), (f64::NAN, f64::NAN)]
                })
                .collect();
            let top = vars
                .0
                .iter()
                .map(|(_, e)| (e.mu_star + e.mu_star_conf).max(e.sigma))
                .fold(0.0, f64::max);
            let interval = "μ* bootstrap interval";
            series.push(Series::new(
                Look::Reference,
                Mark::Solid(2),
                interval,
                whiskers,
            ));
            let equal = vec![(0.0, 0.0), (top, top)];
            series.push(Series::new(Look::Reference, Mark::Dashed, "σ = μ*", equal));
            let half = vec![(0.0, 0.0), (top, 0.5 * top)];
            series.push(Series::new(Look::Reference, Mark::Dotted, "σ = μ*/2", half));
            let mut notes = notes(out, model);
            notes.insert(0, MORRIS_READING.into());
            Some(Figure {
                file: format!("morris_{metric}{tag}.svg"),
                chart: Chart {
                    title: format!("Morris screening of {}, {}", words(metric), short(model)),
                    x_label: format!("μ*, mean absolute elementary effect ({unit})"),
                    y_label: format!("σ, spread of the effects ({unit})"),
                    series,
                    notes,
                    ..Chart::default()
                },
            })
        })
        .collect()
}

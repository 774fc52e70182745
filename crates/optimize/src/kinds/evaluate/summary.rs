//! The evaluate kind's summary: which model is which, then a line per
//! design (or design and scenario) with up to three of the reported
//! metrics in the three models, at most 100 characters wide.

use super::Evaluate;
use super::report::{DesignResult, EvaluateOutput};
use crate::report::{blend_words, sig, sig5, unit_words};
use suspension::{Blend, Metric};

/// The left part's width (characters): the row number and the design.
const LEFT: usize = 48;

/// The summary of `out`.
pub(super) fn summary(study: &Evaluate, out: &EvaluateOutput) -> String {
    // Up to three of the reported metrics, each in the three models, a
    // line per metric: at most 100 characters wide.
    let reported = study.metrics.metrics();
    let shown = &reported[..reported.len().min(3)];
    let mut s = models(study.model.blend());
    s.push_str(&format!(
        "{:>3} {:>8} {:>8} {:>8} {:>8} {:>8} | {:<19} {:>9} {:>9} {:>9}\n",
        "#", "delta", "chi", "varsigma", "u_h", "xi", "metric (unit)", "trad", "hvrs", "linear"
    ));
    for (i, r) in out.first.iter().enumerate() {
        for line in row_lines(out.start + i, r, shown) {
            s.push_str(line.trim_end());
            s.push('\n');
        }
    }
    s.push_str(&footer(study, out, reported.len(), shown.len()));
    s
}

/// The lines saying which model is which.
fn models(blend: Blend) -> String {
    let mut s = String::from("models: trad   = the traditional car at the design's ξ (no HVRS)\n");
    s.push_str(&format!(
        "        hvrs   = the HVRS in the study's model: {}{}\n",
        blend_words(blend),
        if blend == Blend::None {
            " (so hvrs = linear)"
        } else {
            ""
        }
    ));
    s.push_str("        linear = the same HVRS in the physical linear model (no blend)\n");
    s
}

/// The lines of row `index`: the design (and its scenario) on the left,
/// a metric per line on the right in the three models, or why the model
/// refused it.
fn row_lines(index: usize, r: &DesignResult, shown: &[Metric]) -> Vec<String> {
    let var = |v: f64| sig(v, 4);
    let (DesignResult::Evaluated {
        design: d,
        scenario,
        ..
    }
    | DesignResult::Infeasible {
        design: d,
        scenario,
        ..
    }) = r;
    let mut lines = vec![format!(
        "{:>3} {:>8} {:>8} {:>8} {:>8} {:>8}",
        index,
        var(d.delta()),
        var(d.chi()),
        var(d.varsigma()),
        var(d.u_h()),
        var(d.xi())
    )];
    if let Some(name) = scenario {
        let mut label = format!("    in scenario {name}");
        if label.chars().count() > LEFT {
            label = label.chars().take(LEFT - 1).collect::<String>() + "…";
        }
        lines.push(label);
    }
    match r {
        DesignResult::Evaluated {
            traditional,
            hvrs,
            hvrs_linear,
            ..
        } => {
            lines.resize(lines.len().max(shown.len()), String::new());
            for (k, line) in lines.iter_mut().enumerate() {
                let pad = LEFT.saturating_sub(line.chars().count());
                line.push_str(&" ".repeat(pad));
                line.push_str(" |");
                if let Some(m) = shown.get(k) {
                    line.push_str(&format!(
                        " {:<19} {:>9} {:>9} {:>9}",
                        format!("{} ({})", m.name(), unit_words(m.unit())),
                        sig5(m.get(traditional)),
                        sig5(m.get(hvrs)),
                        sig5(m.get(hvrs_linear))
                    ));
                }
            }
        }
        DesignResult::Infeasible { infeasible, .. } => {
            lines[0].push_str(&format!(" | infeasible: {infeasible}"));
        }
    }
    lines
}

/// What the table leaves out: metrics not shown, rows in the file only,
/// an interruption, the scenarios.
fn footer(study: &Evaluate, out: &EvaluateOutput, reported: usize, shown: usize) -> String {
    let mut s = String::new();
    let rows = if study.scenarios.is_empty() {
        "designs"
    } else {
        "design-scenario rows"
    };
    if study.metrics.metrics()[..shown]
        .iter()
        .any(|m| m.measure() == suspension::metrics::Measure::ComfortRms)
    {
        s.push_str(
            "  accel_wk_rms is ISO 2631-1's a_w; Annex C reads < 0.315 m/s² not uncomfortable, 0.315–0.63 a little, 0.5–1 fairly, 0.8–1.6 uncomfortable, 1.25–2.5 very, > 2 extremely uncomfortable\n",
        );
    }
    if reported > shown {
        s.push_str(&format!(
            "  {shown} of the {reported} metrics reported shown; the result file has every one\n"
        ));
    }
    if out.evaluations > out.first.len() {
        s.push_str(&format!(
            "  ... {} more {rows} in the result file\n",
            out.evaluations - out.first.len()
        ));
    }
    if out.evaluations < out.asked {
        s.push_str(&format!(
            "  interrupted after {} of {} {rows}\n",
            out.evaluations, out.asked
        ));
    }
    if !study.scenarios.is_empty() {
        s.push_str(&format!(
            "  {} scenarios, one hardware per design (designed on the study's vehicle)\n",
            study.scenarios.len()
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use suspension::{Design, Metrics};

    #[test]
    fn a_row_is_a_line_per_metric_with_its_scenario_cut_to_the_left_part() {
        let shown = [Metric::PowerTotal, Metric::AccelRms];
        let metrics = Metrics {
            power_total: 3743.6,
            accel_rms: 3.6023,
            ..Metrics::default()
        };
        let r = DesignResult::Evaluated {
            scenario: Some("a long scenario name cut short in tables".into()),
            design: Design::paper(),
            traditional: metrics,
            hvrs: metrics,
            hvrs_linear: metrics,
        };
        let lines = row_lines(7, &r, &shown);
        assert_eq!(lines.len(), 2);
        // The scenario's line is cut to the left part's 48 characters.
        let (left, right) = lines[1].split_once(" |").unwrap();
        assert_eq!(left, "    in scenario a long scenario name cut short …");
        assert_eq!(left.chars().count(), LEFT);
        assert!(right.starts_with(" accel_rms (m/s^2)"), "{right}");
        assert!(lines[0].starts_with("  7    1.500"), "{}", lines[0]);
        // A refused design: its reason on the design's line.
        let refused = DesignResult::Infeasible {
            scenario: None,
            design: Design::paper(),
            infeasible: "no".into(),
        };
        let lines = row_lines(0, &refused, &shown);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].ends_with(" | infeasible: no"), "{}", lines[0]);
    }
}

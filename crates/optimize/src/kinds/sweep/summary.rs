//! The sweep's summary: counts, which model is which, what feasible
//! means, each reported metric's range over the designs, and the best
//! feasible design for each metric one minimises.

use super::Sweep;
use super::report::SweepOutput;
use super::tally::Best;
use crate::report::{blend_words, sig, sig5, unit_words};
use suspension::Metric;

/// The summary of `out`.
pub(super) fn summary(study: &Sweep, out: &SweepOutput) -> String {
    let mut s = models(study, out);
    if out.written == 0 {
        return s;
    }
    s.push_str(&ranges(study, out));
    if out.tally.best.is_empty() {
        return s;
    }
    if out.feasible == 0 {
        s.push_str("no design is feasible: no best feasible design to name\n");
        return s;
    }
    s.push_str(&best(study, out));
    s
}

/// A metric with its unit: `power_total (W)`.
fn label(m: &Metric) -> String {
    format!("{} ({})", m.name(), unit_words(m.unit()))
}

/// The counts, and which model is which, what feasible means and how the
/// scenarios are taken.
fn models(study: &Sweep, out: &SweepOutput) -> String {
    let space = &study.space;
    let linear = space.problem.has_separate_linear_model();
    let mut s = format!(
        "{} designs evaluated, {} feasible, {} failed\n",
        out.written, out.feasible, out.failed_evaluations
    );
    s.push_str(&format!(
        "models: study model = {}{}\n",
        blend_words(space.model.blend()),
        if linear {
            "; linear model = the physical linear model (no blend)"
        } else {
            " (the linear model itself)"
        }
    ));
    s.push_str(&if space.constraints.is_empty() {
        "feasible: no constraints, so every design\n".to_string()
    } else {
        format!(
            "feasible: every constraint holds in the {}\n",
            space
                .feasible_in
                .iter()
                .map(|m| m.words())
                .collect::<Vec<_>>()
                .join(" and the ")
        )
    });
    if !space.scenarios.is_empty() {
        s.push_str(&format!(
            "metrics: each one's largest value over the {} scenarios (feasible in every one)\n",
            space.scenarios.len()
        ));
    }
    s
}

/// Each reported metric's range over the designs, in the study's model
/// (and the linear model, when it is another).
fn ranges(study: &Sweep, out: &SweepOutput) -> String {
    let linear = study.space.problem.has_separate_linear_model();
    let range = |r: Option<(f64, f64)>| {
        r.map_or("–".to_string(), |(lo, hi)| {
            format!("{} to {}", sig5(lo), sig5(hi))
        })
    };
    let mut s = format!(
        "{:<22} {:>24}{}\n",
        "range over the designs",
        "study model",
        if linear {
            format!(" {:>24}", "linear model")
        } else {
            String::new()
        }
    );
    for (m, r) in study.metrics.metrics().iter().zip(&out.tally.ranges) {
        s.push_str(&format!("{:<22} {:>24}", label(m), range(r[0])));
        if linear {
            s.push_str(&format!(" {:>24}", range(r[1])));
        }
        s.push('\n');
        if m.measure() == suspension::metrics::Measure::ComfortRms
            && let Some(words) =
                r[0].and_then(|(lo, hi)| crate::report::comfort_range_words(lo, hi))
        {
            s.push_str(&format!(
                "  {}: ISO 2631-1 Annex C reads {words} (study model)\n",
                m.name()
            ));
        }
    }
    s
}

/// The best feasible design for each minimised metric reported.
fn best(study: &Sweep, out: &SweepOutput) -> String {
    let linear = study.space.problem.has_separate_linear_model();
    let var = |v: f64| sig(v, 4);
    let mut s = format!(
        "best feasible design for each metric one minimises (smallest in the study model{}):\n",
        if linear {
            "; the linear model's value beside it"
        } else {
            ""
        }
    );
    for (m, best) in &out.tally.best {
        let Some(Best(d, v, l)) = best else { continue };
        s.push_str(&format!(
            "  {:<20} {}{} at delta {}, chi {}, varsigma {}, u_h {}, xi {}\n",
            label(m),
            sig5(*v),
            match l {
                Some(l) if linear => format!(" (linear {})", sig5(*l)),
                _ => String::new(),
            },
            var(d.delta()),
            var(d.chi()),
            var(d.varsigma()),
            var(d.u_h()),
            var(d.xi())
        ));
    }
    s
}

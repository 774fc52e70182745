//! The objectives' ranges over a set of results in each model, in words.

use super::Verdict;
use crate::named::Named;
use crate::problem::{ModelKind, SuspensionProblem};
use crate::report::sig;

/// One line per objective: its range over the results in each model, so
/// the user sees what the blend promised beside what the physics gives.
pub fn objective_ranges<'a>(
    problem: &SuspensionProblem,
    results: impl Iterator<Item = (&'a Named, &'a Verdict)>,
) -> String {
    let results: Vec<(&Named, &Verdict)> = results.collect();
    if results.is_empty() {
        return String::new();
    }
    let bounds = |vals: &[f64]| -> Option<(f64, f64)> {
        let finite = vals.iter().copied().filter(|v| v.is_finite());
        let lo = finite.clone().fold(f64::INFINITY, f64::min);
        let hi = finite.fold(f64::NEG_INFINITY, f64::max);
        (lo <= hi).then_some((lo, hi))
    };
    let range = |vals: Vec<f64>| -> Option<String> {
        bounds(&vals).map(|(lo, hi)| format!("{}–{}", sig(lo, 5), sig(hi, 5)))
    };
    let mut s = String::new();
    for (j, m) in problem.objectives.iter().enumerate() {
        let model = range(results.iter().map(|(o, _)| o.0[j].1).collect());
        let of = |kind: ModelKind| {
            range(
                results
                    .iter()
                    .filter_map(|(_, v)| v.get(kind)?.objectives.as_ref().map(|o| o.0[j].1))
                    .collect(),
            )
        };
        s.push_str(&format!(
            "{} ({}): study model {}",
            m.name(),
            crate::report::unit_words(m.unit()),
            model.unwrap_or_default()
        ));
        if problem.has_separate_linear_model()
            && let Some(r) = of(ModelKind::Linear)
        {
            s.push_str(&format!(", linear model {r}"));
        }
        if let Some(r) = of(ModelKind::TimeDomain) {
            s.push_str(&format!(", time domain {r}"));
        }
        s.push('\n');
        if m.measure() == suspension::metrics::Measure::ComfortRms {
            let study: Vec<f64> = results.iter().map(|(o, _)| o.0[j].1).collect();
            if let Some(words) =
                bounds(&study).and_then(|(lo, hi)| crate::report::comfort_range_words(lo, hi))
            {
                s.push_str(&format!(
                    "  {}: ISO 2631-1 Annex C reads {words} (study model)\n",
                    m.name()
                ));
            }
        }
    }
    if problem.has_separate_linear_model() {
        s.push_str(
            "note: the study model applies the paper's P(H) blend of two systems' magnitudes; the linear model and the time domain are the physical figures (docs/model.md)\n",
        );
    }
    s
}

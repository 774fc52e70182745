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
    let range = |vals: Vec<f64>| -> Option<String> {
        let vals: Vec<f64> = vals.into_iter().filter(|v| v.is_finite()).collect();
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo <= hi).then(|| format!("{}–{}", sig(lo, 5), sig(hi, 5)))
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
    }
    if problem.has_separate_linear_model() {
        s.push_str(
            "note: the study model applies the paper's P(H) blend of two systems' magnitudes; the linear model and the time domain are the physical figures (docs/model.md)\n",
        );
    }
    s
}

//! The words a run's warnings use for numbers, and the two-objective
//! front's warnings.

use super::*;

/// Numbers for a message, five significant digits.
pub(super) fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        format!("{:.*}", (4 - magnitude).max(0) as usize, v)
    } else {
        format!("{v:.4e}")
    }
}

/// Objective values for a message.
pub(super) fn numbers(f: &[f64]) -> String {
    f.iter().map(|v| sig(*v)).collect::<Vec<_>>().join(", ")
}

/// The two-objective front's warnings: coinciding ends, a refinement cut
/// short above the spacing, the gaps marked discontinuities.
pub(super) fn two_objective_warnings<T>(
    front: &[Point<T>],
    spacing: &Spacing,
    scale: &Scale,
) -> Vec<String> {
    let mut warnings = Vec::new();
    if front.len() >= 2
        && same(
            &scale.norm(&front[0].objectives),
            &scale.norm(&front[front.len() - 1].objectives),
        )
    {
        warnings.push(format!(
            "the front's ends coincide at ({}): the objectives do not conflict here",
            numbers(&front[0].objectives)
        ));
    }
    if spacing.stopped.cut_short() && spacing.achieved > spacing.target {
        warnings.push(format!(
            "the widest gap is {:.2} % of the range, above the target of {:.2} %: the refinement stopped first ({})",
            100.0 * spacing.achieved,
            100.0 * spacing.target,
            spacing.stopped.code()
        ));
    }
    if !spacing.discontinuities.is_empty() {
        // Each gap's width: the Chebyshev distance of its ends, normalised.
        let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
        let widths: Vec<f64> = spacing
            .discontinuities
            .iter()
            .filter_map(|d| {
                (1..front.len())
                    .find(|&i| front[i - 1].objectives[0] == d[0] && front[i].objectives[0] == d[1])
                    .map(|i| chebyshev(&norms[i - 1], &norms[i]))
            })
            .collect();
        let list: Vec<String> = spacing
            .discontinuities
            .iter()
            .take(4)
            .map(|d| format!("{} to {}", sig(d[0]), sig(d[1])))
            .collect();
        warnings.push(format!(
            "{} gap(s) of the front are marked discontinuities (their subproblems found nothing between the neighbours), the widest {:.2} % of the range; first objective {}{}",
            spacing.discontinuities.len(),
            100.0 * widths.iter().copied().fold(0.0, f64::max),
            list.join(", "),
            if spacing.discontinuities.len() > 4 { ", …" } else { "" }
        ));
    }
    warnings
}

/// The warning for an exploration cut to half the evaluation budget.
pub(super) fn exploration_warning(samples: usize, settings: &Settings) -> Option<String> {
    (samples < settings.samples).then(|| {
        format!(
            "the exploration took {samples} samples instead of {}: half the evaluation budget of {}",
            settings.samples,
            settings.max_evaluations.unwrap_or(0)
        )
    })
}

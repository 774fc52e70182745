//! Which variables move along a front (`front-variables.svg`): each free
//! design variable normalised to its study range (0 its lower bound, 1 its
//! upper, both drawn) against the first objective, a line (with a dot at
//! each point of a front of at most 40) in the first objective's order,
//! broken where the front jumps (three objectives:
//! markers, a surface's points in that order would zigzag); the variables
//! the study fixes and the inert ones named in a note.

use super::Pareto;
use super::charts::{Parts, jump, over};
use super::report::ParetoOutput;
use crate::kinds::search::FreeVariable;
use crate::plot::{Chart, Look, Mark, Series, metric_axis};
use crate::study::Figure;

/// How variable `i` ([`crate::problem::VARIABLES`]' order) is drawn along
/// a front of two objectives: lines of different widths and dashes, so that
/// two at the same place (both on a bound) both show, the widest under.
const LINES: [Mark; 5] = [
    Mark::Solid(5),
    Mark::Solid(2),
    Mark::Dashed,
    Mark::Dotted,
    Mark::Solid(3),
];

/// The most points a front's lines have dots on (more would crowd into a
/// band hiding the lines' dashes).
const MAX_DOTS: usize = 40;

/// The markers of variable `i` on a front of three objectives.
const MARKERS: [Mark; 5] = [
    Mark::Ring,
    Mark::Circle,
    Mark::Square,
    Mark::Triangle,
    Mark::Ring,
];

impl Pareto {
    /// The front's free design variables against its first objective (none
    /// without free variables).
    pub(super) fn variables_figure(&self, out: &ParetoOutput, parts: &Parts) -> Option<Figure> {
        let p = &self.space.problem;
        let free = self.space.free_variables();
        if free.is_empty() {
            return None;
        }
        let n_scenarios = parts.scenarios.len();
        let x_label = metric_axis(p.objectives[0], parts.blend, over(p, n_scenarios, 0), false);
        // The bounds first, beneath a variable on one.
        let mut series = vec![bounds(out)];
        series.extend(free.iter().map(|v| self.variable_series(out, parts, v)));
        let mut notes = self.design_notes(&parts.scenarios, parts.sampled);
        notes.extend(self.space.left_out_notes());
        if parts.k == 2 && !out.spacing.discontinuities.is_empty() {
            notes.push("lines break where the front jumps (its discontinuities)".into());
        }
        let of = if parts.k == 3 { " of 3 objectives" } else { "" };
        Some(Figure {
            file: "front-variables.svg".into(),
            chart: Chart {
                title: format!(
                    "Design variables along the {}{of}, {}",
                    lower_first(&parts.front_title),
                    parts.problem,
                ),
                x_label,
                y_label: "design variable, normalised: 0 at its lower bound, 1 at its upper (–)"
                    .into(),
                series,
                notes,
                ..Chart::default()
            },
        })
    }

    /// Variable `v` along the front.
    fn variable_series(&self, out: &ParetoOutput, parts: &Parts, v: &FreeVariable) -> Series {
        let order = &parts.order;
        let at = |o: usize| {
            let f = &out.front[o];
            (f.objective(0), v.normalised(&f.design))
        };
        if parts.k != 2 {
            let points = order.iter().map(|&o| at(o)).collect();
            return Series::new(Look::Variable(v.index), MARKERS[v.index], &v.name(), points);
        }
        let mut points = Vec::with_capacity(order.len());
        for (n, &o) in order.iter().enumerate() {
            if n > 0 {
                let prev = out.front[order[n - 1]].objective(0);
                if jump(
                    &out.spacing.discontinuities,
                    prev,
                    out.front[o].objective(0),
                ) {
                    points.push((f64::NAN, f64::NAN));
                }
            }
            points.push(at(o));
        }
        let line = Series::new(Look::Variable(v.index), LINES[v.index], &v.name(), points);
        if order.len() <= MAX_DOTS {
            line.with_dots()
        } else {
            line
        }
    }
}

/// The bounds, 0 and 1, across the front's range of the first objective.
fn bounds(out: &ParetoOutput) -> Series {
    let x = out.front.iter().map(|f| f.objective(0));
    let lo = x.clone().fold(f64::INFINITY, f64::min);
    let hi = x.fold(f64::NEG_INFINITY, f64::max);
    Series::new(
        Look::Reference,
        Mark::Dashed,
        "bounds: 0 lower, 1 upper",
        vec![
            (lo, 0.0),
            (hi, 0.0),
            (f64::NAN, f64::NAN),
            (lo, 1.0),
            (hi, 1.0),
        ],
    )
}

/// `Robust Pareto front …` as `robust Pareto front …` inside a sentence
/// (`Pareto` keeps its capital).
pub(super) fn lower_first(words: &str) -> String {
    if words.starts_with("Pareto") {
        return words.to_string();
    }
    let mut c = words.chars();
    c.next().map_or_else(String::new, |f| {
        f.to_lowercase().chain(c).collect::<String>()
    })
}

#[cfg(test)]
mod tests {
    use super::lower_first;

    #[test]
    fn a_front_is_named_inside_a_sentence() {
        assert_eq!(lower_first("Pareto front"), "Pareto front");
        assert_eq!(
            lower_first("Robust Pareto front over 5 scenarios"),
            "robust Pareto front over 5 scenarios"
        );
    }
}

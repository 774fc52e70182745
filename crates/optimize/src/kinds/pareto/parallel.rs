//! The front in parallel coordinates (`front-parallel.svg`): an axis per
//! free design variable (over its study range) and per objective (over the
//! front's), a line per design of the front coloured by the first
//! objective on a colour bar (one that fails physically light grey,
//! beneath).

use super::Pareto;
use super::charts::{Parts, over};
use super::report::ParetoOutput;
use crate::plot::{
    Chart, Look, Mark, Parallel, ParallelAxis, ParallelLine, Series, metric_axis, short_axis,
};
use crate::study::Figure;

impl Pareto {
    /// The front's designs in parallel coordinates (none for an empty front).
    pub(super) fn parallel_figure(&self, out: &ParetoOutput, parts: &Parts) -> Option<Figure> {
        let p = &self.space.problem;
        let first = out.front.first()?;
        let free = self.space.free_variables();
        let k = first.objectives.0.len();
        let mut axes: Vec<ParallelAxis> = free.iter().map(|v| v.axis()).collect();
        axes.extend((0..k).map(|i| {
            ParallelAxis::over(
                &short_axis(p.objectives[i]),
                out.front.iter().map(|f| f.objective(i)),
            )
        }));
        let lines = parts
            .order
            .iter()
            .map(|&o| {
                let f = &out.front[o];
                let mut values: Vec<f64> = free.iter().map(|v| v.of(&f.design)).collect();
                values.extend(f.objective_values());
                ParallelLine {
                    values,
                    colour: f.verdict.holds_physically().then(|| f.objective(0)),
                }
            })
            .collect();
        let n_scenarios = parts.scenarios.len();
        let axis =
            |i: usize| metric_axis(p.objectives[i], parts.blend, over(p, n_scenarios, i), false);
        let mut notes = self.design_notes(&parts.scenarios, parts.sampled);
        notes.push(format!(
            "axes: each design variable from its lower bound up to its upper; each objective over the front's range: {}",
            (0..k).map(axis).collect::<Vec<_>>().join("; ")
        ));
        notes.extend(self.space.left_out_notes());
        let failing = out
            .front
            .iter()
            .filter(|f| !f.verdict.holds_physically())
            .count();
        if failing > 0 {
            notes.push(format!(
                "{failing} of the front's {} designs fail physically: light grey, beneath the others",
                out.front.len()
            ));
        }
        let mut series = Vec::new();
        if failing < out.front.len() {
            series.push(
                Series::new(
                    Look::Front,
                    Mark::Solid(2),
                    &format!("a design of the {}", parts.front_words),
                    Vec::new(),
                )
                .coloured(Vec::new()),
            );
        }
        if failing > 0 {
            series.push(Series::new(
                Look::Infeasible,
                Mark::Solid(2),
                "a design that fails physically",
                Vec::new(),
            ));
        }
        Some(Figure {
            file: "front-parallel.svg".into(),
            chart: Chart {
                title: format!(
                    "{}{} in parallel coordinates, {}",
                    parts.front_title,
                    if k == 3 { " of 3 objectives" } else { "" },
                    parts.problem,
                ),
                series,
                notes,
                colour_bar: Some(axis(0)),
                parallel: Some(Parallel { axes, lines }),
                ..Chart::default()
            },
        })
    }
}

//! The sweep in parallel coordinates (`sweep-parallel.svg`): an axis per
//! free design variable (over its study range) and per drawn metric (over
//! the designs drawn), a line per design, a feasible one coloured by the
//! first drawn metric on a colour bar, an infeasible one light grey
//! beneath. The designs drawn are gathered as the rows are written
//! ([`Drawn`]: every k-th, at most [`MAX_LINES`]), so memory stays bounded
//! whatever the sample's size.

use super::Sweep;
use super::report::SweepOutput;
use super::tally::MINIMISED;
use crate::plot::{
    Chart, Look, Mark, Over, Parallel, ParallelAxis, ParallelLine, Series, metric_axis, short_axis,
};
use crate::study::Figure;
use crate::study::metrics::MetricSet;
use suspension::{Blend, Design, Metric};

/// The most designs a sweep's parallel coordinates draw (more would be
/// one block of colour).
pub(super) const MAX_LINES: usize = 1000;

/// The most metrics drawn as axes (beside at most five variables).
const MAX_METRICS: usize = 5;

/// The designs a sweep's figure draws: every `stride`-th design written.
#[derive(Debug, Default)]
pub struct Drawn {
    /// The metrics drawn, in axis order.
    pub(super) metrics: Vec<Metric>,
    /// Keep every `stride`-th design written.
    stride: usize,
    /// Designs written so far.
    seen: usize,
    /// Each kept design, its drawn metrics' values (study model) and
    /// whether it is feasible.
    pub(super) designs: Vec<(Design, Vec<f64>, bool)>,
}

/// The metrics a sweep's figure draws: the reported ones a user minimises
/// (the summary's), or, if none is reported, the first reported ones.
fn drawn_metrics(set: &MetricSet) -> Vec<Metric> {
    let minimised: Vec<Metric> = set
        .metrics()
        .iter()
        .copied()
        .filter(|m| MINIMISED.contains(m))
        .collect();
    let mut drawn = if minimised.is_empty() {
        set.metrics().to_vec()
    } else {
        minimised
    };
    drawn.truncate(MAX_METRICS);
    drawn
}

/// Every how many designs of `len` one is kept, to keep at most
/// [`MAX_LINES`]. A grid of `k` points per variable, its first variable
/// varying fastest, takes a stride prime to `k`, so that every variable
/// takes all its values among the designs kept (a stride of `k` would keep
/// the first variable at its lower bound).
fn stride(len: usize, grid: Option<usize>) -> usize {
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let mut s = len.div_ceil(MAX_LINES).max(1);
    if let Some(k) = grid {
        while s > 1 && gcd(s, k) != 1 {
            s += 1;
        }
    }
    s
}

impl Drawn {
    /// Nothing kept yet, for a run of `len` designs at most, of a grid of
    /// `grid` points per variable if it is one.
    pub(super) fn new(set: &MetricSet, len: usize, grid: Option<usize>) -> Self {
        Self {
            metrics: drawn_metrics(set),
            stride: stride(len, grid),
            seen: 0,
            designs: Vec::new(),
        }
    }

    /// Takes in one design written, `q`.
    pub(super) fn add(&mut self, q: &crate::problem::Point) {
        if self.seen % self.stride == 0 {
            let e = &q.payload;
            let values = self.metrics.iter().map(|m| m.get(&e.metrics)).collect();
            self.designs.push((e.design, values, q.feasible()));
        }
        self.seen += 1;
    }
}

impl Sweep {
    /// The sweep's figure (none when no design was written).
    pub(super) fn figures(&self, out: &SweepOutput) -> Vec<Figure> {
        let d = &out.drawn;
        if d.designs.is_empty() {
            return Vec::new();
        }
        let space = &self.space;
        let free = space.free_variables();
        let blend = space.model.blend();
        let n_scenarios = space.scenarios.len();
        let over = if n_scenarios == 0 {
            Over::One
        } else {
            Over::Worst(n_scenarios)
        };
        let mut axes: Vec<ParallelAxis> = free.iter().map(|v| v.axis()).collect();
        axes.extend(
            d.metrics.iter().enumerate().map(|(i, m)| {
                ParallelAxis::over(&short_axis(*m), d.designs.iter().map(|x| x.1[i]))
            }),
        );
        let lines = d
            .designs
            .iter()
            .map(|(design, values, feasible)| {
                let mut v: Vec<f64> = free.iter().map(|f| f.of(design)).collect();
                v.extend(values);
                ParallelLine {
                    values: v,
                    colour: feasible.then(|| values[0]),
                }
            })
            .collect();
        let feasible = d.designs.iter().filter(|x| x.2).count();
        let mut notes = Vec::from(space.road_and_model_notes());
        notes.extend(space.limit_notes());
        let drawn = if d.stride > 1 {
            format!(
                "{} of the {} designs drawn (one in every {})",
                d.designs.len(),
                out.written,
                d.stride
            )
        } else {
            format!("all {} designs drawn", d.designs.len())
        };
        notes.push(if space.constraints.is_empty() {
            format!("{drawn}; no limits, so every one is feasible")
        } else {
            format!(
                "{drawn}: {feasible} feasible, coloured; {} breaking a limit, light grey beneath",
                d.designs.len() - feasible
            )
        });
        notes.push(format!(
            "axes: each design variable from its lower bound up to its upper; each metric over the designs drawn: {}",
            d.metrics
                .iter()
                .map(|m| metric_axis(*m, blend, over, false))
                .collect::<Vec<_>>()
                .join("; ")
        ));
        notes.extend(space.left_out_notes());
        let words = match self.method {
            super::SweepMethod::Sobol(n) => format!("a Sobol sample of {n} designs"),
            super::SweepMethod::Grid(k) => format!("a grid of {k} points per variable"),
        };
        let mut series = Vec::new();
        if feasible > 0 {
            series.push(
                Series::new(Look::Front, Mark::Solid(2), "a feasible design", Vec::new())
                    .coloured(Vec::new()),
            );
        }
        if feasible < d.designs.len() {
            series.push(Series::new(
                Look::Infeasible,
                Mark::Solid(2),
                "a design breaking a limit",
                Vec::new(),
            ));
        }
        vec![Figure {
            file: "sweep-parallel.svg".into(),
            chart: Chart {
                title: format!(
                    "Sweep of {words} in parallel coordinates, {}",
                    super::super::search::model_words(
                        crate::problem::ModelKind::Model,
                        blend != Blend::None
                    )
                ),
                series,
                notes,
                colour_bar: (feasible > 0).then(|| metric_axis(d.metrics[0], blend, over, false)),
                parallel: Some(Parallel { axes, lines }),
                ..Chart::default()
            },
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drawn_metrics_are_the_minimised_ones_reported() {
        let all = drawn_metrics(&MetricSet::all());
        assert_eq!(all, MINIMISED);
    }

    #[test]
    fn every_kth_design_is_kept_and_no_more_than_the_most() {
        let set = MetricSet::all();
        let d = Drawn::new(&set, 2500, None);
        assert_eq!(d.stride, 3);
        // 2500 designs, every third: 834, under MAX_LINES.
        assert!(2500usize.div_ceil(d.stride) <= MAX_LINES);
        assert_eq!(Drawn::new(&set, 10, None).stride, 1);
        assert_eq!(Drawn::new(&set, 0, None).stride, 1);
        // A grid of 10 points per variable over 4 variables: not every
        // 10th (one value of the first variable), every 11th.
        assert_eq!(stride(10_000, Some(10)), 11);
        assert_eq!(stride(10_000, None), 10);
        // 6 per variable over 5: 7776 designs, 8 and 9 share a factor
        // with 6, 11 does not.
        assert_eq!(stride(7776, Some(6)), 11);
        // Every value of the fastest variable among those kept.
        let firsts: std::collections::BTreeSet<usize> = (0..10_000)
            .step_by(stride(10_000, Some(10)))
            .map(|i| i % 10)
            .collect();
        assert_eq!(firsts.len(), 10);
    }
}

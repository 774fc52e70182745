//! What the sweep's summary tells of the designs written, gathered as they
//! are written: each reported metric's range in the study's model and the
//! linear model, and the best feasible design for each minimised one.

use crate::study::metrics::MetricSet;
use suspension::{Design, Metric};

/// The metrics a user minimises, for which the summary names the best
/// feasible design (the powers that only say where dissipation goes, the
/// HVRS's stroke, a limit rather than a goal, and the paper's average
/// amplitudes are left out).
pub(super) const MINIMISED: [Metric; 5] = [
    Metric::PowerTotal,
    Metric::PowerDamper,
    Metric::AccelRms,
    Metric::DynLoadRms,
    Metric::DeflectionRms,
];

/// What the summary tells of the designs written: each reported metric's
/// range in the study's model and the linear model, and the best feasible
/// design for each minimised one.
#[derive(Debug, Default)]
pub struct Tally {
    /// Per reported metric: its smallest and largest finite value in the
    /// study's model, and in the linear model.
    pub(super) ranges: Vec<[Option<(f64, f64)>; 2]>,
    /// Per reported metric of [`MINIMISED`]: the feasible design with its
    /// smallest value in the study's model, if any.
    pub(super) best: Vec<(Metric, Option<Best>)>,
}

/// The best feasible design for one metric: the design, its value in the
/// study's model and in the linear model.
#[derive(Debug, Clone, Copy)]
pub(super) struct Best(pub(super) Design, pub(super) f64, pub(super) Option<f64>);

impl Tally {
    /// Nothing seen yet, for the metrics of `set`.
    pub(super) fn new(set: &MetricSet) -> Self {
        Self {
            ranges: vec![[None, None]; set.metrics().len()],
            best: set
                .metrics()
                .iter()
                .filter(|m| MINIMISED.contains(m))
                .map(|m| (*m, None))
                .collect(),
        }
    }

    /// Takes in one design written, `q`.
    pub(super) fn add(&mut self, set: &MetricSet, q: &crate::problem::Point) {
        let widen = |r: &mut Option<(f64, f64)>, v: f64| {
            if v.is_finite() {
                *r = Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
            }
        };
        let e = &q.payload;
        for (r, m) in self.ranges.iter_mut().zip(set.metrics()) {
            widen(&mut r[0], m.get(&e.metrics));
            if let Some(l) = &e.linear {
                widen(&mut r[1], m.get(l));
            }
        }
        if q.feasible() {
            for (m, best) in &mut self.best {
                let v = m.get(&e.metrics);
                if v.is_finite() && best.as_ref().is_none_or(|b| v < b.1) {
                    *best = Some(Best(e.design, v, e.linear.as_ref().map(|l| m.get(l))));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Evaluated, Point};
    use suspension::Metrics;

    /// A design of total power `p` (linear model: `p + 1`), feasible or not.
    fn point(p: f64, feasible: bool) -> Point {
        let metrics = Metrics {
            power_total: p,
            ..Metrics::default()
        };
        Point {
            x: Vec::new(),
            objectives: Vec::new(),
            constraints: vec![if feasible { -1.0 } else { 1.0 }],
            payload: Evaluated {
                design: Design::paper(),
                metrics,
                linear: Some(Metrics {
                    power_total: p + 1.0,
                    ..metrics
                }),
                scenarios: Vec::new(),
            },
        }
    }

    #[test]
    fn ranges_span_the_finite_values_and_the_best_is_feasible() {
        let set = MetricSet::all();
        let mut t = Tally::new(&set);
        for (p, ok) in [
            (3.0, true),
            (1.0, false),
            (f64::NAN, true),
            (2.0, true),
            (5.0, false),
        ] {
            t.add(&set, &point(p, ok));
        }
        let k = set
            .metrics()
            .iter()
            .position(|m| *m == Metric::PowerTotal)
            .unwrap();
        // Every design's value counts in the range, NaN none.
        assert_eq!(t.ranges[k], [Some((1.0, 5.0)), Some((2.0, 6.0))]);
        // Only the minimised metrics have a best; power_total's is the
        // smallest feasible one (2, not the infeasible 1), with its linear
        // value beside it.
        assert_eq!(t.best.len(), MINIMISED.len());
        let (m, best) = &t.best[0];
        assert_eq!(*m, Metric::PowerTotal);
        let Some(Best(_, v, l)) = best else {
            panic!("no best")
        };
        assert_eq!((*v, *l), (2.0, Some(3.0)));
    }
}

//! The front's figures: one for two objectives (`front.svg`), the three
//! pairwise projections for three, with each scenario at the front's
//! designs, the paper's design (and the limits it breaks) and the
//! traditional reference; then its design variables along it
//! (`variables.rs`) and its parallel coordinates (`parallel.rs`).

use super::Pareto;
use super::notes::{excess_note, paper_name};
use super::report::{FrontPoint, ParetoOutput, Stopped};
use crate::kinds::search::ScenarioReport;
use crate::plot::{Chart, Look, Mark, Over, Series, metric_axis};
use crate::problem::{Point, SuspensionProblem};
use crate::study::Figure;
use pareto_search::Space;
use suspension::{Blend, Design};

/// What every figure of a front shares.
pub(super) struct Parts {
    /// The number of objectives.
    pub(super) k: usize,
    pub(super) scenarios: Vec<ScenarioReport>,
    /// The traditional car's objectives, aggregated as the front's are.
    reference: Vec<f64>,
    /// The paper's design, evaluated.
    paper: Option<Point>,
    /// Its legend entry (with the limits it breaks).
    paper_name: String,
    notes: Vec<String>,
    /// A shard's piece of the sample.
    pub(super) sampled: bool,
    pub(super) front_words: &'static str,
    /// The front's name in a title: `Pareto front`, `Robust Pareto front
    /// over 5 scenarios`, `Sampled Pareto front (…)`.
    pub(super) front_title: String,
    /// Which problem the front solves, in a title's words.
    pub(super) problem: &'static str,
    pub(super) blend: Blend,
    /// The front's points in the first objective's order.
    pub(super) order: Vec<usize>,
}

/// How objective `i` is taken over `n_scenarios` scenarios.
pub(super) fn over(p: &SuspensionProblem, n_scenarios: usize, i: usize) -> Over {
    match (n_scenarios, p.aggregate.get(i)) {
        (0, _) | (_, None) => Over::One,
        (n, Some(crate::problem::Aggregate::Worst)) => Over::Worst(n),
        (n, Some(crate::problem::Aggregate::Mean)) => Over::Mean(n),
    }
}

impl Pareto {
    /// The front with the paper's design and the traditional reference: one
    /// figure for two objectives (`front.svg`), the three pairwise
    /// projections for three (`front-<i>-<j>.svg`, objectives numbered from 1).
    pub(super) fn front_charts(&self, out: &ParetoOutput) -> anyhow::Result<Vec<Figure>> {
        let p = &self.space.problem;
        if out.front.is_empty() {
            return Ok(Vec::new());
        }
        let k = p.objectives.len();
        let pairs: Vec<(usize, usize)> = if k == 2 {
            vec![(0, 1)]
        } else {
            vec![(0, 1), (0, 2), (1, 2)]
        };
        let parts = self.parts(out);
        let mut figures: Vec<Figure> = pairs
            .into_iter()
            .map(|(i, j)| self.figure(out, &parts, i, j))
            .collect();
        figures.extend(self.variables_figure(out, &parts));
        figures.extend(self.parallel_figure(out, &parts));
        Ok(figures)
    }

    /// What every figure shares: the reference, the paper's design, the
    /// notes, the problem's words and the front's order.
    fn parts(&self, out: &ParetoOutput) -> Parts {
        let p = &self.space.problem;
        let k = p.objectives.len();
        let space = Space::new(p);
        let paper = space
            .evaluate(&space.scaled(&p.free_values(&Design::paper())))
            .ok();
        let r = &self.space.reference;
        let scenarios = self.space.scenario_reports();
        // The traditional car's objectives, aggregated as the front's are.
        let reference: Vec<f64> = if scenarios.is_empty() {
            p.objectives.iter().map(|o| o.get(&r.metrics)).collect()
        } else {
            p.objectives
                .iter()
                .zip(&p.aggregate)
                .map(|(o, a)| p.aggregated(*a, |s| o.get(&scenarios[s].reference)))
                .collect()
        };
        let blend = self.space.model.blend();
        let problem = self.space.problem_words();
        // A shard's piece of the sample: say so on the figure.
        let sampled = out.spacing.stopped == Stopped::ExplorationOnly;
        let mut notes = self.notes(&scenarios, sampled);
        let breaks = self.paper_breaks(paper.as_ref(), scenarios.is_empty());
        if !breaks.is_empty() {
            notes.push(excess_note(&breaks, &scenarios));
        }
        // The front's points in the first objective's order.
        let mut order: Vec<usize> = (0..out.front.len()).collect();
        order.sort_by(|&a, &b| {
            out.front[a]
                .objective(0)
                .total_cmp(&out.front[b].objective(0))
        });
        let front_title = if sampled {
            "Sampled Pareto front (a piece of the exploration sample)".to_string()
        } else if !scenarios.is_empty() {
            format!("Robust Pareto front over {} scenarios", scenarios.len())
        } else {
            "Pareto front".to_string()
        };
        Parts {
            k,
            front_title,
            paper_name: paper_name(&breaks),
            scenarios,
            reference,
            paper,
            notes,
            sampled,
            front_words: if sampled { "sampled front" } else { "front" },
            problem,
            blend,
            order,
        }
    }

    /// One figure: objective `j` against objective `i` (the third as
    /// colour with three).
    fn figure(&self, out: &ParetoOutput, parts: &Parts, i: usize, j: usize) -> Figure {
        let p = &self.space.problem;
        let k = parts.k;
        let n_scenarios = parts.scenarios.len();
        // Each scenario is drawn on the axes beside the aggregate.
        let axis = |i: usize| {
            metric_axis(
                p.objectives[i],
                parts.blend,
                over(p, n_scenarios, i),
                n_scenarios > 0,
            )
        };
        // Three objectives: the third as colour.
        let third = (k == 3).then(|| 3 - i - j);
        let front = &parts.front_title;
        let of = if k == 3 { " of 3 objectives" } else { "" };
        let shown = format!(
            "{} against {}",
            p.objectives[j].short(),
            p.objectives[i].short()
        );
        let shown = match third {
            Some(c) => format!("{shown}, colour: {}", p.objectives[c].short()),
            None => shown,
        };
        Figure {
            file: if k == 2 {
                "front.svg".into()
            } else {
                format!("front-{}-{}.svg", i + 1, j + 1)
            },
            chart: Chart {
                notes: {
                    let mut notes = parts.notes.clone();
                    notes.extend(comfort_note(p, out, i, j));
                    notes
                },
                title: format!("{front}{of}, {}: {shown}", parts.problem),
                x_label: axis(i),
                y_label: axis(j),
                x_log: false,
                y_log: false,
                series: self.series(out, parts, i, j, third),
                lower: None,
                colour_bar: third.map(|c| {
                    metric_axis(p.objectives[c], parts.blend, over(p, n_scenarios, c), false)
                }),
                ..Chart::default()
            },
        }
    }

    /// A figure's series: the front by verdict, each scenario, the paper's
    /// design and the traditional reference.
    fn series(
        &self,
        out: &ParetoOutput,
        parts: &Parts,
        i: usize,
        j: usize,
        third: Option<usize>,
    ) -> Vec<Series> {
        let split = |holds: bool| -> (Vec<(f64, f64)>, Vec<f64>) {
            out.front
                .iter()
                .filter(|f| f.verdict.holds_physically() == holds)
                .map(|f| {
                    (
                        (f.objective(i), f.objective(j)),
                        third.map_or(f64::NAN, |c| f.objective(c)),
                    )
                })
                .unzip()
        };
        let colour = |s: Series, values: Vec<f64>| match third {
            Some(_) => s.coloured(values),
            None => s,
        };
        let front_words = parts.front_words;
        // A series per verdict, only where it has points (a front
        // that fails everywhere shows no empty "front" entry).
        let mut list = Vec::new();
        let (holding, values) = split(true);
        if !holding.is_empty() {
            list.push(colour(
                Series::new(
                    Look::Front,
                    Mark::Circle,
                    &format!("{front_words}, holds physically"),
                    holding,
                ),
                values,
            ));
        }
        let (failing, values) = split(false);
        if !failing.is_empty() {
            list.push(colour(
                Series::new(
                    Look::FrontFails,
                    Mark::Ring,
                    &format!("{front_words}, fails physically"),
                    failing,
                ),
                values,
            ));
        }
        // Each scenario at the front's designs: the spread the
        // aggregate hides.
        for (s, sc) in parts.scenarios.iter().enumerate() {
            list.push(self.scenario_series(out, parts, s, sc, i, j));
        }
        if let Some(q) = &parts.paper {
            list.push(Series::new(
                Look::Paper,
                Mark::Triangle,
                &parts.paper_name,
                vec![(q.objectives[i], q.objectives[j])],
            ));
        }
        list.extend(comfort_edges(&self.space.problem, out, parts, i, j));
        list.push(Series::new(
            Look::Traditional,
            Mark::Square,
            if parts.scenarios.is_empty() {
                "traditional reference (ξ\u{a0}0.25)"
            } else {
                "traditional reference (ξ\u{a0}0.25), aggregated as the front"
            },
            vec![(parts.reference[i], parts.reference[j])],
        ));
        list
    }

    /// Scenario `s` at the front's designs.
    fn scenario_series(
        &self,
        out: &ParetoOutput,
        parts: &Parts,
        s: usize,
        sc: &ScenarioReport,
        i: usize,
        j: usize,
    ) -> Series {
        let p = &self.space.problem;
        let k = parts.k;
        let order = &parts.order;
        let at = |f: &FrontPoint| {
            let m = &f.scenarios.get(s)?.metrics;
            Some((p.objectives[i].get(m), p.objectives[j].get(m)))
        };
        // Two objectives: a line along the front (in the first
        // objective's order), broken where the front jumps; a
        // projection of three would zigzag, so rings.
        let pts: Vec<(f64, f64)> = if k == 2 {
            let mut pts = Vec::new();
            for (n, &o) in order.iter().enumerate() {
                if n > 0 {
                    let prev = &out.front[order[n - 1]];
                    if jump(
                        &out.spacing.discontinuities,
                        prev.objective(0),
                        out.front[o].objective(0),
                    ) {
                        pts.push((f64::NAN, f64::NAN));
                    }
                }
                pts.extend(at(&out.front[o]));
            }
            pts
        } else {
            out.front.iter().filter_map(at).collect()
        };
        let mark = match (k, s % 2) {
            (2, 0) => Mark::Solid(2),
            (2, _) => Mark::Dashed,
            _ => Mark::Ring,
        };
        Series::new(Look::Scenario(s), mark, &sc.name, pts)
    }
}

/// Where the front jumps (two objectives): no line across `a`–`b` when
/// they are a discontinuity's ends.
pub(super) fn jump(jumps: &[[f64; 2]], a: f64, b: f64) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-300);
    jumps
        .iter()
        .any(|d| (near(d[0], a) && near(d[1], b)) || (near(d[0], b) && near(d[1], a)))
}

/// The objective among `i`, `j` (x, y) that is ISO 2631-1's a_w, as
/// (its index, whether it is the y axis).
fn comfort_axis(p: &SuspensionProblem, i: usize, j: usize) -> Option<(usize, bool)> {
    let comfort = |k: usize| p.objectives[k].measure() == suspension::metrics::Measure::ComfortRms;
    if comfort(j) {
        Some((j, true))
    } else {
        comfort(i).then_some((i, false))
    }
}

/// The range of `values`' finite ones.
fn range(values: impl Iterator<Item = f64> + Clone) -> Option<(f64, f64)> {
    let v = values.filter(|v| v.is_finite());
    let lo = v.clone().fold(f64::INFINITY, f64::min);
    let hi = v.fold(f64::NEG_INFINITY, f64::max);
    (lo <= hi).then_some((lo, hi))
}

/// The front's range of objective `k`.
fn range_of(out: &ParetoOutput, k: usize) -> Option<(f64, f64)> {
    range(out.front.iter().map(|f| f.objective(k)))
}

/// The range of objective `k` over everything a figure draws: the front,
/// the traditional reference and the paper's design.
fn drawn_range(out: &ParetoOutput, parts: &Parts, k: usize) -> Option<(f64, f64)> {
    let extra = [
        parts.reference.get(k).copied(),
        parts
            .paper
            .as_ref()
            .and_then(|q| q.objectives.get(k).copied()),
    ];
    range(
        out.front
            .iter()
            .map(|f| f.objective(k))
            .chain(extra.into_iter().flatten()),
    )
}

/// ISO 2631-1 Annex C's band edges (m/s²) inside the range of a_w the
/// figure draws, as one dashed dark-grey series of segments across the other
/// objective's range (none when no edge falls inside, or no axis is a_w).
fn comfort_edges(
    p: &SuspensionProblem,
    out: &ParetoOutput,
    parts: &Parts,
    i: usize,
    j: usize,
) -> Option<Series> {
    let (k, on_y) = comfort_axis(p, i, j)?;
    let (lo, hi) = drawn_range(out, parts, k)?;
    let (a, b) = drawn_range(out, parts, if on_y { i } else { j })?;
    let mut edges: Vec<f64> = suspension::comfort::ComfortBand::ALL
        .iter()
        .flat_map(|band| {
            let (l, h) = band.edges_m_s2();
            [l, h]
        })
        .filter(|e| e.is_finite() && *e > lo && *e < hi)
        .collect();
    edges.sort_by(f64::total_cmp);
    edges.dedup();
    if edges.is_empty() {
        return None;
    }
    let name = format!(
        "ISO 2631-1 Annex C band edges: {} m/s²",
        edges
            .iter()
            .map(|e| crate::plot::tick_label(*e))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut points = Vec::new();
    for e in edges {
        let ends = if on_y {
            [(a, e), (b, e)]
        } else {
            [(e, a), (e, b)]
        };
        points.extend(ends);
        points.push((f64::NAN, f64::NAN));
    }
    Some(Series::new(Look::Reference, Mark::Dashed, &name, points))
}

/// A figure note on a front in a_w: how ISO 2631-1 Annex C reads the
/// front's range.
fn comfort_note(p: &SuspensionProblem, out: &ParetoOutput, i: usize, j: usize) -> Option<String> {
    let (k, _) = comfort_axis(p, i, j)?;
    let (lo, hi) = range_of(out, k)?;
    let words = crate::report::comfort_range_words(lo, hi)?;
    Some(format!(
        "a_w by ISO 2631-1 Annex C (< 0.315 m/s² not uncomfortable … > 2 extremely): the front reads {words}"
    ))
}

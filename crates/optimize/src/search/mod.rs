//! The search: exploration by a scrambled Sobol sample evaluated in
//! parallel, refinement by ε-constraint SQP with Clarabel QPs, the front and
//! its hypervolume, and verification of every front point.

pub mod front;
pub mod problem;
pub mod qp;
pub mod sample;
pub mod sqp;
pub mod verify;

use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use problem::{Point, Problem};
use rayon::prelude::*;

/// Evaluates scaled points in parallel (results in input order); designs the
/// model cannot evaluate are dropped and counted.
pub fn evaluate_all(
    problem: &Problem,
    xs: &[Vec<f64>],
    bar: &ProgressBar,
    stage: &str,
) -> (Vec<Point>, usize) {
    bar.set_length(xs.len() as u64);
    bar.set_position(0);
    if let Ok(style) = ProgressStyle::with_template(&format!(
        "{stage:<12} {{bar:30}} {{pos}}/{{len}} {{elapsed}}"
    )) {
        bar.set_style(style);
    }
    let results: Vec<Result<Point, String>> = xs
        .par_iter()
        .progress_with(bar.clone())
        .map(|x| problem.evaluate(x))
        .collect();
    let failed = results.iter().filter(|r| r.is_err()).count();
    (results.into_iter().filter_map(Result::ok).collect(), failed)
}

/// What the ε-constraint refinement produced.
#[derive(Debug, Clone)]
pub struct Refinement {
    /// Points found (feasible or not), in level order.
    pub points: Vec<Point>,
    /// SQP runs, and how many converged without the polish.
    pub runs: usize,
    /// Converged runs.
    pub converged: usize,
}

/// Objective scales: the spread of each objective over the sampled front
/// (or its magnitude when the front is a single point).
pub fn scales(front: &[Point], k: usize) -> Vec<f64> {
    (0..k)
        .map(|j| {
            let (lo, hi) = front.iter().fold((f64::MAX, f64::MIN), |(a, b), p| {
                (a.min(p.objectives[j]), b.max(p.objectives[j]))
            });
            let spread = hi - lo;
            if spread > 1e-12 * hi.abs().max(1e-300) {
                spread
            } else {
                hi.abs().max(1e-12)
            }
        })
        .collect()
}

/// ε-constraint refinement: for levels of every objective but the first,
/// spanning the sampled front, minimise the first objective subject to the
/// others ≤ level, from the best sampled points near each level; plus each
/// objective alone (the front's ends).
pub fn refine(
    problem: &Problem,
    sampled: &[Point],
    front: &[Point],
    levels: usize,
    starts: usize,
    settings: &sqp::Settings,
    bar: &ProgressBar,
) -> Refinement {
    let k = problem.objectives.len();
    let scale = scales(front, k);
    let feasible: Vec<&Point> = sampled.iter().filter(|p| p.feasible()).collect();
    let target_of = |(obj, eps): &(usize, Vec<(usize, f64)>)| sqp::Target {
        problem,
        objective: *obj,
        epsilon: eps.iter().map(|&(j, e)| (j, e, scale[j])).collect(),
        scale: scale[*obj],
    };
    let within = |p: &Point, eps: &[(usize, f64)]| {
        p.feasible()
            && eps
                .iter()
                .all(|&(j, e)| p.objectives[j] <= e + LEVEL_TOL * e.abs().max(scale[j]))
    };
    // From the best sampled points within a level and the one nearest it.
    let from_samples = |task: &(usize, Vec<(usize, f64)>)| {
        let (obj, eps) = task;
        let mut inside: Vec<&&Point> = feasible.iter().filter(|p| within(p, eps)).collect();
        inside.sort_by(|a, b| a.objectives[*obj].total_cmp(&b.objectives[*obj]));
        let mut x0s: Vec<Vec<f64>> = inside.iter().take(starts).map(|p| p.x.clone()).collect();
        let distance = |p: &Point| {
            eps.iter()
                .map(|&(j, e)| ((p.objectives[j] - e) / scale[j]).powi(2))
                .sum::<f64>()
        };
        if let Some(near) = feasible
            .iter()
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
            && !x0s.contains(&near.x)
        {
            x0s.push(near.x.clone());
        }
        let out = run_level(&target_of(task), task, &x0s, settings, &within);
        bar.inc(1);
        out
    };
    // The ends of the front first (each objective alone), so that the levels
    // span the whole front even where the sample missed its ends.
    let end_tasks: Vec<(usize, Vec<(usize, f64)>)> = (0..k).map(|j| (j, Vec::new())).collect();
    let per = if k == 3 {
        ((levels as f64).sqrt().ceil() as usize).max(2)
    } else {
        levels
    };
    let level_count = if k == 3 {
        per * per
    } else if k == 2 {
        per
    } else {
        0
    };
    bar.set_length((k + level_count * (1 + 2 * CONTINUATION_ROUNDS)) as u64);
    bar.set_position(0);
    if let Ok(style) =
        ProgressStyle::with_template("refinement   {bar:30} {pos}/{len} level runs {elapsed}")
    {
        bar.set_style(style);
    }
    let ends: Vec<(Option<Point>, usize, usize)> = end_tasks.par_iter().map(from_samples).collect();
    let mut spanned: Vec<Point> = front.to_vec();
    spanned.extend(ends.iter().filter_map(|e| e.0.clone()));
    // Level grid over objectives 1.. (a grid for three objectives).
    let span = |j: usize| {
        let (lo, hi) = spanned.iter().fold((f64::MAX, f64::MIN), |(a, b), p| {
            (a.min(p.objectives[j]), b.max(p.objectives[j]))
        });
        (0..per).map(move |i| lo + (hi - lo) * i as f64 / (per - 1) as f64)
    };
    let mut tasks: Vec<(usize, Vec<(usize, f64)>)> = Vec::new();
    match k {
        2 => tasks.extend(span(1).map(|e| (0, vec![(1, e)]))),
        3 => {
            for e1 in span(1) {
                for e2 in span(2) {
                    tasks.push((0, vec![(1, e1), (2, e2)]));
                }
            }
        }
        _ => {}
    }
    let first: Vec<(Option<Point>, usize, usize)> = tasks.par_iter().map(from_samples).collect();
    let mut best: Vec<Option<Point>> = first.iter().map(|r| r.0.clone()).collect();
    let mut runs: usize = first.iter().chain(&ends).map(|r| r.1).sum();
    let mut converged: usize = first.iter().chain(&ends).map(|r| r.2).sum();
    // Continuation sweeps: along the ε levels upwards and downwards, each
    // level also starts from the optimum just found at the level before it.
    // This carries a branch of the front across levels whose own sampled
    // starts sit in another basin (the blended functions are kinked and the
    // front is disconnected). Sweeps repeat while they improve a level.
    let n_levels = tasks.len();
    let sweep =
        |order: Vec<usize>, snapshot: &[Option<Point>]| -> (Vec<Option<Point>>, usize, usize) {
            let mut found: Vec<Option<Point>> = snapshot.to_vec();
            let (mut runs, mut converged) = (0, 0);
            let mut previous: Option<Vec<f64>> = None;
            for i in order {
                if let Some(x0) = previous.clone() {
                    let (p, r, c) =
                        run_level(&target_of(&tasks[i]), &tasks[i], &[x0], settings, &within);
                    runs += r;
                    converged += c;
                    let obj = tasks[i].0;
                    if let Some(p) = p
                        && found[i]
                            .as_ref()
                            .is_none_or(|b| p.objectives[obj] < b.objectives[obj] * (1.0 - 1e-9))
                    {
                        found[i] = Some(p);
                    }
                }
                // A level without a result passes on the last start that had one.
                if let Some(p) = &found[i] {
                    previous = Some(p.x.clone());
                }
                bar.inc(1);
            }
            (found, runs, converged)
        };
    for _ in 0..CONTINUATION_ROUNDS {
        if crate::interrupt::interrupted() {
            break;
        }
        let snapshot = best.clone();
        let ((up, ru, cu), (down, rd, cd)) = rayon::join(
            || sweep((0..n_levels).collect(), &snapshot),
            || sweep((0..n_levels).rev().collect(), &snapshot),
        );
        runs += ru + rd;
        converged += cu + cd;
        let mut improved = false;
        for i in 0..n_levels {
            let obj = tasks[i].0;
            for cand in [&up[i], &down[i]].into_iter().flatten() {
                if best[i]
                    .as_ref()
                    .is_none_or(|b| cand.objectives[obj] < b.objectives[obj] * (1.0 - 1e-9))
                {
                    best[i] = Some(cand.clone());
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
    Refinement {
        points: ends
            .into_iter()
            .filter_map(|e| e.0)
            .chain(best.into_iter().flatten())
            .collect(),
        runs,
        converged,
    }
}

/// How far (relative) a refined point may exceed its ε level and still count
/// for it: the SQP meets its linearised constraints to about 1e-9; levels are
/// only a device to spread the points, the front is built from true
/// feasibility and domination.
pub const LEVEL_TOL: f64 = 1e-6;

/// Most rounds of continuation sweeps (each an upward and a downward sweep).
pub const CONTINUATION_ROUNDS: usize = 3;

/// A level membership test: is the point feasible and within the ε levels?
type Within<'a> = dyn Fn(&Point, &[(usize, f64)]) -> bool + 'a;

/// An ε level task: (objective minimised, [(objective, level)]).
pub type Level = (usize, Vec<(usize, f64)>);

/// Runs the SQP of one level from each start; returns the best point within
/// the level (feasible, objectives ≤ levels), the runs, and the converged runs.
fn run_level(
    target: &sqp::Target,
    task: &Level,
    x0s: &[Vec<f64>],
    settings: &sqp::Settings,
    within: &Within,
) -> (Option<Point>, usize, usize) {
    let (obj, eps) = task;
    let mut best: Option<Point> = None;
    let mut converged = 0;
    for x0 in x0s {
        if crate::interrupt::interrupted() {
            break;
        }
        if let Some(out) = target.solve(x0, settings) {
            converged += usize::from(out.converged);
            if within(&out.point, eps)
                && best
                    .as_ref()
                    .is_none_or(|b| out.point.objectives[*obj] < b.objectives[*obj])
            {
                best = Some(out.point);
            }
        }
    }
    (best, x0s.len(), converged)
}

/// The hypervolume reference derived from a front: the worst value of each
/// objective plus 10 % of its spread (or of its magnitude for a single point).
pub fn derived_reference(front: &[Point], k: usize) -> Vec<f64> {
    let s = scales(front, k);
    (0..k)
        .map(|j| {
            front
                .iter()
                .map(|p| p.objectives[j])
                .fold(f64::MIN, f64::max)
                + 0.1 * s[j]
        })
        .collect()
}

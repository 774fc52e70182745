//! Pareto fronts: a Sobol exploration, the front's ends, ε-constraint SQP
//! on levels spread between them, continuation sweeps along the levels, and
//! the merged non-dominated front.

use super::sample::sobol;
use super::{Observer, Point, Problem, Space, Termination, front, sqp};

/// How a front is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Exploration sample size (scrambled Sobol points).
    pub samples: usize,
    /// Seed of the scrambling.
    pub seed: u64,
    /// ε levels per ε-constrained objective.
    pub levels: usize,
    /// SQP starts per level from the sample.
    pub starts: usize,
    /// The SQP's settings.
    pub sqp: sqp::Settings,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            samples: 16384,
            seed: 1,
            levels: 24,
            starts: 2,
            sqp: sqp::Settings::default(),
        }
    }
}

/// A searched front.
#[derive(Debug, Clone)]
pub struct Run<T> {
    /// The feasible non-dominated points, sorted by the first objective.
    pub front: Vec<Point<T>>,
    /// Points of the sampled front (feasible, non-dominated samples).
    pub sampled_front: usize,
    /// SQP runs, and how many converged without the polish.
    pub refinement: RefinementCounts,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped).
    pub failed: usize,
    /// Why the front is empty, when it is.
    pub reason: Option<&'static str>,
    /// Whether every stage ran.
    pub termination: Termination,
}

/// SQP runs of a refinement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct RefinementCounts {
    /// ε levels (per ε-constrained objective).
    pub levels: usize,
    /// SQP runs.
    pub runs: usize,
    /// Runs whose SQP converged without the polish.
    pub converged: usize,
}

/// Searches the front of `problem`.
pub fn run<P: Problem>(
    problem: &P,
    settings: &Settings,
    observer: &dyn Observer,
) -> Run<P::Payload> {
    let space = Space::new(problem);
    let xs = sobol(settings.samples, space.dim(), settings.seed);
    let (sampled, failed) = space.evaluate_all(&xs, observer, "exploration");
    let sampled_front = front::front(&sampled);
    if sampled_front.is_empty() {
        observer.finish();
        return Run {
            front: Vec::new(),
            sampled_front: 0,
            refinement: RefinementCounts {
                levels: settings.levels,
                ..RefinementCounts::default()
            },
            evaluations: space.evaluations(),
            failed,
            reason: Some("no sampled design satisfies the constraints"),
            termination: termination(observer),
        };
    }
    let refined = refine(
        &space,
        &sampled,
        &sampled_front,
        settings.levels,
        settings.starts,
        &settings.sqp,
        observer,
    );
    observer.finish();
    let mut all = sampled_front.clone();
    all.extend(refined.points.iter().cloned());
    Run {
        front: front::front(&all),
        sampled_front: sampled_front.len(),
        refinement: RefinementCounts {
            levels: settings.levels,
            runs: refined.runs,
            converged: refined.converged,
        },
        evaluations: space.evaluations(),
        failed,
        reason: None,
        termination: termination(observer),
    }
}

fn termination(observer: &dyn Observer) -> Termination {
    if observer.interrupted() {
        Termination::Interrupted
    } else {
        Termination::Completed
    }
}

/// What the ε-constraint refinement produced.
#[derive(Debug, Clone)]
struct Refinement<T> {
    /// Points found (feasible or not), in level order.
    points: Vec<Point<T>>,
    /// SQP runs.
    runs: usize,
    /// Converged runs.
    converged: usize,
}

use rayon::prelude::*;

/// Objective scales: the spread of each objective over the sampled front
/// (or its magnitude when the front is a single point).
pub fn scales<T>(front: &[Point<T>], k: usize) -> Vec<f64> {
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
fn refine<P: Problem>(
    space: &Space<P>,
    sampled: &[Point<P::Payload>],
    front: &[Point<P::Payload>],
    levels: usize,
    starts: usize,
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Refinement<P::Payload> {
    let k = space.problem().objectives();
    let scale = scales(front, k);
    let feasible: Vec<&Point<P::Payload>> = sampled.iter().filter(|p| p.feasible()).collect();
    let target_of = |(obj, eps): &(usize, Vec<(usize, f64)>)| sqp::Target {
        space,
        objective: *obj,
        epsilon: eps.iter().map(|&(j, e)| (j, e, scale[j])).collect(),
        scale: scale[*obj],
    };
    let within = |p: &Point<P::Payload>, eps: &[(usize, f64)]| {
        p.feasible()
            && eps
                .iter()
                .all(|&(j, e)| p.objectives[j] <= e + LEVEL_TOL * e.abs().max(scale[j]))
    };
    // From the best sampled points within a level and the one nearest it.
    let from_samples = |task: &(usize, Vec<(usize, f64)>)| {
        let (obj, eps) = task;
        let mut inside: Vec<&&Point<P::Payload>> =
            feasible.iter().filter(|p| within(p, eps)).collect();
        inside.sort_by(|a, b| a.objectives[*obj].total_cmp(&b.objectives[*obj]));
        let mut x0s: Vec<Vec<f64>> = inside.iter().take(starts).map(|p| p.x.clone()).collect();
        let distance = |p: &Point<P::Payload>| {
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
        let out = run_level(&target_of(task), task, &x0s, settings, &within, observer);
        observer.advance(1);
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
    observer.stage(
        "refinement",
        k + level_count * (1 + 2 * CONTINUATION_ROUNDS),
    );
    type LevelRun<T> = (Option<Point<T>>, usize, usize);
    let ends: Vec<LevelRun<P::Payload>> = end_tasks.par_iter().map(from_samples).collect();
    let mut spanned: Vec<Point<P::Payload>> = front.to_vec();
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
    let first: Vec<LevelRun<P::Payload>> = tasks.par_iter().map(from_samples).collect();
    let mut best: Vec<Option<Point<P::Payload>>> = first.iter().map(|r| r.0.clone()).collect();
    let mut runs: usize = first.iter().chain(&ends).map(|r| r.1).sum();
    let mut converged: usize = first.iter().chain(&ends).map(|r| r.2).sum();
    // Continuation sweeps: along the ε levels upwards and downwards, each
    // level also starts from the optimum just found at the level before it.
    // This carries a branch of the front across levels whose own sampled
    // starts sit in another basin (the blended functions are kinked and the
    // front is disconnected). Sweeps repeat while they improve a level.
    let n_levels = tasks.len();
    let sweep = |order: Vec<usize>,
                 snapshot: &[Option<Point<P::Payload>>]|
     -> (Vec<Option<Point<P::Payload>>>, usize, usize) {
        let mut found: Vec<Option<Point<P::Payload>>> = snapshot.to_vec();
        let (mut runs, mut converged) = (0, 0);
        let mut previous: Option<Vec<f64>> = None;
        for i in order {
            if let Some(x0) = previous.clone() {
                let (p, r, c) = run_level(
                    &target_of(&tasks[i]),
                    &tasks[i],
                    &[x0],
                    settings,
                    &within,
                    observer,
                );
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
            observer.advance(1);
        }
        (found, runs, converged)
    };
    for _ in 0..CONTINUATION_ROUNDS {
        if observer.interrupted() {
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
type Within<'a, T> = dyn Fn(&Point<T>, &[(usize, f64)]) -> bool + 'a;

/// An ε level task: (objective minimised, [(objective, level)]).
pub type Level = (usize, Vec<(usize, f64)>);

/// Runs the SQP of one level from each start; returns the best point within
/// the level (feasible, objectives ≤ levels), the runs, and the converged runs.
fn run_level<P: Problem>(
    target: &sqp::Target<P>,
    task: &Level,
    x0s: &[Vec<f64>],
    settings: &sqp::Settings,
    within: &Within<P::Payload>,
    observer: &dyn Observer,
) -> (Option<Point<P::Payload>>, usize, usize) {
    let (obj, eps) = task;
    let mut best: Option<Point<P::Payload>> = None;
    let mut converged = 0;
    for x0 in x0s {
        if observer.interrupted() {
            break;
        }
        if let Ok(out) = target.solve(x0, settings, observer) {
            converged += usize::from(out.converged());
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
pub fn derived_reference<T>(front: &[Point<T>], k: usize) -> Vec<f64> {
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

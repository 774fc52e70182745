//! Pareto fronts of two or three objectives: a Sobol exploration, the
//! front's ends, then Pascoletti–Serafini subproblems placed where the front
//! is still sparse, each solved by the SQP from several starts.
//!
//! In objectives normalised by the ends (ideal 0, nadir 1), the subproblem
//! for a reference point z and a direction d ≥ 0 is
//!
//! ```text
//! minimise t   subject to   f̂(x) ≤ z + t·d,   g(x) ≤ 0,   x in the box,
//! ```
//!
//! whose solution is where the ray z + t·d meets the front. With two
//! objectives the front is refined gap by gap: z is the middle of the widest
//! gap between neighbours and d its normal, so steep and flat stretches are
//! filled alike; a gap whose subproblem returns nothing new is a true
//! discontinuity of the front (kept, reported). Starts: both neighbours, the
//! sampled points best for that subproblem (other basins, other branches),
//! and, when no sample is feasible, the least-violating ones (the SQP's
//! constraints are elastic). With three objectives z runs over an even
//! (Das–Dennis) grid of the simplex spanned by the ends and d = (1, 1, 1);
//! the front is then the grid's solutions and the ends (a known point that
//! dominates one replaces it), not every non-dominated sample: in three
//! objectives most of a Sobol sample is mutually non-dominated.
//! A last pass solves again, from its neighbours, every point that the
//! straight line between its neighbours dominates.
//!
//! `mod.rs` is the pipeline (settings, result, ends, rounds);
//! `subproblem.rs` the normalisation and one Pascoletti–Serafini solve;
//! `gaps.rs` the two-objective gap refinement and chord passes; `grid.rs`
//! the three-objective grid.

use super::sample::{sobol, sobol_range};
use super::{
    Evaluation, EvaluationError, Jacobian, Observer, Point, Problem, Space, Termination, sqp,
};
use rayon::prelude::*;
use serde::Serialize;

mod gaps;
mod grid;
mod subproblem;
use gaps::*;
use grid::*;
use subproblem::*;

/// How a front is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Exploration sample size (scrambled Sobol points).
    pub samples: usize,
    /// Seed of the scrambling.
    pub seed: u64,
    /// Sampled starts per subproblem (besides the neighbours).
    pub starts: usize,
    /// Front points aimed at.
    pub points: usize,
    /// Largest gap allowed between neighbours, as a fraction of the front's
    /// range in each objective (two objectives).
    pub spacing: f64,
    /// Most subproblems solved, as a multiple of `points`.
    pub budget: usize,
    /// The SQP's settings.
    pub sqp: sqp::Settings,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            samples: 16384,
            seed: 1,
            starts: 2,
            points: 100,
            spacing: 0.01,
            budget: 4,
            sqp: sqp::Settings::default(),
        }
    }
}

/// How the refinement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// Every gap within the spacing and at least the points asked for.
    SpacingMet,
    /// The remaining gaps are discontinuities of the front (their
    /// subproblems return nothing between their ends).
    OnlyDiscontinuities,
    /// The subproblem budget ran out first.
    Budget,
    /// Interrupted by the observer.
    Interrupted,
    /// Three objectives: the reference grid was solved.
    GridSolved,
    /// No feasible point was found.
    NoFeasiblePoint,
    /// Only a piece of the sample was explored (a shard): no refinement.
    ExplorationOnly,
}

/// What the refinement did.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RefinementCounts {
    /// Subproblems solved (the ends included).
    pub subproblems: usize,
    /// SQP runs (starts).
    pub runs: usize,
    /// Runs whose SQP converged on its own (to a feasible point or, from
    /// an infeasible start, to a least-violating one).
    pub converged: usize,
    /// Runs the Nelder–Mead polish improved (they may also count as
    /// converged or failed: the three counts overlap).
    pub polished: usize,
    /// Runs that could not start or ended without a feasible point.
    pub failed: usize,
    /// SQP iterations, over every run.
    pub iterations: usize,
    /// QPs solved (Clarabel), over every run.
    pub qps: usize,
    /// Jacobians computed, over every run.
    pub gradients: usize,
    /// Evaluations taken by finite differences for those Jacobians (part of
    /// the run's evaluations).
    pub gradient_evaluations: usize,
}

/// The spacing of a two-objective front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spacing {
    /// The spacing asked for (fraction of each objective's range).
    pub target: f64,
    /// The widest gap between neighbours, discontinuities aside.
    pub achieved: f64,
    /// The points asked for.
    pub points_target: usize,
    /// Discontinuities of the front: (first objective at the gap's ends).
    pub discontinuities: Vec<[f64; 2]>,
    /// Why the refinement stopped.
    pub stopped: Stop,
}

/// A searched front.
#[derive(Debug, Clone)]
pub struct Run<T> {
    /// The feasible non-dominated points, sorted by the first objective.
    pub front: Vec<Point<T>>,
    /// Points of the sampled front (feasible, non-dominated samples).
    pub sampled_front: usize,
    /// The refinement's work.
    pub refinement: RefinementCounts,
    /// The spacing reached.
    pub spacing: Spacing,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped).
    pub failed: usize,
    /// Why the front is empty, when it is.
    pub reason: Option<&'static str>,
    /// Things the user should know (a tiny front, coinciding ends).
    pub warnings: Vec<String>,
    /// Whether every stage ran.
    pub termination: Termination,
}

/// A piece of the exploration sample, explored alone (a shard).
#[derive(Debug, Clone)]
pub struct Explored<T> {
    /// The piece's feasible points no other of its points dominates
    /// ([`super::front::nondominated_exact`]), in lexicographic order.
    pub front: Vec<Point<T>>,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped).
    pub failed: usize,
    /// Whether every point was evaluated.
    pub termination: Termination,
}

/// Sample points evaluated at a time by [`explore`] (memory holds one
/// chunk and the front so far).
const EXPLORE_CHUNK: usize = 4096;

/// Explores points `range` of the study's Sobol sample (the sample of
/// [`run`] with `settings.samples ≥ range.end`) and keeps their
/// non-dominated feasible points: the front of the union of pieces is the
/// front of the whole sample, so shards explored on many machines merge to
/// what one exploration of the whole sample finds.
pub fn explore<P: Problem>(
    problem: &P,
    settings: &Settings,
    range: std::ops::Range<usize>,
    observer: &dyn Observer,
) -> Explored<P::Payload> {
    let space = Space::new(problem);
    observer.stage("exploration", range.len());
    let mut front: Vec<Point<P::Payload>> = Vec::new();
    let mut failed = 0;
    for start in range.clone().step_by(EXPLORE_CHUNK) {
        if observer.interrupted() {
            break;
        }
        let end = (start + EXPLORE_CHUNK).min(range.end);
        let xs = sobol_range(start..end, space.dim(), settings.seed);
        let (points, refused) = space.evaluate_many(&xs, observer);
        failed += refused;
        front.extend(points.into_iter().filter(|p| p.feasible()));
        let objectives: Vec<&[f64]> = front.iter().map(|p| p.objectives.as_slice()).collect();
        let keep = super::front::nondominated_exact(&objectives);
        let mut slots: Vec<Option<Point<P::Payload>>> = front.into_iter().map(Some).collect();
        front = keep.into_iter().filter_map(|i| slots[i].take()).collect();
    }
    observer.finish();
    Explored {
        front,
        evaluations: space.evaluations(),
        failed,
        termination: termination(observer),
    }
}

/// Normalised Chebyshev distance under which two points are one.
pub const DUPLICATE: f64 = 1e-6;

/// Searches the front of `problem`.
pub fn run<P: Problem>(
    problem: &P,
    settings: &Settings,
    observer: &dyn Observer,
) -> Run<P::Payload> {
    let space = Space::new(problem);
    let k = problem.objectives();
    let xs = sobol(settings.samples, space.dim(), settings.seed);
    let (sampled, failed) = space.evaluate_all(&xs, observer, "exploration");
    let mut counts = RefinementCounts::default();
    let empty = |counts: RefinementCounts, reason, stopped| Run {
        front: Vec::new(),
        sampled_front: 0,
        refinement: RefinementCounts {
            gradient_evaluations: space.gradient_evaluations(),
            ..counts
        },
        spacing: Spacing {
            target: settings.spacing,
            achieved: f64::NAN,
            points_target: settings.points,
            discontinuities: Vec::new(),
            stopped,
        },
        evaluations: space.evaluations(),
        failed,
        reason: Some(reason),
        warnings: Vec::new(),
        termination: termination(observer),
    };
    if sampled.is_empty() {
        observer.finish();
        return empty(
            counts,
            "no sampled design could be evaluated",
            Stop::NoFeasiblePoint,
        );
    }
    // The start pool: feasible samples, or the least violating ones.
    let feasible: Vec<&Point<P::Payload>> = sampled.iter().filter(|p| p.feasible()).collect();
    let mut by_violation: Vec<&Point<P::Payload>> = sampled.iter().collect();
    by_violation.sort_by(|a, b| a.violation().total_cmp(&b.violation()));
    let pool: Vec<&Point<P::Payload>> = if feasible.is_empty() {
        by_violation.iter().take(64).copied().collect()
    } else {
        feasible.clone()
    };
    let sampled_scale = Scale::of(&pool, k);
    let sampled_front = nondominated(&sampled, &sampled_scale);

    // The ends: each objective alone (a unit direction from far below),
    // from the samples best for it.
    observer.stage("ends", k);
    let end_runs: Vec<Solved<P::Payload>> = (0..k)
        .into_par_iter()
        .map(|j| {
            let mut d = vec![0.0; k];
            d[j] = 1.0;
            // z far below in objective j and far above in the others: the
            // subproblem minimises fⱼ with the others free.
            let z: Vec<f64> = (0..k).map(|i| if i == j { 0.0 } else { 1e3 }).collect();
            let starts = sample_starts(&pool, &sampled_scale, &z, &d, END_STARTS);
            let r = solve_at(
                &space,
                &sampled_scale,
                z,
                d,
                &starts,
                &settings.sqp,
                observer,
            );
            observer.advance(1);
            r
        })
        .collect();
    let mut found: Vec<Point<P::Payload>> = Vec::new();
    for r in end_runs {
        add(&mut counts, r.counts);
        found.extend(r.best);
    }
    found.extend(sampled_front.iter().cloned());
    let feasible_found: Vec<&Point<P::Payload>> = found.iter().filter(|p| p.feasible()).collect();
    if feasible_found.is_empty() {
        observer.finish();
        return empty(
            counts,
            "no feasible design found (samples and SQP from the least-violating samples)",
            Stop::NoFeasiblePoint,
        );
    }
    let mut ends = tidy_ends(
        &space,
        &feasible_found,
        k,
        &settings.sqp,
        observer,
        &mut counts,
    );
    found.extend(ends.iter().cloned());
    let mut warnings = Vec::new();
    let mut budget = settings.budget * settings.points.max(8);
    let mut round = 0;
    let (front, spacing) = loop {
        let end_refs: Vec<&Point<P::Payload>> = ends.iter().collect();
        let scale = Scale::of(&end_refs, k);
        let (front, spacing) = if k == 2 {
            refine_gaps(
                &space,
                &scale,
                found.clone(),
                &pool,
                settings,
                &mut budget,
                observer,
                &mut counts,
            )
        } else {
            refine_grid(
                &space,
                &scale,
                found.clone(),
                &pool,
                settings,
                observer,
                &mut counts,
            )
        };
        round += 1;
        if round >= END_ROUNDS || observer.interrupted() || front.is_empty() {
            break (front, spacing);
        }
        // The ends again, from the front points nearest each: a branch the
        // samples missed may reach further (continuation along the front).
        let improved = improve_ends(
            &space,
            &scale,
            &front,
            &mut ends,
            &settings.sqp,
            observer,
            &mut counts,
        );
        if !improved {
            break (front, spacing);
        }
        found = front;
        found.extend(ends.iter().cloned());
    };
    let end_refs: Vec<&Point<P::Payload>> = ends.iter().collect();
    let scale = Scale::of(&end_refs, k);
    observer.finish();
    let mut front = front;
    // Outside the normalised box the merge still filters by true domination.
    front.retain(|p| p.feasible());
    if front.len() < 3 {
        warnings.push(format!(
            "the front has only {} point(s): the objectives may not conflict under these constraints",
            front.len()
        ));
    }
    if front.len() >= 2
        && same(
            &scale.norm(&front[0].objectives),
            &scale.norm(&front[front.len() - 1].objectives),
        )
    {
        warnings.push("the front's ends coincide".into());
    }
    counts.gradient_evaluations = space.gradient_evaluations();
    Run {
        front,
        sampled_front: sampled_front.len(),
        refinement: counts,
        spacing,
        evaluations: space.evaluations(),
        failed,
        reason: None,
        warnings,
        termination: termination(observer),
    }
}

/// Chord passes (re-solving points above their neighbours' chord) at most.
const CHORD_PASSES: usize = 3;

/// Sampled starts for each end of the front (the ends set the whole front's
/// extent, so they get more than a subproblem).
const END_STARTS: usize = 8;

/// Rounds of (refine, re-solve the ends) at most.
const END_ROUNDS: usize = 3;

/// Each objective's best point, then the best of the others there (a
/// lexicographic end, not a weakly dominated one).
fn tidy_ends<P: Problem>(
    space: &Space<P>,
    found: &[&Point<P::Payload>],
    k: usize,
    sqp: &sqp::Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> Vec<Point<P::Payload>> {
    let scale = Scale::of(found, k);
    (0..k)
        .filter_map(|j| {
            let b = found
                .iter()
                .min_by(|a, b| a.objectives[j].total_cmp(&b.objectives[j]))?;
            let f = scale.norm(&b.objectives);
            let mut d = vec![1.0; k];
            d[j] = 0.0;
            let mut z = vec![0.0; k];
            z[j] = f[j] + 1e-7;
            let r = solve_at(space, &scale, z, d, &[b], sqp, observer);
            add(counts, r.counts);
            Some(match r.best {
                Some(p) if p.objectives[j] <= b.objectives[j] + 1e-9 * b.objectives[j].abs() => p,
                _ => (*b).clone(),
            })
        })
        .collect()
}

/// Minimises each objective again from the three front points best in it;
/// replaces an end that improves (true when one did).
fn improve_ends<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    front: &[Point<P::Payload>],
    ends: &mut [Point<P::Payload>],
    sqp: &sqp::Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> bool {
    let k = ends.len();
    let runs: Vec<Solved<P::Payload>> = (0..k)
        .into_par_iter()
        .map(|j| {
            let mut d = vec![0.0; k];
            d[j] = 1.0;
            let z: Vec<f64> = (0..k).map(|i| if i == j { 0.0 } else { 1e3 }).collect();
            let mut near: Vec<&Point<P::Payload>> = front.iter().collect();
            near.sort_by(|a, b| a.objectives[j].total_cmp(&b.objectives[j]));
            near.truncate(3);
            // Every tenth front point too: an end on another branch.
            near.extend(front.iter().step_by(25));
            solve_at(space, scale, z, d, &near, sqp, observer)
        })
        .collect();
    let mut candidates: Vec<Point<P::Payload>> = Vec::new();
    for r in runs {
        add(counts, r.counts);
        candidates.extend(r.best);
    }
    let mut improved = false;
    let pool: Vec<&Point<P::Payload>> = candidates.iter().chain(ends.iter()).collect();
    let tidy = tidy_ends(space, &pool, k, sqp, observer, counts);
    for (j, t) in tidy.into_iter().enumerate() {
        let old = scale.norm(&ends[j].objectives)[j];
        if scale.norm(&t.objectives)[j] < old - 10.0 * DUPLICATE {
            ends[j] = t;
            improved = true;
        }
    }
    improved
}

fn termination(observer: &dyn Observer) -> Termination {
    if observer.interrupted() {
        Termination::Interrupted
    } else {
        Termination::Completed
    }
}

/// The hypervolume reference derived from a front: the worst value of each
/// objective plus 10 % of its spread (or of its magnitude for a single point).
pub fn derived_reference<T>(front: &[Point<T>], k: usize) -> Vec<f64> {
    let objectives: Vec<&[f64]> = front.iter().map(|p| p.objectives.as_slice()).collect();
    derived_reference_of(&objectives, k)
}

/// [`derived_reference`] of a front's objective vectors.
pub fn derived_reference_of(front: &[&[f64]], k: usize) -> Vec<f64> {
    (0..k)
        .map(|j| {
            let (lo, hi) = front
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[j]), b.max(p[j])));
            let spread = hi - lo;
            let s = if spread > 1e-12 * hi.abs().max(1e-300) {
                spread
            } else {
                hi.abs().max(1e-12)
            };
            hi + 0.1 * s
        })
        .collect()
}

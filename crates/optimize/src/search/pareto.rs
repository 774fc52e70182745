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

use super::sample::sobol;
use super::{Evaluation, EvaluationError, Observer, Point, Problem, Space, Termination, sqp};
use rayon::prelude::*;
use serde::Serialize;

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

/// Normalised Chebyshev distance under which two points are one.
pub const DUPLICATE: f64 = 1e-6;

/// Bounds of the scalarisation's t, in normalised objective units.
const T_RANGE: (f64, f64) = (-1.5, 1.5);

/// The normalisation: f̂ⱼ = (fⱼ − idealⱼ)/rangeⱼ.
#[derive(Debug, Clone)]
struct Scale {
    ideal: Vec<f64>,
    range: Vec<f64>,
}

impl Scale {
    fn of<T>(ends: &[&Point<T>], k: usize) -> Self {
        let ideal: Vec<f64> = (0..k)
            .map(|j| {
                ends.iter()
                    .map(|p| p.objectives[j])
                    .fold(f64::MAX, f64::min)
            })
            .collect();
        let range = (0..k)
            .map(|j| {
                let hi = ends
                    .iter()
                    .map(|p| p.objectives[j])
                    .fold(f64::MIN, f64::max);
                let r = hi - ideal[j];
                if r > 1e-12 * ideal[j].abs().max(1e-300) {
                    r
                } else {
                    ideal[j].abs().max(1e-12)
                }
            })
            .collect();
        Self { ideal, range }
    }

    fn norm(&self, f: &[f64]) -> Vec<f64> {
        f.iter()
            .zip(&self.ideal)
            .zip(&self.range)
            .map(|((v, i), r)| (v - i) / r)
            .collect()
    }
}

/// The last evaluated design and its point.
type Cached<T> = (Vec<f64>, Point<T>);

/// The Pascoletti–Serafini subproblem as a problem of its own: variables
/// the unit box of the original and t, objective t, constraints the
/// original's and f̂ − z − t·d ≤ 0.
struct Scalarised<'s, 'p, P: Problem> {
    space: &'s Space<'p, P>,
    scale: &'s Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    /// The last inner evaluation: a finite-difference step in t alone
    /// re-evaluates the same design.
    last: std::sync::Mutex<Option<Cached<P::Payload>>>,
}

impl<P: Problem> Problem for Scalarised<'_, '_, P> {
    type Payload = Point<P::Payload>;
    type Error = EvaluationError<P::Error>;
    fn bounds(&self) -> Vec<(f64, f64)> {
        let mut b = vec![(0.0, 1.0); self.space.dim()];
        b.push(T_RANGE);
        b
    }
    fn objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation<Point<P::Payload>>, Self::Error> {
        let n = self.space.dim();
        let cached = self.last.lock().ok().and_then(|c| {
            c.as_ref()
                .filter(|(cx, _)| cx[..] == x[..n])
                .map(|c| c.1.clone())
        });
        let inner = match cached {
            Some(p) => p,
            None => {
                let p = self.space.evaluate(&x[..n])?;
                if let Ok(mut c) = self.last.lock() {
                    *c = Some((x[..n].to_vec(), p.clone()));
                }
                p
            }
        };
        let t = x[n];
        let f = self.scale.norm(&inner.objectives);
        let mut constraints = inner.constraints.clone();
        constraints.extend((0..f.len()).map(|j| f[j] - self.z[j] - t * self.d[j]));
        Ok(Evaluation {
            objectives: vec![t],
            constraints,
            payload: inner,
        })
    }
}

impl<P: Problem> Scalarised<'_, '_, P> {
    /// The smallest t that makes a known point satisfy the scalarisation's rows.
    fn t_of(&self, f: &[f64]) -> f64 {
        let f = self.scale.norm(f);
        (0..f.len())
            .filter(|&j| self.d[j] > 1e-12)
            .map(|j| (f[j] - self.z[j]) / self.d[j])
            .fold(T_RANGE.0, f64::max)
            .min(T_RANGE.1)
    }
}

/// One subproblem's outcome.
struct Solved<T> {
    best: Option<Point<T>>,
    counts: RefinementCounts,
}

/// Solves the subproblem (z, d) from each start; keeps the best feasible
/// point (least t).
fn solve_at<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    starts: &[&Point<P::Payload>],
    settings: &sqp::Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    let problem = Scalarised {
        space,
        scale,
        z,
        d,
        last: std::sync::Mutex::new(None),
    };
    let outer = Space::new(&problem);
    let target = sqp::Target {
        space: &outer,
        objective: 0,
        epsilon: Vec::new(),
        scale: 1.0,
    };
    let mut counts = RefinementCounts {
        subproblems: 1,
        ..RefinementCounts::default()
    };
    let mut best: Option<(f64, Point<P::Payload>)> = None;
    for s in starts {
        if observer.interrupted() {
            break;
        }
        let t0 = problem.t_of(&s.objectives);
        let mut x0 = s.x.clone();
        x0.push((t0 - T_RANGE.0) / (T_RANGE.1 - T_RANGE.0));
        counts.runs += 1;
        match target.solve(&x0, settings, observer) {
            Ok(out) => {
                counts.converged += usize::from(out.converged());
                counts.polished += usize::from(out.polished);
                // Feasible in the original problem and on its ray.
                let t = out.point.objectives[0];
                let on_ray = out.point.feasible();
                let inner = out.point.payload;
                if inner.feasible() && on_ray {
                    if best.as_ref().is_none_or(|(bt, _)| t < *bt) {
                        best = Some((t, inner));
                    }
                } else {
                    counts.failed += 1;
                }
            }
            Err(_) => counts.failed += 1,
        }
    }
    Solved {
        best: best.map(|b| b.1),
        counts,
    }
}

fn add(a: &mut RefinementCounts, b: RefinementCounts) {
    a.subproblems += b.subproblems;
    a.runs += b.runs;
    a.converged += b.converged;
    a.polished += b.polished;
    a.failed += b.failed;
}

/// a dominates b in normalised objectives, beyond the duplicate tolerance.
fn dominates_norm(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| *x <= y + DUPLICATE)
        && a.iter().zip(b).any(|(x, y)| *x < y - DUPLICATE)
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= DUPLICATE)
}

/// The feasible non-dominated subset (normalised tolerance), sorted by the
/// objectives; ties keep the earlier point.
fn nondominated<T: Clone>(points: &[Point<T>], scale: &Scale) -> Vec<Point<T>> {
    let feasible: Vec<(&Point<T>, Vec<f64>)> = points
        .iter()
        .filter(|p| p.feasible())
        .map(|p| (p, scale.norm(&p.objectives)))
        .collect();
    let mut out: Vec<(&Point<T>, &Vec<f64>)> = Vec::new();
    for (i, (p, f)) in feasible.iter().enumerate() {
        let dominated = feasible
            .iter()
            .enumerate()
            .any(|(j, (_, g))| j != i && dominates_norm(g, f));
        if !dominated && !out.iter().any(|(_, g)| same(g, f)) {
            out.push((p, f));
        }
    }
    let mut out: Vec<Point<T>> = out.into_iter().map(|(p, _)| p.clone()).collect();
    out.sort_by(|a, b| {
        a.objectives
            .iter()
            .zip(&b.objectives)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

/// The sampled points best suited as starts for the subproblem (z, d): the
/// feasible ones with the least t, or, when none is feasible, the least
/// violating.
fn sample_starts<'a, T>(
    pool: &'a [&'a Point<T>],
    scale: &Scale,
    z: &[f64],
    d: &[f64],
    n: usize,
) -> Vec<&'a Point<T>> {
    let t = |p: &Point<T>| {
        let f = scale.norm(&p.objectives);
        (0..f.len())
            .filter(|&j| d[j] > 1e-12)
            .map(|j| (f[j] - z[j]) / d[j])
            .fold(f64::MIN, f64::max)
    };
    let mut ranked: Vec<(&Point<T>, (f64, f64))> =
        pool.iter().map(|p| (*p, (p.violation(), t(p)))).collect();
    ranked.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal));
    ranked.into_iter().take(n).map(|(p, _)| p).collect()
}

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
    let empty = |counts, reason, stopped| Run {
        front: Vec::new(),
        sampled_front: 0,
        refinement: counts,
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

/// Chebyshev gap between neighbours in normalised objectives.
fn gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Two objectives: bisect the widest gaps until the spacing holds.
#[allow(clippy::too_many_arguments)]
fn refine_gaps<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    mut all: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    budget: &mut usize,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing) {
    observer.stage("refinement", *budget);
    // Gaps known to be discontinuities, by the normalised ends.
    let mut discontinuous: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let batch = 8;
    let mut solved = 0;
    let mut front = nondominated(&all, scale);
    let spent = |solved: usize, budget: &mut usize| *budget = budget.saturating_sub(solved);
    let mut chords = 0;
    let stopped = loop {
        if observer.interrupted() {
            break Stop::Interrupted;
        }
        let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
        let mut gaps: Vec<(f64, usize)> = (1..front.len())
            .filter(|&i| {
                !discontinuous
                    .iter()
                    .any(|(a, b)| same(a, &norms[i - 1]) && same(b, &norms[i]))
            })
            .map(|i| (gap(&norms[i - 1], &norms[i]), i))
            .collect();
        gaps.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let widest = gaps.first().map_or(0.0, |g| g.0);
        let done = if widest <= settings.spacing && front.len() >= settings.points {
            Some(Stop::SpacingMet)
        } else if gaps.is_empty() || widest <= DUPLICATE * 10.0 {
            Some(Stop::OnlyDiscontinuities)
        } else {
            None
        };
        if let Some(stop) = done {
            chords += 1;
            if chords > CHORD_PASSES
                || !chord_pass(
                    space, scale, &mut all, &mut front, settings, observer, counts,
                )
            {
                break stop;
            }
            continue;
        }
        if solved >= *budget {
            break Stop::Budget;
        }
        let take = batch.min(*budget - solved).min(gaps.len());
        let tasks: Vec<usize> = gaps[..take].iter().map(|g| g.1).collect();
        let results: Vec<(usize, Solved<P::Payload>)> = tasks
            .par_iter()
            .map(|&i| {
                let (a, b) = (&norms[i - 1], &norms[i]);
                let z: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
                // The normal of the gap, pointing away from the ideal point.
                let (d0, d1) = ((a[1] - b[1]).abs(), (b[0] - a[0]).abs());
                let norm = (d0 * d0 + d1 * d1).sqrt().max(1e-300);
                let d = vec![d0 / norm, d1 / norm];
                let starts: Vec<&Point<P::Payload>> = vec![&front[i - 1], &front[i]];
                let mut r = solve_at(
                    space,
                    scale,
                    z.clone(),
                    d.clone(),
                    &starts,
                    &settings.sqp,
                    observer,
                );
                let splits = |r: &Solved<P::Payload>| {
                    r.best.as_ref().is_some_and(|p| {
                        let f = scale.norm(&p.objectives);
                        !norms.iter().any(|g| same(g, &f) || dominates_norm(g, &f))
                    })
                };
                if !splits(&r) {
                    // Nothing between the neighbours from them: try the
                    // samples best for this subproblem (another basin or
                    // branch), then the design halfway between the
                    // neighbours aimed at a third and two thirds of the gap,
                    // before calling the gap a discontinuity.
                    let mut retry = |z: Vec<f64>, starts: Vec<&Point<P::Payload>>| {
                        let again =
                            solve_at(space, scale, z, d.clone(), &starts, &settings.sqp, observer);
                        add(&mut r.counts, again.counts);
                        if splits(&again) {
                            r.best = again.best;
                            true
                        } else {
                            false
                        }
                    };
                    let more = sample_starts(pool, scale, &z, &d, settings.starts);
                    if !retry(z.clone(), more) {
                        let mid: Vec<f64> = front[i - 1]
                            .x
                            .iter()
                            .zip(&front[i].x)
                            .map(|(p, q)| 0.5 * (p + q))
                            .collect();
                        if let Ok(m) = space.evaluate(&mid) {
                            for f in [1.0 / 3.0, 2.0 / 3.0] {
                                let zf: Vec<f64> =
                                    a.iter().zip(b).map(|(x, y)| x + f * (y - x)).collect();
                                if retry(zf, vec![&m, &front[i - 1], &front[i]]) {
                                    break;
                                }
                            }
                        }
                    }
                }
                observer.advance(1);
                (i, r)
            })
            .collect();
        solved += take;
        for (i, r) in results {
            add(counts, r.counts);
            let (a, b) = (norms[i - 1].clone(), norms[i].clone());
            let new = r.best.filter(|p| {
                let f = scale.norm(&p.objectives);
                !norms.iter().any(|g| same(g, &f) || dominates_norm(g, &f))
            });
            match new {
                Some(p) => all.push(p),
                None => discontinuous.push((a, b)),
            }
        }
        front = nondominated(&all, scale);
    };
    spent(solved, budget);
    let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
    let mut achieved: f64 = 0.0;
    let mut discontinuities = Vec::new();
    for i in 1..front.len() {
        if discontinuous
            .iter()
            .any(|(a, b)| same(a, &norms[i - 1]) && same(b, &norms[i]))
        {
            discontinuities.push([front[i - 1].objectives[0], front[i].objectives[0]]);
        } else {
            achieved = achieved.max(gap(&norms[i - 1], &norms[i]));
        }
    }
    (
        front,
        Spacing {
            target: settings.spacing,
            achieved,
            points_target: settings.points,
            discontinuities,
            stopped,
        },
    )
}

/// The last pass of a two-objective refinement: every point above the
/// chord of its neighbours is solved again from them (a local optimum the
/// bisection left behind). True when the front changed.
fn chord_pass<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    all: &mut Vec<Point<P::Payload>>,
    front: &mut Vec<Point<P::Payload>>,
    settings: &Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> bool {
    let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
    let suspects: Vec<usize> = (1..front.len().saturating_sub(1))
        .filter(|&i| {
            let (a, p, b) = (&norms[i - 1], &norms[i], &norms[i + 1]);
            let w = if (b[0] - a[0]).abs() > 1e-300 {
                (p[0] - a[0]) / (b[0] - a[0])
            } else {
                0.5
            };
            let chord = a[1] + w * (b[1] - a[1]);
            p[1] > chord + DUPLICATE
        })
        .collect();
    let results: Vec<Solved<P::Payload>> = suspects
        .par_iter()
        .map(|&i| {
            let (a, b) = (&norms[i - 1], &norms[i + 1]);
            let z = norms[i].clone();
            let (d0, d1) = ((a[1] - b[1]).abs(), (b[0] - a[0]).abs());
            let norm = (d0 * d0 + d1 * d1).sqrt().max(1e-300);
            let starts = [&front[i - 1], &front[i + 1], &front[i]];
            solve_at(
                space,
                scale,
                z,
                vec![d0 / norm, d1 / norm],
                &starts,
                &settings.sqp,
                observer,
            )
        })
        .collect();
    for r in results {
        add(counts, r.counts);
        all.extend(r.best);
    }
    let new = nondominated(all, scale);
    let changed = new.len() != front.len()
        || new
            .iter()
            .zip(front.iter())
            .any(|(a, b)| !same(&scale.norm(&a.objectives), &scale.norm(&b.objectives)));
    *front = new;
    changed
}

/// Three objectives: an even grid of reference points on the simplex of
/// the ends, each solved along (1, 1, 1) from its solved neighbours.
fn refine_grid<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    mut all: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing) {
    // Das–Dennis: H divisions give (H + 1)(H + 2)/2 points.
    let mut h = 1;
    while (h + 1) * (h + 2) / 2 < settings.points {
        h += 1;
    }
    let ends_points: Vec<Point<P::Payload>> = (0..3)
        .filter_map(|j| {
            all.iter()
                .filter(|p| p.feasible())
                .min_by(|a, b| a.objectives[j].total_cmp(&b.objectives[j]))
                .cloned()
        })
        .collect();
    let ends: Vec<Vec<f64>> = (0..3)
        .map(|j| {
            ends_points
                .get(j)
                .map(|p| scale.norm(&p.objectives))
                .unwrap_or_else(|| vec![0.0; 3])
        })
        .collect();
    let mut surface: Vec<Point<P::Payload>> = Vec::new();
    let mut grid: Vec<Vec<f64>> = Vec::new();
    for i in 0..=h {
        for j in 0..=h - i {
            let w = [
                i as f64 / h as f64,
                j as f64 / h as f64,
                (h - i - j) as f64 / h as f64,
            ];
            grid.push(
                (0..3)
                    .map(|c| (0..3).map(|e| w[e] * ends[e][c]).sum())
                    .collect(),
            );
        }
    }
    observer.stage("refinement", grid.len());
    let d = vec![1.0 / 3f64.sqrt(); 3];
    // Rows of the grid in turn (parallel within a row), each point starting
    // from the nearest solution found so far and the best samples.
    let mut row_start = 0;
    let mut stopped = Stop::GridSolved;
    for i in 0..=h {
        if observer.interrupted() {
            stopped = Stop::Interrupted;
            break;
        }
        let len = h - i + 1;
        let row = &grid[row_start..row_start + len];
        row_start += len;
        let known: Vec<(Vec<f64>, &Point<P::Payload>)> = all
            .iter()
            .filter(|p| p.feasible())
            .map(|p| (scale.norm(&p.objectives), p))
            .collect();
        let results: Vec<Solved<P::Payload>> = row
            .par_iter()
            .map(|z| {
                let nearest = known.iter().min_by(|a, b| {
                    let da: f64 = a.0.iter().zip(z).map(|(x, y)| (x - y).powi(2)).sum();
                    let db: f64 = b.0.iter().zip(z).map(|(x, y)| (x - y).powi(2)).sum();
                    da.total_cmp(&db)
                });
                let mut starts: Vec<&Point<P::Payload>> =
                    nearest.map(|n| n.1).into_iter().collect();
                starts.extend(sample_starts(pool, scale, z, &d, settings.starts));
                let r = solve_at(
                    space,
                    scale,
                    z.clone(),
                    d.clone(),
                    &starts,
                    &settings.sqp,
                    observer,
                );
                observer.advance(1);
                r
            })
            .collect();
        for r in results {
            add(counts, r.counts);
            surface.extend(r.best.iter().cloned());
            all.extend(r.best);
        }
    }
    // The front is the surface the grid solved plus the ends, not every
    // non-dominated sample (in three objectives most of a Sobol sample is
    // mutually non-dominated, which is neither even nor converged). A known
    // point that dominates a candidate replaces it, so nothing reported is
    // dominated by what the search saw.
    for p in ends_points {
        surface.push(p.clone());
    }
    let feasible: Vec<&Point<P::Payload>> = all.iter().filter(|p| p.feasible()).collect();
    let mut candidates = surface.clone();
    for q in &feasible {
        if surface.iter().any(|c| {
            c.feasible() && dominates_norm(&scale.norm(&q.objectives), &scale.norm(&c.objectives))
        }) {
            candidates.push((*q).clone());
        }
    }
    let front = nondominated(&candidates, scale);
    let achieved = largest_neighbour_distance(&front, scale);
    (
        front,
        Spacing {
            target: settings.spacing,
            achieved,
            points_target: settings.points,
            discontinuities: Vec::new(),
            stopped,
        },
    )
}

/// The largest distance from a front point to its nearest neighbour, in
/// normalised objectives (the widest hole of a surface; Chebyshev norm).
fn largest_neighbour_distance<T>(front: &[Point<T>], scale: &Scale) -> f64 {
    if front.len() < 2 {
        return f64::NAN;
    }
    let f: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
    f.iter()
        .enumerate()
        .map(|(i, a)| {
            f.iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, b)| {
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The hypervolume reference derived from a front: the worst value of each
/// objective plus 10 % of its spread (or of its magnitude for a single point).
pub fn derived_reference<T>(front: &[Point<T>], k: usize) -> Vec<f64> {
    (0..k)
        .map(|j| {
            let (lo, hi) = front.iter().fold((f64::MAX, f64::MIN), |(a, b), p| {
                (a.min(p.objectives[j]), b.max(p.objectives[j]))
            });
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

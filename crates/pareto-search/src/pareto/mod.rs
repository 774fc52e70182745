//! Pareto fronts of any number k ≥ 2 of objectives: a Sobol exploration, the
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
//! constraints are elastic). A last pass solves again, from its neighbours,
//! every point that the straight line between its neighbours dominates, and
//! once, every 16th front point from the samples best for its ray (not its
//! neighbours): a point that comes out dominated lies on a dominated local
//! branch, and the refinement goes on around what replaced it.
//!
//! With k ≥ 3 objectives (`simplex`) the ends are lexicographic optima
//! (each objective least, then each other one, the rest by an augmented
//! Chebyshev term: Pareto optimal, never weakly dominated), the box is the
//! ideal and the nadir of those k(k − 1) points, and each point w of an even
//! (Das–Dennis) lattice of the simplex Σ w = 1 gives a ray from the ideal
//! (z = 0) along d = (w + 0.01)/|w + 0.01| (the Chebyshev decomposition);
//! the box is re-estimated from the solved front and the
//! lattice solved again when it moved. Then the lattice's edges whose
//! solutions lie further apart than the spacing are split (a finer lattice
//! there, up to 8 × finer), an edge whose split lands on one of its ends
//! being a discontinuity, and every cluster of non-dominated samples the
//! front neither dominates nor reaches gets a subproblem of its own (a
//! patch the lattice missed). The front is then the solved points and the
//! ends (a known point that dominates one replaces it), not every
//! non-dominated sample: with k ≥ 3 most of a Sobol sample is mutually
//! non-dominated.
//!
//! Budgets: `budget` subproblems (a multiple of `points`), `max_evaluations`
//! (checked between batches of subproblems, so that a run is the same
//! whatever the thread count; the exploration takes at most half) and
//! `max_seconds` (wall time, checked everywhere: not reproducible).
//!
//! `mod.rs` is the pipeline (settings, result, ends, rounds);
//! `subproblem.rs` the normalisation and one Pascoletti–Serafini solve;
//! `gaps.rs` the two-objective gap refinement and chord passes;
//! `simplex.rs` the k-objective ends, lattice, holes and patches.

use super::sample::{sobol, sobol_range};
use super::settings::{SettingsError, builder, require, sample_count};
use super::{
    Evaluation, EvaluationError, Jacobian, Observer, Point, Problem, Reason, Refused, Space, sqp,
};
use rayon::prelude::*;

mod ends;
mod explore;
mod gaps;
mod limits;
mod report;
mod settings;
mod simplex;
mod subproblem;
mod warnings;
use ends::*;
pub use explore::explore;
use gaps::*;
use limits::Limits;
use report::shape_error;
pub use report::{Error, Explored, RefinementCounts, Run, Spacing};
pub use settings::{Settings, SettingsBuilder};
use subproblem::*;
use warnings::*;

/// Normalised Chebyshev distance under which two points are one.
pub const DUPLICATE: f64 = 1e-6;

/// Searches the front of `problem`: [`Error`] when it has fewer than two
/// objectives or its evaluations do not have the shape it declares.
pub fn run<P: Problem>(
    problem: &P,
    settings: &Settings,
    observer: &dyn Observer,
) -> Result<Run<P::Payload>, Error> {
    settings.validate()?;
    let k = problem.objectives();
    if k < 2 {
        return Err(Error::TooFewObjectives { objectives: k });
    }
    let limits = Limits::new(settings, observer);
    let observer: &dyn Observer = &limits;
    let space = Space::new(problem);
    let (samples, sampled, refused) = explore_sample(&space, settings, observer)?;
    let mut counts = RefinementCounts::default();
    let run = Finish {
        space: &space,
        settings,
        limits: &limits,
        refused,
    };
    if sampled.is_empty() {
        observer.finish();
        return Ok(run.empty(counts, Reason::NothingEvaluated));
    }
    let mut warnings: Vec<String> = exploration_warning(samples, settings).into_iter().collect();
    let pool = start_pool(&sampled);
    let sampled_scale = Scale::of(&pool, k);
    let sampled_front = nondominated(&sampled, &sampled_scale);
    let mut found = ends_from(
        &space,
        &pool,
        &sampled_scale,
        settings,
        &limits,
        &mut counts,
    );
    found.extend(sampled_front.iter().cloned());
    let feasible_found: Vec<&Point<P::Payload>> = found.iter().filter(|p| p.feasible()).collect();
    if feasible_found.is_empty() {
        observer.finish();
        return Ok(run.empty(counts, Reason::NoFeasiblePoint));
    }
    let (mut front, spacing, scale) = if k > 2 {
        let starts = simplex::Starts {
            pool: &pool,
            all: &sampled,
        };
        let out = simplex::refine(
            &space,
            &feasible_found,
            &sampled_front,
            &starts,
            settings,
            &limits,
            &mut counts,
        );
        warnings.extend(out.warnings);
        (out.front, out.spacing, None)
    } else {
        drop(feasible_found);
        let (front, spacing, scale) =
            two_objectives(&space, found, &pool, settings, &limits, &mut counts);
        (front, spacing, Some(scale))
    };
    observer.finish();
    // Outside the normalised box the merge still filters by true domination.
    front.retain(|p| p.feasible());
    if front.len() < 3 {
        warnings.push(format!(
            "the front has only {} point(s): the objectives may not conflict under these constraints",
            front.len()
        ));
    }
    if let Some(scale) = scale {
        warnings.extend(two_objective_warnings(&front, &spacing, &scale));
    }
    Ok(run.finished(front, sampled_front.len(), counts, spacing, warnings))
}

/// The exploration: the Sobol sample (at most half of an evaluation
/// budget) evaluated; its size, its points, the refusals. [`Error::Shape`]
/// when an evaluation has the wrong shape.
#[allow(clippy::type_complexity)]
fn explore_sample<P: Problem>(
    space: &Space<P>,
    settings: &Settings,
    observer: &dyn Observer,
) -> Result<(usize, Vec<Point<P::Payload>>, Refused), Error> {
    let samples = match settings.max_evaluations {
        Some(m) => settings.samples.min((m / 2).max(1)),
        None => settings.samples,
    };
    let xs = sobol(samples, space.dim(), settings.seed);
    let (sampled, refused) = space.evaluate_all(&xs, observer, "exploration");
    if let Some(e) = shape_error(space) {
        observer.finish();
        return Err(e);
    }
    Ok((samples, sampled, refused))
}

/// The start pool: the feasible samples, or the 64 least violating.
fn start_pool<T>(sampled: &[Point<T>]) -> Vec<&Point<T>> {
    let feasible: Vec<&Point<T>> = sampled.iter().filter(|p| p.feasible()).collect();
    let mut by_violation: Vec<&Point<T>> = sampled.iter().collect();
    by_violation.sort_by(|a, b| a.violation().total_cmp(&b.violation()));
    if feasible.is_empty() {
        by_violation.iter().take(64).copied().collect()
    } else {
        feasible
    }
}

/// Two objectives: the ends made lexicographic, then rounds of (refine the
/// gaps, re-solve the ends from the front) while an end improves, at most
/// [`END_ROUNDS`]; the front, its spacing and the final ends' box.
fn two_objectives<P: Problem>(
    space: &Space<P>,
    mut found: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    limits: &Limits,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing, Scale) {
    let observer: &dyn Observer = limits;
    let k = 2;
    let feasible: Vec<&Point<P::Payload>> = found.iter().filter(|p| p.feasible()).collect();
    let mut ends = tidy_ends(space, &feasible, k, &settings.sqp, observer, counts);
    found.extend(ends.iter().cloned());
    let mut budget = settings.budget * settings.points.max(8);
    let mut round = 0;
    let (front, spacing) = loop {
        let end_refs: Vec<&Point<P::Payload>> = ends.iter().collect();
        let scale = Scale::of(&end_refs, k);
        let (front, spacing) = refine_gaps(
            space,
            &scale,
            found.clone(),
            pool,
            settings,
            limits,
            &mut budget,
            counts,
        );
        round += 1;
        if round >= END_ROUNDS || limits.stop(space).is_some() || front.is_empty() {
            break (front, spacing);
        }
        // The ends again, from the front points nearest each: a branch the
        // samples missed may reach further (continuation along the front).
        let improved = improve_ends(
            space,
            &scale,
            &front,
            &mut ends,
            &settings.sqp,
            observer,
            counts,
        );
        if !improved {
            break (front, spacing);
        }
        found = front;
        found.extend(ends.iter().cloned());
    };
    let end_refs: Vec<&Point<P::Payload>> = ends.iter().collect();
    let scale = Scale::of(&end_refs, k);
    (front, spacing, scale)
}

/// What every run's result takes from the run: the evaluations, the
/// refusals, the limits' termination.
struct Finish<'a, 'p, P: Problem> {
    space: &'a Space<'p, P>,
    settings: &'a Settings,
    limits: &'a Limits<'a>,
    refused: Refused,
}

impl<P: Problem> Finish<'_, '_, P> {
    /// A run that found no front (`stopped` says why).
    fn empty(self, counts: RefinementCounts, stopped: Reason) -> Run<P::Payload> {
        let k = self.space.problem().objectives();
        let spacing = Spacing {
            target: self.settings.spacing_target(k),
            achieved: f64::NAN,
            points_target: self.settings.points,
            discontinuities: Vec::new(),
            stopped,
        };
        self.finished(Vec::new(), 0, counts, spacing, Vec::new())
    }

    /// The run's result.
    fn finished(
        self,
        front: Vec<Point<P::Payload>>,
        sampled_front: usize,
        counts: RefinementCounts,
        spacing: Spacing,
        warnings: Vec<String>,
    ) -> Run<P::Payload> {
        Run {
            front,
            sampled_front,
            refinement: RefinementCounts {
                gradient_evaluations: self.space.gradient_evaluations(),
                ..counts
            },
            spacing,
            evaluations: self.space.evaluations(),
            refused: self.refused,
            warnings,
            termination: self.limits.termination(self.space),
        }
    }
}

/// Chord passes (re-solving points above their neighbours' chord) at most.
const CHORD_PASSES: usize = 3;

/// Rounds of (refine, re-solve the ends) at most.
const END_ROUNDS: usize = 3;

fn termination(observer: &dyn Observer) -> Reason {
    if observer.interrupted() {
        Reason::Interrupted
    } else {
        Reason::Completed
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

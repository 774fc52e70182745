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
//! With k ≥ 3 objectives ([`simplex`]) the ends are lexicographic optima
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

mod gaps;
mod simplex;
mod subproblem;
use gaps::*;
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
    /// range in each objective (Chebyshev). Two objectives: between
    /// neighbours along the front (`None`: 0.01). k ≥ 3: between the
    /// solutions of neighbouring reference points of the lattice (`None`:
    /// twice the lattice's own spacing, 2/H, so that only holes are filled).
    pub spacing: Option<f64>,
    /// Most subproblems solved, as a multiple of `points` (at least 8).
    pub budget: usize,
    /// Most evaluations of the problem (`None`: no limit). Checked between
    /// batches of subproblems: a run may overshoot by one batch.
    pub max_evaluations: Option<usize>,
    /// Most wall time, s (`None`: no limit). Checked before every
    /// evaluation; a run cut by it is not reproducible.
    pub max_seconds: Option<f64>,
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
            spacing: None,
            budget: 4,
            max_evaluations: None,
            max_seconds: None,
            sqp: sqp::Settings::default(),
        }
    }
}

/// What the refinement did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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

/// The spacing of a front.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spacing {
    /// The spacing asked for (fraction of each objective's range).
    pub target: f64,
    /// The widest gap between neighbours, discontinuities aside (k ≥ 3:
    /// between the solutions of neighbouring reference points).
    pub achieved: f64,
    /// The points asked for.
    pub points_target: usize,
    /// Discontinuities of the front: (first objective at the gap's ends;
    /// k ≥ 3: at the ends of each lattice edge that is one).
    pub discontinuities: Vec<[f64; 2]>,
    /// Why the refinement stopped.
    pub stopped: Reason,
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
    /// Evaluations the problem refused (dropped): how many, the first few.
    pub refused: Refused,
    /// Things the user should know (a tiny front, coinciding ends).
    pub warnings: Vec<String>,
    /// Whether every stage ran.
    pub termination: Reason,
}

/// A piece of the exploration sample, explored alone (a shard).
#[derive(Debug, Clone)]
pub struct Explored<T> {
    /// The piece's feasible points no other of its points dominates
    /// ([`super::front::nondominated_exact`]), in lexicographic order.
    pub front: Vec<Point<T>>,
    /// Evaluations of the problem.
    pub evaluations: usize,
    /// Evaluations the problem refused (dropped): how many, the first few.
    pub refused: Refused,
    /// Whether every point was evaluated.
    pub termination: Reason,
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
) -> Result<Explored<P::Payload>, Error> {
    settings.validate()?;
    let k = problem.objectives();
    if k < 2 {
        return Err(Error::TooFewObjectives { objectives: k });
    }
    if range.start >= range.end || range.end > settings.samples {
        return Err(Error::Range {
            start: range.start,
            end: range.end,
            samples: settings.samples,
        });
    }
    let space = Space::new(problem);
    observer.stage("exploration", range.len());
    let mut front: Vec<Point<P::Payload>> = Vec::new();
    let mut refused = Refused::default();
    for start in range.clone().step_by(EXPLORE_CHUNK) {
        if observer.interrupted() {
            break;
        }
        let end = (start + EXPLORE_CHUNK).min(range.end);
        let xs = sobol_range(start..end, space.dim(), settings.seed);
        let (points, more) = space.evaluate_many(&xs, observer);
        refused.add(more);
        front.extend(points.into_iter().filter(|p| p.feasible()));
        let objectives: Vec<&[f64]> = front.iter().map(|p| p.objectives.as_slice()).collect();
        let keep = super::front::nondominated_exact(&objectives);
        let mut slots: Vec<Option<Point<P::Payload>>> = front.into_iter().map(Some).collect();
        front = keep.into_iter().filter_map(|i| slots[i].take()).collect();
        if let Some(e) = shape_error(&space) {
            observer.finish();
            return Err(e);
        }
    }
    observer.finish();
    Ok(Explored {
        front,
        evaluations: space.evaluations(),
        refused,
        termination: termination(observer),
    })
}

/// Normalised Chebyshev distance under which two points are one.
pub const DUPLICATE: f64 = 1e-6;

/// Why a front cannot be searched at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A front needs at least two objectives ([`super::minimise`] takes one).
    #[error("a Pareto front needs at least 2 objectives; the problem declares {objectives}")]
    TooFewObjectives {
        /// The objectives declared.
        objectives: usize,
    },
    /// The problem's evaluations do not have the shape it declares.
    #[error("the problem's evaluations returned {returned} {what} where {expected} were expected")]
    Shape {
        /// "objectives" or "constraints".
        what: &'static str,
        /// Declared ([`Problem::objectives`]) or the first evaluation's count.
        expected: usize,
        /// Returned.
        returned: usize,
    },
    /// A setting is outside what the search accepts.
    #[error("settings: {0}")]
    Settings(#[from] SettingsError),
    /// [`explore`]'s range is empty or reaches beyond the sample.
    #[error("sample points {start}..{end} are not a piece of a sample of {samples}")]
    Range {
        /// The range's start.
        start: usize,
        /// Its end.
        end: usize,
        /// The sample's size (`samples`).
        samples: usize,
    },
}

/// [`Error::Shape`] when the space has seen an evaluation of the wrong shape.
fn shape_error<P: Problem>(space: &Space<P>) -> Option<Error> {
    space
        .mismatch()
        .map(|(what, expected, returned)| Error::Shape {
            what,
            expected,
            returned,
        })
}

/// The run's limits beside the observer: the wall-time limit interrupts
/// like the observer does (and is remembered), the evaluation budget is
/// checked between batches ([`Limits::spent`]).
pub(super) struct Limits<'a> {
    inner: &'a dyn Observer,
    deadline: Option<std::time::Instant>,
    timed_out: std::sync::atomic::AtomicBool,
    max_evaluations: Option<usize>,
}

impl<'a> Limits<'a> {
    fn new(settings: &Settings, inner: &'a dyn Observer) -> Self {
        Self {
            inner,
            deadline: settings
                .max_seconds
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map(|s| std::time::Instant::now() + std::time::Duration::from_secs_f64(s)),
            timed_out: std::sync::atomic::AtomicBool::new(false),
            max_evaluations: settings.max_evaluations,
        }
    }

    /// True when the evaluation budget is spent.
    pub(super) fn spent<P: Problem>(&self, space: &Space<P>) -> bool {
        self.max_evaluations
            .is_some_and(|m| space.evaluations() >= m)
    }

    /// Why a stage stops taking work, if it must: a budget, a limit or
    /// the observer.
    pub(super) fn stop<P: Problem>(&self, space: &Space<P>) -> Option<Reason> {
        if self.interrupted() {
            Some(self.interrupted_stop())
        } else if self.spent(space) {
            Some(Reason::EvaluationBudget)
        } else {
            None
        }
    }

    /// The stop an interruption means: the time limit or the observer.
    pub(super) fn interrupted_stop(&self) -> Reason {
        if self.timed_out.load(std::sync::atomic::Ordering::Relaxed) {
            Reason::TimeLimit
        } else {
            Reason::Interrupted
        }
    }

    fn termination<P: Problem>(&self, space: &Space<P>) -> Reason {
        if self.timed_out.load(std::sync::atomic::Ordering::Relaxed) {
            Reason::TimeLimit
        } else if self.inner.interrupted() {
            Reason::Interrupted
        } else if self.spent(space) {
            Reason::EvaluationBudget
        } else {
            Reason::Completed
        }
    }
}

impl Observer for Limits<'_> {
    fn stage(&self, name: &str, total: usize) {
        self.inner.stage(name, total)
    }
    fn advance(&self, n: usize) {
        self.inner.advance(n)
    }
    fn interrupted(&self) -> bool {
        if self.inner.interrupted() {
            return true;
        }
        match self.deadline {
            Some(d) if std::time::Instant::now() >= d => {
                self.timed_out
                    .store(true, std::sync::atomic::Ordering::Relaxed);
                true
            }
            _ => false,
        }
    }
    fn finish(&self) {
        self.inner.finish()
    }
}

impl Settings {
    /// The spacing a run of k objectives aims at: `spacing`, or by default
    /// 0.01 for two objectives and 2/H for k ≥ 3 (H the divisions of the
    /// smallest Das–Dennis lattice with `points` points).
    pub fn spacing_target(&self, k: usize) -> f64 {
        self.spacing.unwrap_or(if k == 2 {
            0.01
        } else {
            2.0 / simplex::divisions(self.points, k) as f64
        })
    }

    /// Checks every value ([`run`] and [`explore`] call it first): 1 ≤
    /// `samples` ≤ 2³² (the Sobol index's range), `starts`, `budget` ≥ 1,
    /// `points` ≥ 2, 0 < `spacing` < 1, `max_evaluations` ≥ 2, `max_seconds`
    /// > 0, and the SQP's ([`sqp::Settings::validate`], as `sqp.…`).
    pub fn validate(&self) -> Result<(), SettingsError> {
        sample_count(self.samples)?;
        for (field, v) in [("starts", self.starts), ("budget", self.budget)] {
            require(v >= 1, field, v, "must be at least 1")?;
        }
        require(
            self.points >= 2,
            "points",
            self.points,
            "must be at least 2 (the front's ends)",
        )?;
        if let Some(v) = self.spacing {
            require(
                v > 0.0 && v < 1.0,
                "spacing",
                v,
                "must be above 0 and below 1 (a fraction of each objective's range)",
            )?;
        }
        if let Some(v) = self.max_evaluations {
            require(
                v >= 2,
                "max_evaluations",
                v,
                "must be at least 2 (the exploration takes at most half)",
            )?;
        }
        if let Some(v) = self.max_seconds {
            require(
                v.is_finite() && v > 0.0,
                "max_seconds",
                v,
                "must be a number of seconds above 0",
            )?;
        }
        self.sqp.validate().map_err(|e| e.within("sqp"))
    }
}

builder!(
    /// Builds validated [`Settings`]:
    /// `pareto::Settings::builder().samples(4096).points(50).build()?`.
    Settings => SettingsBuilder {
        samples: usize,
        seed: u64,
        starts: usize,
        points: usize,
        spacing: Option<f64>,
        budget: usize,
        max_evaluations: Option<usize>,
        max_seconds: Option<f64>,
        sqp: sqp::Settings,
    }
);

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
    // The exploration takes at most half of an evaluation budget.
    let samples = match settings.max_evaluations {
        Some(m) => settings.samples.min((m / 2).max(1)),
        None => settings.samples,
    };
    let xs = sobol(samples, space.dim(), settings.seed);
    let (sampled, refused) = space.evaluate_all(&xs, observer, "exploration");
    if let Some(e) = shape_error(&space) {
        observer.finish();
        return Err(e);
    }
    let mut counts = RefinementCounts::default();
    let empty = |counts: RefinementCounts, stopped| Run {
        front: Vec::new(),
        sampled_front: 0,
        refinement: RefinementCounts {
            gradient_evaluations: space.gradient_evaluations(),
            ..counts
        },
        spacing: Spacing {
            target: settings.spacing_target(k),
            achieved: f64::NAN,
            points_target: settings.points,
            discontinuities: Vec::new(),
            stopped,
        },
        evaluations: space.evaluations(),
        refused: refused.clone(),
        warnings: Vec::new(),
        termination: limits.termination(&space),
    };
    if sampled.is_empty() {
        observer.finish();
        return Ok(empty(counts, Reason::NothingEvaluated));
    }
    let mut warnings = Vec::new();
    if samples < settings.samples {
        warnings.push(format!(
            "the exploration took {samples} samples instead of {}: half the evaluation budget of {}",
            settings.samples,
            settings.max_evaluations.unwrap_or(0)
        ));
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
    let end_runs: Vec<Solved<P::Payload>> = if limits.stop(&space).is_some() {
        Vec::new()
    } else {
        (0..k)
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
            .collect()
    };
    let mut found: Vec<Point<P::Payload>> = Vec::new();
    for r in end_runs {
        add(&mut counts, r.counts);
        found.extend(r.best);
    }
    found.extend(sampled_front.iter().cloned());
    let feasible_found: Vec<&Point<P::Payload>> = found.iter().filter(|p| p.feasible()).collect();
    if feasible_found.is_empty() {
        observer.finish();
        return Ok(empty(counts, Reason::NoFeasiblePoint));
    }
    if k > 2 {
        let out = simplex::refine(
            &space,
            &feasible_found,
            &sampled_front,
            &simplex::Starts {
                pool: &pool,
                all: &sampled,
            },
            settings,
            &limits,
            &mut counts,
        );
        drop(feasible_found);
        observer.finish();
        warnings.extend(out.warnings);
        counts.gradient_evaluations = space.gradient_evaluations();
        let mut front = out.front;
        front.retain(|p| p.feasible());
        if front.len() < 3 {
            warnings.push(format!(
                "the front has only {} point(s): the objectives may not conflict under these constraints",
                front.len()
            ));
        }
        return Ok(Run {
            front,
            sampled_front: sampled_front.len(),
            refinement: counts,
            spacing: out.spacing,
            evaluations: space.evaluations(),
            refused,
            warnings,
            termination: limits.termination(&space),
        });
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
    let mut budget = settings.budget * settings.points.max(8);
    let mut round = 0;
    let (front, spacing) = loop {
        let end_refs: Vec<&Point<P::Payload>> = ends.iter().collect();
        let scale = Scale::of(&end_refs, k);
        let (front, spacing) = refine_gaps(
            &space,
            &scale,
            found.clone(),
            &pool,
            settings,
            &limits,
            &mut budget,
            &mut counts,
        );
        round += 1;
        if round >= END_ROUNDS || limits.stop(&space).is_some() || front.is_empty() {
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
        warnings.push(format!(
            "the front's ends coincide at ({}): the objectives do not conflict here",
            numbers(&front[0].objectives)
        ));
    }
    if spacing.stopped.cut_short() && spacing.achieved > spacing.target {
        warnings.push(format!(
            "the widest gap is {:.2} % of the range, above the target of {:.2} %: the refinement stopped first ({})",
            100.0 * spacing.achieved,
            100.0 * spacing.target,
            spacing.stopped.code()
        ));
    }
    if !spacing.discontinuities.is_empty() {
        // Each gap's width: the Chebyshev distance of its ends, normalised.
        let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
        let widths: Vec<f64> = spacing
            .discontinuities
            .iter()
            .filter_map(|d| {
                (1..front.len())
                    .find(|&i| front[i - 1].objectives[0] == d[0] && front[i].objectives[0] == d[1])
                    .map(|i| chebyshev(&norms[i - 1], &norms[i]))
            })
            .collect();
        let list: Vec<String> = spacing
            .discontinuities
            .iter()
            .take(4)
            .map(|d| format!("{} to {}", sig(d[0]), sig(d[1])))
            .collect();
        warnings.push(format!(
            "{} gap(s) of the front are marked discontinuities (their subproblems found nothing between the neighbours), the widest {:.2} % of the range; first objective {}{}",
            spacing.discontinuities.len(),
            100.0 * widths.iter().copied().fold(0.0, f64::max),
            list.join(", "),
            if spacing.discontinuities.len() > 4 { ", …" } else { "" }
        ));
    }
    counts.gradient_evaluations = space.gradient_evaluations();
    Ok(Run {
        front,
        sampled_front: sampled_front.len(),
        refinement: counts,
        spacing,
        evaluations: space.evaluations(),
        refused,
        warnings,
        termination: limits.termination(&space),
    })
}

/// Numbers for a message, five significant digits.
pub(super) fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        format!("{:.*}", (4 - magnitude).max(0) as usize, v)
    } else {
        format!("{v:.4e}")
    }
}

/// Objective values for a message.
pub(super) fn numbers(f: &[f64]) -> String {
    f.iter().map(|v| sig(*v)).collect::<Vec<_>>().join(", ")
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
            // Every 25th front point too: an end on another branch.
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

//! k ≥ 3 objectives: lexicographic ends, the ideal–nadir box, an even
//! (Das–Dennis) lattice of reference points on its simplex, holes split on a
//! finer lattice, and the patches the lattice missed found from the sample.
//!
//! Reference points are integer compositions of the finest resolution
//! `R = H·2^LEVELS` (so a point of every level has exact integer
//! coordinates): w = r/R, Σ w = 1, each solved along the ray from the ideal
//! point along w lifted by [`LIFT`] and normalised ([`ray`]). Two
//! reference points are neighbours at step s when they differ by
//! s·(eᵢ − eⱼ); the first lattice has step 2^LEVELS, each split halves it.

use super::*;
use std::collections::{BTreeMap, BTreeSet};

mod ends;
mod lattice;
mod passes;
mod reached;
mod solve;
use ends::{box_of, lexicographic_ends};
pub(in crate::pareto) use lattice::divisions;
use lattice::{Edge, LIFT, Lattice, Node, das_dennis, edges, insert, ray};
use solve::{push_new, solve_from, solve_refs};

/// ρ of the augmented Chebyshev term t + ρ·Σ f̂ⱼ in every k ≥ 3
/// subproblem: large enough that a weakly optimal point (an end where one
/// objective still falls at no cost in the others) loses to a Pareto
/// optimal one by more than the SQP's tolerance, small enough to move a
/// ray's solution by a few thousandths of the range at most.
pub(super) const AUGMENT: f64 = 1e-3;

/// Splits of the first lattice at most: the finest is 2^LEVELS times finer.
pub(super) const LEVELS: u32 = 3;

/// Passes of (solve the lattice, re-estimate the box from its front) at most.
const PASSES: usize = 3;

/// A box whose ideal or nadir moved by more than this fraction of a range
/// is solved again.
const MOVED: f64 = 0.05;

/// Subproblems given to patches of the sample, per round, at most.
const PATCHES: usize = 32;

/// Rounds of patch subproblems.
const PATCH_ROUNDS: usize = 2;

/// Subproblems solved at a time in the hole refinement.
const BATCH: usize = 32;

/// Where a subproblem's sampled starts come from: the start pool (the
/// feasible samples, or the least violating) and the whole sample.
pub(super) struct Starts<'a, T> {
    pub(super) pool: &'a [&'a Point<T>],
    pub(super) all: &'a [Point<T>],
}

impl<T> Starts<'_, T> {
    /// The `n` pool points best for the ray (z, d) ([`sample_starts`]), and
    /// the sampled point of least elastic merit for it, feasible or not: t
    /// plus ten times its violation and its excess over the rows with
    /// dⱼ = 0 (a patch of the front no feasible sample reaches is still
    /// reached from an infeasible sample near it; the SQP is elastic).
    pub(super) fn for_ray(&self, scale: &Scale, z: &[f64], d: &[f64], n: usize) -> Vec<&Point<T>> {
        let mut out = sample_starts(self.pool, scale, z, d, n);
        let merit = |p: &Point<T>| {
            let f = scale.norm(&p.objectives);
            let mut t = f64::MIN;
            let mut excess = 0.0;
            for j in 0..f.len() {
                if d[j] > 1e-12 {
                    t = t.max((f[j] - z[j]) / d[j]);
                } else {
                    excess += (f[j] - z[j]).max(0.0);
                }
            }
            t + 10.0 * (p.violation() + excess)
        };
        let best = self
            .all
            .iter()
            .map(|p| (merit(p), p))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, p)| p);
        if let Some(b) = best
            && !out.iter().any(|q| q.x == b.x)
        {
            out.push(b);
        }
        out
    }
}

/// What the k-objective refinement found.
pub(super) struct Outcome<T> {
    pub(super) front: Vec<Point<T>>,
    pub(super) spacing: Spacing,
    pub(super) warnings: Vec<String>,
}

/// The k-objective refinement (see the module's and [`super`]'s docs).
pub(super) fn refine<P: Problem>(
    space: &Space<P>,
    found: &[&Point<P::Payload>],
    sampled_front: &[Point<P::Payload>],
    pool: &Starts<'_, P::Payload>,
    settings: &Settings,
    limits: &Limits,
    counts: &mut RefinementCounts,
) -> Outcome<P::Payload> {
    let k = space.problem().objectives();
    // The ends: every ordered pair (j, i), fⱼ least, then fᵢ.
    let lex = lexicographic_ends(space, found, pool, k, settings, limits, counts);
    let (scale, warnings) = box_of(&lex, sampled_front, k);
    let surface = lex.into_iter().map(|(_, _, p)| p).collect();
    let mut r = Refinement::new(space, pool, settings, limits, scale, surface);
    r.lattice_passes(counts);
    r.patches(sampled_front, counts);
    r.holes(counts);
    r.outcome(found, warnings)
}

/// A k-objective refinement under way: the box, the lattice solved so far
/// and the surface of its solutions, the budget spent.
struct Refinement<'a, 'p, P: Problem> {
    space: &'a Space<'p, P>,
    pool: &'a Starts<'a, P::Payload>,
    settings: &'a Settings,
    limits: &'a Limits<'a>,
    observer: &'a dyn Observer,
    k: usize,
    /// Divisions of the first lattice.
    h: usize,
    /// Steps of the first lattice in the finest's units (2^LEVELS).
    fine: u32,
    /// The finest resolution R = H·2^LEVELS.
    res: f64,
    /// The spacing aimed at.
    threshold: f64,
    /// Subproblems allowed, and solved.
    budget: usize,
    solved: usize,
    /// Why a stage stopped taking work (a limit or the observer).
    stopped: Option<Reason>,
    /// The budget ran out before an edge wider than the spacing.
    budget_hit: bool,
    scale: Scale,
    /// Every solution found (the ends first), indexed by the lattice.
    surface: Vec<Point<P::Payload>>,
    lattice: Lattice,
}

impl<'a, 'p, P: Problem> Refinement<'a, 'p, P> {
    fn new(
        space: &'a Space<'p, P>,
        pool: &'a Starts<'a, P::Payload>,
        settings: &'a Settings,
        limits: &'a Limits<'a>,
        scale: Scale,
        surface: Vec<Point<P::Payload>>,
    ) -> Self {
        let k = space.problem().objectives();
        let h = divisions(settings.points, k);
        let fine = 1u32 << LEVELS;
        let budget = settings.budget * settings.points.max(8);
        let observer: &dyn Observer = limits;
        observer.stage("refinement", budget);
        Self {
            space,
            pool,
            settings,
            limits,
            observer,
            k,
            h,
            fine,
            res: (h as u32 * fine) as f64,
            threshold: settings.spacing_target(k),
            budget,
            solved: 0,
            stopped: None,
            budget_hit: false,
            scale,
            surface,
            lattice: Lattice {
                nodes: BTreeMap::new(),
                jumps: BTreeSet::new(),
            },
        }
    }

    /// True (and the reason kept) when a limit or the observer stops the run.
    fn must_stop(&mut self) -> bool {
        if let Some(s) = self.limits.stop(self.space) {
            self.stopped = Some(s);
            true
        } else {
            false
        }
    }
}

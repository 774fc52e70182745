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
mod solve;
use ends::lexicographic_ends;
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
    let observer: &dyn Observer = limits;
    let k = space.problem().objectives();
    let mut warnings = Vec::new();

    // The ends: every ordered pair (j, i), fⱼ least, then fᵢ.
    let lex = lexicographic_ends(space, found, pool, k, settings, limits, counts);
    let end_points: Vec<&Point<P::Payload>> = lex.iter().map(|(_, _, p)| p).collect();
    let mut scale = Scale::of(&end_points, k);
    // An objective with (next to) no range over the ends, against the
    // sampled front's: the sampled front's (the rescale passes then take
    // the solved front's).
    for j in 0..k {
        let hi = end_points
            .iter()
            .map(|p| p.objectives[j])
            .fold(f64::MIN, f64::max);
        let sampled_hi = sampled_front
            .iter()
            .filter(|p| p.feasible())
            .map(|p| p.objectives[j])
            .fold(f64::MIN, f64::max);
        let sampled = sampled_hi - scale.ideal[j];
        if sampled > 0.0 && hi - scale.ideal[j] < 1e-3 * sampled {
            scale.range[j] = sampled;
            warnings.push(format!(
                "objective {} spans only {} over the lexicographic ends (the sampled front: {}): the box takes the sampled front's range for it",
                j + 1,
                sig(hi - scale.ideal[j]),
                sig(sampled)
            ));
        }
    }
    for a in 0..k {
        for b in a + 1..k {
            let set = |j: usize| -> Vec<Vec<f64>> {
                lex.iter()
                    .filter(|(e, _, _)| *e == j)
                    .map(|(_, _, p)| scale.norm(&p.objectives))
                    .collect()
            };
            let (sa, sb) = (set(a), set(b));
            let covered =
                |x: &[Vec<f64>], y: &[Vec<f64>]| x.iter().all(|p| y.iter().any(|q| same(p, q)));
            if !sa.is_empty() && covered(&sa, &sb) && covered(&sb, &sa) {
                let p = lex.iter().find(|(e, _, _)| *e == a).map(|(_, _, p)| p);
                warnings.push(format!(
                    "the ends minimising objectives {} and {} coincide{}: those two objectives do not conflict on the front",
                    a + 1,
                    b + 1,
                    p.map(|p| format!(" at ({})", numbers(&p.objectives)))
                        .unwrap_or_default()
                ));
            }
        }
    }

    let h = divisions(settings.points, k);
    let fine = 1u32 << LEVELS;
    let res = (h as u32 * fine) as f64;
    let threshold = settings.spacing_target(k);
    let budget = settings.budget * settings.points.max(8);
    let mut solved = 0usize;
    let mut stopped: Option<Reason> = None;
    let mut budget_hit = false;
    observer.stage("refinement", budget);

    let mut surface: Vec<Point<P::Payload>> = lex.iter().map(|(_, _, p)| p.clone()).collect();
    let mut lattice = Lattice {
        nodes: BTreeMap::new(),
        jumps: BTreeSet::new(),
    };
    let rows = das_dennis(h as u32, k);
    for pass in 0..PASSES {
        lattice.nodes.clear();
        lattice.jumps.clear();
        let mut start = 0;
        while start < rows.len() {
            if let Some(s) = limits.stop(space) {
                stopped = Some(s);
                break;
            }
            let end = rows[start..]
                .iter()
                .position(|r| r[0] != rows[start][0])
                .map_or(rows.len(), |p| start + p);
            let refs: Vec<Node> = rows[start..end]
                .iter()
                .map(|r| r.iter().map(|c| c * fine).collect())
                .collect();
            start = end;
            let results = solve_refs(
                space, &scale, &refs, res, &lattice, &surface, pool, settings, observer,
            );
            solved += refs.len();
            insert(&mut lattice, &mut surface, refs, results, counts);
        }
        if stopped.is_some() || pass + 1 == PASSES {
            break;
        }
        // The box of what the lattice found: solve again if it moved.
        let front_now = nondominated(&surface, &scale);
        if front_now.is_empty() {
            break;
        }
        let mut moved: f64 = 0.0;
        let mut ideal = scale.ideal.clone();
        let mut range = scale.range.clone();
        for j in 0..k {
            let lo = front_now
                .iter()
                .map(|p| p.objectives[j])
                .fold(f64::MAX, f64::min)
                .min(scale.ideal[j]);
            let hi = front_now
                .iter()
                .map(|p| p.objectives[j])
                .fold(f64::MIN, f64::max);
            let old_hi = scale.ideal[j] + scale.range[j];
            moved = moved
                .max((lo - scale.ideal[j]).abs() / scale.range[j])
                .max((hi - old_hi).abs() / scale.range[j]);
            if hi - lo > 1e-12 * lo.abs().max(1e-300) {
                ideal[j] = lo;
                range[j] = hi - lo;
            }
        }
        if moved <= MOVED || solved + rows.len() > budget {
            break;
        }
        scale = Scale { ideal, range };
    }

    // Patches: clusters of non-dominated samples the front neither
    // dominates nor comes near.
    for _ in 0..PATCH_ROUNDS {
        if stopped.is_some() {
            break;
        }
        if let Some(s) = limits.stop(space) {
            stopped = Some(s);
            break;
        }
        let norms: Vec<Vec<f64>> = surface
            .iter()
            .filter(|p| p.feasible())
            .map(|p| scale.norm(&p.objectives))
            .collect();
        let mut uncovered: Vec<(f64, usize, Vec<f64>)> = sampled_front
            .iter()
            .enumerate()
            .filter(|(_, p)| p.feasible())
            .map(|(i, p)| (i, scale.norm(&p.objectives)))
            .filter(|(_, f)| {
                !norms.iter().any(|g| dominates_norm(g, f))
                    && norms.iter().all(|g| chebyshev(g, f) > threshold)
            })
            .map(|(i, f)| (f.iter().sum::<f64>(), i, f))
            .collect();
        uncovered.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut seeds: Vec<(usize, Vec<f64>)> = Vec::new();
        for (_, i, f) in uncovered {
            if seeds.len() >= PATCHES || solved + seeds.len() >= budget {
                break;
            }
            if seeds
                .iter()
                .all(|(_, g)| chebyshev(g, &f) > 2.0 * threshold)
            {
                seeds.push((i, f));
            }
        }
        if seeds.is_empty() {
            break;
        }
        let results: Vec<Solved<P::Payload>> = seeds
            .par_iter()
            .map(|(i, f)| {
                // The ray from the ideal point through the sample.
                let w: Vec<f64> = f.iter().map(|v| v.max(0.0) + LIFT).collect();
                let n = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                let d: Vec<f64> = w.iter().map(|v| v / n).collect();
                let z = vec![0.0; k];
                let mut starts: Vec<&Point<P::Payload>> = vec![&sampled_front[*i]];
                push_new(&mut starts, pool.for_ray(&scale, &z, &d, settings.starts));
                let r = solve_augmented(
                    space,
                    &scale,
                    z,
                    d,
                    AUGMENT,
                    &starts,
                    &settings.sqp,
                    observer,
                );
                observer.advance(1);
                r
            })
            .collect();
        solved += seeds.len();
        let before = surface.len();
        for r in results {
            add(counts, r.counts);
            surface.extend(r.best);
        }
        if surface.len() == before {
            break;
        }
    }

    // Holes: split every edge whose solutions lie further apart than the
    // spacing, level by level.
    for level in 0..LEVELS {
        if stopped.is_some() {
            break;
        }
        let step = fine >> level;
        let norms: Vec<Vec<f64>> = surface.iter().map(|p| scale.norm(&p.objectives)).collect();
        let mut candidates: Vec<(f64, Node, usize, usize, Edge)> = Vec::new();
        for (a, b, ia, ib) in edges(&lattice, step, k) {
            let dist = chebyshev(&norms[ia], &norms[ib]);
            let m: Node = a.iter().zip(&b).map(|(x, y)| (x + y) / 2).collect();
            if dist > threshold
                && !lattice.nodes.contains_key(&m)
                && !lattice.jumps.contains(&(a.clone(), b.clone()))
            {
                candidates.push((dist, m, ia, ib, (a, b)));
            }
        }
        candidates.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        candidates.dedup_by(|x, y| x.1 == y.1);
        for chunk in candidates.chunks(BATCH) {
            if let Some(s) = limits.stop(space) {
                stopped = Some(s);
                break;
            }
            if solved >= budget {
                budget_hit = true;
                break;
            }
            let take = chunk.len().min(budget - solved);
            let chunk = &chunk[..take];
            let results: Vec<Solved<P::Payload>> = chunk
                .par_iter()
                .map(|(_, m, ia, ib, _)| {
                    let (z, d) = ray(m, res);
                    let r = solve_from(
                        space,
                        &scale,
                        z,
                        d,
                        &[&surface[*ia], &surface[*ib]],
                        pool,
                        settings,
                        observer,
                    );
                    observer.advance(1);
                    r
                })
                .collect();
            solved += chunk.len();
            for ((_, m, _, _, edge), r) in chunk.iter().zip(results) {
                add(counts, r.counts);
                match r.best {
                    Some(p) => {
                        lattice.nodes.insert(m.clone(), Some(surface.len()));
                        surface.push(p);
                    }
                    None => {
                        // Nothing feasible on the ray between: a jump.
                        lattice.nodes.insert(m.clone(), None);
                        lattice.jumps.insert(edge.clone());
                    }
                }
            }
            if take < BATCH.min(candidates.len()) && solved >= budget {
                budget_hit = true;
                break;
            }
        }
    }

    // The front: the surface and any known point that dominates one of it.
    let surface_norms: Vec<Vec<f64>> = surface
        .iter()
        .filter(|c| c.feasible())
        .map(|c| scale.norm(&c.objectives))
        .collect();
    let mut candidates = surface.clone();
    for q in found {
        let f = scale.norm(&q.objectives);
        if surface_norms.iter().any(|c| dominates_norm(&f, c)) {
            candidates.push((*q).clone());
        }
    }
    let front = nondominated(&candidates, &scale);

    // The spacing reached: the widest leaf edge that is not a jump; the
    // leaf edges still wider are discontinuities (the finest lattice could
    // not split them, or their split found nothing).
    let norms: Vec<Vec<f64>> = surface.iter().map(|p| scale.norm(&p.objectives)).collect();
    let mut achieved: f64 = 0.0;
    let mut jumps: Vec<(f64, usize, usize)> = Vec::new();
    for level in 0..=LEVELS {
        let step = fine >> level;
        for (a, b, ia, ib) in edges(&lattice, step, k) {
            let m: Node = a.iter().zip(&b).map(|(x, y)| (x + y) / 2).collect();
            let split = step > 1 && matches!(lattice.nodes.get(&m), Some(Some(_)));
            if split {
                continue;
            }
            let dist = chebyshev(&norms[ia], &norms[ib]);
            let jump = lattice.jumps.contains(&(a.clone(), b.clone()));
            if jump || (dist > threshold && (step == 1 || lattice.nodes.contains_key(&m))) {
                jumps.push((dist, ia, ib));
            } else {
                achieved = achieved.max(dist);
            }
        }
    }
    jumps.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let discontinuities: Vec<[f64; 2]> = jumps
        .iter()
        .map(|(_, a, b)| [surface[*a].objectives[0], surface[*b].objectives[0]])
        .collect();
    let stopped = match stopped {
        Some(s) => s,
        // Wider edges left unsplit: the budget ran out before them.
        None if budget_hit || achieved > threshold => Reason::SubproblemBudget,
        None if !jumps.is_empty() => Reason::OnlyDiscontinuities,
        None => Reason::SpacingMet,
    };
    if achieved > threshold {
        warnings.push(format!(
            "the widest distance between neighbouring solutions is {:.2} % of the range, above the target of {:.2} %: the refinement stopped first ({})",
            100.0 * achieved,
            100.0 * threshold,
            stopped.code()
        ));
    }
    if let Some((dist, a, b)) = jumps.first() {
        warnings.push(format!(
            "{} edge(s) of the reference lattice are marked discontinuities (solutions further apart than the spacing that no finer reference point joins), the widest {:.2} % of the range, from ({}) to ({})",
            jumps.len(),
            100.0 * dist,
            numbers(&surface[*a].objectives),
            numbers(&surface[*b].objectives)
        ));
    }
    Outcome {
        front,
        spacing: Spacing {
            target: threshold,
            achieved,
            points_target: settings.points,
            discontinuities,
            stopped,
        },
        warnings,
    }
}

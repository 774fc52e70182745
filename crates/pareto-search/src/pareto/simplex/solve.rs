//! One reference point's subproblem: from its solved neighbours on the
//! lattice, then from the samples best for its ray.

use super::*;

/// Solves reference points `refs` (compositions of `res`) in parallel, each
/// from the solutions of its solved neighbours on the lattice (else the
/// known solution best for its ray), then, when those give no feasible
/// point, from the samples best for it.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_refs<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    refs: &[Node],
    res: f64,
    lattice: &Lattice,
    surface: &[Point<P::Payload>],
    pool: &Starts<'_, P::Payload>,
    settings: &Settings,
    observer: &dyn Observer,
) -> Vec<Solved<P::Payload>> {
    let k = scale.ideal.len();
    let step = 1u32 << LEVELS;
    refs.par_iter()
        .map(|r| {
            let (z, d) = ray(r, res);
            let mut near: Vec<&Point<P::Payload>> = Vec::new();
            for i in 0..k {
                for j in 0..k {
                    if i == j || r[j] < step {
                        continue;
                    }
                    let mut n = r.clone();
                    n[i] += step;
                    n[j] -= step;
                    if let Some(Some(ix)) = lattice.nodes.get(&n) {
                        let p = &surface[*ix];
                        if !near.iter().any(|q| q.x == p.x) {
                            near.push(p);
                        }
                    }
                }
            }
            let out = solve_from(space, scale, z, d, &near, pool, settings, observer);
            observer.advance(1);
            out
        })
        .collect()
}

/// Appends the points of `more` not already among `starts` (by variables).
pub(super) fn push_new<'a, T>(
    starts: &mut Vec<&'a Point<T>>,
    more: impl IntoIterator<Item = &'a Point<T>>,
) {
    for s in more {
        if !starts.iter().any(|q| q.x == s.x) {
            starts.push(s);
        }
    }
}

/// One reference point's subproblem from the neighbouring solution best
/// for its ray; from the samples best for it when there is none, when it
/// gives no feasible point, or when the SQP could not leave it (a start
/// returned unchanged: at a degenerate point such as a corner of the front
/// the linearisation does not see the way out). The better of the two by
/// the subproblem's own value.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_from<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    z: Vec<f64>,
    d: Vec<f64>,
    near: &[&Point<P::Payload>],
    pool: &Starts<'_, P::Payload>,
    settings: &Settings,
    observer: &dyn Observer,
) -> Solved<P::Payload> {
    let first = sample_starts(near, scale, &z, &d, 1);
    let mut out = Solved {
        best: None,
        warm: None,
        counts: RefinementCounts::default(),
    };
    if !first.is_empty() {
        out = solve_augmented(
            space,
            scale,
            z.clone(),
            d.clone(),
            AUGMENT,
            &first,
            &settings.sqp,
            observer,
        );
    }
    // Suspect: no point, the start unchanged, or a point off its ray's
    // tip (a row with slack: where the ray meets the front every row is
    // active, so slack means a degenerate stationary point, a boundary
    // of the front, or a patch's edge).
    let stuck = out
        .best
        .as_ref()
        .is_none_or(|p| first.iter().any(|q| q.x == p.x) || slack(scale, &z, &d, p) > SLACK);
    if stuck {
        let mut starts: Vec<&Point<P::Payload>> = near
            .iter()
            .copied()
            .filter(|q| !first.iter().any(|f| f.x == q.x))
            .collect();
        push_new(
            &mut starts,
            pool.for_ray(scale, &z, &d, settings.starts.max(1)),
        );
        let again = solve_augmented(
            space,
            scale,
            z.clone(),
            d.clone(),
            AUGMENT,
            &starts,
            &settings.sqp,
            observer,
        );
        let mut counts = out.counts;
        add(&mut counts, again.counts);
        counts.subproblems = 1;
        let value = |p: &Point<P::Payload>| ray_value(scale, &z, &d, p);
        let better = match (&out.best, &again.best) {
            (_, None) => false,
            (None, Some(_)) => true,
            (Some(a), Some(b)) => value(b) < value(a),
        };
        out = if better {
            Solved { counts, ..again }
        } else {
            Solved { counts, ..out }
        };
    }
    out
}

/// A solution whose rows leave more slack than this (normalised units)
/// is solved again from every start.
const SLACK: f64 = 0.02;

/// The largest slack of a point's rows on the ray (z, d): t·dⱼ − (f̂ⱼ − zⱼ)
/// at the least t that satisfies every row.
fn slack<T>(scale: &Scale, z: &[f64], d: &[f64], p: &Point<T>) -> f64 {
    let f = scale.norm(&p.objectives);
    let t = ray_t(&f, z, d);
    (0..f.len())
        .map(|j| t * d[j] - (f[j] - z[j]))
        .fold(0.0, f64::max)
}

/// The least t with f̂ ≤ z + t·d (every dⱼ > 0: a lattice ray).
fn ray_t(f: &[f64], z: &[f64], d: &[f64]) -> f64 {
    (0..f.len())
        .map(|j| (f[j] - z[j]) / d[j])
        .fold(f64::MIN, f64::max)
}

/// The augmented subproblem's value at a point: the least t that puts it
/// on the ray's side, plus the augmented term.
fn ray_value<T>(scale: &Scale, z: &[f64], d: &[f64], p: &Point<T>) -> f64 {
    let f = scale.norm(&p.objectives);
    let t = ray_t(&f, z, d);
    t + AUGMENT * f.iter().sum::<f64>()
}

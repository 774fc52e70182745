//! The ends of a two-objective front: each objective's best point, made
//! lexicographic, and improved from the front between rounds.

use super::*;

/// Sampled starts for each end of the front (the ends set the whole front's
/// extent, so they get more than a subproblem).
const END_STARTS: usize = 8;

/// The ends: each objective alone (a unit direction from far below), from
/// the samples best for it; the points found.
pub(super) fn ends_from<P: Problem>(
    space: &Space<P>,
    pool: &[&Point<P::Payload>],
    sampled_scale: &Scale,
    settings: &Settings,
    limits: &Limits,
    counts: &mut RefinementCounts,
) -> Vec<Point<P::Payload>> {
    let observer: &dyn Observer = limits;
    let k = space.problem().objectives();
    // The ends: each objective alone (a unit direction from far below),
    // from the samples best for it.
    observer.stage("ends", k);
    let end_runs: Vec<Solved<P::Payload>> = if limits.stop(space).is_some() {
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
                let starts = sample_starts(pool, sampled_scale, &z, &d, END_STARTS);
                let r = solve_at(space, sampled_scale, z, d, &starts, &settings.sqp, observer);
                observer.advance(1);
                r
            })
            .collect()
    };
    let mut found: Vec<Point<P::Payload>> = Vec::new();
    for r in end_runs {
        add(counts, r.counts);
        found.extend(r.best);
    }
    found
}

/// Each objective's best point, then the best of the others there (a
/// lexicographic end, not a weakly dominated one).
pub(super) fn tidy_ends<P: Problem>(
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
pub(super) fn improve_ends<P: Problem>(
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

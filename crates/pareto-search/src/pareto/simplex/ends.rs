//! The lexicographic ends of a k-objective front and the box they span.

use super::*;

/// The lexicographic ends: for every ordered pair (j, i), j ≠ i, the point
/// with fⱼ least, then fᵢ least, the others by the augmented term (Pareto
/// optimal); (j, i, point). An end whose second stage fails keeps the
/// first stage's point.
pub(super) fn lexicographic_ends<P: Problem>(
    space: &Space<P>,
    found: &[&Point<P::Payload>],
    pool: &Starts<'_, P::Payload>,
    k: usize,
    settings: &Settings,
    limits: &Limits,
    counts: &mut RefinementCounts,
) -> Vec<(usize, usize, Point<P::Payload>)> {
    let observer: &dyn Observer = limits;
    let scale = Scale::of(found, k);
    let best: Vec<&Point<P::Payload>> = (0..k)
        .filter_map(|j| {
            found
                .iter()
                .copied()
                .min_by(|a, b| a.objectives[j].total_cmp(&b.objectives[j]))
        })
        .collect();
    let pairs: Vec<(usize, usize)> = (0..k)
        .flat_map(|j| (0..k).filter(move |&i| i != j).map(move |i| (j, i)))
        .collect();
    if limits.stop(space).is_some() || best.len() < k {
        return pairs
            .iter()
            .filter_map(|&(j, i)| best.get(j).map(|b| (j, i, (*b).clone())))
            .collect();
    }
    let runs: Vec<Solved<P::Payload>> = pairs
        .par_iter()
        .map(|&(j, i)| {
            let b = best[j];
            let mut z = vec![1e3; k];
            z[j] = scale.norm(&b.objectives)[j] + 1e-7;
            z[i] = 0.0;
            let mut d = vec![0.0; k];
            d[i] = 1.0;
            // From fⱼ's best, the known points best for this stage and
            // the sampled point of least elastic merit: the way along fⱼ's
            // least values may cross infeasible ground.
            let mut starts = vec![b];
            let known = sample_starts(found, &scale, &z, &d, settings.starts.max(1));
            push_new(
                &mut starts,
                known.into_iter().chain(pool.for_ray(&scale, &z, &d, 0)),
            );
            solve_augmented(
                space,
                &scale,
                z,
                d,
                AUGMENT,
                &starts,
                &settings.sqp,
                observer,
            )
        })
        .collect();
    let ends: Vec<(usize, usize, Point<P::Payload>)> = pairs
        .iter()
        .zip(runs)
        .map(|(&(j, i), r)| {
            add(counts, r.counts);
            let b = best[j];
            let tol = 1e-6 * scale.range[j];
            let p = match r.best {
                Some(p) if p.objectives[j] <= b.objectives[j] + tol => p,
                _ => b.clone(),
            };
            (j, i, p)
        })
        .collect();
    // Then the point that dominates each end with the least sum of the
    // objectives (Benson's test: the objectives the two stages left to the
    // augmented term, weak in it, reach their least values).
    let polished: Vec<Solved<P::Payload>> = ends
        .par_iter()
        .map(|(_, _, p)| {
            solve_augmented(
                space,
                &scale,
                scale.norm(&p.objectives),
                vec![0.0; k],
                1.0,
                &[p],
                &settings.sqp,
                observer,
            )
        })
        .collect();
    ends.into_iter()
        .zip(polished)
        .map(|((j, i, p), r)| {
            add(counts, r.counts);
            let f = scale.norm(&p.objectives);
            match r.best {
                Some(q) if dominates_norm(&scale.norm(&q.objectives), &f) => (j, i, q),
                _ => (j, i, p),
            }
        })
        .collect()
}

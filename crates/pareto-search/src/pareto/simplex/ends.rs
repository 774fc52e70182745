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
    let ends = second_stages(
        space, &scale, found, pool, &best, &pairs, settings, observer, counts,
    );
    polish(space, &scale, ends, &settings.sqp, observer, counts)
}

/// Each pair's second stage: fᵢ least with fⱼ held to its least value
/// (from fⱼ's best); an end whose stage fails or loses fⱼ keeps fⱼ's best.
#[allow(clippy::too_many_arguments)]
fn second_stages<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    found: &[&Point<P::Payload>],
    pool: &Starts<'_, P::Payload>,
    best: &[&Point<P::Payload>],
    pairs: &[(usize, usize)],
    settings: &Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> Vec<(usize, usize, Point<P::Payload>)> {
    let k = scale.ideal.len();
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
            let known = sample_starts(found, scale, &z, &d, settings.starts.max(1));
            push_new(
                &mut starts,
                known.into_iter().chain(pool.for_ray(scale, &z, &d, 0)),
            );
            solve_augmented(
                space,
                scale,
                z,
                d,
                AUGMENT,
                &starts,
                &settings.sqp,
                observer,
            )
        })
        .collect();
    pairs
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
        .collect()
}

/// The point that dominates each end with the least sum of the
/// objectives (Benson's test: the objectives the two stages left to the
/// augmented term, weak in it, reach their least values), where one does.
fn polish<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    ends: Vec<(usize, usize, Point<P::Payload>)>,
    sqp: &sqp::Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> Vec<(usize, usize, Point<P::Payload>)> {
    let k = scale.ideal.len();
    let polished: Vec<Solved<P::Payload>> = ends
        .par_iter()
        .map(|(_, _, p)| {
            solve_augmented(
                space,
                scale,
                scale.norm(&p.objectives),
                vec![0.0; k],
                1.0,
                &[p],
                sqp,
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

/// The box of the lexicographic ends `lex` (the normalisation), and the
/// warnings it calls for: an objective with (next to) no range over the
/// ends takes the sampled front's (the rescale passes then take the solved
/// front's); two objectives whose ends coincide do not conflict.
pub(super) fn box_of<T>(
    lex: &[(usize, usize, Point<T>)],
    sampled_front: &[Point<T>],
    k: usize,
) -> (Scale, Vec<String>) {
    let mut warnings = Vec::new();
    let end_points: Vec<&Point<T>> = lex.iter().map(|(_, _, p)| p).collect();
    let mut scale = Scale::of(&end_points, k);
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
    (scale, warnings)
}

//! Two objectives: the widest gap between neighbours gets the next
//! subproblem (z its middle, d its normal) until the spacing holds; chord
//! passes re-solve points their neighbours' chord dominates; a sampled pass
//! re-solves every 16th point from the samples (a dominated local branch).

use super::*;

/// Two objectives: bisect the widest gaps until the spacing holds.
#[allow(clippy::too_many_arguments)]
pub(super) fn refine_gaps<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    mut all: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    limits: &Limits,
    budget: &mut usize,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing) {
    let observer: &dyn Observer = limits;
    let spacing = settings.spacing_target(2);
    observer.stage("refinement", *budget);
    // Gaps known to be discontinuities, by the normalised ends.
    let mut discontinuous: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let batch = 8;
    let mut solved = 0;
    let mut front = nondominated(&all, scale);
    let spent = |solved: usize, budget: &mut usize| *budget = budget.saturating_sub(solved);
    let mut chords = 0;
    let mut sampled_pass_done = false;
    // The SQP state at each point a subproblem found, by its variables.
    let mut warms: Warms = Vec::new();
    let stopped = loop {
        if let Some(stop) = limits.stop(space) {
            break stop;
        }
        let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
        let mut gaps: Vec<(f64, usize)> = (1..front.len())
            .filter(|&i| {
                !discontinuous
                    .iter()
                    .any(|(a, b)| same(a, &norms[i - 1]) && same(b, &norms[i]))
            })
            .map(|i| (chebyshev(&norms[i - 1], &norms[i]), i))
            .collect();
        gaps.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let widest = gaps.first().map_or(0.0, |g| g.0);
        let done = if widest <= spacing && front.len() >= settings.points {
            Some(Reason::SpacingMet)
        } else if gaps.is_empty() || widest <= DUPLICATE * 10.0 {
            Some(Reason::OnlyDiscontinuities)
        } else {
            None
        };
        if let Some(stop) = done {
            chords += 1;
            if chords > CHORD_PASSES
                || !chord_pass(
                    space, scale, &mut all, &mut front, &mut warms, settings, observer, counts,
                )
            {
                // Once: front points solved again from the samples, where
                // a dominated local branch shows (its gaps are then
                // refined again).
                if !sampled_pass_done {
                    sampled_pass_done = true;
                    if sampled_pass(
                        space, scale, &mut all, &mut front, pool, settings, observer, counts,
                    ) {
                        chords = 0;
                        continue;
                    }
                }
                break stop;
            }
            continue;
        }
        if solved >= *budget {
            break Reason::SubproblemBudget;
        }
        let take = batch.min(*budget - solved).min(gaps.len());
        let tasks: Vec<usize> = gaps[..take].iter().map(|g| g.1).collect();
        let results: Vec<(usize, Solved<P::Payload>)> = tasks
            .par_iter()
            .map(|&i| {
                let (a, b) = (&norms[i - 1], &norms[i]);
                let z: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
                let d = normal(a, b);
                let starts: Vec<&Point<P::Payload>> = vec![&front[i - 1], &front[i]];
                let warm: Vec<Option<&sqp::Warm>> =
                    starts.iter().map(|p| warm_of(&warms, p)).collect();
                let splits = |r: &Solved<P::Payload>| {
                    r.best.as_ref().is_some_and(|p| {
                        let f = scale.norm(&p.objectives);
                        !norms.iter().any(|g| same(g, &f) || dominates_norm(g, &f))
                    })
                };
                // The predictor: the design halfway between the neighbours
                // (the secant along the front), solved from a neighbour's
                // quasi-Newton matrix; the neighbours themselves only when
                // it does not split the gap.
                let mid: Vec<f64> = front[i - 1]
                    .x
                    .iter()
                    .zip(&front[i].x)
                    .map(|(p, q)| 0.5 * (p + q))
                    .collect();
                let predicted = space.evaluate(&mid).ok();
                let mut r = match &predicted {
                    Some(m) => solve_warm(
                        space,
                        scale,
                        z.clone(),
                        d.clone(),
                        &[m],
                        &[warm[0].or(warm[1])],
                        &settings.sqp,
                        observer,
                    ),
                    None => Solved {
                        best: None,
                        warm: None,
                        counts: RefinementCounts::default(),
                    },
                };
                if !splits(&r) {
                    let again = solve_warm(
                        space,
                        scale,
                        z.clone(),
                        d.clone(),
                        &starts,
                        &warm,
                        &settings.sqp,
                        observer,
                    );
                    let mut counts = r.counts;
                    add(&mut counts, again.counts);
                    r = Solved { counts, ..again };
                }
                if !splits(&r) {
                    // Nothing between the neighbours from them: try each
                    // objective alone with the other held to the gap's
                    // middle, from the neighbour that satisfies it
                    // (ε-constraints, cheap from a neighbour: a branch that
                    // leaves a neighbour flat lies above the gap's chord,
                    // out of its normal's reach), then the samples best for
                    // this subproblem (another basin or branch), then the
                    // design halfway between the neighbours aimed at a third
                    // and two thirds of the gap, then the ε-constraints from
                    // the neighbours with a variable moved off its bound,
                    // before calling the gap a discontinuity.
                    let mut retry = |z: Vec<f64>, d: Vec<f64>, starts: Vec<&Point<P::Payload>>| {
                        let again = solve_at(space, scale, z, d, &starts, &settings.sqp, observer);
                        add(&mut r.counts, again.counts);
                        if splits(&again) {
                            r.best = again.best;
                            r.warm = again.warm;
                            true
                        } else {
                            false
                        }
                    };
                    let mut split = retry(z.clone(), vec![0.0, 1.0], vec![&front[i - 1]])
                        || retry(z.clone(), vec![1.0, 0.0], vec![&front[i]]);
                    if !split {
                        let more = sample_starts(pool, scale, &z, &d, settings.starts);
                        split = retry(z.clone(), d.clone(), more);
                    }
                    if !split && let Some(m) = &predicted {
                        for f in [1.0 / 3.0, 2.0 / 3.0] {
                            let zf: Vec<f64> =
                                a.iter().zip(b).map(|(x, y)| x + f * (y - x)).collect();
                            if retry(zf, d.clone(), vec![m, &front[i - 1], &front[i]]) {
                                split = true;
                                break;
                            }
                        }
                    }
                    if !split {
                        // The same from each neighbour with one variable on
                        // a bound moved off it: the branch on which that
                        // bound stops being active.
                        for (dir, p) in
                            [(vec![0.0, 1.0], &front[i - 1]), (vec![1.0, 0.0], &front[i])]
                        {
                            let off = off_bounds(space, p);
                            if retry(z.clone(), dir, off.iter().collect()) {
                                break;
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
                Some(p) => {
                    if let Some(w) = r.warm {
                        warms.push((p.x.clone(), w));
                    }
                    all.push(p)
                }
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
            achieved = achieved.max(chebyshev(&norms[i - 1], &norms[i]));
        }
    }
    (
        front,
        Spacing {
            target: spacing,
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
#[allow(clippy::too_many_arguments)]
pub(super) fn chord_pass<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    all: &mut Vec<Point<P::Payload>>,
    front: &mut Vec<Point<P::Payload>>,
    warms: &mut Warms,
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
            let starts = [&front[i - 1], &front[i + 1], &front[i]];
            let warm: Vec<Option<&sqp::Warm>> = starts.iter().map(|p| warm_of(warms, p)).collect();
            solve_warm(
                space,
                scale,
                z,
                normal(a, b),
                &starts,
                &warm,
                &settings.sqp,
                observer,
            )
        })
        .collect();
    for r in results {
        add(counts, r.counts);
        if let (Some(p), Some(w)) = (&r.best, r.warm) {
            warms.push((p.x.clone(), w));
        }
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

/// Front points solved again at stride [`SAMPLED_STRIDE`]: each along
/// its neighbours' normal from the samples best for that ray (not from
/// its neighbours). A solution that dominates the point means the front
/// there follows a dominated local branch; true when one was found.
#[allow(clippy::too_many_arguments)]
pub(super) fn sampled_pass<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    all: &mut Vec<Point<P::Payload>>,
    front: &mut Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> bool {
    let norms: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
    let picks: Vec<usize> = (1..front.len().saturating_sub(1))
        .step_by(SAMPLED_STRIDE)
        .collect();
    let results: Vec<(usize, Solved<P::Payload>)> = picks
        .par_iter()
        .map(|&i| {
            let (a, b) = (&norms[i - 1], &norms[i + 1]);
            let d = normal(a, b);
            let z = norms[i].clone();
            let starts = sample_starts(pool, scale, &z, &d, settings.starts);
            (
                i,
                solve_at(space, scale, z, d, &starts, &settings.sqp, observer),
            )
        })
        .collect();
    let mut changed = false;
    for (i, r) in results {
        add(counts, r.counts);
        if let Some(p) = r.best
            && dominates_norm(&scale.norm(&p.objectives), &norms[i])
        {
            all.push(p);
            changed = true;
        }
    }
    if changed {
        *front = nondominated(all, scale);
    }
    changed
}

/// Every this many front points is solved again from the samples.
const SAMPLED_STRIDE: usize = 16;

/// The unit normal of the segment between normalised neighbours `a` and
/// `b`, pointing away from the ideal point.
fn normal(a: &[f64], b: &[f64]) -> Vec<f64> {
    let (d0, d1) = ((a[1] - b[1]).abs(), (b[0] - a[0]).abs());
    let norm = (d0 * d0 + d1 * d1).sqrt().max(1e-300);
    vec![d0 / norm, d1 / norm]
}

/// The SQP state at points found, by their variables.
pub(super) type Warms = Vec<(Vec<f64>, sqp::Warm)>;

/// The SQP state at `p`, when a subproblem found it.
fn warm_of<'a, T>(warms: &'a Warms, p: &Point<T>) -> Option<&'a sqp::Warm> {
    warms.iter().rev().find(|(x, _)| *x == p.x).map(|(_, w)| w)
}

/// Steps a variable on a bound takes off it, in scaled units.
const OFF_BOUND: f64 = 0.05;

/// `p` with each variable that lies on a bound moved [`OFF_BOUND`] inside,
/// one at a time, evaluated (those the problem refuses left out).
fn off_bounds<P: Problem>(space: &Space<P>, p: &Point<P::Payload>) -> Vec<Point<P::Payload>> {
    let xs: Vec<Vec<f64>> = (0..p.x.len())
        .filter_map(|k| {
            let v = p.x[k];
            let moved = if v <= 1e-6 {
                OFF_BOUND
            } else if v >= 1.0 - 1e-6 {
                1.0 - OFF_BOUND
            } else {
                return None;
            };
            let mut x = p.x.clone();
            x[k] = moved;
            Some(x)
        })
        .collect();
    xs.iter().filter_map(|x| space.evaluate(x).ok()).collect()
}

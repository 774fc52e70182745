//! The passes of a bisection that is over: chord passes, then once the
//! sampled pass.

use super::*;

/// The passes a bisection that is over gets ([`chord_pass`], [`sampled_pass`]).
pub(super) enum Pass {
    Chord,
    Sampled,
}

/// How many chord passes ran since the front last changed, and whether the
/// sampled pass has run (it runs once).
#[derive(Default)]
pub(super) struct Passes {
    chords: usize,
    sampled: bool,
}

impl Passes {
    /// A bisection is over: a chord pass (at most [`CHORD_PASSES`] in a
    /// row), or when none changes the front, once, the sampled pass (which
    /// starts the chord passes afresh). True when `run` changed the front
    /// (its gaps are then refined again).
    pub(super) fn again(&mut self, mut run: impl FnMut(Pass) -> bool) -> bool {
        self.chords += 1;
        if self.chords <= CHORD_PASSES && run(Pass::Chord) {
            return true;
        }
        // Once: front points solved again from the samples, where a
        // dominated local branch shows.
        if !self.sampled {
            self.sampled = true;
            if run(Pass::Sampled) {
                self.chords = 0;
                return true;
            }
        }
        false
    }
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
pub(super) const SAMPLED_STRIDE: usize = 16;

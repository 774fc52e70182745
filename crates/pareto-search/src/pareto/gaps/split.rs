//! One gap's subproblem and its fallbacks, and what a batch of them found.

use super::*;

/// What a bisection has found: the points, the SQP state at them, the
/// gaps known to be discontinuities.
pub(super) struct Found<'a, T> {
    pub(super) all: &'a mut Vec<Point<T>>,
    pub(super) warms: &'a mut Warms,
    pub(super) discontinuous: &'a mut Discontinuous,
}

impl<T> Found<'_, T> {
    /// Keeps each gap's point that splits it (with its SQP state), and
    /// marks a gap whose subproblem found none a discontinuity.
    pub(super) fn record(
        self,
        results: Vec<(usize, Solved<T>)>,
        norms: &[Vec<f64>],
        scale: &Scale,
        counts: &mut RefinementCounts,
    ) {
        for (i, r) in results {
            add(counts, r.counts);
            match r.best.filter(|p| is_new(norms, scale, p)) {
                Some(p) => {
                    if let Some(w) = r.warm {
                        self.warms.push((p.x.clone(), w));
                    }
                    self.all.push(p)
                }
                None => self
                    .discontinuous
                    .push((norms[i - 1].clone(), norms[i].clone())),
            }
        }
    }
}

/// What a gap's subproblem needs: the front it lies in and the starts.
pub(super) struct Gap<'a, 'p, P: Problem> {
    pub(super) space: &'a Space<'p, P>,
    pub(super) scale: &'a Scale,
    pub(super) front: &'a [Point<P::Payload>],
    /// The front's objectives, normalised.
    pub(super) norms: &'a [Vec<f64>],
    pub(super) warms: &'a Warms,
    pub(super) pool: &'a [&'a Point<P::Payload>],
    pub(super) settings: &'a Settings,
    pub(super) observer: &'a dyn Observer,
}

impl<P: Problem> Gap<'_, '_, P> {
    /// The subproblems of `gaps` (width, index), in parallel, by index.
    pub(super) fn split_all(&self, gaps: &[(f64, usize)]) -> Vec<(usize, Solved<P::Payload>)> {
        gaps.par_iter()
            .map(|&(_, i)| {
                let r = self.split(i);
                self.observer.advance(1);
                (i, r)
            })
            .collect()
    }

    /// True when `r` found a point that splits the gap.
    pub(super) fn splits(&self, r: &Solved<P::Payload>) -> bool {
        r.best
            .as_ref()
            .is_some_and(|p| is_new(self.norms, self.scale, p))
    }

    /// The subproblem of gap `i` (z its middle, d its normal): from the
    /// predictor, then from the neighbours, then the rescues.
    pub(super) fn split(&self, i: usize) -> Solved<P::Payload> {
        let (space, scale, front) = (self.space, self.scale, self.front);
        let (a, b) = (&self.norms[i - 1], &self.norms[i]);
        let z: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
        let d = normal(a, b);
        let starts: Vec<&Point<P::Payload>> = vec![&front[i - 1], &front[i]];
        let warm: Vec<Option<&sqp::Warm>> = starts.iter().map(|p| warm_of(self.warms, p)).collect();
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
        let sqp = &self.settings.sqp;
        let mut r = match &predicted {
            Some(m) => solve_warm(
                space,
                scale,
                z.clone(),
                d.clone(),
                &[m],
                &[warm[0].or(warm[1])],
                sqp,
                self.observer,
            ),
            None => Solved {
                best: None,
                warm: None,
                counts: RefinementCounts::default(),
            },
        };
        if !self.splits(&r) {
            let again = solve_warm(
                space,
                scale,
                z.clone(),
                d.clone(),
                &starts,
                &warm,
                sqp,
                self.observer,
            );
            let mut counts = r.counts;
            add(&mut counts, again.counts);
            r = Solved { counts, ..again };
        }
        if !self.splits(&r) {
            self.rescue(i, &z, &d, predicted.as_ref(), &mut r);
        }
        r
    }

    /// Nothing between the neighbours from them: try each objective alone
    /// with the other held to the gap's middle, from the neighbour that
    /// satisfies it (ε-constraints, cheap from a neighbour: a branch that
    /// leaves a neighbour flat lies above the gap's chord, out of its
    /// normal's reach), then the samples best for this subproblem (another
    /// basin or branch), then the design halfway between the neighbours
    /// aimed at a third and two thirds of the gap, then the ε-constraints
    /// from the neighbours with a variable moved off its bound, then from
    /// the nearest front point on each side on other bounds than its
    /// neighbour (another branch), before calling the gap a discontinuity.
    /// The first that splits it goes into `r`; every attempt's work is
    /// counted there.
    fn rescue(
        &self,
        i: usize,
        z: &[f64],
        d: &[f64],
        predicted: Option<&Point<P::Payload>>,
        r: &mut Solved<P::Payload>,
    ) {
        let front = self.front;
        let (a, b) = (&self.norms[i - 1], &self.norms[i]);
        let mut retry = |z: Vec<f64>, d: Vec<f64>, starts: Vec<&Point<P::Payload>>| {
            let again = solve_at(
                self.space,
                self.scale,
                z,
                d,
                &starts,
                &self.settings.sqp,
                self.observer,
            );
            add(&mut r.counts, again.counts);
            if self.splits(&again) {
                r.best = again.best;
                r.warm = again.warm;
                true
            } else {
                false
            }
        };
        let mut split = retry(z.to_vec(), vec![0.0, 1.0], vec![&front[i - 1]])
            || retry(z.to_vec(), vec![1.0, 0.0], vec![&front[i]]);
        if !split {
            let more = sample_starts(self.pool, self.scale, z, d, self.settings.starts);
            split = retry(z.to_vec(), d.to_vec(), more);
        }
        if !split && let Some(m) = predicted {
            for f in [1.0 / 3.0, 2.0 / 3.0] {
                let zf: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + f * (y - x)).collect();
                if retry(zf, d.to_vec(), vec![m, &front[i - 1], &front[i]]) {
                    split = true;
                    break;
                }
            }
        }
        if !split {
            // The same from each neighbour with one variable on a bound
            // moved off it: the branch on which that bound stops being
            // active.
            for (dir, p) in [(vec![0.0, 1.0], &front[i - 1]), (vec![1.0, 0.0], &front[i])] {
                let off = off_bounds(self.space, p);
                if retry(z.to_vec(), dir, off.iter().collect()) {
                    split = true;
                    break;
                }
            }
        }
        if !split {
            // The same from the nearest front point on each side whose
            // bounds are active otherwise than its neighbour's: the
            // neighbour may end a local branch (a variable on one bound)
            // beside the branch that goes on (the same variable on the
            // other), as `paper-method.json`'s seed 2 did at 3575 W.
            let left = front[..i - 1].iter().rev();
            let right = front[i + 1..].iter();
            let others = [
                (vec![0.0, 1.0], other_branch(&front[i - 1], left)),
                (vec![1.0, 0.0], other_branch(&front[i], right)),
            ];
            for (dir, p) in others {
                if let Some(p) = p
                    && retry(z.to_vec(), dir, vec![p])
                {
                    break;
                }
            }
        }
    }
}

/// Which bound each scaled variable of `x` lies on ([`bound_of`], as
/// [`off_bounds`] reads them).
fn active_bounds(x: &[f64]) -> Vec<i8> {
    x.iter().map(|&v| bound_of(v)).collect()
}

/// The first of `side` (front points in order away from `neighbour`) whose
/// bounds are active otherwise than `neighbour`'s.
fn other_branch<'a, T: 'a>(
    neighbour: &Point<T>,
    mut side: impl Iterator<Item = &'a Point<T>>,
) -> Option<&'a Point<T>> {
    let bounds = active_bounds(&neighbour.x);
    side.find(|p| active_bounds(&p.x) != bounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: Vec<f64>) -> Point<()> {
        Point {
            x,
            objectives: Vec::new(),
            constraints: Vec::new(),
            payload: (),
        }
    }

    #[test]
    fn the_other_branch_is_the_nearest_point_on_other_bounds() {
        // The neighbour has its second variable on the upper bound; the
        // next point too (the same local branch); the one after has it on
        // the lower bound (the branch beside it), and so has the last.
        let neighbour = at(vec![1.0, 1.0, 0.3]);
        let side = [
            at(vec![1.0, 1.0 - 1e-7, 0.31]),
            at(vec![1.0, 0.0, 0.32]),
            at(vec![1.0, 0.0, 0.33]),
        ];
        let found = other_branch(&neighbour, side.iter()).map(|p| p.x.clone());
        assert_eq!(found, Some(vec![1.0, 0.0, 0.32]));
        // A variable leaving its bound is another branch too.
        assert_eq!(
            other_branch(&neighbour, [at(vec![0.5, 1.0, 0.3])].iter()).map(|p| p.x[0]),
            Some(0.5)
        );
        // None when every point is on the neighbour's bounds.
        assert!(other_branch(&neighbour, side[..1].iter()).is_none());
        assert_eq!(active_bounds(&[0.0, 1e-7, 0.5, 1.0]), vec![-1, -1, 0, 1]);
    }
}

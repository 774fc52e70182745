//! What a k-objective refinement reached: its front, its spacing and
//! discontinuities, and the warnings they call for.

use super::*;

impl<P: Problem> Refinement<'_, '_, P> {
    /// The front, the spacing reached and the warnings (after `warnings`,
    /// the box's).
    pub(super) fn outcome(
        &self,
        found: &[&Point<P::Payload>],
        mut warnings: Vec<String>,
    ) -> Outcome<P::Payload> {
        let front = self.front(found);
        let (achieved, jumps) = self.reached();
        let threshold = self.threshold;
        let surface = &self.surface;
        let discontinuities: Vec<[f64; 2]> = jumps
            .iter()
            .map(|(_, a, b)| [surface[*a].objectives[0], surface[*b].objectives[0]])
            .collect();
        let stopped = match self.stopped {
            Some(s) => s,
            // Wider edges left unsplit: the budget ran out before them.
            None if self.budget_hit || achieved > threshold => Reason::SubproblemBudget,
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
                points_target: self.settings.points,
                discontinuities,
                stopped,
            },
            warnings,
        }
    }

    /// The front: the surface and any known point that dominates one of it.
    fn front(&self, found: &[&Point<P::Payload>]) -> Vec<Point<P::Payload>> {
        let scale = &self.scale;
        let surface_norms: Vec<Vec<f64>> = self
            .surface
            .iter()
            .filter(|c| c.feasible())
            .map(|c| scale.norm(&c.objectives))
            .collect();
        let mut candidates = self.surface.clone();
        for q in found {
            let f = scale.norm(&q.objectives);
            if surface_norms.iter().any(|c| dominates_norm(&f, c)) {
                candidates.push((*q).clone());
            }
        }
        nondominated(&candidates, scale)
    }

    /// The spacing reached: the widest leaf edge that is not a jump; the
    /// leaf edges still wider are discontinuities (the finest lattice could
    /// not split them, or their split found nothing), widest first
    /// (distance, surface indices of the ends).
    fn reached(&self) -> (f64, Vec<(f64, usize, usize)>) {
        let lattice = &self.lattice;
        let norms: Vec<Vec<f64>> = self
            .surface
            .iter()
            .map(|p| self.scale.norm(&p.objectives))
            .collect();
        let mut achieved: f64 = 0.0;
        let mut jumps: Vec<(f64, usize, usize)> = Vec::new();
        for level in 0..=LEVELS {
            let step = self.fine >> level;
            for (a, b, ia, ib) in edges(lattice, step, self.k) {
                let m: Node = a.iter().zip(&b).map(|(x, y)| (x + y) / 2).collect();
                let split = step > 1 && matches!(lattice.nodes.get(&m), Some(Some(_)));
                if split {
                    continue;
                }
                let dist = chebyshev(&norms[ia], &norms[ib]);
                let jump = lattice.jumps.contains(&(a.clone(), b.clone()));
                if jump || (dist > self.threshold && (step == 1 || lattice.nodes.contains_key(&m)))
                {
                    jumps.push((dist, ia, ib));
                } else {
                    achieved = achieved.max(dist);
                }
            }
        }
        jumps.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
        (achieved, jumps)
    }
}

//! The stages of a k-objective refinement: the lattice (solved again while
//! its box moves), the patches of the sample it missed, the holes split on
//! finer lattices.

use super::*;

/// A hole: an edge's distance, its midpoint, its ends' surface indices,
/// the edge.
type Hole = (f64, Node, usize, usize, Edge);

impl<P: Problem> Refinement<'_, '_, P> {
    /// Solves the lattice, then again in the box of what it found while
    /// that box moves by more than [`MOVED`] (at most [`PASSES`] passes).
    pub(super) fn lattice_passes(&mut self, counts: &mut RefinementCounts) {
        let rows = das_dennis(self.h as u32, self.k);
        for pass in 0..PASSES {
            self.lattice.nodes.clear();
            self.lattice.jumps.clear();
            self.solve_rows(&rows, counts);
            if self.stopped.is_some() || pass + 1 == PASSES {
                break;
            }
            // The box of what the lattice found: solve again if it moved.
            let Some((moved, scale)) = self.solved_box() else {
                break;
            };
            if moved <= MOVED || self.solved + rows.len() > self.budget {
                break;
            }
            self.scale = scale;
        }
    }

    /// Solves the lattice `rows` (compositions of H), a batch per value of
    /// the first part.
    fn solve_rows(&mut self, rows: &[Vec<u32>], counts: &mut RefinementCounts) {
        let fine = self.fine;
        let mut start = 0;
        while start < rows.len() {
            if self.must_stop() {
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
                self.space,
                &self.scale,
                &refs,
                self.res,
                &self.lattice,
                &self.surface,
                self.pool,
                self.settings,
                self.observer,
            );
            self.solved += refs.len();
            insert(&mut self.lattice, &mut self.surface, refs, results, counts);
        }
    }

    /// The box of the surface's front and how far it moved from the current
    /// one (the largest shift of an ideal or nadir value, in ranges);
    /// `None` when the surface has no front.
    fn solved_box(&self) -> Option<(f64, Scale)> {
        let scale = &self.scale;
        let front_now = nondominated(&self.surface, scale);
        if front_now.is_empty() {
            return None;
        }
        let mut moved: f64 = 0.0;
        let mut ideal = scale.ideal.clone();
        let mut range = scale.range.clone();
        for j in 0..self.k {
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
        Some((moved, Scale { ideal, range }))
    }

    /// Patches: clusters of non-dominated samples the front neither
    /// dominates nor comes near, a subproblem each ([`PATCH_ROUNDS`]
    /// rounds of at most [`PATCHES`]).
    pub(super) fn patches(
        &mut self,
        sampled_front: &[Point<P::Payload>],
        counts: &mut RefinementCounts,
    ) {
        for _ in 0..PATCH_ROUNDS {
            if self.stopped.is_some() || self.must_stop() {
                break;
            }
            let seeds = self.seeds(sampled_front);
            if seeds.is_empty() {
                break;
            }
            let (scale, pool, settings, observer) =
                (&self.scale, self.pool, self.settings, self.observer);
            let k = self.k;
            let space = self.space;
            let results: Vec<Solved<P::Payload>> = seeds
                .par_iter()
                .map(|(i, f)| {
                    // The ray from the ideal point through the sample.
                    let w: Vec<f64> = f.iter().map(|v| v.max(0.0) + LIFT).collect();
                    let n = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                    let d: Vec<f64> = w.iter().map(|v| v / n).collect();
                    let z = vec![0.0; k];
                    let mut starts: Vec<&Point<P::Payload>> = vec![&sampled_front[*i]];
                    push_new(&mut starts, pool.for_ray(scale, &z, &d, settings.starts));
                    let r = solve_augmented(
                        space,
                        scale,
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
            self.solved += seeds.len();
            let before = self.surface.len();
            for r in results {
                add(counts, r.counts);
                self.surface.extend(r.best);
            }
            if self.surface.len() == before {
                break;
            }
        }
    }

    /// The sampled front's points no surface point dominates or comes
    /// within the spacing of, least Σ f̂ first, each more than twice the
    /// spacing from the seeds before it (index, normalised objectives).
    fn seeds(&self, sampled_front: &[Point<P::Payload>]) -> Vec<(usize, Vec<f64>)> {
        let (scale, threshold) = (&self.scale, self.threshold);
        let norms: Vec<Vec<f64>> = self
            .surface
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
            if seeds.len() >= PATCHES || self.solved + seeds.len() >= self.budget {
                break;
            }
            if seeds
                .iter()
                .all(|(_, g)| chebyshev(g, &f) > 2.0 * threshold)
            {
                seeds.push((i, f));
            }
        }
        seeds
    }

    /// Holes: every edge whose solutions lie further apart than the
    /// spacing is split, level by level ([`LEVELS`]), widest first, in
    /// batches of [`BATCH`]; a split that finds nothing marks a jump.
    pub(super) fn holes(&mut self, counts: &mut RefinementCounts) {
        for level in 0..LEVELS {
            if self.stopped.is_some() {
                break;
            }
            let candidates = self.hole_candidates(self.fine >> level);
            for chunk in candidates.chunks(BATCH) {
                if self.must_stop() {
                    break;
                }
                if self.solved >= self.budget {
                    self.budget_hit = true;
                    break;
                }
                let take = chunk.len().min(self.budget - self.solved);
                let chunk = &chunk[..take];
                let results = self.split_holes(chunk);
                self.solved += chunk.len();
                for ((_, m, _, _, edge), r) in chunk.iter().zip(results) {
                    add(counts, r.counts);
                    match r.best {
                        Some(p) => {
                            self.lattice
                                .nodes
                                .insert(m.clone(), Some(self.surface.len()));
                            self.surface.push(p);
                        }
                        None => {
                            // Nothing feasible on the ray between: a jump.
                            self.lattice.nodes.insert(m.clone(), None);
                            self.lattice.jumps.insert(edge.clone());
                        }
                    }
                }
                if take < BATCH.min(candidates.len()) && self.solved >= self.budget {
                    self.budget_hit = true;
                    break;
                }
            }
        }
    }

    /// The edges at `step` wider than the spacing whose midpoint is not
    /// solved yet and that are not jumps, widest first, one per midpoint.
    fn hole_candidates(&self, step: u32) -> Vec<Hole> {
        let norms: Vec<Vec<f64>> = self
            .surface
            .iter()
            .map(|p| self.scale.norm(&p.objectives))
            .collect();
        let mut candidates: Vec<Hole> = Vec::new();
        for (a, b, ia, ib) in edges(&self.lattice, step, self.k) {
            let dist = chebyshev(&norms[ia], &norms[ib]);
            let m: Node = a.iter().zip(&b).map(|(x, y)| (x + y) / 2).collect();
            if dist > self.threshold
                && !self.lattice.nodes.contains_key(&m)
                && !self.lattice.jumps.contains(&(a.clone(), b.clone()))
            {
                candidates.push((dist, m, ia, ib, (a, b)));
            }
        }
        candidates.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        candidates.dedup_by(|x, y| x.1 == y.1);
        candidates
    }

    /// The subproblems of the holes' midpoints, in parallel, each from its
    /// edge's two solutions.
    fn split_holes(&self, chunk: &[Hole]) -> Vec<Solved<P::Payload>> {
        let (space, scale, surface) = (self.space, &self.scale, &self.surface);
        let (pool, settings, observer, res) = (self.pool, self.settings, self.observer, self.res);
        chunk
            .par_iter()
            .map(|(_, m, ia, ib, _)| {
                let (z, d) = ray(m, res);
                let r = solve_from(
                    space,
                    scale,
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
            .collect()
    }
}

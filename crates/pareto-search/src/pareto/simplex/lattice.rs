//! The reference lattice: Das–Dennis compositions of the finest resolution,
//! the lattice solved so far, its edges, and each point's ray.

use super::*;

/// A lattice point: its integer composition of the finest resolution.
pub(super) type Node = Vec<u32>;

/// An edge of the lattice, its ends in order.
pub(super) type Edge = (Node, Node);

/// The lattice solved so far: each reference point's solution (an index
/// into the surface), `None` where its subproblem found no feasible point.
pub(super) struct Lattice {
    pub(super) nodes: BTreeMap<Node, Option<usize>>,
    /// Edges known to be discontinuities of the front.
    pub(super) jumps: BTreeSet<Edge>,
}

/// Das–Dennis compositions of `h` into `k` parts, the first part
/// ascending, then the next (the order the rows are solved in).
pub(super) fn das_dennis(h: u32, k: usize) -> Vec<Vec<u32>> {
    fn fill(left: u32, rest: usize, prefix: &mut Vec<u32>, out: &mut Vec<Vec<u32>>) {
        if rest == 1 {
            prefix.push(left);
            out.push(prefix.clone());
            prefix.pop();
            return;
        }
        for c in 0..=left {
            prefix.push(c);
            fill(left - c, rest - 1, prefix, out);
            prefix.pop();
        }
    }
    let mut out = Vec::new();
    fill(h, k, &mut Vec::with_capacity(k), &mut out);
    out
}

/// Lattice points C(h + k − 1, k − 1).
fn lattice_size(h: usize, k: usize) -> usize {
    (1..k).fold(1usize, |acc, i| acc.saturating_mul(h + i) / i)
}

/// The smallest division count whose lattice has at least `points` points.
pub(in crate::pareto) fn divisions(points: usize, k: usize) -> usize {
    let mut h = 1;
    while lattice_size(h, k) < points {
        h += 1;
    }
    h
}

/// Every edge at `step` of the solved lattice: both ends solved, their
/// surface indices.
pub(super) fn edges(lattice: &Lattice, step: u32, k: usize) -> Vec<(Node, Node, usize, usize)> {
    let mut out = Vec::new();
    for (a, ia) in &lattice.nodes {
        let Some(ia) = *ia else { continue };
        if a.iter().any(|c| c % step != 0) {
            continue;
        }
        for i in 0..k {
            for j in 0..k {
                if i == j || a[j] < step {
                    continue;
                }
                let mut b = a.clone();
                b[i] += step;
                b[j] -= step;
                if b <= *a {
                    continue;
                }
                if let Some(Some(ib)) = lattice.nodes.get(&b) {
                    out.push((a.clone(), b, ia, *ib));
                }
            }
        }
    }
    out
}

/// Records a batch of solved reference points.
pub(super) fn insert<T>(
    lattice: &mut Lattice,
    surface: &mut Vec<Point<T>>,
    refs: Vec<Node>,
    results: Vec<Solved<T>>,
    counts: &mut RefinementCounts,
) {
    for (r, s) in refs.into_iter().zip(results) {
        add(counts, s.counts);
        let slot = s.best.map(|p| {
            surface.push(p);
            surface.len() - 1
        });
        lattice.nodes.insert(r, slot);
    }
}

/// Lifts a direction's components off 0 by this much (before
/// normalising): a ray with dⱼ = 0 would pin fⱼ to its ideal value, a thin
/// set the SQP reaches only approximately.
pub(super) const LIFT: f64 = 0.01;

/// The subproblem of lattice point `r` (a composition of `res`): from the
/// ideal point (ẑ = 0) along the weight vector w = r/res, lifted by
/// [`LIFT`] and normalised (Chebyshev decomposition: on a sphere-like
/// front the solutions are the normalised weights, so an even lattice
/// gives an even front, its boundary included).
pub(super) fn ray(r: &[u32], res: f64) -> (Vec<f64>, Vec<f64>) {
    let w: Vec<f64> = r.iter().map(|&c| c as f64 / res + LIFT).collect();
    let n = w.iter().map(|v| v * v).sum::<f64>().sqrt();
    (vec![0.0; r.len()], w.iter().map(|v| v / n).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn das_dennis_counts_and_sums() {
        for (h, k, n) in [(13, 3, 105), (1, 3, 3), (6, 4, 84), (3, 5, 35)] {
            let l = das_dennis(h, k);
            assert_eq!(l.len(), n, "h {h} k {k}");
            assert_eq!(lattice_size(h as usize, k), n);
            assert!(l.iter().all(|r| r.len() == k && r.iter().sum::<u32>() == h));
            let mut sorted = l.clone();
            sorted.dedup();
            assert_eq!(sorted.len(), n);
        }
        assert_eq!(divisions(100, 3), 13);
        assert_eq!(divisions(91, 3), 12);
        assert_eq!(divisions(100, 4), 7);
    }
}

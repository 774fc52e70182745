//! Non-dominated sorting, front merging and exact hypervolume (any number
//! of objectives; O(n log n) up to three).

use super::Point;
use std::collections::BTreeMap;

/// True when `a` dominates `b` (minimisation): no worse in every objective,
/// better in one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Relative tolerance under which two objective values count as equal when
/// building a front: ε-constrained optima sit on their levels up to the
/// solver's tolerance, and a point 1e-10 better in one objective but worse in
/// another is not a distinct trade-off.
pub const TIE: f64 = 1e-8;

/// `a` dominates `b` up to [`TIE`]: no worse than `b` (within the tie) in
/// every objective, and better by more than the tie in one.
pub fn dominates_with_ties(a: &[f64], b: &[f64]) -> bool {
    let tie = |x: f64, y: f64| TIE * x.abs().max(y.abs());
    a.iter().zip(b).all(|(x, y)| *x <= y + tie(*x, *y))
        && a.iter().zip(b).any(|(x, y)| *x < y - tie(*x, *y))
}

/// The feasible non-dominated points, sorted by the first objective, with
/// duplicates (objectives equal to [`TIE`] relative) removed. Ties keep the
/// earlier point, so the result depends only on the input order.
pub fn front<T: Clone>(points: &[Point<T>]) -> Vec<Point<T>> {
    let feasible: Vec<&Point<T>> = points.iter().filter(|p| p.feasible()).collect();
    let mut out: Vec<Point<T>> = Vec::new();
    for (i, p) in feasible.iter().enumerate() {
        let dominated = feasible
            .iter()
            .enumerate()
            .any(|(j, q)| j != i && dominates_with_ties(&q.objectives, &p.objectives));
        let duplicate = out.iter().any(|q| {
            q.objectives
                .iter()
                .zip(&p.objectives)
                .all(|(a, b)| (a - b).abs() <= TIE * a.abs().max(b.abs()))
        });
        if !dominated && !duplicate {
            out.push((*p).clone());
        }
    }
    out.sort_by(|a, b| lexicographic(&a.objectives, &b.objectives));
    out
}

/// Indices of the vectors no other vector dominates (exact [`dominates`]),
/// an exact duplicate of an earlier one dropped, in [`lexicographic`] order.
/// Exact, so that the front of a union is the front of its parts' fronts:
/// pieces of a sample explored apart merge to the whole sample's front.
pub fn nondominated_exact(objectives: &[&[f64]]) -> Vec<usize> {
    let mut keep: Vec<usize> = (0..objectives.len())
        .filter(|&i| {
            !objectives
                .iter()
                .enumerate()
                .any(|(j, q)| dominates(q, objectives[i]) || (j < i && *q == objectives[i]))
        })
        .collect();
    keep.sort_by(|&a, &b| lexicographic(objectives[a], objectives[b]));
    keep
}

/// Objective vectors ordered by the first objective, then the next (total
/// order on floats).
pub fn lexicographic(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or(std::cmp::Ordering::Equal)
}

/// Exact hypervolume dominated by `points` and bounded by `reference`
/// (minimisation), for any number of objectives. Points not strictly better
/// than the reference in every objective add nothing.
///
/// - 1 and 2 objectives: a sort and a sweep, O(n log n);
/// - 3 objectives: a sweep along the third objective keeping the 2-D
///   staircase of the points so far in a [`BTreeMap`], each point adding the
///   area it newly dominates (Beume, Fonseca, López-Ibáñez, Paquete &
///   Vahrenhold, "On the complexity of computing the hypervolume indicator",
///   IEEE TEVC 13(5), 2009): O(n log n), 100 000 points in a few tens of
///   milliseconds;
/// - k ≥ 4 objectives: slicing along the last objective (HSO, While, Hingston,
///   Barone & Huband, IEEE TEVC 10(1), 2006) down to the 3-D sweep:
///   O(n^(k−2) log n), about 0.1 s for 2 000 points in 4-D, hopeless
///   beyond a few hundred points in 6-D.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let inside: Vec<Vec<f64>> = points
        .iter()
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .cloned()
        .collect();
    match reference.len() {
        1 => inside
            .iter()
            .map(|p| reference[0] - p[0])
            .fold(0.0, f64::max),
        2 => hv2(&inside, reference),
        3 => hv3(&inside, reference),
        0 => f64::NAN,
        _ => hv_slices(&inside, reference),
    }
}

/// A float key ordered by [`f64::total_cmp`] (no NaN reaches it; −0 is
/// folded into +0 by the caller).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key(f64);

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The 3-D sweep: points sorted by f3; the staircase maps f1 to f2 of the
/// 2-D non-dominated points seen so far (f2 decreasing as f1 increases),
/// its area kept up to date by adding what each new point dominates beyond
/// it; every slab between consecutive f3 values adds area × thickness.
fn hv3(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let mut sorted: Vec<[f64; 3]> = points
        .iter()
        .map(|p| [p[0] + 0.0, p[1] + 0.0, p[2]])
        .collect();
    sorted.sort_by(|a, b| {
        a[2].total_cmp(&b[2])
            .then(a[0].total_cmp(&b[0]))
            .then(a[1].total_cmp(&b[1]))
    });
    let (r1, r2) = (reference[0], reference[1]);
    let mut stair: BTreeMap<Key, f64> = BTreeMap::new();
    let mut area = 0.0;
    let mut volume = 0.0;
    for (i, p) in sorted.iter().enumerate() {
        let (x, y) = (p[0], p[1]);
        // The height of the staircase at x (r2 when nothing lies left of x).
        let mut height = stair.range(..=Key(x)).next_back().map_or(r2, |(_, &h)| h);
        if height > y {
            let mut at = x;
            let mut added = 0.0;
            let mut dominated = Vec::new();
            let mut closed = false;
            for (&Key(sx), &sy) in stair.range(Key(x)..) {
                added += (sx - at) * (height - y);
                if sy < y {
                    closed = true;
                    break;
                }
                dominated.push(Key(sx));
                at = sx;
                height = sy;
            }
            if !closed {
                added += (r1 - at) * (height - y);
            }
            for k in dominated {
                stair.remove(&k);
            }
            stair.insert(Key(x), y);
            area += added;
        }
        let next = sorted.get(i + 1).map_or(reference[2], |q| q[2]);
        volume += area * (next - p[2]);
    }
    volume
}

/// Slices along the last objective: each point opens a slab from its value
/// up to the next point's, covering the (k−1)-D hypervolume of all points so
/// far (HSO), down to the 3-D sweep.
fn hv_slices(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let k = reference.len();
    if k == 3 {
        return hv3(points, reference);
    }
    let mut sorted: Vec<&Vec<f64>> = points.iter().collect();
    sorted.sort_by(|a, b| a[k - 1].total_cmp(&b[k - 1]));
    let mut volume = 0.0;
    let mut upto: Vec<Vec<f64>> = Vec::with_capacity(sorted.len());
    for (i, p) in sorted.iter().enumerate() {
        upto.push(p[..k - 1].to_vec());
        let next = sorted.get(i + 1).map_or(reference[k - 1], |q| q[k - 1]);
        let slab = next - p[k - 1];
        if slab > 0.0 {
            volume += slab * hv_slices(&upto, &reference[..k - 1]);
        }
    }
    volume
}

fn hv2(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let mut sorted: Vec<&Vec<f64>> = points.iter().collect();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut area = 0.0;
    let mut best_f2 = reference[1];
    for p in sorted {
        if p[1] < best_f2 {
            area += (reference[0] - p[0]) * (best_f2 - p[1]);
            best_f2 = p[1];
        }
    }
    area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hypervolume_by_hand() {
        // Two points (1, 3) and (2, 1) against (4, 4): 3·1 + 2·2 = 7... by hand:
        // (4−1)(4−3) + (4−2)(3−1) = 3 + 4 = 7.
        let pts = vec![vec![1.0, 3.0], vec![2.0, 1.0], vec![3.0, 3.5]];
        assert!((hypervolume(&pts, &[4.0, 4.0]) - 7.0).abs() < 1e-12);
        // 3-D: a unit cube corner at the origin against (1, 1, 1) is 1; two
        // points (0, 0, 0.5) and (0.5, 0.5, 0): 0.5·1 + 0.5·(1 − 0.25)... by slices:
        // f3 ∈ [0, 0.5): only (0.5, 0.5) → 0.25; f3 ∈ [0.5, 1): both → 1.
        let p3 = vec![vec![0.0, 0.0, 0.5], vec![0.5, 0.5, 0.0]];
        assert!((hypervolume(&p3, &[1.0, 1.0, 1.0]) - (0.5 * 0.25 + 0.5 * 1.0)).abs() < 1e-12);
        assert_eq!(hypervolume(&[vec![5.0, 5.0]], &[4.0, 4.0]), 0.0);
    }

    /// The previous 3-D hypervolume (quadratic slicing, a 2-D staircase
    /// recomputed per slab), kept as the oracle of the sweep.
    fn hv3_quadratic(points: &[Vec<f64>], reference: &[f64]) -> f64 {
        let mut sorted: Vec<Vec<f64>> = points
            .iter()
            .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
            .cloned()
            .collect();
        sorted.sort_by(|a, b| a[2].total_cmp(&b[2]));
        let mut volume = 0.0;
        for (i, p) in sorted.iter().enumerate() {
            let next = sorted.get(i + 1).map_or(reference[2], |q| q[2]);
            let slab = next - p[2];
            if slab > 0.0 {
                let upto: Vec<Vec<f64>> = sorted[..=i].iter().map(|q| vec![q[0], q[1]]).collect();
                volume += slab * hv2(&upto, &reference[..2]);
            }
        }
        volume
    }

    /// Inclusion–exclusion over every subset: exact in any dimension, for a
    /// dozen points at most.
    fn hv_inclusion_exclusion(points: &[Vec<f64>], reference: &[f64]) -> f64 {
        let n = points.len();
        let mut total = 0.0;
        for mask in 1u32..(1 << n) {
            let mut v = 1.0;
            for (j, r) in reference.iter().enumerate() {
                let worst = (0..n)
                    .filter(|i| mask >> i & 1 == 1)
                    .map(|i| points[i][j])
                    .fold(f64::NEG_INFINITY, f64::max);
                v *= (r - worst).max(0.0);
            }
            total += if mask.count_ones() % 2 == 1 { v } else { -v };
        }
        total
    }

    /// A small deterministic generator (xorshift64*), uniform on [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        /// A point on the unit sphere's positive orthant part (mutually
        /// non-dominated sets), or in the unit cube, or on a coarse lattice
        /// (ties in every objective).
        fn point(&mut self, k: usize, kind: usize) -> Vec<f64> {
            let mut p: Vec<f64> = (0..k).map(|_| self.next()).collect();
            match kind {
                0 => {
                    let norm = p.iter().map(|v| v * v).sum::<f64>().sqrt();
                    p.iter_mut().for_each(|v| *v /= norm);
                }
                1 => {}
                _ => p.iter_mut().for_each(|v| *v = (*v * 5.0).floor() / 5.0),
            }
            p
        }
    }

    #[test]
    fn sweep_matches_quadratic_slicing_in_3d() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let reference = [1.1, 1.2, 1.05];
        for trial in 0..300 {
            let n = 1 + trial % 150;
            let pts: Vec<Vec<f64>> = (0..n).map(|_| rng.point(3, trial % 3)).collect();
            let fast = hypervolume(&pts, &reference);
            let slow = hv3_quadratic(&pts, &reference);
            assert!(
                (fast - slow).abs() <= 1e-12 * slow.abs().max(1e-300),
                "trial {trial}: sweep {fast} vs slicing {slow}"
            );
        }
        // Some points outside the reference, and a point exactly on it.
        let pts = vec![
            vec![0.5, 0.5, 0.5],
            vec![2.0, 0.0, 0.0],
            vec![0.0, 1.2, 0.0],
        ];
        assert_eq!(
            hypervolume(&pts, &reference),
            hv3_quadratic(&pts, &reference)
        );
        assert!((hypervolume(&pts, &reference) - 0.6 * 0.7 * 0.55).abs() < 1e-15);
    }

    #[test]
    fn slicing_matches_inclusion_exclusion_in_4d_and_5d() {
        let mut rng = Rng(12345);
        for trial in 0..200 {
            let k = 4 + trial % 2;
            let n = 1 + trial % 10;
            let pts: Vec<Vec<f64>> = (0..n).map(|_| rng.point(k, trial % 3)).collect();
            let reference = vec![1.1; k];
            let exact = hv_inclusion_exclusion(&pts, &reference);
            let sliced = hypervolume(&pts, &reference);
            assert!(
                (sliced - exact).abs() <= 1e-12 * exact,
                "trial {trial} ({k}-D, {n} points): {sliced} vs {exact}"
            );
        }
    }

    #[test]
    fn four_objectives_by_hand() {
        let r = [1.0; 4];
        // One corner point: the whole unit box.
        assert_eq!(hypervolume(&[vec![0.0; 4]], &r), 1.0);
        // Two half-boxes overlapping in a quarter: 0.5 + 0.5 − 0.25.
        let two = vec![vec![0.5, 0.0, 0.0, 0.0], vec![0.0, 0.5, 0.0, 0.0]];
        assert!((hypervolume(&two, &r) - 0.75).abs() < 1e-15);
        // ½eᵢ dominates {y ≤ 1 : yᵢ ≥ ½}; the four together cover [0, 1]⁴
        // but [0, ½)⁴: 1 − 1/16. (0.6, 0.1, 0.2, 0.3) is dominated by ½e₁.
        let mut four: Vec<Vec<f64>> = (0..4)
            .map(|i| (0..4).map(|j| if i == j { 0.5 } else { 0.0 }).collect())
            .collect();
        four.push(vec![0.6, 0.1, 0.2, 0.3]);
        assert!((hypervolume(&four, &r) - 15.0 / 16.0).abs() < 1e-15);
    }

    #[test]
    fn four_objectives_against_monte_carlo() {
        let mut rng = Rng(777);
        let pts: Vec<Vec<f64>> = (0..300).map(|_| rng.point(4, 0)).collect();
        let reference = [1.1; 4];
        let exact = hypervolume(&pts, &reference);
        let samples = 200_000;
        let hits = (0..samples)
            .filter(|_| {
                let y: Vec<f64> = (0..4).map(|_| 1.1 * rng.next()).collect();
                pts.iter().any(|p| p.iter().zip(&y).all(|(a, b)| a <= b))
            })
            .count();
        let box_volume = 1.1f64.powi(4);
        let q = hits as f64 / samples as f64;
        let estimate = q * box_volume;
        let sigma = box_volume * (q * (1.0 - q) / samples as f64).sqrt();
        assert!(
            (exact - estimate).abs() < 4.0 * sigma,
            "exact {exact}, Monte Carlo {estimate} ± {sigma}"
        );
    }

    #[test]
    fn domination() {
        assert!(dominates(&[1.0, 1.0], &[1.0, 2.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[0.0, 3.0], &[1.0, 2.0]));
    }
}

//! Non-dominated sorting, front merging and exact hypervolume (2-D, 3-D).

use super::Point;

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
/// (minimisation), for 1, 2 or 3 objectives. Points not strictly better than
/// the reference in every objective add nothing.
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
        3 => {
            // Slices along the third objective: each point opens a slab from its
            // f3 up to the next point's, covering the 2-D front of all points so far.
            let mut sorted = inside.clone();
            sorted.sort_by(|a, b| a[2].total_cmp(&b[2]));
            let mut volume = 0.0;
            for (i, p) in sorted.iter().enumerate() {
                let next = sorted.get(i + 1).map_or(reference[2], |q| q[2]);
                let slab = next - p[2];
                if slab > 0.0 {
                    let upto: Vec<Vec<f64>> =
                        sorted[..=i].iter().map(|q| vec![q[0], q[1]]).collect();
                    volume += slab * hv2(&upto, &reference[..2]);
                }
            }
            volume
        }
        _ => f64::NAN,
    }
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

    #[test]
    fn domination() {
        assert!(dominates(&[1.0, 1.0], &[1.0, 2.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[0.0, 3.0], &[1.0, 2.0]));
    }
}

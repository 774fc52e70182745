//! Three objectives: an even grid of reference points on the simplex of
//! the ends, and the widest hole of the surface found.

use super::*;

/// Three objectives: an even grid of reference points on the simplex of
/// the ends, each solved along (1, 1, 1) from its solved neighbours.
pub(super) fn refine_grid<P: Problem>(
    space: &Space<P>,
    scale: &Scale,
    mut all: Vec<Point<P::Payload>>,
    pool: &[&Point<P::Payload>],
    settings: &Settings,
    observer: &dyn Observer,
    counts: &mut RefinementCounts,
) -> (Vec<Point<P::Payload>>, Spacing) {
    // Das–Dennis: H divisions give (H + 1)(H + 2)/2 points.
    let mut h = 1;
    while (h + 1) * (h + 2) / 2 < settings.points {
        h += 1;
    }
    let ends_points: Vec<Point<P::Payload>> = (0..3)
        .filter_map(|j| {
            all.iter()
                .filter(|p| p.feasible())
                .min_by(|a, b| a.objectives[j].total_cmp(&b.objectives[j]))
                .cloned()
        })
        .collect();
    let ends: Vec<Vec<f64>> = (0..3)
        .map(|j| {
            ends_points
                .get(j)
                .map(|p| scale.norm(&p.objectives))
                .unwrap_or_else(|| vec![0.0; 3])
        })
        .collect();
    let mut surface: Vec<Point<P::Payload>> = Vec::new();
    let mut grid: Vec<Vec<f64>> = Vec::new();
    for i in 0..=h {
        for j in 0..=h - i {
            let w = [
                i as f64 / h as f64,
                j as f64 / h as f64,
                (h - i - j) as f64 / h as f64,
            ];
            grid.push(
                (0..3)
                    .map(|c| (0..3).map(|e| w[e] * ends[e][c]).sum())
                    .collect(),
            );
        }
    }
    observer.stage("refinement", grid.len());
    let d = vec![1.0 / 3f64.sqrt(); 3];
    // Rows of the grid in turn (parallel within a row), each point starting
    // from the nearest solution found so far and the best samples.
    let mut row_start = 0;
    let mut stopped = Stop::GridSolved;
    for i in 0..=h {
        if observer.interrupted() {
            stopped = Stop::Interrupted;
            break;
        }
        let len = h - i + 1;
        let row = &grid[row_start..row_start + len];
        row_start += len;
        let known: Vec<(Vec<f64>, &Point<P::Payload>)> = all
            .iter()
            .filter(|p| p.feasible())
            .map(|p| (scale.norm(&p.objectives), p))
            .collect();
        let results: Vec<Solved<P::Payload>> = row
            .par_iter()
            .map(|z| {
                let nearest = known.iter().min_by(|a, b| {
                    let da: f64 = a.0.iter().zip(z).map(|(x, y)| (x - y).powi(2)).sum();
                    let db: f64 = b.0.iter().zip(z).map(|(x, y)| (x - y).powi(2)).sum();
                    da.total_cmp(&db)
                });
                let mut starts: Vec<&Point<P::Payload>> =
                    nearest.map(|n| n.1).into_iter().collect();
                starts.extend(sample_starts(pool, scale, z, &d, settings.starts));
                let r = solve_at(
                    space,
                    scale,
                    z.clone(),
                    d.clone(),
                    &starts,
                    &settings.sqp,
                    observer,
                );
                observer.advance(1);
                r
            })
            .collect();
        for r in results {
            add(counts, r.counts);
            surface.extend(r.best.iter().cloned());
            all.extend(r.best);
        }
    }
    // The front is the surface the grid solved plus the ends, not every
    // non-dominated sample (in three objectives most of a Sobol sample is
    // mutually non-dominated, which is neither even nor converged). A known
    // point that dominates a candidate replaces it, so nothing reported is
    // dominated by what the search saw.
    for p in ends_points {
        surface.push(p.clone());
    }
    let feasible: Vec<&Point<P::Payload>> = all.iter().filter(|p| p.feasible()).collect();
    let surface_norms: Vec<Vec<f64>> = surface
        .iter()
        .filter(|c| c.feasible())
        .map(|c| scale.norm(&c.objectives))
        .collect();
    let mut candidates = surface.clone();
    for q in &feasible {
        let f = scale.norm(&q.objectives);
        if surface_norms.iter().any(|c| dominates_norm(&f, c)) {
            candidates.push((*q).clone());
        }
    }
    let front = nondominated(&candidates, scale);
    let achieved = largest_neighbour_distance(&front, scale);
    (
        front,
        Spacing {
            target: settings.spacing,
            achieved,
            points_target: settings.points,
            discontinuities: Vec::new(),
            stopped,
        },
    )
}

/// The largest distance from a front point to its nearest neighbour, in
/// normalised objectives (the widest hole of a surface; Chebyshev norm).
pub(super) fn largest_neighbour_distance<T>(front: &[Point<T>], scale: &Scale) -> f64 {
    if front.len() < 2 {
        return f64::NAN;
    }
    let f: Vec<Vec<f64>> = front.iter().map(|p| scale.norm(&p.objectives)).collect();
    f.iter()
        .enumerate()
        .map(|(i, a)| {
            f.iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, b)| chebyshev(a, b))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

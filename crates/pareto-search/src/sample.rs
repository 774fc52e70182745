//! Exploration: an Owen-scrambled Sobol sample of the unit box
//! (`sobol_burley`), the same for a seed on every machine, and full
//! factorial grids; either whole or any contiguous piece of it, point i
//! being the same point whichever piece holds it.

use std::ops::Range;

/// Points a Sobol sample can hold (its index is 32 bits wide).
pub const SOBOL_MAX: usize = 1 << 32;

/// `n` points of the d-dimensional unit box, scrambled by `seed`.
pub fn sobol(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    sobol_range(0..n, d, seed)
}

/// Points `range` of [`sobol`]`(n, d, seed)` for any n ≥ `range.end`
/// (indices below [`SOBOL_MAX`]).
pub fn sobol_range(range: Range<usize>, d: usize, seed: u64) -> Vec<Vec<f64>> {
    let s = (seed ^ (seed >> 32)) as u32;
    range
        .map(|i| {
            (0..d)
                .map(|k| f64::from(sobol_burley::sample(i as u32, k as u32, s)))
                .collect()
        })
        .collect()
}

/// A full-factorial grid with `per_axis` points per dimension (end points included).
pub fn grid(per_axis: usize, d: usize) -> Vec<Vec<f64>> {
    grid_range(0..per_axis.max(1).pow(d as u32), per_axis, d)
}

/// Points `range` of [`grid`]`(per_axis, d)`.
pub fn grid_range(range: Range<usize>, per_axis: usize, d: usize) -> Vec<Vec<f64>> {
    let per_axis = per_axis.max(1);
    range
        .map(|mut i| {
            (0..d)
                .map(|_| {
                    let k = i % per_axis;
                    i /= per_axis;
                    if per_axis == 1 {
                        0.5
                    } else {
                        k as f64 / (per_axis - 1) as f64
                    }
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sobol_is_deterministic_and_fills_the_box() {
        let a = sobol(256, 5, 1);
        assert_eq!(a, sobol(256, 5, 1));
        assert_ne!(a, sobol(256, 5, 2));
        for k in 0..5 {
            // Each axis: every 1/16 stratum holds 16 of 256 points (a (0, m, s)-net property).
            let mut counts = [0; 16];
            for p in &a {
                assert!((0.0..1.0).contains(&p[k]));
                counts[(p[k] * 16.0) as usize] += 1;
            }
            assert!(counts.iter().all(|&c| c == 16), "{counts:?}");
        }
    }

    #[test]
    fn pieces_are_the_same_points_as_the_whole() {
        let whole = sobol(300, 4, 7);
        assert_eq!(sobol_range(120..300, 4, 7), whole[120..].to_vec());
        let g = grid(4, 3);
        assert_eq!(grid_range(10..40, 4, 3), g[10..40].to_vec());
    }

    #[test]
    fn grid_has_every_corner() {
        let g = grid(3, 2);
        assert_eq!(g.len(), 9);
        assert!(
            g.contains(&vec![0.0, 0.0])
                && g.contains(&vec![1.0, 1.0])
                && g.contains(&vec![0.5, 0.5])
        );
    }
}

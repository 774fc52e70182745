//! Canonical sample problems shared by tests, benches and docs: the paper's
//! vehicle and design, and reproducible random designs within the bounds used
//! throughout the project.

use crate::design::Design;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// The design bounds of the project's studies: (name, lower, upper).
pub const DESIGN_BOUNDS: [(&str, f64, f64); 5] = [
    ("delta", 0.3, 5.0),
    ("chi", 0.5, 20.0),
    ("varsigma", 0.002, 0.05),
    ("u_h", 0.02, 0.5),
    ("xi", 0.1, 0.6),
];

/// `n` designs drawn uniformly within [`DESIGN_BOUNDS`], the same for a given
/// seed on every machine (ChaCha8).
pub fn random_designs(n: usize, seed: u64) -> Vec<Design> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut v = [0.0; 5];
            for (slot, (_, lo, hi)) in v.iter_mut().zip(DESIGN_BOUNDS) {
                *slot = rng.random_range(lo..hi);
            }
            Design::new(v[0], v[1], v[2], v[3], v[4]).expect("bounds are positive")
        })
        .collect()
}

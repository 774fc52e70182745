//! SplitMix64 (Steele, Lea & Flood 2014): a small, fast, seedable
//! generator, the same stream on every machine, for the bootstrap's
//! resampled rows and Morris's trajectories.

/// The generator's state.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator for `seed` and `stream` (independent streams of one seed:
    /// a trajectory's index, say, so that item i is the same whichever
    /// shard draws it).
    pub(crate) fn new(seed: u64, stream: u64) -> Self {
        let mut g = Self(seed);
        let s = g.next_u64() ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03);
        Self(s)
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// An integer uniform on `0..n` (Lemire's multiply-shift; the bias is
    /// below n/2⁶⁴, nil for the sizes used here). `n` must be positive.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_deterministic_distinct_and_uniform() {
        let mut a = SplitMix64::new(7, 0);
        let mut b = SplitMix64::new(7, 0);
        let mut c = SplitMix64::new(7, 1);
        let xs: Vec<u64> = (0..4).map(|_| a.next_u64()).collect();
        assert_eq!(xs, (0..4).map(|_| b.next_u64()).collect::<Vec<_>>());
        assert_ne!(xs, (0..4).map(|_| c.next_u64()).collect::<Vec<_>>());
        // 60 000 draws of 0..6: each face within 4 σ of 10 000.
        let mut counts = [0usize; 6];
        let mut g = SplitMix64::new(1, 0);
        for _ in 0..60_000 {
            counts[g.below(6)] += 1;
        }
        for c in counts {
            assert!(
                (c as f64 - 10_000.0).abs()
                    < 4.0 * (60_000.0f64 * (1.0 / 6.0) * (5.0 / 6.0)).sqrt(),
                "{counts:?}"
            );
        }
    }
}

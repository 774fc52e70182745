//! Frequency grids and their quadrature weights.

use crate::error::{ModelError, Result};
use std::f64::consts::PI;

/// Lanes per block in the fast evaluation loop; grids are padded to a multiple.
pub const LANES: usize = 8;

/// Powers of x kept with the weights for the compiled kernel's moments
/// (wᵢ·xᵢᵐ, m = 1 … POWERS).
pub const POWERS: usize = 6;

/// A set of frequencies with trapezoid-rule weights, padded to whole blocks
/// of [`LANES`] for the fast path (padding has zero weight).
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyGrid {
    hz: Vec<f64>,
    /// ω² per point, rad²/s², padded.
    pub(crate) x: Vec<f64>,
    /// 1/ω², padded.
    pub(crate) inv_x: Vec<f64>,
    /// Trapezoid weights in Hz, padded with zeros.
    pub(crate) trapezoid: Vec<f64>,
    /// 1/N for real points, 0 for padding (the arithmetic mean).
    pub(crate) mean: Vec<f64>,
    /// wᵢ·xᵢᵐ (trapezoid weight times ω^{2m}, Hz·rad^{2m}/s^{2m}) for
    /// m = 1 … [`POWERS`], one padded array after the other: [m − 1][point].
    pub(crate) powers: Vec<f64>,
    /// |Wk(fᵢ)|², ISO 2631-1's vertical comfort weighting squared, padded
    /// with zeros.
    pub(crate) wk2: Vec<f64>,
    /// The trapezoid weights times |Wk|² (Σ over them integrates |Wk·H|²).
    pub(crate) trapezoid_wk: Vec<f64>,
    /// [`FrequencyGrid::powers`] times |Wk|²: wᵢ·|Wk(fᵢ)|²·xᵢᵐ.
    pub(crate) powers_wk: Vec<f64>,
}

impl FrequencyGrid {
    /// Builds a grid from strictly increasing, finite, positive frequencies in Hz
    /// (at least two).
    pub fn from_hz(hz: Vec<f64>) -> Result<Self> {
        if hz.len() < 2 {
            return Err(ModelError::InvalidGrid {
                reason: format!("needs at least 2 frequencies (got {})", hz.len()),
            });
        }
        if let Some(&bad) = hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(ModelError::InvalidGrid {
                reason: format!("frequencies must be finite and positive (got {bad})"),
            });
        }
        if let Some(w) = hz.windows(2).find(|w| w[1] <= w[0]) {
            return Err(ModelError::InvalidGrid {
                reason: format!("frequencies must increase (got {} then {})", w[0], w[1]),
            });
        }
        let n = hz.len();
        let padded = n.div_ceil(LANES) * LANES;
        let last = hz[n - 1];
        let mut trapezoid = vec![0.0; padded];
        let x: Vec<f64> = hz
            .iter()
            .copied()
            .chain(std::iter::repeat(last))
            .take(padded)
            .map(|f| (2.0 * PI * f).powi(2))
            .collect();
        for i in 0..n - 1 {
            let h = 0.5 * (hz[i + 1] - hz[i]);
            trapezoid[i] += h;
            trapezoid[i + 1] += h;
        }
        let inv_x = x.iter().map(|v| 1.0 / v).collect();
        let mean = (0..padded)
            .map(|i| if i < n { 1.0 / n as f64 } else { 0.0 })
            .collect();
        let wk = crate::comfort::Weighting::wk();
        let wk2 = (0..padded)
            .map(|i| hz.get(i).map_or(0.0, |&f| wk.magnitude_squared(f)))
            .collect();
        let mut grid = Self {
            hz,
            x,
            inv_x,
            trapezoid,
            mean,
            powers: Vec::new(),
            wk2,
            trapezoid_wk: Vec::new(),
            powers_wk: Vec::new(),
        };
        grid.derive_weights();
        Ok(grid)
    }

    /// The weights derived from the trapezoid's: the powers, and both
    /// weighted by |Wk|².
    fn derive_weights(&mut self) {
        self.trapezoid_wk = self
            .trapezoid
            .iter()
            .zip(&self.wk2)
            .map(|(w, c)| w * c)
            .collect();
        self.powers = self.weighted_powers(&self.trapezoid);
        self.powers_wk = self.weighted_powers(&self.trapezoid_wk);
    }

    /// wᵢ·xᵢᵐ, m = 1 … [`POWERS`], for weights `w` (see
    /// [`FrequencyGrid::powers`]).
    fn weighted_powers(&self, w: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.x.len() * POWERS);
        let mut t: Vec<f64> = self.x.iter().zip(w).map(|(x, w)| w * x).collect();
        for _ in 0..POWERS {
            out.extend_from_slice(&t);
            for (t, x) in t.iter_mut().zip(&self.x) {
                *t *= x;
            }
        }
        out
    }

    /// `n` points linearly spaced from `f_min` to `f_max` Hz inclusive.
    pub fn linear(f_min: f64, f_max: f64, n: usize) -> Result<Self> {
        if n < 2 || !(f_min > 0.0 && f_max > f_min && f_max.is_finite()) {
            return Err(ModelError::InvalidGrid {
                reason: format!(
                    "linear grid needs 0 < f_min < f_max and n ≥ 2 (got {f_min}, {f_max}, {n})"
                ),
            });
        }
        let step = (f_max - f_min) / (n - 1) as f64;
        Self::from_hz((0..n).map(|i| f_min + step * i as f64).collect())
    }

    /// `n` points logarithmically spaced from `f_min` to `f_max` Hz inclusive.
    pub fn logarithmic(f_min: f64, f_max: f64, n: usize) -> Result<Self> {
        if n < 2 || !(f_min > 0.0 && f_max > f_min && f_max.is_finite()) {
            return Err(ModelError::InvalidGrid {
                reason: format!(
                    "log grid needs 0 < f_min < f_max and n ≥ 2 (got {f_min}, {f_max}, {n})"
                ),
            });
        }
        let r = (f_max / f_min).ln() / (n - 1) as f64;
        Self::from_hz((0..n).map(|i| f_min * (r * i as f64).exp()).collect())
    }

    /// The paper's grid: 1000 points from 0.1 to 100 Hz (step 0.1 Hz).
    pub fn paper() -> Self {
        // Exact multiples of 0.1 Hz, as the paper's tools produce them.
        Self::from_hz((1..=1000).map(|i| i as f64 / 10.0).collect())
            .expect("the paper grid is valid")
    }

    /// The same grid with each trapezoid weight multiplied by `shape(f)`
    /// (a spectrum's shape, so that Σ wᵢ·shape(fᵢ)·|H(fᵢ)|² integrates
    /// |H|²·shape); the means and the padding are unchanged.
    pub fn shaped(&self, shape: impl Fn(f64) -> f64) -> Self {
        let mut out = self.clone();
        for (w, &f) in out.trapezoid.iter_mut().zip(&self.hz) {
            *w *= shape(f);
        }
        out.derive_weights();
        out
    }

    /// The frequencies, Hz.
    pub fn hz(&self) -> &[f64] {
        &self.hz
    }
    /// Number of frequencies (without padding).
    pub fn len(&self) -> usize {
        self.hz.len()
    }
    /// Always false: a grid has at least two points.
    pub fn is_empty(&self) -> bool {
        self.hz.is_empty()
    }
    /// Trapezoid weights of the real points, Hz.
    pub fn weights(&self) -> &[f64] {
        &self.trapezoid[..self.hz.len()]
    }
    /// The trapezoid weights times |Wk(f)|² (ISO 2631-1's vertical comfort
    /// weighting squared) of the real points, Hz.
    pub fn comfort_weights(&self) -> &[f64] {
        &self.trapezoid_wk[..self.hz.len()]
    }
    /// Lowest and highest frequency, Hz.
    pub fn band(&self) -> (f64, f64) {
        (self.hz[0], self.hz[self.hz.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_grid_is_step_0_1() {
        let g = FrequencyGrid::paper();
        assert_eq!(g.len(), 1000);
        assert_eq!(g.band(), (0.1, 100.0));
        let total: f64 = g.weights().iter().sum();
        // 1000 additions to a running sum below 100: rounding ≤ 1000·100·2⁻⁵³ ≈ 1.1e-11.
        assert!((total - 99.9).abs() < 1.2e-11, "{total}");
        assert_eq!(g.x.len() % LANES, 0);
    }

    #[test]
    fn rejects_bad_grids() {
        assert!(FrequencyGrid::from_hz(vec![1.0]).is_err());
        assert!(FrequencyGrid::from_hz(vec![1.0, 1.0]).is_err());
        assert!(FrequencyGrid::from_hz(vec![0.0, 1.0]).is_err());
        assert!(FrequencyGrid::from_hz(vec![1.0, f64::NAN]).is_err());
        assert!(FrequencyGrid::linear(1.0, 0.5, 10).is_err());
    }
}

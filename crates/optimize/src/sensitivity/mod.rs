//! Global sensitivity analysis of any function of the unit box, apart from
//! the suspension: Sobol' indices from a Saltelli design ([`sobol`]) and
//! Morris's elementary effects ([`morris`]), each with bootstrap intervals.
//! The designs give rows of the unit box (map them onto your ranges), the
//! estimators take the outputs in the designs' row order (or a closure,
//! `indices_of`); the `sensitivity` study kind
//! ([`crate::kinds::sensitivity`]) runs them on the suspension.
//!
//! ```
//! use optimize::sensitivity::{Bootstrap, sobol};
//! // y = x₀ + 2·x₁ on the unit square: S = (1/5, 4/5), no interaction.
//! let design = sobol::SaltelliDesign::new(2, 1024, false).unwrap();
//! let s = sobol::indices_of(|x| x[0] + 2.0 * x[1], &design, 1, &Bootstrap::default()).unwrap();
//! assert!((s.s1[0] - 0.2).abs() < 0.02 && (s.st[1] - 0.8).abs() < 0.02);
//! ```

pub mod morris;
mod normal;
mod rng;
pub mod sobol;
#[cfg(test)]
mod tests;

/// How the intervals are bootstrapped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bootstrap {
    /// Resamples (≥ 2).
    pub resamples: usize,
    /// The intervals' confidence level, in (0, 1).
    pub confidence: f64,
    /// Seed of the resampled rows.
    pub seed: u64,
}

impl Default for Bootstrap {
    /// 200 resamples, 95 %, seed 1.
    fn default() -> Self {
        Self {
            resamples: 200,
            confidence: 0.95,
            seed: 1,
        }
    }
}

impl Bootstrap {
    fn check(&self) -> Result<(), SensitivityError> {
        if self.resamples < 2 {
            return Err(SensitivityError::Resamples(self.resamples));
        }
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return Err(SensitivityError::Confidence(self.confidence));
        }
        Ok(())
    }
}

/// Why a design or an analysis cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensitivityError {
    /// Input dimensions out of range.
    #[error("{0} input dimensions: a design takes 1 to {max}", max = sobol::MAX_DIM)]
    Dimensions(usize),
    /// A Saltelli base size that is not a power of two ≥ 2.
    #[error("{0} base points: a Sobol' design takes a power of two, at least 2")]
    Base(usize),
    /// Fewer than two Morris trajectories.
    #[error("{0} trajectories: Morris's σ needs at least 2")]
    Trajectories(usize),
    /// An odd or too small number of Morris levels.
    #[error("{0} levels: Morris's grid takes an even number, at least 2")]
    Levels(usize),
    /// Fewer than two bootstrap resamples.
    #[error("{0} bootstrap resamples: an interval needs at least 2")]
    Resamples(usize),
    /// A confidence level outside (0, 1).
    #[error("confidence {0}: must be between 0 and 1, both excluded")]
    Confidence(f64),
    /// Outputs that do not fill the design.
    #[error("{got} outputs for a design of {want} rows")]
    Outputs {
        /// Outputs given.
        got: usize,
        /// Rows of the design.
        want: usize,
    },
    /// An output that is NaN or infinite.
    #[error("the output of row {row} is not a finite number")]
    NotFinite {
        /// Its row.
        row: usize,
    },
    /// Morris rows in which not exactly one input moved.
    #[error(
        "row {row} does not move exactly one input from the row before it, once in its trajectory"
    )]
    NotOneAtATime {
        /// The row.
        row: usize,
    },
}

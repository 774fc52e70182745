//! The SQP's settings, validated when built.

use super::*;

/// SQP settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Iteration limit.
    pub max_iterations: usize,
    /// Initial trust-region radius (scaled units).
    pub radius: f64,
    /// Smallest radius before giving up.
    pub min_radius: f64,
    /// Forward-difference step (scaled units).
    pub fd_step: f64,
    /// Converged when the step's ∞-norm falls below this.
    pub step_tolerance: f64,
    /// Nelder–Mead iterations of the polish.
    pub polish_iterations: u64,
    /// Converged when the QP predicts a reduction of the merit below this
    /// (relative) at a feasible point.
    pub reduction_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_iterations: 40,
            radius: 0.1,
            min_radius: 1e-7,
            fd_step: 1e-7,
            step_tolerance: 1e-7,
            polish_iterations: 150,
            reduction_tolerance: 1e-12,
        }
    }
}

impl Settings {
    /// Checks every value: at least one iteration; 0 < `min_radius` <
    /// `radius` ≤ 1; 0 < `fd_step` ≤ 0.1; `step_tolerance` > 0;
    /// `reduction_tolerance` ≥ 0 (all in scaled units, finite).
    pub fn validate(&self) -> Result<(), SettingsError> {
        require(
            self.max_iterations >= 1,
            "max_iterations",
            self.max_iterations,
            "must be at least 1",
        )?;
        require(
            self.radius > 0.0 && self.radius <= 1.0,
            "radius",
            self.radius,
            "must be above 0 and at most 1 (the unit box's width)",
        )?;
        require(
            self.min_radius > 0.0 && self.min_radius < self.radius,
            "min_radius",
            self.min_radius,
            "must be above 0 and below radius",
        )?;
        require(
            self.fd_step > 0.0 && self.fd_step <= 0.1,
            "fd_step",
            self.fd_step,
            "must be above 0 and at most 0.1 (scaled units)",
        )?;
        require(
            self.step_tolerance > 0.0 && self.step_tolerance.is_finite(),
            "step_tolerance",
            self.step_tolerance,
            "must be a finite number above 0",
        )?;
        require(
            self.reduction_tolerance >= 0.0 && self.reduction_tolerance.is_finite(),
            "reduction_tolerance",
            self.reduction_tolerance,
            "must be a finite number of at least 0",
        )
    }
}

builder!(
    /// Builds validated [`Settings`]:
    /// `sqp::Settings::builder().max_iterations(60).build()?`.
    Settings => SettingsBuilder {
        max_iterations: usize,
        radius: f64,
        min_radius: f64,
        fd_step: f64,
        step_tolerance: f64,
        polish_iterations: u64,
        reduction_tolerance: f64,
    }
);

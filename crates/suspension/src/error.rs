//! Typed errors of the model crate.

use thiserror::Error;

/// Everything that can go wrong when building or evaluating a model.
///
/// Each variant carries the context a user needs to fix the input: the field
/// name and the offending value, or the frequency at which a solve failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A physical value that must be finite and strictly positive is not.
    #[error("{field}: must be finite and positive (got {value})")]
    NotPositive {
        /// Name of the field, e.g. `ms` or `design.xi`.
        field: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// A physical value that must be finite and non-negative is not.
    #[error("{field}: must be finite and non-negative (got {value})")]
    Negative {
        /// Name of the field.
        field: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// A value outside the range the model accepts.
    #[error("{name}: must be {range} (got {value})")]
    OutOfRange {
        /// Name of the value.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// What is allowed, in words.
        range: &'static str,
    },
    /// A measured road profile too short for the warm-up and 1 s measured.
    #[error(
        "the measured profile is {length_m:.4} m long, {duration_s:.4} s at {speed_kmh:.4} km/h: it must cover warmup_s = {warmup_s} s and at least 1 s measured"
    )]
    ProfileTooShort {
        /// Its length, m.
        length_m: f64,
        /// Its duration at the speed, s.
        duration_s: f64,
        /// The speed, km/h.
        speed_kmh: f64,
        /// The warm-up asked for, s.
        warmup_s: f64,
    },
    /// A road class letter outside A–H.
    #[error("road class: must be one of A, B, C, D, E, F, G, H (got {got:?})")]
    UnknownRoadClass {
        /// The letter that was given.
        got: String,
    },
    /// A network that cannot be built (no masses, too many, a dangling link).
    #[error("network: {reason}")]
    InvalidNetwork {
        /// What is wrong.
        reason: String,
    },
    /// A frequency band or grid that cannot be integrated over.
    #[error("frequency grid: {reason}")]
    InvalidGrid {
        /// What is wrong with the grid.
        reason: String,
    },
    /// The dynamic stiffness matrix could not be inverted.
    #[error("the network is singular at {frequency_hz} Hz")]
    Singular {
        /// Frequency of the failed solve, Hz.
        frequency_hz: f64,
    },
    /// The network has no stationary white-noise response (no damping path,
    /// or an unstable configuration).
    #[error("the network has no stationary white-noise response: {reason}")]
    NotStationary {
        /// Why the Lyapunov equation has no admissible solution.
        reason: String,
    },
    /// The requested output has a direct feed-through of road velocity, so its
    /// white-noise variance over an infinite band is infinite.
    #[error(
        "output `{output}` has a direct road-velocity feed-through: infinite white-noise variance"
    )]
    NotStrictlyProper {
        /// Name of the output.
        output: &'static str,
    },
    /// The network has no element with the role an output needs.
    #[error("output `{output}` needs a {role} that this network does not have")]
    MissingElement {
        /// Name of the output.
        output: &'static str,
        /// The role of the missing element.
        role: &'static str,
    },
    /// A metric came out infinite or NaN (a singular or unstable design).
    #[error("{configuration}: {metric} is not finite (singular or unstable design)")]
    NotFinite {
        /// Which configuration.
        configuration: &'static str,
        /// Which metric.
        metric: &'static str,
    },
    /// The fixed time step is too long for the model's fastest mode.
    #[error("dt_s: too long for this design: RK4 needs dt < {limit:.3e} s (got {dt})")]
    StepTooLong {
        /// The step given, s.
        dt: f64,
        /// The largest stable step, s.
        limit: f64,
    },
    /// The fixed time step was too long for the stiffest state the run
    /// reached (a stiffening element, an end-stop engaged).
    #[error(
        "dt_s: too long for this design at the stroke it reached ({stroke:.3e} m): RK4 needs dt < {limit:.3e} s there (got {dt})"
    )]
    StepTooLongAtStroke {
        /// The step given, s.
        dt: f64,
        /// The largest stable step at that stroke, s.
        limit: f64,
        /// The HVRS stroke's peak, m.
        stroke: f64,
    },
    /// The adaptive integrator's step collapsed.
    #[error("the adaptive step became too small at t = {time} s")]
    StepTooSmall {
        /// Simulated time, s.
        time: f64,
    },
    /// A one-dimensional search (root, peak) failed.
    #[error("{what}: {reason}")]
    Search {
        /// What was searched for.
        what: &'static str,
        /// Why it failed.
        reason: String,
    },
}

/// Result type of the model crate.
pub type Result<T, E = ModelError> = std::result::Result<T, E>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::NotPositive { field, value })
    }
}

/// Checks that `value` is finite and non-negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::Negative { field, value })
    }
}

//! Ride comfort as ISO 2631-1 judges it: the frequency weightings Wk
//! (vertical) and Wd (horizontal) of ISO 2631-1 / ISO 8041, their rational
//! transfer functions and state-space realisations, a discrete weighting
//! filter for a signal sampled at a fixed step, the measures read off a
//! weighted signal (RMS, running RMS and MTVV, VDV, crest factor) and the
//! Annex C comfort bands. See `docs/comfort.md`.
//!
//! - [`weighting`]: W(s) by its factors, |W(j2πf)|, |W|², N(s)/D(s), the
//!   squared magnitude in ω², the state-space;
//! - [`state_space`]: SISO (A, b, c, d) and the series connection that
//!   appends a weighting's states to a model's;
//! - [`discrete`]: the first-order-hold discretisation with its sinc²
//!   correction, batch and streaming;
//! - [`measures`]: RMS, VDV, running RMS / MTVV, crest factor, batch and
//!   streaming;
//! - [`bands`]: the Annex C bands in the standard's words.
//!
//! SI units: accelerations m/s², VDV m/s^1.75, time s, steps h s, angular
//! frequencies rad/s, frequencies in Hz where the name says `_hz`.
//!
//! ```
//! use suspension::comfort::{Weighting, comfort_reading, measure};
//! let wk = Weighting::wk();
//! assert!((wk.magnitude(1.0) - 0.482).abs() < 0.0025);
//! // A 4 Hz sine of 0.8 m/s² amplitude, 30 s at 1 ms, weighted.
//! let h = 1e-3;
//! let a: Vec<f64> = (0..30_000)
//!     .map(|k| 0.8 * (2.0 * std::f64::consts::PI * 4.0 * k as f64 * h).sin())
//!     .collect();
//! let aw = wk.filter(&a, h).unwrap();
//! let m = measure(&aw[10_000..], h).unwrap();
//! assert!((m.rms_m_s2 - 0.8 * wk.magnitude(4.0) / 2f64.sqrt()).abs() < 1e-3);
//! assert_eq!(m.reading().unwrap().words(), "a little uncomfortable to fairly uncomfortable");
//! ```

pub mod bands;
pub mod discrete;
pub mod measures;
pub mod state_space;
#[cfg(test)]
mod table3;
pub mod weighting;

pub use bands::{ComfortBand, ComfortReading, comfort_reading};
pub use discrete::{DiscreteWeighting, WeightingFilter};
pub use measures::{
    CREST_FACTOR_LIMIT, ComfortMeasures, ComfortMeter, MTVV_WINDOW_S, crest_factor, measure, mtvv,
    rms, running_rms, vdv,
};
pub use state_space::StateSpace;
pub use weighting::{
    RationalFunction, Section, SectionKind, UpwardStep, Weighting, WeightingParams,
};

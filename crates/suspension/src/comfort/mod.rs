//! Ride comfort as ISO 2631-1 judges it: the frequency weightings Wk
//! (vertical) and Wd (horizontal) of ISO 2631-1 / ISO 8041, their rational
//! transfer functions and state-space realisations, a discrete weighting
//! filter for a signal sampled at a fixed step and the Annex C comfort
//! bands. See `docs/comfort.md`.
//!
//! - [`weighting`]: W(s) by its factors, |W(j2πf)|, |W|², N(s)/D(s), the
//!   squared magnitude in ω², the state-space;
//! - [`state_space`]: SISO (A, b, c, d) and the series connection that
//!   appends a weighting's states to a model's;
//! - [`discrete`]: the first-order-hold discretisation with its sinc²
//!   correction, batch and streaming;
//! - [`bands`]: the Annex C bands in the standard's words.
//!
//! SI units: accelerations m/s², time s, steps h s, angular
//! frequencies rad/s, frequencies in Hz where the name says `_hz`.

pub mod bands;
pub mod discrete;
pub mod state_space;
#[cfg(test)]
mod table3;
pub mod weighting;

pub use bands::{ComfortBand, ComfortReading, comfort_reading};
pub use discrete::{DiscreteWeighting, WeightingFilter};
pub use state_space::StateSpace;
pub use weighting::{
    RationalFunction, Section, SectionKind, UpwardStep, Weighting, WeightingParams,
};

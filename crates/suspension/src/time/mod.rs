//! Time domain: random ISO 8608 road profiles, the quarter car as masses and
//! force elements (linear links, the paper's gas spring, a one-way valve, an
//! end-stop, a progressive spring, or any [`ForceElement`]), fixed-step RK4 and adaptive
//! Dormand–Prince steppers, one measuring loop with an energy balance, Welch
//! PSDs.
//!
//! - [`element`]: force laws with their stored energy and linearisation;
//! - [`model`]: the model (masses and connections);
//! - `system`: the fixed-size ODE system assembled from it;
//! - `stepper`: RK4 and Dormand–Prince, one accepted step at a time;
//! - [`measure`]: warm-up, the measured period, observers, energy;
//! - `comfort`: the sprung acceleration weighted by ISO 2631-1's Wk and its
//!   measures (a_w, VDV, MTVV, crest factor), in every measuring loop;
//! - `lanes`: the same loop for linear models by their RK4 map, several designs
//!   at a time, one per SIMD lane (bitwise each design's own run);
//! - [`simulate`](mod@simulate): configuration, entry point, results;
//! - [`road`], [`measured`], [`welch`]: generated and measured road profiles, spectra.

mod comfort;
mod compiled;
pub mod element;
mod lanes;
pub mod measure;
pub mod measured;
pub mod model;
pub mod road;
pub mod simulate;
mod stepper;
mod system;
pub mod welch;

pub use comfort::COMFORT_STEP_S;
pub use element::{
    ElementState, EndStop, ForceElement, GasSpring, GasTable, HvrsElement, LinearDamper,
    LinearSpring, Linearised, MAX_PIECE, OneWayDamper, ProgressiveSpring,
};
pub use measured::MeasuredProfile;
pub use model::{Connection, TimeModel};
pub use road::{Generator, ProfileSpec, RoadSamples};
pub use simulate::{
    ENERGY_TOLERANCE, Integrator, Series, Simulation, SimulationConfig, Spectra, batch_lanes,
    energy_warning, simulate, simulate_many,
};

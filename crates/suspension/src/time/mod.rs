//! Time domain: random ISO 8608 road profiles, the traditional and HVRS
//! quarter cars with a pluggable HVRS element (linear, the paper's gas spring
//! with a one-way valve, an end-stop), fixed-step RK4 and adaptive
//! Dormand–Prince integrators, metrics with an energy balance, Welch PSDs.

pub mod element;
pub mod model;
pub mod road;
pub mod simulate;
pub mod welch;

pub use element::{EndStop, GasSpring, HvrsElement, SpringLaw};
pub use model::TimeModel;
pub use road::{Generator, ProfileSpec, RoadSamples};
pub use simulate::{Integrator, Series, Simulation, SimulationConfig, Spectra, simulate};

//! # suspension
//!
//! Quarter-car suspension models after Song, Dong & Gu (*Sustainability* 2024,
//! 16, 4208): the traditional 2-DOF suspension and the 3-DOF suspension with a
//! high-frequency vibration reduction structure (HVRS), as one mechanical
//! network type. Frequency responses relative to road velocity, ISO 8608 road
//! spectra, band metrics (RMS, damper powers, average amplitudes), the paper's
//! P(H) blend, exact white-noise responses by the Lyapunov equation, and the
//! paper's turning frequencies.
//!
//! SI units throughout. No I/O. Errors are [`ModelError`].
//!
//! ```
//! use suspension::{Design, FrequencyModel};
//! let model = FrequencyModel::paper().unwrap();
//! let m = model.evaluate(&Design::paper()).unwrap();
//! assert!((m.traditional.accel_avg - 2.0204).abs() < 5e-5);
//! ```

pub mod comfort;
pub mod design;
pub mod error;
pub mod frequency;
pub mod lyapunov;
pub mod metrics;
pub mod network;
pub mod poly;
pub mod road;
pub mod samples;
pub mod time;
pub mod turning;
pub mod vehicle;

pub use design::{Design, HvrsElements};
pub use error::{ModelError, Result};
pub use frequency::{Blend, FrequencyGrid, FrequencyModel, PairMetrics};
pub use lyapunov::WhiteNoiseResponse;
pub use metrics::{Metric, Metrics, TimeMetric, TimeMetrics};
pub use network::{Network, OutputKind, PerOutput};
pub use road::{ClassValue, Road, RoadClass};
pub use vehicle::Vehicle;

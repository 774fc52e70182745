//! Frequency domain: responses relative to road velocity, band metrics, the
//! paper's P(H) blend, and the fast polynomial path.

pub mod baseline;
pub mod blend;
pub mod compiled;
pub mod evaluator;
pub mod fast;
pub mod grid;
pub mod reference;
pub mod spectral;
pub mod transfer;

pub use blend::{Blend, Peak, reference_peak};
pub use evaluator::{FrequencyModel, PairMetrics};
pub use grid::FrequencyGrid;
pub use spectral::Magnitudes;
pub use transfer::TransferSet;

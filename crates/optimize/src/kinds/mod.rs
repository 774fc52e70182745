//! The study kinds, one module each: its file type, validation, run, typed
//! result, summary and figures (see [`crate::study::StudyKind`]).

pub mod evaluate;
pub mod optimise;
pub mod pareto;
mod registry;
pub mod reproduce;
pub mod search;
pub mod sensitivity;
pub mod simulate;
pub mod sweep;

pub use registry::{KINDS, kinds_where, parse, schema};

//! Study files: the shared pieces (vehicle, road, model, designs, element),
//! each resolving itself once, and the kind trait. Each kind's own file
//! type, validation, run and figures live in [`crate::kinds`], with the
//! registry of kinds ([`crate::kinds::KINDS`]) that parses a study: this
//! module knows no kind.

pub mod ctx;
pub mod designs;
pub mod element;
pub mod header;
pub mod kind;
pub mod metrics;
pub mod model;
pub mod plausible;
pub mod road;
pub mod scenario;
pub mod sharding;
pub mod vehicle;

pub use crate::plot::Figure;
pub use ctx::{All, Ctx, each};
pub use header::{Header, Keyed, SharedKeys};
pub use kind::{Entry, Env, Extras, Study, StudyKind};
pub use sharding::{FrontMerge, Sharding, Work};

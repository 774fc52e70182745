//! Writing results safely and as they are computed: every file goes to a
//! temporary file beside its target and is renamed into place when complete
//! ([`AtomicFile`]), so a crash never leaves a half-written result and an
//! existing file is replaced only by a complete one; a result document is
//! written piece by piece ([`JsonStream`], [`Doc`]) so that long row lists
//! never have to be held in memory.

mod atomic;
pub mod doc;
pub mod guard;
mod json;
pub mod pipeline;

pub use atomic::{
    AtomicFile, TargetKind, follow_links, protect, remove_temporary_files_and_exit, same_file,
    target_kind,
};
pub use doc::{Doc, Target};
pub use json::{JsonStream, field_text, row_text};

use crate::error::RunError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The default result path: `results/<study file stem>.json`, or
/// `results/<stem>.<I>-of-<N>.json` for shard I of N.
pub fn default_output(study: &Path, shard: Option<crate::shard::Shard>) -> PathBuf {
    let stem = study
        .file_stem()
        .map_or_else(|| "study".into(), |s| s.to_string_lossy().into_owned());
    let name = match shard {
        Some(s) => format!("{stem}.{}-of-{}.json", s.index, s.count),
        None => format!("{stem}.json"),
    };
    PathBuf::from("results").join(name)
}

/// Writes `contents` to `path` atomically, creating the directory as needed.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), RunError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(contents).map_err(|source| RunError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    f.commit()
}

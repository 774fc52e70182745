//! The keys every study has besides its kind: a description and a figures
//! directory.

use std::path::{Path, PathBuf};

/// `description` and `plots`, resolved once.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Header {
    /// Free text, copied to the result.
    pub description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    pub plots: Option<PathBuf>,
}

impl Header {
    /// From the file's keys.
    pub fn new(description: Option<String>, plots: Option<String>) -> Self {
        Self {
            description,
            plots: plots.map(PathBuf::from),
        }
    }

    /// The figures directory the study names, if any.
    pub fn plots(&self) -> Option<&Path> {
        self.plots.as_deref()
    }
}

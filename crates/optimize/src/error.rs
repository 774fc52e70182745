//! Typed errors of study files and runs.

use std::path::PathBuf;
use thiserror::Error;

/// An error in a study file: reading it, parsing it, or a value in it.
///
/// Every variant names the file; value errors name the field by its JSON path
/// (`designs[2].xi`) and the value that was given, so the one-line message is
/// enough to fix the input.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The file could not be read.
    #[error("{}: cannot read", path.display())]
    Read {
        /// The study file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid JSON, or does not fit the study format.
    #[error("{}: {field}{message} at line {line} column {column}", path.display(), field = field_prefix(field))]
    Syntax {
        /// The study file.
        path: PathBuf,
        /// JSON path of the field, empty at the top level.
        field: String,
        /// What serde reported.
        message: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        column: usize,
    },
    /// A value that parses but is not allowed.
    #[error("{}: {field}: {message} (got {got})", path.display())]
    Value {
        /// The study file.
        path: PathBuf,
        /// JSON path of the field.
        field: String,
        /// What is wrong.
        message: String,
        /// The value given, as written in JSON.
        got: String,
    },
    /// Every error of a study that parses, in file order, one a line (at
    /// most [`StudyError::SHOWN`] shown); never holds another `Many`.
    #[error("{}", many_lines(.0))]
    Many(Vec<StudyError>),
}

impl StudyError {
    /// The most errors shown of a [`StudyError::Many`].
    pub const SHOWN: usize = 20;

    /// One error for all of `errors` (flattened; `None` when there is none).
    pub fn many(errors: impl IntoIterator<Item = StudyError>) -> Option<StudyError> {
        let mut all = Vec::new();
        for e in errors {
            match e {
                StudyError::Many(v) => all.extend(v),
                e => all.push(e),
            }
        }
        match all.len() {
            0 => None,
            1 => all.pop(),
            _ => Some(StudyError::Many(all)),
        }
    }

    /// How many errors this is.
    pub fn count(&self) -> usize {
        match self {
            StudyError::Many(v) => v.len(),
            _ => 1,
        }
    }
}

fn many_lines(errors: &[StudyError]) -> String {
    let mut lines: Vec<String> = errors
        .iter()
        .take(StudyError::SHOWN)
        .map(|e| e.to_string())
        .collect();
    if errors.len() > StudyError::SHOWN {
        lines.push(format!(
            "… and {} more errors (the first {} are shown)",
            errors.len() - StudyError::SHOWN,
            StudyError::SHOWN
        ));
    }
    lines.join("\n")
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() || field == "." {
        String::new()
    } else {
        format!("{field}: ")
    }
}

/// An error while running a valid study.
#[derive(Debug, Error)]
pub enum RunError {
    /// The model refused a computation that the study asked for.
    #[error("{context}")]
    Model {
        /// What was being computed.
        context: String,
        /// The model's error.
        source: suspension::ModelError,
    },
    /// An output is one of the run's inputs (the study, a measured
    /// profile, a shard being merged): refused before anything is written.
    #[error("{}: is the input {}; writing there would overwrite it (give another output path)", path.display(), input.display())]
    Input {
        /// The output as named.
        path: PathBuf,
        /// The input it is.
        input: PathBuf,
    },
    /// Writing the result failed.
    #[error("{}: cannot write", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

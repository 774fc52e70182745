//! The validation context: the study file's path, and the one-line errors
//! that name a field by its JSON path and the value that was given.

use crate::error::StudyError;
use std::path::{Path, PathBuf};
use suspension::ModelError;

/// Where validation errors point: the study file.
#[derive(Debug, Clone, Copy)]
pub struct Ctx<'a> {
    path: &'a Path,
}

impl<'a> Ctx<'a> {
    /// A context for the study at `path` (used in messages only).
    pub fn new(path: &'a Path) -> Self {
        Self { path }
    }

    /// The study file.
    pub fn file(&self) -> PathBuf {
        self.path.to_path_buf()
    }

    /// Checks that `value` at `field` is finite and positive.
    pub fn positive(&self, field: &str, value: f64) -> Result<f64, StudyError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.value(
                field,
                "must be finite and positive",
                &serde_json::json!(value),
            ))
        }
    }

    /// A JSON syntax or shape error at `field`.
    pub fn syntax(&self, field: String, e: serde_json::Error) -> StudyError {
        let msg = e.to_string();
        // serde_json appends " at line L column C"; keep the message without it.
        let message = msg
            .rsplit_once(" at line ")
            .map_or(msg.clone(), |(m, _)| m.to_string());
        StudyError::Syntax {
            path: self.file(),
            field,
            message,
            line: e.line(),
            column: e.column(),
        }
    }

    /// A value that parses but is not allowed.
    pub fn value(&self, field: &str, message: &str, got: &serde_json::Value) -> StudyError {
        StudyError::Value {
            path: self.file(),
            field: field.into(),
            message: message.into(),
            got: got.to_string(),
        }
    }

    /// Maps a model error about `field` (a name such as `xi`) under `prefix`.
    pub fn model(&self, prefix: &str, e: ModelError) -> StudyError {
        let (field, value, message) = match &e {
            ModelError::NotPositive { field, value } => {
                (*field, *value, "must be finite and positive")
            }
            ModelError::Negative { field, value } => {
                (*field, *value, "must be finite and non-negative")
            }
            _ => {
                return StudyError::Value {
                    path: self.file(),
                    field: prefix.into(),
                    message: e.to_string(),
                    got: "-".into(),
                };
            }
        };
        StudyError::Value {
            path: self.file(),
            field: if prefix.is_empty() {
                field.into()
            } else {
                format!("{prefix}.{field}")
            },
            message: message.into(),
            got: json_number(value),
        }
    }

    /// Deserialises `text` into `T`, reporting the JSON path of a failing field.
    pub fn typed<T: serde::de::DeserializeOwned>(&self, text: &str) -> Result<T, StudyError> {
        let mut de = serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let field = e.path().to_string();
            self.syntax(
                if field == "." { String::new() } else { field },
                e.into_inner(),
            )
        })
    }
}

/// A number as JSON would write it (NaN and infinities cannot come from JSON,
/// but derived values may be non-finite).
fn json_number(v: f64) -> String {
    serde_json::Number::from_f64(v).map_or_else(|| v.to_string(), |n| n.to_string())
}

//! The validation context: the study file's path, and the one-line errors
//! that name a field by its JSON path and the value that was given.

use crate::error::StudyError;
use std::path::{Path, PathBuf};
use suspension::ModelError;

/// Where validation errors point: the study file.
#[derive(Debug, Clone, Copy)]
pub struct Ctx<'a> {
    path: &'a Path,
    /// Put before every field named (`scenarios[2].`), empty at the top.
    prefix: &'a str,
}

impl<'a> Ctx<'a> {
    /// A context for the study at `path` (used in messages only).
    pub fn new(path: &'a Path) -> Self {
        Self { path, prefix: "" }
    }

    /// The same file, with every field named under `prefix` (which ends in a
    /// dot: `scenarios[2].`), for a block that reuses a top-level one's checks.
    pub fn within(&self, prefix: &'a str) -> Self {
        Self {
            path: self.path,
            prefix,
        }
    }

    fn field(&self, field: &str) -> String {
        format!("{}{field}", self.prefix)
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
        let message = in_words(&message);
        StudyError::Syntax {
            path: self.file(),
            field: if field.is_empty() {
                field
            } else {
                self.field(&field)
            },
            message,
            line: e.line(),
            column: e.column(),
        }
    }

    /// A value that parses but is not allowed.
    pub fn value(&self, field: &str, message: &str, got: &serde_json::Value) -> StudyError {
        StudyError::Value {
            path: self.file(),
            field: self.field(field),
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
                    field: self.field(prefix),
                    message: e.to_string(),
                    got: "-".into(),
                };
            }
        };
        StudyError::Value {
            path: self.file(),
            field: if prefix.is_empty() {
                self.field(field)
            } else {
                self.field(&format!("{prefix}.{field}"))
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

/// serde's message in the words of a study file rather than of Rust types:
/// `invalid type: string "x", expected f64` becomes `expected a number, got
/// the string "x"`; a struct is named by its keys.
pub fn in_words(message: &str) -> String {
    let body = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "));
    if let Some((got, expected)) = body.and_then(|b| b.rsplit_once(", expected ")) {
        return format!(
            "expected {}, got {}",
            expected_words(expected),
            got_words(got)
        );
    }
    if let Some(name) = message.strip_prefix("data did not match any variant of untagged enum ") {
        return format!(
            "is none of the allowed forms ({})",
            untagged_forms(name).unwrap_or("see docs/study-format.md")
        );
    }
    message.to_string()
}

fn expected_words(e: &str) -> String {
    match e {
        "f64" | "f32" => "a number".into(),
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number ≥ 0".into(),
        "isize" | "i64" | "i32" | "i16" | "i8" => "a whole number".into(),
        "a sequence" => "a list [...]".into(),
        "a boolean" => "true or false".into(),
        "unit" => "null".into(),
        _ => match e.strip_prefix("struct ") {
            Some(name) => match keys_of(name) {
                Some(keys) if !keys.is_empty() => {
                    format!("an object with keys {}", keys.join(", "))
                }
                _ => "an object {...}".into(),
            },
            None => e.to_string(),
        },
    }
}

fn got_words(g: &str) -> String {
    let tick = |s: &str| s.trim_matches('`').to_string();
    if let Some(v) = g.strip_prefix("floating point ") {
        return tick(v);
    }
    if let Some(v) = g.strip_prefix("integer ") {
        return tick(v);
    }
    if let Some(v) = g.strip_prefix("boolean ") {
        return tick(v);
    }
    if let Some(v) = g.strip_prefix("string ") {
        return format!("the string {v}");
    }
    match g {
        "map" => "an object".into(),
        "sequence" => "a list".into(),
        "unit value" | "null" => "null".into(),
        other => other.to_string(),
    }
}

/// The keys of a study-file struct, from the JSON Schema of every kind.
fn keys_of(name: &str) -> Option<Vec<String>> {
    let schema = super::schema();
    let props = schema
        .get("$defs")?
        .get(name)?
        .get("properties")?
        .as_object()?;
    Some(props.keys().map(|k| format!("\"{k}\"")).collect())
}

/// What an untagged enum of a study file accepts.
fn untagged_forms(name: &str) -> Option<&'static str> {
    Some(match name {
        "VariableFile" => "a number to fix the variable, or [min, max] to search it",
        "WavinessFile" => "a number, or [below n0, above n0]",
        "AggregateFile" => "\"worst\" or \"mean\", or a list of them, one per objective",
        _ => return None,
    })
}

/// A number as JSON would write it (NaN and infinities cannot come from JSON,
/// but derived values may be non-finite).
fn json_number(v: f64) -> String {
    serde_json::Number::from_f64(v).map_or_else(|| v.to_string(), |n| n.to_string())
}

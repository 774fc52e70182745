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
    /// The JSON Schema of study files, when the caller has it: a message
    /// about an object then names its keys.
    schema: Option<fn() -> serde_json::Value>,
}

impl<'a> Ctx<'a> {
    /// A context for the study at `path` (used in messages only).
    pub fn new(path: &'a Path) -> Self {
        Self {
            path,
            prefix: "",
            schema: None,
        }
    }

    /// The same context, naming an object's allowed keys in messages from
    /// `schema` (the registry's: [`crate::kinds::schema`]).
    pub fn with_schema(self, schema: fn() -> serde_json::Value) -> Self {
        Self {
            schema: Some(schema),
            ..self
        }
    }

    /// The same file, with every field named under `prefix` (which ends in a
    /// dot: `scenarios[2].`), for a block that reuses a top-level one's checks.
    pub fn within(&self, prefix: &'a str) -> Self {
        Self {
            path: self.path,
            prefix,
            schema: self.schema,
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
        let message = in_words(&message, self.schema);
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
    ///
    /// A file that parses is read once, without tracking paths (a study of
    /// 10⁵ designs reads in a third of the time); only a failing one is
    /// read again, tracking the path, for the message.
    /// Characters after the value are an error too (the first read's).
    pub fn typed<T: serde::de::DeserializeOwned>(&self, text: &str) -> Result<T, StudyError> {
        let first = match serde_json::from_str(text) {
            Ok(value) => return Ok(value),
            Err(e) => e,
        };
        let mut de = serde_json::Deserializer::from_str(text);
        match serde_path_to_error::deserialize::<_, T>(&mut de) {
            // The value reads: what failed is after it.
            Ok(_) => Err(self.syntax(String::new(), first)),
            Err(e) => {
                let field = e.path().to_string();
                Err(self.syntax(
                    if field == "." { String::new() } else { field },
                    e.into_inner(),
                ))
            }
        }
    }
}

/// Every error of a list of independent checks, not only the first: the
/// values if all pass, else one [`StudyError`] holding each failure
/// ([`StudyError::Many`]). With [`All::all`] for a few checks of
/// different types, this is how validation reports every error at once:
/// checks that do not depend on each other run side by side, and a check
/// that needs another's value runs after it passes.
pub fn each<T>(
    checks: impl IntoIterator<Item = Result<T, StudyError>>,
) -> Result<Vec<T>, StudyError> {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for c in checks {
        match c {
            Ok(v) => ok.push(v),
            Err(e) => errors.push(e),
        }
    }
    match StudyError::many(errors) {
        None => Ok(ok),
        Some(e) => Err(e),
    }
}

/// Independent checks of different types, run side by side: `(a, b,
/// c).all()?` gives the three values, or every error of the three.
pub trait All {
    /// The values of the checks.
    type Values;
    /// The values, or every error.
    fn all(self) -> Result<Self::Values, StudyError>;
}

macro_rules! all_for_tuples {
    ($(($($t:ident $v:ident),+)),+) => {$(
        impl<$($t),+> All for ($(Result<$t, StudyError>,)+) {
            type Values = ($($t,)+);
            fn all(self) -> Result<Self::Values, StudyError> {
                let ($($v,)+) = self;
                match ($($v,)+) {
                    ($(Ok($v),)+) => Ok(($($v,)+)),
                    ($($v,)+) => Err(StudyError::many(
                        [$($v.err()),+].into_iter().flatten(),
                    )
                    .unwrap_or_else(|| StudyError::Many(Vec::new()))),
                }
            }
        }
    )+};
}

all_for_tuples!(
    (A a, B b),
    (A a, B b, C c),
    (A a, B b, C c, D d),
    (A a, B b, C c, D d, E e),
    (A a, B b, C c, D d, E e, F f)
);

/// serde's message in the words of a study file rather than of Rust types:
/// `invalid type: string "x", expected f64` becomes `expected a number, got
/// the string "x"`; a struct is named by its keys.
pub fn in_words(message: &str, schema: Option<fn() -> serde_json::Value>) -> String {
    let body = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "));
    if let Some((got, expected)) = body.and_then(|b| b.rsplit_once(", expected ")) {
        return format!(
            "expected {}, got {}",
            expected_words(expected, schema),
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

fn expected_words(e: &str, schema: Option<fn() -> serde_json::Value>) -> String {
    match e {
        "f64" | "f32" => "a number".into(),
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number ≥ 0".into(),
        "isize" | "i64" | "i32" | "i16" | "i8" => "a whole number".into(),
        "a sequence" => "a list [...]".into(),
        "a boolean" => "true or false".into(),
        "unit" => "null".into(),
        _ => match e.strip_prefix("struct ") {
            Some(name) => match schema.and_then(|s| keys_of(name, &s())) {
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
fn keys_of(name: &str, schema: &serde_json::Value) -> Option<Vec<String>> {
    let props = schema
        .get("$defs")?
        .get(name)?
        .get("properties")?
        .as_object()?;
    Some(props.keys().map(|k| format!("\"{k}\"")).collect())
}

/// Reads a value of one of several forms (an untagged enum of a study
/// file, `name`): `pick` tries each form ([`form`]); when none fits, the
/// error names the allowed forms and what was given (`the string "20"`,
/// `a list of 1 value`), at the value's own place in the file.
pub fn one_of<'de, D, T>(
    d: D,
    name: &str,
    pick: impl FnOnce(&serde_json::Value) -> Option<T>,
) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
{
    d.deserialize_any(OneOf { name, pick })
}

/// The visitor of [`one_of`]: it reads the value whole and fails inside
/// the visit, so that the parser places the error at the value (not at the
/// end of the object around it).
struct OneOf<'a, F> {
    name: &'a str,
    pick: F,
}

impl<T, F: FnOnce(&serde_json::Value) -> Option<T>> OneOf<'_, F> {
    fn finish<E: serde::de::Error>(self, v: serde_json::Value) -> Result<T, E> {
        (self.pick)(&v).ok_or_else(|| {
            E::custom(format!(
                "is none of the allowed forms ({}), got {}",
                untagged_forms(self.name).unwrap_or("see docs/study-format.md"),
                given(&v)
            ))
        })
    }
}

impl<'de, T, F: FnOnce(&serde_json::Value) -> Option<T>> serde::de::Visitor<'de> for OneOf<'_, F> {
    type Value = T;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(untagged_forms(self.name).unwrap_or("one of the allowed forms"))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<T, E> {
        self.finish(v.into())
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<T, E> {
        self.finish(v.into())
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<T, E> {
        self.finish(v.into())
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<T, E> {
        self.finish(v.into())
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
        self.finish(v.into())
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<T, E> {
        self.finish(serde_json::Value::Null)
    }
    fn visit_none<E: serde::de::Error>(self) -> Result<T, E> {
        self.finish(serde_json::Value::Null)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<T, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<serde_json::Value>()? {
            items.push(v);
        }
        self.finish(serde_json::Value::Array(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let mut object = serde_json::Map::new();
        while let Some((k, v)) = map.next_entry::<String, serde_json::Value>()? {
            object.insert(k, v);
        }
        self.finish(serde_json::Value::Object(object))
    }
}

/// One form of [`one_of`]: `v` read as `T`, made the enum's variant by `make`.
pub fn form<T: serde::de::DeserializeOwned, E>(
    v: &serde_json::Value,
    make: impl FnOnce(T) -> E,
) -> Option<E> {
    T::deserialize(v).ok().map(make)
}

/// A JSON value in words, for a message.
fn given(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::String(s) => format!("the string {}", Value::String(s.clone())),
        Value::Array(a) => format!(
            "{v}, a list of {} value{}",
            a.len(),
            if a.len() == 1 { "" } else { "s" }
        ),
        Value::Object(_) => "an object".into(),
        other => other.to_string(),
    }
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

//! Settings that validate: every solver's `Settings` has a `builder()` whose
//! `build()` checks each value (after Clarabel's `DefaultSettingsBuilder`),
//! and a `validate()` that the solver itself calls before any work, so that a
//! `Settings` written as a struct literal is held to the same rules.

use thiserror::Error;

/// A setting outside what the engine accepts.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field} = {value}: {allowed}")]
pub struct SettingsError {
    /// The field, as the settings struct names it (`"samples"`,
    /// `"sqp.radius"`).
    pub field: &'static str,
    /// The value given.
    pub value: Value,
    /// What is allowed, in words ("must be at least 1").
    pub allowed: &'static str,
}

impl SettingsError {
    /// The same error under a nested name: `sqp` + `radius` → `sqp.radius`.
    pub(crate) fn within(self, parent: &'static str) -> Self {
        // The nested names are few and fixed: spelled out, not allocated.
        let field = match (parent, self.field) {
            ("sqp", "max_iterations") => "sqp.max_iterations",
            ("sqp", "radius") => "sqp.radius",
            ("sqp", "min_radius") => "sqp.min_radius",
            ("sqp", "fd_step") => "sqp.fd_step",
            ("sqp", "step_tolerance") => "sqp.step_tolerance",
            ("sqp", "reduction_tolerance") => "sqp.reduction_tolerance",
            (_, f) => f,
        };
        Self { field, ..self }
    }
}

/// A setting's value, as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A count (samples, iterations).
    Count(u64),
    /// A real number (a fraction, seconds, a radius).
    Number(f64),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Count(n) => write!(f, "{n}"),
            Value::Number(x) => write!(f, "{x}"),
        }
    }
}

impl From<usize> for Value {
    fn from(n: usize) -> Self {
        Value::Count(n as u64)
    }
}

impl From<u64> for Value {
    fn from(n: u64) -> Self {
        Value::Count(n)
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

/// `Err` unless `ok`.
pub(crate) fn require(
    ok: bool,
    field: &'static str,
    value: impl Into<Value>,
    allowed: &'static str,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(SettingsError {
            field,
            value: value.into(),
            allowed,
        })
    }
}

/// A builder's setter for each named field: `name(value)` sets it (an
/// `Option` field takes `Some(value)` or `None`).
macro_rules! setters {
    ($builder:ident { $($field:ident: $ty:ty),* $(,)? }) => {
        impl $builder {
            $(
                #[doc = concat!("Sets `", stringify!($field), "` (see the field's documentation).")]
                pub fn $field(mut self, value: $ty) -> Self {
                    self.0.$field = value;
                    self
                }
            )*
        }
    };
}
pub(crate) use setters;

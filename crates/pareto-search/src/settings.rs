//! Settings that validate: every solver's `Settings` has a `builder()` whose
//! `build()` checks each value (after Clarabel's `DefaultSettingsBuilder`),
//! and a `validate()` that the solver itself calls before any work, so that a
//! `Settings` written as a struct literal is held to the same rules.

use thiserror::Error;

/// A setting outside what the engine accepts.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{} = {value}: {allowed}", self.path())]
pub struct SettingsError {
    /// The settings the field belongs to when they sit inside others
    /// (`Some("sqp")` for a front's SQP settings), else `None`.
    pub within: Option<&'static str>,
    /// The field, as its settings struct names it (`"samples"`, `"radius"`).
    pub field: &'static str,
    /// The value given.
    pub value: Value,
    /// What is allowed, in words ("must be at least 1").
    pub allowed: &'static str,
}

impl SettingsError {
    /// The same error inside the settings named `parent` (`sqp`).
    pub(crate) fn within(self, parent: &'static str) -> Self {
        Self {
            within: Some(parent),
            ..self
        }
    }

    /// The field's full name: `sqp.radius` inside a front's settings,
    /// `samples` at the top.
    pub fn path(&self) -> String {
        match self.within {
            Some(parent) => format!("{parent}.{}", self.field),
            None => self.field.to_string(),
        }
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
            within: None,
            field,
            value: value.into(),
            allowed,
        })
    }
}

/// `samples` within a Sobol sample's range (1 to 2³², its index's width).
pub(crate) fn sample_count(samples: usize) -> Result<(), SettingsError> {
    require(
        (1..=crate::sample::SOBOL_MAX).contains(&samples),
        "samples",
        samples,
        "must be at least 1 and at most 4294967296 (2^32, the Sobol index's range)",
    )
}

/// A validating builder for a solver's `Settings` (which must have
/// `Default` and `validate`): `Settings::builder()`, a setter per named
/// field (`name(value)`; an `Option` field takes `Some(value)` or `None`)
/// and `build()`, which returns the settings when `validate` allows them.
macro_rules! builder {
    ($(#[$doc:meta])* $settings:ident => $builder:ident { $($field:ident: $ty:ty),* $(,)? }) => {
        impl $settings {
            /// The defaults, to change and build ([`SettingsBuilder::build`]).
            pub fn builder() -> $builder {
                $builder(Self::default())
            }
        }

        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $builder($settings);

        impl $builder {
            $(
                #[doc = concat!("Sets `", stringify!($field), "` (see the field's documentation).")]
                pub fn $field(mut self, value: $ty) -> Self {
                    self.0.$field = value;
                    self
                }
            )*

            /// The settings, when every value is allowed (`Settings::validate`).
            pub fn build(self) -> Result<$settings, SettingsError> {
                self.0.validate()?;
                Ok(self.0)
            }
        }
    };
}
pub(crate) use builder;

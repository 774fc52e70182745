//! The keys every study file has whatever its kind (`kind`, `description`,
//! `plots`), declared once: [`SharedKeys`]. The registry reads them off the
//! file ([`Keyed`]) and hands the rest of the object to the kind's own file
//! type, which declares only its own keys and still denies unknown ones.
//! The schema of a kind is its own keys after these ([`with_shared_keys`]).

use schemars::JsonSchema;
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

/// The keys every study file has, whatever its kind (their schema; the
/// values are read by [`Keyed`]).
#[derive(Debug, Clone, Default, PartialEq, JsonSchema)]
pub struct SharedKeys {
    /// The study's kind (the registry's names, [`crate::kinds::KINDS`]).
    pub kind: String,
    /// Free text, copied to the result.
    pub description: Option<String>,
    /// Directory for SVG figures (as `--plots`, which wins).
    pub plots: Option<String>,
}

impl SharedKeys {
    /// The keys' names, in the order the schema lists them.
    pub const NAMES: [&'static str; 3] = ["kind", "description", "plots"];
}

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

/// A study file: the shared keys, read here, and the kind's own file `F`,
/// which sees every other key of the object (so its
/// `deny_unknown_fields` names an unknown key, listing the shared keys with
/// its own as the allowed ones).
#[derive(Debug)]
pub struct Keyed<F> {
    /// The study's `kind`, if given (the registry checks it first).
    pub kind: Option<String>,
    /// Its description and figures directory.
    pub header: Header,
    /// The kind's own keys.
    pub file: F,
}

impl<'de, F: Deserialize<'de>> Deserialize<'de> for Keyed<F> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(KeyedVisitor(PhantomData))
    }
}

struct KeyedVisitor<F>(PhantomData<F>);

impl<'de, F: Deserialize<'de>> Visitor<'de> for KeyedVisitor<F> {
    type Value = Keyed<F>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a study object")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Keyed<F>, A::Error> {
        let mut shared = Read::default();
        let file = F::deserialize(de::value::MapAccessDeserializer::new(Rest {
            map,
            shared: &mut shared,
        }))?;
        Ok(Keyed {
            kind: shared.kind,
            header: Header::new(shared.description.flatten(), shared.plots.flatten()),
            file,
        })
    }
}

/// The shared keys' values as read (`Some` once seen, to refuse a second).
#[derive(Default)]
struct Read {
    kind: Option<String>,
    description: Option<Option<String>>,
    plots: Option<Option<String>>,
}

/// The study object without its shared keys, as the kind's file type reads it.
struct Rest<'s, A> {
    map: A,
    shared: &'s mut Read,
}

/// A key: a shared one (read here), or one of the kind's.
enum Key<V> {
    Shared(usize),
    Own(V),
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Rest<'_, A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let mut seed = Some(seed);
        loop {
            match self.map.next_key_seed(KeySeed(&mut seed))? {
                None => return Ok(None),
                Some(Key::Own(v)) => return Ok(Some(v)),
                Some(Key::Shared(i)) => self.read_shared(i)?,
            }
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }

    fn size_hint(&self) -> Option<usize> {
        self.map.size_hint()
    }
}

impl<'de, A: MapAccess<'de>> Rest<'_, A> {
    /// Reads the value of shared key `i` ([`SharedKeys::NAMES`]), refusing
    /// it twice (before its value, as serde refuses any key twice).
    fn read_shared(&mut self, i: usize) -> Result<(), A::Error> {
        let seen = match i {
            0 => self.shared.kind.is_some(),
            1 => self.shared.description.is_some(),
            _ => self.shared.plots.is_some(),
        };
        if seen {
            return Err(de::Error::duplicate_field(SharedKeys::NAMES[i]));
        }
        match i {
            0 => self.shared.kind = Some(self.map.next_value()?),
            1 => self.shared.description = Some(self.map.next_value()?),
            _ => self.shared.plots = Some(self.map.next_value()?),
        }
        Ok(())
    }
}

/// Reads a key: a shared one by its index, any other through the kind's
/// seed (taken only then, so the next key still has it).
struct KeySeed<'s, K>(&'s mut Option<K>);

impl<'de, K: DeserializeSeed<'de>> DeserializeSeed<'de> for KeySeed<'_, K> {
    type Value = Key<K::Value>;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl<'de, K: DeserializeSeed<'de>> Visitor<'de> for KeySeed<'_, K> {
    type Value = Key<K::Value>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a key")
    }

    fn visit_str<E: de::Error>(self, key: &str) -> Result<Self::Value, E> {
        if let Some(i) = SharedKeys::NAMES.iter().position(|n| *n == key) {
            return Ok(Key::Shared(i));
        }
        let seed = self.0.take().ok_or_else(|| E::custom("a key read twice"))?;
        match seed.deserialize(IntoDeserializer::<KeyError>::into_deserializer(key)) {
            Ok(v) => Ok(Key::Own(v)),
            Err(KeyError::Unknown { field, expected }) => {
                Err(E::custom(unknown_field(&field, expected)))
            }
            Err(KeyError::Other(m)) => Err(E::custom(m)),
        }
    }
}

/// serde's words for an unknown key, the shared keys listed first among
/// the allowed ones (as the schema lists them).
fn unknown_field(field: &str, own: &[&str]) -> String {
    let all: Vec<String> = SharedKeys::NAMES
        .iter()
        .chain(own)
        .map(|n| format!("`{n}`"))
        .collect();
    format!(
        "unknown field `{field}`, expected one of {}",
        all.join(", ")
    )
}

/// A kind's key refused by its file type: unknown (its own keys kept, to be
/// listed after the shared ones), or any other reason.
#[derive(Debug)]
enum KeyError {
    Unknown {
        field: String,
        expected: &'static [&'static str],
    },
    Other(String),
}

impl fmt::Display for KeyError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            KeyError::Unknown { field, expected } => f.write_str(&unknown_field(field, expected)),
            KeyError::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for KeyError {}

impl de::Error for KeyError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        KeyError::Other(msg.to_string())
    }
    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        KeyError::Unknown {
            field: field.into(),
            expected,
        }
    }
}

/// A kind's schema (`own`, its file type's) with the shared keys before its
/// own, `kind` fixed to `name` and required.
pub fn with_shared_keys(mut own: serde_json::Value, name: &str) -> serde_json::Value {
    let shared = serde_json::to_value(schemars::schema_for!(SharedKeys)).unwrap_or_default();
    let mut properties = serde_json::Map::new();
    if let Some(p) = shared["properties"].as_object() {
        properties.extend(p.clone());
    }
    properties.insert("kind".into(), serde_json::json!({"const": name}));
    if let Some(p) = own["properties"].as_object() {
        properties.extend(p.clone());
    }
    let mut required = vec![serde_json::json!("kind")];
    if let Some(r) = own["required"].as_array() {
        required.extend(r.iter().filter(|k| *k != "kind").cloned());
    }
    if let Some(o) = own.as_object_mut() {
        o.insert("required".into(), required.into());
        o.insert("properties".into(), properties.into());
        // The keys in the order a file type with the shared keys among its
        // own had them (schemars' order), the rest after.
        let mut rest = std::mem::take(o);
        for k in [
            "$schema",
            "required",
            "title",
            "description",
            "type",
            "properties",
            "additionalProperties",
        ] {
            if let Some(v) = rest.shift_remove(k) {
                o.insert(k.into(), v);
            }
        }
        o.extend(rest);
    }
    own
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Ctx;

    /// A kind's own keys, as a kind's file type declares them.
    #[derive(Debug, Deserialize, JsonSchema)]
    #[serde(deny_unknown_fields)]
    struct Own {
        /// A length, m.
        #[serde(default)]
        a: f64,
        b: Vec<u8>,
    }

    fn read(text: &str) -> Result<Keyed<Own>, String> {
        Ctx::new(Path::new("s.json"))
            .typed::<Keyed<Own>>(text)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn the_shared_keys_are_read_off_and_the_rest_reaches_the_kind() {
        let k = read(r#"{"b": [1], "kind": "x", "plots": "figs", "a": 2, "description": "d"}"#)
            .unwrap();
        assert_eq!(k.kind.as_deref(), Some("x"));
        assert_eq!(k.header, Header::new(Some("d".into()), Some("figs".into())));
        assert_eq!((k.file.a, k.file.b), (2.0, vec![1]));
        let bare = read(r#"{"b": []}"#).unwrap();
        assert_eq!((bare.kind, bare.header), (None, Header::default()));
    }

    #[test]
    fn an_unknown_key_is_named_with_every_allowed_key() {
        assert_eq!(
            read(r#"{"kind": "x", "bb": [], "b": []}"#).unwrap_err(),
            "s.json: bb: unknown field `bb`, expected one of `kind`, `description`, \
             `plots`, `a`, `b` at line 1 column 18"
        );
    }

    #[test]
    fn a_shared_key_is_checked_and_refused_twice() {
        assert_eq!(
            read(r#"{"description": 3, "b": []}"#).unwrap_err(),
            "s.json: description: expected a string, got 3 at line 1 column 17"
        );
        assert_eq!(
            read(r#"{"plots": "a", "plots": "b", "b": []}"#).unwrap_err(),
            "s.json: duplicate field `plots` at line 1 column 22"
        );
        // The kind's own keys keep serde's own checks.
        assert!(
            read(r#"{"kind": "x"}"#)
                .unwrap_err()
                .contains("missing field `b`")
        );
    }

    #[test]
    fn the_names_are_the_schema_s_keys() {
        let schema = serde_json::to_value(schemars::schema_for!(SharedKeys)).unwrap();
        let keys: Vec<&str> = schema["properties"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(keys, SharedKeys::NAMES);
    }

    #[test]
    fn a_kind_s_schema_has_the_shared_keys_first() {
        let own = serde_json::to_value(schemars::schema_for!(Own)).unwrap();
        let s = with_shared_keys(own, "x");
        let keys: Vec<&String> = s["properties"].as_object().unwrap().keys().collect();
        assert_eq!(keys, ["kind", "description", "plots", "a", "b"]);
        assert_eq!(s["properties"]["kind"], serde_json::json!({"const": "x"}));
        assert_eq!(s["required"], serde_json::json!(["kind", "b"]));
        assert_eq!(s["additionalProperties"], false);
        let order: Vec<&String> = s.as_object().unwrap().keys().collect();
        assert_eq!(
            order,
            [
                "$schema",
                "required",
                "title",
                "description",
                "type",
                "properties",
                "additionalProperties"
            ]
        );
        assert_eq!(
            s["properties"]["plots"]["description"],
            "Directory for SVG figures (as `--plots`, which wins)."
        );
    }
}

//! The registry of study kinds: which kinds this version knows, a study's
//! text parsed into its kind, and the JSON Schema of every kind's file.

use crate::error::StudyError;
use crate::study::kind::entry;
use crate::study::{Ctx, Entry, Study};
use std::path::Path;

/// Every study kind this version knows: adding a kind is one module in
/// [`crate::kinds`] and one line here.
pub const KINDS: &[Entry] = &[
    entry::<super::reproduce::Reproduce>(),
    entry::<super::evaluate::Evaluate>(),
    entry::<super::simulate::Simulate>(),
    entry::<super::pareto::Pareto>(),
    entry::<super::optimise::Optimise>(),
    entry::<super::sweep::Sweep>(),
    entry::<super::sensitivity::Sensitivity>(),
];

fn names() -> String {
    KINDS.iter().map(|k| k.name).collect::<Vec<_>>().join(", ")
}

/// The names of the kinds `which` selects, in words: "a", "a and b",
/// "a, b and c" (the CLI's messages name kinds from here, never by a list
/// of their own).
pub fn kinds_where(which: impl Fn(&Entry) -> bool) -> String {
    let names: Vec<&str> = KINDS.iter().filter(|k| which(k)).map(|k| k.name).collect();
    match names.as_slice() {
        [] => "no".into(),
        [one] => (*one).into(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

#[derive(serde::Deserialize)]
struct KindOnly {
    kind: Option<serde_json::Value>,
}

/// The value of `kind` when it is the object's first key (as every shipped
/// study and `optimize schema`'s examples have it), read without scanning
/// the rest: the kind's own parse reads the whole text, its syntax
/// included, next. None when the text does not open so.
fn leading_kind(text: &str) -> Option<serde_json::Value> {
    let rest = text.trim_start().strip_prefix('{')?;
    let mut key = serde_json::Deserializer::from_str(rest).into_iter::<String>();
    if key.next()?.ok()? != "kind" {
        return None;
    }
    let rest = rest[key.byte_offset()..].trim_start().strip_prefix(':')?;
    serde_json::Deserializer::from_str(rest)
        .into_iter::<serde_json::Value>()
        .next()?
        .ok()
}

/// Parses and validates study text; `path` is used in messages only.
pub fn parse(text: &str, path: &Path) -> Result<Box<dyn Study>, StudyError> {
    let ctx = Ctx::new(path).with_schema(schema);
    // A study that opens with its kind is read once, by its kind (a 20 000-
    // design study's scan for the kind alone took 40 % of its parse); when
    // that fails, a syntax error anywhere in the file is the error, as for
    // any other file. Otherwise syntax, then the top level's type, without
    // holding the whole file as a `Value` (a study of 10^5 designs would
    // take ~100 MB as one): a JSON object that parses is read once here.
    // Only a file that is not one is parsed again, and whole, for the
    // message (serde_json's `Value` names trailing commas and the like).
    if let Some(kind) = leading_kind(text) {
        return of_kind(Some(kind), text, &ctx).map_err(|e| syntax(text, &ctx).unwrap_or(e));
    }
    let kind = match serde_json::from_str::<KindOnly>(text) {
        Ok(k) if text.trim_start().starts_with('{') => k.kind,
        _ => {
            use serde::de::IgnoredAny;
            if serde_json::from_str::<std::collections::BTreeMap<String, IgnoredAny>>(text).is_err()
            {
                let top: serde_json::Value =
                    serde_json::from_str(text).map_err(|e| ctx.syntax(String::new(), e))?;
                if !top.is_object() {
                    return Err(ctx.value("(top level)", "a study must be a JSON object", &top));
                }
            }
            ctx.typed::<KindOnly>(text)?.kind
        }
    };
    of_kind(kind, text, &ctx)
}

/// The syntax error of `text`, if it has one, in serde_json's words for a
/// `Value` (which names trailing commas and the like); None when it parses.
fn syntax(text: &str, ctx: &Ctx) -> Option<StudyError> {
    serde_json::from_str::<serde::de::IgnoredAny>(text)
        .is_err()
        .then(|| serde_json::from_str::<serde_json::Value>(text).err())
        .flatten()
        .map(|e| ctx.syntax(String::new(), e))
}

/// `text` parsed by the kind `kind` names.
fn of_kind(
    kind: Option<serde_json::Value>,
    text: &str,
    ctx: &Ctx,
) -> Result<Box<dyn Study>, StudyError> {
    let name = match &kind {
        Some(serde_json::Value::String(s)) => s.as_str(),
        Some(other) => return Err(ctx.value("kind", "must be a string", other)),
        None => {
            return Err(ctx.value(
                "kind",
                &format!("missing; one of {}", names()),
                &serde_json::Value::Null,
            ));
        }
    };
    match KINDS.iter().find(|k| k.name == name) {
        Some(k) => (k.parse)(text, ctx),
        None => Err(ctx.value(
            "kind",
            &format!("unknown study kind; one of {}", names()),
            &serde_json::Value::String(name.into()),
        )),
    }
}

/// The JSON Schema of study files: one alternative per kind, each with its
/// `kind` fixed, unknown keys forbidden (as the parser does).
pub fn schema() -> serde_json::Value {
    let mut defs = serde_json::Map::new();
    let mut one_of = Vec::new();
    for k in KINDS {
        let mut a = (k.schema)();
        // shift_remove: each alternative keeps its keys' order.
        if let Some(serde_json::Value::Object(d)) =
            a.as_object_mut().and_then(|o| o.shift_remove("$defs"))
        {
            defs.extend(d);
        }
        if let Some(o) = a.as_object_mut() {
            o.shift_remove("$schema");
        }
        one_of.push(a);
    }
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "optimize study file",
        "description": "A study for the optimize tool: its kind selects the job; docs/study-format.md explains every key with units and defaults.",
        "oneOf": one_of,
        "$defs": defs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        match parse(text, Path::new("s.json")) {
            Ok(_) => panic!("{text} parsed"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn the_kind_is_read_from_the_first_key_alone() {
        let kind = |t: &str| leading_kind(t).map(|v| v.to_string());
        assert_eq!(
            kind(r#" { "kind" : "evaluate", "designs": [1,"#).as_deref(),
            Some(r#""evaluate""#)
        );
        assert_eq!(kind(r#"{"kind": 3}"#).as_deref(), Some("3"));
        assert_eq!(kind(r#"{"designs": [], "kind": "evaluate"}"#), None);
        assert_eq!(kind(r#"["kind", "evaluate"]"#), None);
        assert_eq!(kind(r#"{"kind" "evaluate"}"#), None);
    }

    /// A study read by its leading kind gives the errors of one that is
    /// not: a syntax error anywhere (after a kind error too), characters
    /// after the object.
    #[test]
    fn a_leading_kind_keeps_the_syntax_errors() {
        let d = r#"{"delta": 1, "chi": 5, "varsigma": 0.01, "u_h": 0.1, "xi": 0.3}"#;
        let first = format!(r#"{{"kind": "evaluate", "designs": [{d},]}}"#);
        let last = format!(r#"{{"designs": [{d},], "kind": "evaluate"}}"#);
        assert!(
            error(&first).contains("trailing comma"),
            "{}",
            error(&first)
        );
        assert!(error(&last).contains("trailing comma"), "{}", error(&last));
        let after = format!(r#"{{"kind": "evaluate", "designs": [{d}]}} x"#);
        assert!(
            error(&after).contains("trailing characters"),
            "{}",
            error(&after)
        );
        let truncated = format!(r#"{{"kind": "evaluate", "designs": [{d}"#);
        assert!(
            error(&truncated).contains("EOF while parsing"),
            "{}",
            error(&truncated)
        );
        let unknown = r#"{"kind": "nope", "designs": [1,]}"#;
        assert!(
            error(unknown).contains("trailing comma"),
            "{}",
            error(unknown)
        );
        let valid = format!(r#"{{"kind": "evaluate", "designs": [{d}]}}"#);
        assert!(parse(&valid, Path::new("s.json")).is_ok());
    }

    #[test]
    fn an_unknown_key_of_any_kind_is_one_line_naming_it_and_the_allowed_keys() {
        for k in KINDS {
            let e = error(&format!(r#"{{"kind": "{}", "zzz": 1}}"#, k.name));
            assert!(!e.contains('\n'), "{e}");
            assert!(
                e.contains(
                    "zzz: unknown field `zzz`, expected one of `kind`, `description`, `plots`"
                ),
                "{}: {e}",
                k.name
            );
        }
    }

    #[test]
    fn the_shared_keys_reach_every_kind_s_header() {
        let s = parse(
            r#"{"plots": "figs", "kind": "reproduce", "description": "d"}"#,
            Path::new("s.json"),
        )
        .unwrap();
        assert_eq!(s.kind(), "reproduce");
        assert_eq!(s.header().description.as_deref(), Some("d"));
        assert_eq!(s.header().plots(), Some(Path::new("figs")));
        assert!(error(r#"{"kind": "reproduce", "plots": 1}"#).contains("plots: expected a string"));
    }

    #[test]
    fn every_kind_s_schema_lists_the_shared_keys_then_its_own() {
        let schema = schema();
        let alternatives = schema["oneOf"].as_array().unwrap();
        assert_eq!(alternatives.len(), KINDS.len());
        for (a, k) in alternatives.iter().zip(KINDS) {
            let keys: Vec<&String> = a["properties"].as_object().unwrap().keys().collect();
            assert_eq!(keys[..3], ["kind", "description", "plots"], "{}", k.name);
            assert_eq!(a["properties"]["kind"]["const"], k.name);
            assert_eq!(a["required"][0], "kind");
            assert_eq!(a["additionalProperties"], false);
            let order: Vec<&String> = a.as_object().unwrap().keys().collect();
            assert_eq!(
                order,
                [
                    "required",
                    "title",
                    "description",
                    "type",
                    "properties",
                    "additionalProperties"
                ],
                "{}",
                k.name
            );
        }
    }
}

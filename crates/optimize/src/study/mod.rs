//! Study files: the shared pieces (vehicle, road, model, designs, element),
//! each resolving itself once, the kind trait, and the registry of kinds.
//! Each kind's own file type, validation, run and figures live in
//! [`crate::kinds`].

pub mod ctx;
pub mod designs;
pub mod element;
mod header;
pub mod kind;
pub mod metrics;
pub mod model;
pub mod plausible;
pub mod road;
pub mod scenario;
pub mod vehicle;

pub use ctx::{All, Ctx, each};
pub use header::Header;
pub use kind::{Entry, Env, Extras, Figure, Sharding, Study, StudyKind, Work};

use crate::error::StudyError;
use crate::kinds;
use kind::entry;
use std::path::Path;

/// Every study kind this version knows: adding a kind is one module in
/// [`crate::kinds`] and one line here.
pub const KINDS: &[Entry] = &[
    entry::<kinds::reproduce::Reproduce>(),
    entry::<kinds::evaluate::Evaluate>(),
    entry::<kinds::simulate::Simulate>(),
    entry::<kinds::pareto::Pareto>(),
    entry::<kinds::optimise::Optimise>(),
    entry::<kinds::sweep::Sweep>(),
];

fn names() -> String {
    KINDS.iter().map(|k| k.name).collect::<Vec<_>>().join(", ")
}

#[derive(serde::Deserialize)]
struct KindOnly {
    kind: Option<serde_json::Value>,
}

/// Reads, parses and validates a study file.
pub fn load(path: &Path) -> Result<Box<dyn Study>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and validates study text; `path` is used in messages only.
pub fn parse(text: &str, path: &Path) -> Result<Box<dyn Study>, StudyError> {
    let ctx = Ctx::new(path);
    // Syntax, then the top level's type, without holding the whole file as
    // a `Value` (a study of 10^5 designs would take ~100 MB as one): a
    // JSON object that parses is read once here. Only a file that is not
    // one is parsed again, and whole, for the message (serde_json's `Value`
    // names trailing commas and the like).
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
        Some(k) => (k.parse)(text, &ctx),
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
        if let Some(serde_json::Value::Object(d)) =
            a.as_object_mut().and_then(|o| o.remove("$defs"))
        {
            defs.extend(d);
        }
        if let Some(o) = a.as_object_mut() {
            o.remove("$schema");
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

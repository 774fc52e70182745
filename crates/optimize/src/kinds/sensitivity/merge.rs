//! The merge of a sensitivity study's shards (`optimize merge`): their
//! rows joined in the design's order, then analysed by the function one
//! run uses, so the merged result is the unsharded run's byte for byte
//! (provenance aside).

use super::analysis::{self, OWN};
use super::plan::Plan;
use super::run::Row;
use super::table::{self, Labels};
use crate::output::field_text;
use crate::study::sharding::{FrontMerge, Joined, PieceError, Pieces};
use std::collections::BTreeMap;

/// How a sensitivity study's shards merge ([`crate::study::Sharding::Front`]).
pub(super) const ROWS: FrontMerge = FrontMerge {
    field: "rows",
    own: OWN,
    merge,
};

fn merge(pieces: &Pieces) -> Result<Joined, PieceError> {
    let first = pieces.shards.first().ok_or_else(|| PieceError {
        path: Default::default(),
        message: "no shard results given".into(),
    })?;
    let plan: Plan = first.read("sample")?;
    let mut rows: Vec<Row> = Vec::with_capacity(plan.rows);
    let mut texts = Vec::new();
    for s in pieces.shards {
        let piece: Vec<Row> = s.read("rows")?;
        if !piece.is_empty() {
            texts.push(inner(s.raw("rows").unwrap_or("[]")));
        }
        rows.extend(piece);
    }
    if rows.len() != plan.rows {
        return Err(first.error(format!(
            "the shards hold {} rows of a design of {}",
            rows.len(),
            plan.rows
        )));
    }
    let analysis = analysis::analyse(&plan, &rows);
    let a = serde_json::to_value(&analysis)
        .map_err(|e| first.error(format!("the merged analysis cannot be written: {e}")))?;
    let units: BTreeMap<String, String> = first.read("units")?;
    let conventions: serde_json::Value = first.read("conventions")?;
    let labels = Labels {
        units: &units,
        blend: conventions["blend"].as_str().unwrap_or("none"),
    };
    let csv = table::csv(&plan, &analysis, &labels);
    let mut fields: Vec<(&'static str, Option<String>)> = vec![(
        "rows",
        // The rows as the shards wrote them (not written again from the
        // numbers read: the text is the one a single run writes).
        Some(if texts.is_empty() {
            "[]".into()
        } else {
            format!("[{}\n  ]", texts.join(","))
        }),
    )];
    for key in &OWN[1..] {
        fields.push((key, a.get(*key).map(field_text)));
    }
    // A shard's reason (its indices are pending) is not the merged result's.
    fields.push(("reason", None));
    Ok(Joined {
        fields,
        rows: rows.len(),
        csv: Some(csv),
    })
}

/// The elements of a list written at depth 1 (`[\n    {…},\n    {…}\n  ]`):
/// the text between its brackets, without the line break before `]`.
fn inner(list: &str) -> &str {
    let t = list.trim();
    let t = t.strip_prefix('[').unwrap_or(t);
    let t = t.strip_suffix(']').unwrap_or(t);
    t.trim_end()
}

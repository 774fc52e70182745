//! The shards' results read and checked, each on its own (a shard's
//! result, complete, its piece where it says) and against the first (the
//! same study, tool version and split, every field but the counts and the
//! kind's own equal), then put in shard order.

use super::{MergeError, bad, scan, sharding, summed};
use crate::shard::{Shard, ShardRecord};
use crate::study::Sharding;
use crate::study::sharding::Piece;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The envelope's own fields, made anew for the merged result.
const ENVELOPE: &[&str] = &["complete", "reason", "provenance"];

/// A field of a result as it stands in the file; `None` at the rows' place.
pub(super) type Fields = Vec<(String, Option<String>)>;

/// The provenance a shard's result carries.
#[derive(Debug, Deserialize)]
pub(super) struct ProvenanceIn {
    pub(super) tool: String,
    pub(super) version: String,
    pub(super) kind: String,
    pub(super) study_fnv1a64: String,
    pub(super) seed: Option<u64>,
    pub(super) threads: usize,
    pub(super) wall_time_s: f64,
    pub(super) shard: Option<ShardRecord>,
}

/// One checked shard.
pub(super) struct ShardDoc {
    pub(super) path: PathBuf,
    pub(super) fields: Fields,
    pub(super) rows: usize,
    pub(super) record: ShardRecord,
    pub(super) provenance: ProvenanceIn,
}

impl ShardDoc {
    pub(super) fn piece(&self) -> Piece<'_> {
        Piece {
            path: &self.path,
            fields: &self.fields,
        }
    }

    pub(super) fn raw(&self, key: &str) -> Option<&str> {
        self.piece().raw(key)
    }
}

/// Reads a result document as a stream ([`scan`]): every field's text but
/// the rows', which go one by one to `on_row` (or are only checked and
/// counted). The
/// rows' field is the one the document's kind streams
/// ([`crate::study::Sharding::Rows`]).
pub(super) fn read(path: &Path, on_row: Option<OnRow>) -> Result<(Fields, usize), MergeError> {
    let file = std::fs::File::open(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    let rows_key = |kind: &str| match sharding(kind) {
        Sharding::Rows(field) => Some(field),
        _ => None,
    };
    // The first pass checks every row and counts them; the second, over
    // files already checked, copies them.
    let mut count = |_: &[u8]| Ok(());
    let (check, on_row): (bool, OnRow) = match on_row {
        Some(f) => (false, f),
        None => (true, &mut count),
    };
    scan::scan(file, rows_key, check, on_row).map_err(|e| bad(path, e))
}

/// What is done with each row's text.
pub(super) type OnRow<'a> = &'a mut dyn FnMut(&[u8]) -> std::io::Result<()>;

/// Reads and checks one shard's result on its own.
pub(super) fn check(path: &Path) -> Result<ShardDoc, MergeError> {
    let (fields, rows) = read(path, None)?;
    let get = |key: &str| {
        fields
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.as_deref())
    };
    let provenance: ProvenanceIn = get("provenance")
        .and_then(|p| serde_json::from_str(p).ok())
        .ok_or_else(|| bad(path, "not a result of optimize (no provenance)"))?;
    let Some(record) = provenance.shard.clone() else {
        return Err(bad(
            path,
            "not a shard's result (its provenance has no \"shard\"): \
             only results of runs with --shard I/N are merged",
        ));
    };
    if !fields.iter().any(|(k, _)| *k == record.rows) {
        return Err(bad(
            path,
            format!("has no list \"{}\" of rows to merge", record.rows),
        ));
    }
    let shard = Shard::new(record.index, record.count).map_err(|e| bad(path, e))?;
    let range = shard.range(record.of);
    if [range.start, range.end] != record.range {
        return Err(bad(
            path,
            format!(
                "shard {shard} of {} items should hold items {}..{}, it says {}..{}",
                record.of, range.start, range.end, record.range[0], record.range[1]
            ),
        ));
    }
    let complete: bool = get("complete")
        .and_then(|c| serde_json::from_str(c).ok())
        .unwrap_or(false);
    if !complete {
        let reason: String = get("reason")
            .and_then(|r| serde_json::from_str(r).ok())
            .unwrap_or_else(|| "no reason given".into());
        return Err(bad(
            path,
            format!(
                "shard {shard} is partial ({reason}): rerun it with --shard {shard} and merge again"
            ),
        ));
    }
    Ok(ShardDoc {
        path: path.to_path_buf(),
        fields,
        rows,
        record,
        provenance,
    })
}

/// Checks that `doc` comes from the same study and run as `first`.
pub(super) fn same_study(first: &ShardDoc, doc: &ShardDoc) -> Result<(), MergeError> {
    let (a, b) = (&first.provenance, &doc.provenance);
    let differs = |what: &str, x: &dyn std::fmt::Display, y: &dyn std::fmt::Display| {
        bad(
            &doc.path,
            format!(
                "from another run: its {what} is {y}, {}'s is {x}",
                first.path.display()
            ),
        )
    };
    if a.kind != b.kind || a.study_fnv1a64 != b.study_fnv1a64 {
        return Err(differs(
            "study (kind, study_fnv1a64)",
            &format!("{} {}", a.kind, a.study_fnv1a64),
            &format!("{} {}", b.kind, b.study_fnv1a64),
        ));
    }
    if a.tool != b.tool || a.version != b.version {
        return Err(differs("tool version", &a.version, &b.version));
    }
    if first.record.count != doc.record.count || first.record.of != doc.record.of {
        return Err(bad(
            &doc.path,
            format!(
                "a piece of {} items split into {} shards, {}'s of {} items into {} \
                 (merge the shards of one split)",
                doc.record.of,
                doc.record.count,
                first.path.display(),
                first.record.of,
                first.record.count
            ),
        ));
    }
    let keys = |d: &ShardDoc| d.fields.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>();
    if keys(first) != keys(doc) {
        return Err(differs(
            "list of fields",
            &keys(first).join(", "),
            &keys(doc).join(", "),
        ));
    }
    let own: &[&str] = match sharding(&a.kind) {
        Sharding::Front(m) => m.own,
        _ => &[],
    };
    for (key, raw) in &first.fields {
        let key_ = key.as_str();
        if summed(&a.kind).contains(&key_) || ENVELOPE.contains(&key_) || own.contains(&key_) {
            continue;
        }
        if let Some(raw) = raw
            && doc.raw(key) != Some(raw.as_str())
        {
            return Err(bad(
                &doc.path,
                format!(
                    "from another run: its \"{key}\" differs from {}'s (another --seed?)",
                    first.path.display()
                ),
            ));
        }
    }
    Ok(())
}

/// The shards in their order, each once and none missing.
pub(super) fn in_order(docs: &[ShardDoc]) -> Result<Vec<&ShardDoc>, MergeError> {
    let first = &docs[0];
    let count = first.record.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (i, d) in docs.iter().enumerate() {
        if let Some(j) = by_index[d.record.index] {
            return Err(bad(
                &d.path,
                format!(
                    "shard {}/{count} again ({} holds it too; give each shard once)",
                    d.record.index,
                    docs[j].path.display()
                ),
            ));
        }
        by_index[d.record.index] = Some(i);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| by_index[i].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        let many = missing.len() > 1;
        let rerun = if many {
            "run them with --shard I/N".to_string()
        } else {
            format!("run it with --shard {}", missing[0])
        };
        return Err(MergeError::Missing(format!(
            "shard{} {} {} missing (the {} study of {}, study_fnv1a64 {}): none of the {} \
             files given holds {}; {rerun} and merge again",
            if many { "s" } else { "" },
            missing.join(", "),
            if many { "are" } else { "is" },
            first.provenance.kind,
            first.path.display(),
            first.provenance.study_fnv1a64,
            docs.len(),
            if many { "them" } else { "it" },
        )));
    }
    Ok(by_index.iter().flatten().map(|&i| &docs[i]).collect())
}

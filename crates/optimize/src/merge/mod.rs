//! `optimize merge`: the results of a study's shards into the one result an
//! unsharded run writes.
//!
//! Each shard's result is read twice as a stream, never whole (`scan`):
//! once to check it (JSON, same study, tool version and pieces, complete,
//! every field but the counts equal to the first shard's), once to copy its
//! rows as they stand.
//! The merged document is the first shard's with the rows of every shard in
//! order, the counts the kind names (`StudyKind::SUMMED`) summed and a new
//! provenance, so it is byte for byte the unsharded run's apart from the
//! provenance (tested). A CSV table beside the shards is merged likewise.
//! Shards that each keep a piece of one result ([`Sharding::Front`], a
//! pareto study's exploration) are joined by their kind's own merge
//! ([`crate::study::FrontMerge`]): this module knows no kind, only the
//! registry's entries.

use crate::error::RunError;
use crate::output::{AtomicFile, JsonStream, field_text};
use crate::study::Sharding;
use crate::study::sharding::{Joined, Piece, PieceError, Pieces};
use serde::Serialize;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

/// How the shards' kind merges.
fn sharding(kind: &str) -> Sharding {
    crate::kinds::KINDS
        .iter()
        .find(|k| k.name == kind)
        .map_or(Sharding::None, |k| k.sharding)
}

/// The fields of the shards' kind that count work, summed by the merge
/// ([`crate::study::StudyKind::SUMMED`]).
fn summed(kind: &str) -> &'static [&'static str] {
    crate::kinds::KINDS
        .iter()
        .find(|k| k.name == kind)
        .map_or(&[], |k| k.summed)
}

/// Why shards cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// One file is not a usable shard (unreadable, not a shard's result,
    /// partial, from another study, a duplicate).
    #[error("{}: {message}", path.display())]
    Shard {
        /// The shard's result file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// The set of shards is incomplete.
    #[error("{0}")]
    Missing(String),
    /// Writing the merged result failed.
    #[error(transparent)]
    Write(#[from] RunError),
}

impl From<PieceError> for MergeError {
    fn from(e: PieceError) -> Self {
        MergeError::Shard {
            path: e.path,
            message: e.message,
        }
    }
}

fn bad(path: &Path, message: impl Into<String>) -> MergeError {
    MergeError::Shard {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

mod scan;
mod shards;

use shards::{ShardDoc, check, in_order, read, same_study};

/// The merged result's provenance (the keys of an unsharded run's, the
/// shard's record replaced by their number).
#[derive(Debug, Serialize)]
struct MergedProvenance<'a> {
    tool: &'a str,
    version: &'a str,
    kind: &'a str,
    study_fnv1a64: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    /// The most threads any shard ran on.
    threads: usize,
    /// Summed over the shards.
    evaluations: u64,
    /// The shards' wall times summed, s.
    wall_time_s: f64,
    merged_shards: usize,
}

/// What [`merge`] wrote.
#[derive(Debug)]
pub struct Merged {
    /// Shards merged.
    pub shards: usize,
    /// Rows written.
    pub rows: usize,
    /// The CSV table written beside the result, if the shards had one.
    pub csv: Option<PathBuf>,
}

/// Merges the shards' results at `paths` into `out` (and their CSV tables,
/// `<shard>.csv`, into `out` with `.csv`). Every check runs before anything
/// is written; an error leaves nothing at `out`.
pub fn merge(paths: &[PathBuf], out: &Path) -> Result<Merged, MergeError> {
    not_onto_a_shard(paths, out)?;
    let docs = paths
        .iter()
        .map(|p| check(p))
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = docs.first() else {
        return Err(MergeError::Missing("no shard results given".into()));
    };
    for d in &docs[1..] {
        same_study(first, d)?;
    }
    let order = in_order(&docs)?;
    let csvs = csv_paths(&order)?;
    let sums = sum_counts(&order)?;
    let provenance = merged_provenance(&order, &sums);
    // A kind whose shards keep pieces of one result joins them itself.
    let joined = match sharding(&first.provenance.kind) {
        Sharding::Front(m) => {
            let shards: Vec<Piece> = order.iter().map(|d| d.piece()).collect();
            Some((m.merge)(&Pieces {
                shards: &shards,
                of: first.record.of,
                evaluations: provenance.evaluations,
            })?)
        }
        Sharding::None | Sharding::Rows(_) => None,
    };
    let file = AtomicFile::create(out)?;
    let mut json = JsonStream::new(file).map_err(io(out))?;
    let rows = write_fields(&order, &sums, &provenance, joined.as_ref(), &mut json, out)?;
    let file = json.finish().map_err(io(out))?;
    // A piece of one result has no table to merge, unless its kind makes
    // the merged result's table anew.
    let csv = match (csvs, joined.as_ref()) {
        (Some(paths), None) => {
            let target = out.with_extension("csv");
            let mut csv = AtomicFile::create(&target)?;
            copy_csv(&paths, &mut csv).map_err(|(p, e)| bad(&p, e))?;
            Some((csv, target))
        }
        (
            Some(_),
            Some(Joined {
                csv: Some(text), ..
            }),
        ) => {
            let target = out.with_extension("csv");
            let mut csv = AtomicFile::create(&target)?;
            csv.write_all(text.as_bytes()).map_err(io(&target))?;
            Some((csv, target))
        }
        _ => None,
    };
    let csv = match csv {
        Some((f, target)) => {
            f.commit()?;
            Some(target)
        }
        None => None,
    };
    file.commit()?;
    Ok(Merged {
        shards: order.len(),
        rows,
        csv,
    })
}

/// A write error at `path`.
fn io(path: &Path) -> impl Fn(std::io::Error) -> MergeError + '_ {
    move |source| {
        MergeError::Write(RunError::Write {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// Refuses an `out` that would replace a shard (or a shard's table).
fn not_onto_a_shard(paths: &[PathBuf], out: &Path) -> Result<(), MergeError> {
    let same = |a: &Path, b: &Path| match (std::fs::canonicalize(a), b.parent()) {
        (Ok(a), Some(dir)) => std::fs::canonicalize(if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        })
        .is_ok_and(|d| b.file_name().is_some_and(|n| d.join(n) == a)),
        _ => false,
    };
    for p in paths {
        if same(p, out) || same(&p.with_extension("csv"), &out.with_extension("csv")) {
            return Err(bad(
                p,
                format!(
                    "is a shard being merged: --out {} would replace it (write the merge elsewhere)",
                    out.display()
                ),
            ));
        }
    }
    Ok(())
}

/// The counts the kind sums ([`crate::study::StudyKind::SUMMED`]), over the
/// shards that have them.
fn sum_counts(order: &[&ShardDoc]) -> Result<Vec<(&'static str, u64)>, MergeError> {
    let mut sums = Vec::new();
    for key in summed(&order[0].provenance.kind) {
        let mut total: Option<u64> = None;
        for d in order {
            if let Some(raw) = d.raw(key) {
                let n: u64 = raw
                    .parse()
                    .map_err(|_| bad(&d.path, format!("\"{key}\" is not a whole number: {raw}")))?;
                total = Some(total.unwrap_or(0) + n);
            }
        }
        if let Some(t) = total {
            sums.push((*key, t));
        }
    }
    Ok(sums)
}

/// The merged result's provenance.
fn merged_provenance<'a>(order: &[&'a ShardDoc], sums: &[(&str, u64)]) -> MergedProvenance<'a> {
    let first = &order[0].provenance;
    MergedProvenance {
        tool: &first.tool,
        version: &first.version,
        kind: &first.kind,
        study_fnv1a64: &first.study_fnv1a64,
        seed: first.seed,
        threads: order
            .iter()
            .map(|d| d.provenance.threads)
            .max()
            .unwrap_or(1),
        evaluations: sums
            .iter()
            .find(|(k, _)| *k == "evaluations")
            .map_or(0, |s| s.1),
        wall_time_s: order.iter().map(|d| d.provenance.wall_time_s).sum(),
        merged_shards: order.len(),
    }
}

/// Writes the merged document: every field of the first shard's in its
/// order, the fields the kind made anew (`joined`) as it made them, the
/// rows of every shard in order, the counts summed and the provenance new.
/// Returns the rows written (or the merged list's length).
fn write_fields(
    order: &[&ShardDoc],
    sums: &[(&str, u64)],
    provenance: &MergedProvenance,
    joined: Option<&Joined>,
    json: &mut JsonStream<impl Write>,
    out: &Path,
) -> Result<usize, MergeError> {
    let mut rows = joined.map_or(0, |j| j.rows);
    for (key, raw) in &order[0].fields {
        let made = joined.and_then(|j| j.fields.iter().find(|(k, _)| k == key));
        let text = match (made, raw) {
            (Some((_, Some(text))), _) => text.clone(),
            (Some((_, None)), _) => continue,
            (None, None) => {
                rows += copy_rows(key, order, json, out)?;
                continue;
            }
            (None, Some(_)) if key == "complete" => "true".into(),
            (None, Some(_)) if key == "provenance" => field_text(provenance),
            (None, Some(raw)) => match sums.iter().find(|(k, _)| k == key) {
                Some((_, total)) => total.to_string(),
                None => raw.clone(),
            },
        };
        json.field_raw(key, &text).map_err(io(out))?;
    }
    Ok(rows)
}

/// Copies the rows of list `key` of every shard, in order, as they stand.
fn copy_rows(
    key: &str,
    order: &[&ShardDoc],
    json: &mut JsonStream<impl Write>,
    out: &Path,
) -> Result<usize, MergeError> {
    json.begin_rows(key).map_err(io(out))?;
    let mut rows = 0;
    for d in order {
        let (_, n) = read(
            &d.path,
            Some(&mut |row| {
                let text = std::str::from_utf8(row).map_err(std::io::Error::other)?;
                json.row_raw(text)
            }),
        )?;
        if n != d.rows {
            return Err(bad(&d.path, "changed while being merged"));
        }
        rows += n;
    }
    json.end_rows().map_err(io(out))?;
    Ok(rows)
}

/// The shards' CSV tables (`<shard>.csv`), if any shard has one: then
/// every shard must.
fn csv_paths(order: &[&ShardDoc]) -> Result<Option<Vec<PathBuf>>, MergeError> {
    let paths: Vec<PathBuf> = order.iter().map(|d| d.path.with_extension("csv")).collect();
    let Some(has) = paths.iter().find(|p| p.is_file()) else {
        return Ok(None);
    };
    if let Some(p) = paths.iter().find(|p| !p.is_file()) {
        return Err(bad(
            p,
            format!(
                "missing: {} has its CSV table beside it, so every shard must",
                has.display()
            ),
        ));
    }
    Ok(Some(paths))
}

/// Copies the tables' lines, the header once (every header the same).
fn copy_csv(paths: &[PathBuf], out: &mut dyn Write) -> Result<(), (PathBuf, String)> {
    let mut header: Option<Vec<u8>> = None;
    for p in paths {
        let err = |e: std::io::Error| (p.clone(), format!("cannot read: {e}"));
        let mut r = BufReader::with_capacity(1 << 20, std::fs::File::open(p).map_err(err)?);
        let mut line = Vec::new();
        r.read_until(b'\n', &mut line).map_err(err)?;
        match &header {
            None => {
                out.write_all(&line).map_err(err)?;
                header = Some(line);
            }
            Some(h) if *h != line => {
                return Err((
                    p.clone(),
                    "its header differs from the first shard's table".into(),
                ));
            }
            Some(_) => {}
        }
        std::io::copy(&mut r, out).map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::shards::ProvenanceIn;
    use super::*;
    use crate::shard::ShardRecord;

    fn shard(fields: &[(&str, &str)]) -> ShardDoc {
        ShardDoc {
            path: "s0.json".into(),
            fields: fields
                .iter()
                .map(|(k, v)| (k.to_string(), Some(v.to_string())))
                .collect(),
            rows: 0,
            record: ShardRecord {
                index: 0,
                count: 2,
                rows: "front".into(),
                range: [0, 2],
                of: 4,
            },
            provenance: ProvenanceIn {
                tool: "optimize".into(),
                version: "0".into(),
                kind: "x".into(),
                study_fnv1a64: "f".into(),
                seed: None,
                threads: 3,
                wall_time_s: 1.5,
                shard: None,
            },
        }
    }

    #[test]
    fn the_fields_a_kind_makes_anew_replace_the_first_shard_s() {
        let doc = shard(&[
            ("kind", "\"x\""),
            ("front", "[1]"),
            ("evaluations", "3"),
            ("note", "\"kept\""),
            ("complete", "false"),
            ("reason", "\"r\""),
            ("provenance", "{}"),
        ]);
        let order = [&doc];
        let sums = [("evaluations", 7)];
        let provenance = merged_provenance(&order, &sums);
        let joined = Joined {
            fields: vec![("front", Some("[2]".into())), ("reason", None)],
            rows: 1,
            csv: None,
        };
        let mut json = JsonStream::new(Vec::new()).unwrap();
        let rows = write_fields(
            &order,
            &sums,
            &provenance,
            Some(&joined),
            &mut json,
            Path::new("m.json"),
        )
        .unwrap();
        let text = String::from_utf8(json.finish().unwrap()).unwrap();
        assert_eq!(rows, 1);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        // The made field in the first shard's place, the one left out gone.
        assert_eq!(
            keys,
            [
                "kind",
                "front",
                "evaluations",
                "note",
                "complete",
                "provenance"
            ]
        );
        assert_eq!(v["front"], serde_json::json!([2]));
        assert_eq!(v["evaluations"], 7);
        assert_eq!(v["note"], "kept");
        assert_eq!(v["complete"], true);
        assert_eq!(v["provenance"]["evaluations"], 7);
        assert_eq!(v["provenance"]["merged_shards"], 1);
        assert_eq!(v["provenance"]["threads"], 3);
    }

    #[test]
    fn a_piece_error_is_the_shard_s_one_line() {
        let e: MergeError = doc_error();
        assert_eq!(e.to_string(), "s0.json: has no \"front\"");
    }

    fn doc_error() -> MergeError {
        let doc = shard(&[("kind", "\"x\"")]);
        doc.piece()
            .read::<serde_json::Value>("front")
            .unwrap_err()
            .into()
    }
}

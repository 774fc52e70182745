//! `optimize merge`: the results of a study's shards into the one result an
//! unsharded run writes.
//!
//! Each shard's result is read twice as a stream, never whole ([`scan`]):
//! once to check it (JSON, same study, tool version and pieces, complete,
//! every field but the counts equal to the first shard's), once to copy its
//! rows as they stand.
//! The merged document is the first shard's with the rows of every shard in
//! order, the counts the kind names (`StudyKind::SUMMED`) summed and a new
//! provenance, so it is byte for byte the unsharded run's apart from the
//! provenance (tested). A CSV table beside the shards is merged likewise.
//! Shards of a Pareto study's exploration ([`Sharding::Front`]) merge into
//! the non-dominated union of their fronts, with its hypervolume and
//! verdict counts recomputed: the front of the whole sample.

use crate::error::RunError;
use crate::output::{AtomicFile, JsonStream};
use crate::shard::{Shard, ShardRecord};
use crate::study::Sharding;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

/// The envelope's own fields, made anew for the merged result.
const ENVELOPE: &[&str] = &["complete", "reason", "provenance"];

/// A front shard's fields that are its piece's own, made anew for the merge.
const FRONT_FIELDS: &[&str] = &[
    "front",
    "hypervolume",
    "verdicts",
    "sampled_front",
    "per_point",
    "warnings",
];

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

fn bad(path: &Path, message: impl Into<String>) -> MergeError {
    MergeError::Shard {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

mod scan;

/// A field of a result as it stands in the file; `None` at the rows' place.
type Fields = Vec<(String, Option<String>)>;

/// The provenance a shard's result carries.
#[derive(Debug, Deserialize)]
struct ProvenanceIn {
    tool: String,
    version: String,
    kind: String,
    study_fnv1a64: String,
    seed: Option<u64>,
    threads: usize,
    wall_time_s: f64,
    shard: Option<ShardRecord>,
}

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

/// One checked shard.
struct ShardDoc {
    path: PathBuf,
    fields: Fields,
    rows: usize,
    record: ShardRecord,
    provenance: ProvenanceIn,
}

impl ShardDoc {
    fn raw(&self, key: &str) -> Option<&str> {
        self.fields
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.as_deref())
    }
}

/// Reads a result document as a stream ([`scan`]): every field's text but
/// the rows', which go one by one to `on_row` (or are only checked and
/// counted). The
/// rows' field is the one the document's kind streams
/// ([`crate::study::Sharding::Rows`]).
fn read(path: &Path, on_row: Option<OnRow>) -> Result<(Fields, usize), MergeError> {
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
type OnRow<'a> = &'a mut dyn FnMut(&[u8]) -> std::io::Result<()>;

/// Reads and checks one shard's result on its own.
fn check(path: &Path) -> Result<ShardDoc, MergeError> {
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
fn same_study(first: &ShardDoc, doc: &ShardDoc) -> Result<(), MergeError> {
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
        Sharding::Front => FRONT_FIELDS,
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
    // The merged result must not replace a shard (or a shard's table).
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
    let mut docs = Vec::new();
    for p in paths {
        docs.push(check(p)?);
    }
    let Some(first) = docs.first() else {
        return Err(MergeError::Missing("no shard results given".into()));
    };
    for d in &docs[1..] {
        same_study(first, d)?;
    }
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
    let order: Vec<&ShardDoc> = by_index.iter().flatten().map(|&i| &docs[i]).collect();
    let csvs = csv_paths(&order)?;

    let mut sums = Vec::new();
    for key in summed(&first.provenance.kind) {
        let mut total: Option<u64> = None;
        for d in &order {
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
    let provenance = MergedProvenance {
        tool: &first.provenance.tool,
        version: &first.provenance.version,
        kind: &first.provenance.kind,
        study_fnv1a64: &first.provenance.study_fnv1a64,
        seed: first.provenance.seed,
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
        merged_shards: count,
    };

    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| MergeError::Write(RunError::Write { path, source })
    };
    let file = AtomicFile::create(out)?;
    let mut json = JsonStream::new(file).map_err(io(out))?;
    if sharding(&first.provenance.kind) == Sharding::Front {
        let rows = write_front(&order, &sums, &provenance, &mut json, out)?;
        json.finish().map_err(io(out))?.commit()?;
        return Ok(Merged {
            shards: count,
            rows,
            csv: None,
        });
    }
    let mut rows = 0;
    for (key, raw) in &order[0].fields {
        match raw {
            None => {
                json.begin_rows(key).map_err(io(out))?;
                for d in &order {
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
            }
            Some(_) if key == "complete" => json.field_raw(key, "true").map_err(io(out))?,
            Some(_) if key == "provenance" => {
                let text = serde_json::to_string_pretty(&provenance)
                    .map_err(|e| io(out)(e.into()))?
                    .replace('\n', "\n  ");
                json.field_raw(key, &text).map_err(io(out))?
            }
            Some(raw) => match sums.iter().find(|(k, _)| k == key) {
                Some((_, total)) => json.field_raw(key, &total.to_string()).map_err(io(out))?,
                None => json.field_raw(key, raw).map_err(io(out))?,
            },
        }
    }
    let file = json.finish().map_err(io(out))?;
    let csv = match csvs {
        Some(paths) => {
            let target = out.with_extension("csv");
            let mut csv = AtomicFile::create(&target)?;
            copy_csv(&paths, &mut csv).map_err(|(p, e)| bad(&p, e))?;
            Some((csv, target))
        }
        None => None,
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
        shards: count,
        rows,
        csv,
    })
}

/// The text of a top-level field's value as the document writes it (pretty,
/// indented as at depth 1).
fn field_text(value: &impl Serialize) -> String {
    serde_json::to_string_pretty(value)
        .unwrap_or_else(|_| "null".into())
        .replace('\n', "\n  ")
}

/// Writes the merged front of exploration shards: every field of the first
/// shard's, the front the non-dominated union of the shards' (exact
/// dominance, lexicographic order, as one exploration of the whole sample
/// keeps it), its hypervolume (the study's reference point, or one derived
/// from the merged front as a single run derives it), verdict counts,
/// `sampled_front` and the counts recomputed. Returns the front's size.
fn write_front(
    order: &[&ShardDoc],
    sums: &[(&str, u64)],
    provenance: &MergedProvenance,
    json: &mut JsonStream<AtomicFile>,
    out: &Path,
) -> Result<usize, MergeError> {
    use serde_json::{Value, json};
    let first = order[0];
    let parse = |d: &ShardDoc, key: &str| -> Result<Value, MergeError> {
        d.raw(key)
            .and_then(|r| serde_json::from_str(r).ok())
            .ok_or_else(|| bad(&d.path, format!("has no \"{key}\"")))
    };
    let names: Vec<String> = serde_json::from_value(parse(first, "objectives")?)
        .map_err(|_| bad(&first.path, "\"objectives\" is not a list of names"))?;
    let mut points: Vec<Value> = Vec::new();
    let mut sources: Vec<&Path> = Vec::new();
    let mut objectives: Vec<Vec<f64>> = Vec::new();
    let mut given: Option<Vec<f64>> = None;
    for d in order {
        let Value::Array(front) = parse(d, "front")? else {
            return Err(bad(&d.path, "\"front\" is not a list"));
        };
        for p in front {
            let o: Option<Vec<f64>> = names.iter().map(|n| p["objectives"][n].as_f64()).collect();
            objectives.push(o.ok_or_else(|| bad(&d.path, "a front point without its objectives"))?);
            points.push(p);
            sources.push(&d.path);
        }
        let hv = parse(d, "hypervolume")?;
        if hv["reference_given"] == true {
            given = serde_json::from_value(hv["reference_point"].clone()).ok();
        }
    }
    let refs: Vec<&[f64]> = objectives.iter().map(Vec::as_slice).collect();
    let keep = pareto_search::front::nondominated_exact(&refs);
    let front: Vec<&Value> = keep.iter().map(|&i| &points[i]).collect();
    let front_objectives: Vec<Vec<f64>> = keep.iter().map(|&i| objectives[i].clone()).collect();
    // The hypervolume and the verdict counts as a run computes them: the
    // front points' verdicts read back typed, counted by `Verdicts::of`.
    let hypervolume = crate::kinds::pareto::Hypervolume::of(&front_objectives, given.as_deref());
    let judged: Vec<crate::verdict::Verdict> = keep
        .iter()
        .map(|&i| {
            serde_json::from_value(points[i]["verdict"].clone()).map_err(|e| {
                bad(
                    sources[i],
                    format!("a front point's verdict cannot be read: {e}"),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    let verdicts = crate::verdict::Verdicts::of(&judged);
    let of = first.record.of;
    let warnings = json!([format!(
        "{}; the fronts of {} shards merged: samples 0..{of} of {of}",
        crate::kinds::pareto::EXPLORATION_ONLY,
        order.len()
    )]);
    let io = |source: std::io::Error| {
        MergeError::Write(RunError::Write {
            path: out.to_path_buf(),
            source,
        })
    };
    for (key, raw) in &first.fields {
        let text = match key.as_str() {
            "front" => field_text(&front),
            "hypervolume" => field_text(&hypervolume),
            "verdicts" => field_text(&verdicts),
            "sampled_front" => front.len().to_string(),
            "per_point" => {
                // Exploration only: evaluations, and no SQP work.
                let evaluations = sums
                    .iter()
                    .find(|(s, _)| *s == "evaluations")
                    .map_or(0, |(_, t)| *t);
                let per = if front.is_empty() {
                    0.0
                } else {
                    evaluations as f64 / front.len() as f64
                };
                field_text(&json!({
                    "evaluations": per,
                    "gradient_evaluations": 0.0,
                    "iterations": 0.0,
                    "qps": 0.0
                }))
            }
            "warnings" => field_text(&warnings),
            "complete" => "true".into(),
            "reason" if !front.is_empty() => continue,
            "reason" => field_text(&"no feasible design in the whole sample"),
            "provenance" => field_text(provenance),
            k => match sums.iter().find(|(s, _)| *s == k) {
                Some((_, total)) => total.to_string(),
                None => raw.as_deref().unwrap_or("null").to_string(),
            },
        };
        json.field_raw(key, &text).map_err(io)?;
    }
    Ok(front.len())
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

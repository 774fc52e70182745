//! The study-kind trait: each kind owns its file type (with its JSON
//! Schema), its validation, its run, its typed result, its summary and its
//! figures. The registry ([`crate::kinds::KINDS`]) holds one line per kind; the rest
//! of the tool sees kinds only through the object-safe [`Study`] and
//! [`Finished`] traits below (after ripgrep's `Flag` trait: each part parses
//! and validates itself).

use super::header::{Keyed, with_shared_keys};
use super::sharding::{Sharding, Work};
use super::{Ctx, Header};
use crate::error::{RunError, StudyError};
use crate::output::Doc;
use crate::plot::Figure;
use crate::shard::{Shard, ShardRecord};
use pareto_search::Observer;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// What a run may use from its caller.
pub struct Env<'a> {
    /// The study file (named in errors found while running).
    pub path: &'a std::path::Path,
    /// Progress and interruption.
    pub observer: &'a dyn Observer,
    /// Overrides the study's seed (kinds that draw random numbers).
    pub seed: Option<u64>,
    /// Also write CSV where the kind has a table.
    pub csv: bool,
    /// The piece of the work list to run (kinds whose
    /// [`StudyKind::SHARDING`] is not `None`); `None`: all of it.
    pub shard: Option<Shard>,
    /// The result document, written as the run goes: a kind with a long
    /// list writes its fields before the list, then the list row by row
    /// (and its CSV), and returns the fields after it as its output.
    pub doc: &'a Doc,
}

impl Env<'_> {
    /// The piece of a work list of `len` items this run computes.
    pub fn range(&self, len: usize) -> std::ops::Range<usize> {
        self.shard.map_or(0..len, |s| s.range(len))
    }
}

/// Files written beside the JSON result.
#[derive(Debug, Clone, Default)]
pub struct Extras {
    /// A CSV table (written to the result's path with `.csv`).
    pub csv: Option<String>,
    /// A Markdown page (written where `--markdown` says).
    pub markdown: Option<String>,
}

/// One study kind.
pub trait StudyKind: Sized + Send + Sync + 'static {
    /// The `"kind"` value of its files.
    const NAME: &'static str;
    /// Its file type: its own keys only (the shared `kind`, `description`
    /// and `plots` are read by the registry, [`super::header::SharedKeys`]),
    /// serde with unknown keys denied, and its JSON Schema.
    type File: DeserializeOwned + schemars::JsonSchema;
    /// Its result, serialised once into the result document (after what
    /// the run wrote into [`Env::doc`] itself, if anything).
    type Output: Serialize + Send + Sync;
    /// Whether it draws random numbers from the study's `seed` (which
    /// `--seed` overrides).
    const SEEDED: bool = false;
    /// Whether it writes a Markdown page (`--markdown`).
    const MARKDOWN: bool = false;
    /// How its runs split into shards (`--shard`) and merge back.
    const SHARDING: Sharding = Sharding::None;
    /// Fields of its output that count work: summed over the shards by
    /// `optimize merge` (every other field must be equal in every shard).
    const SUMMED: &'static [&'static str] = &["evaluations", "failed_evaluations"];

    /// Validates a parsed file into the study (errors name the field).
    fn validate(file: Self::File, ctx: &Ctx) -> Result<Self, StudyError>;
    /// Runs the study.
    fn run(&self, env: &Env) -> anyhow::Result<Self::Output>;
    /// Model evaluations the run made (for the provenance).
    fn evaluations(&self, out: &Self::Output) -> usize;
    /// A few lines for the terminal.
    fn summary(&self, out: &Self::Output) -> String;

    /// Warnings about the study's inputs (printed to stderr before the run).
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
    /// Files the study reads besides itself (measured profiles), as
    /// written: relative to the study file's directory. No output may be
    /// written onto one.
    fn inputs(&self) -> Vec<String> {
        Vec::new()
    }
    /// The seed the run used, when the kind is [`StudyKind::SEEDED`].
    fn seed(&self, _env: &Env) -> Option<u64> {
        None
    }
    /// Why the result is not what was asked for (an empty front, say).
    fn reason(&self, _out: &Self::Output) -> Option<String> {
        None
    }
    /// Items in the study's work list (designs, sample points), for kinds
    /// that shard ([`StudyKind::SHARDING`]).
    fn work_len(&self) -> usize {
        0
    }
    /// How far an interrupted run got, in words (`"12288 of 1000000
    /// designs"`).
    fn done(&self, _out: &Self::Output) -> Option<String> {
        None
    }
    /// The figures of a finished run.
    fn charts(&self, _out: &Self::Output) -> anyhow::Result<Vec<Figure>> {
        Ok(Vec::new())
    }
    /// Files beside the JSON.
    fn extras(&self, _out: &Self::Output, _env: &Env) -> Extras {
        Extras::default()
    }
    /// Why a finished run has no figures, in words (said instead of
    /// writing none).
    fn no_figures(&self, _out: &Self::Output) -> String {
        format!("{} studies have no figures", Self::NAME)
    }
}

/// A validated study of any kind.
pub trait Study: Send + Sync {
    /// Its kind, as written in the file.
    fn kind(&self) -> &'static str;
    /// Description and figures directory.
    fn header(&self) -> &Header;
    /// Whether the kind draws random numbers (so a seed means something).
    fn seeded(&self) -> bool;
    /// Whether it writes a Markdown page.
    fn markdown(&self) -> bool;
    /// The work list shards split, if the kind has one.
    fn work(&self) -> Option<Work>;
    /// Warnings about the study's inputs.
    fn warnings(&self) -> Vec<String>;
    /// Files it reads besides itself, as written ([`StudyKind::inputs`]).
    fn inputs(&self) -> Vec<String>;
    /// Runs it.
    fn run<'a>(&'a self, env: &Env) -> anyhow::Result<Box<dyn Finished + 'a>>;
}

/// A finished run of any kind.
pub trait Finished: Send + Sync {
    /// Model evaluations made.
    fn evaluations(&self) -> usize;
    /// The seed used, if any.
    fn seed(&self) -> Option<u64>;
    /// The kind's own reason for an unexpected result.
    fn reason(&self) -> Option<String>;
    /// How far an interrupted run got, in words.
    fn done(&self) -> Option<String>;
    /// The terminal summary.
    fn summary(&self) -> String;
    /// The figures.
    fn charts(&self) -> anyhow::Result<Vec<Figure>>;
    /// Files beside the JSON.
    fn extras(&self) -> &Extras;
    /// Why there are no figures ([`StudyKind::no_figures`]).
    fn no_figures(&self) -> String;
    /// Writes the kind's output (the fields after any it streamed).
    fn write_output(&self, doc: &Doc) -> Result<(), RunError>;
}

/// The keys of every result document besides the kind's own.
#[derive(Debug, Clone, Serialize)]
pub struct Envelope {
    /// The study's kind.
    pub kind: &'static str,
    /// The study's description.
    pub description: Option<String>,
    /// False when the run was interrupted.
    pub complete: bool,
    /// Why the result is partial or empty.
    pub reason: Option<String>,
    /// Where the result comes from.
    pub provenance: Provenance,
}

/// Where a result comes from.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    /// "optimize".
    pub tool: &'static str,
    /// The tool's version.
    pub version: &'static str,
    /// The study's kind.
    pub kind: &'static str,
    /// FNV-1a 64 of the study file's text, hex.
    pub study_fnv1a64: String,
    /// The seed, for kinds that draw random numbers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Worker threads.
    pub threads: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
    /// The piece of the study this result holds, for a shard's result.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardRecord>,
    /// The shards a merged result was made of.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merged_shards: Option<usize>,
}

/// The document's first keys, before the kind's own.
#[derive(Serialize)]
pub(crate) struct Head<'a> {
    pub(crate) kind: &'static str,
    pub(crate) description: Option<&'a str>,
}

/// The document's last keys, after the kind's own.
#[derive(Serialize)]
pub(crate) struct Tail<'a> {
    pub(crate) complete: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) reason: Option<&'a str>,
    pub(crate) provenance: &'a Provenance,
}

/// A validated study of kind K, with the file's shared keys.
pub(crate) struct Parsed<K: StudyKind> {
    pub(crate) header: Header,
    pub(crate) study: K,
}

struct Ran<'a, K: StudyKind> {
    study: &'a K,
    output: K::Output,
    seed: Option<u64>,
    extras: Extras,
}

impl<K: StudyKind> Study for Parsed<K> {
    fn kind(&self) -> &'static str {
        K::NAME
    }
    fn header(&self) -> &Header {
        &self.header
    }
    fn seeded(&self) -> bool {
        K::SEEDED
    }
    fn markdown(&self) -> bool {
        K::MARKDOWN
    }
    fn work(&self) -> Option<Work> {
        K::SHARDING.field().map(|rows| Work {
            rows,
            len: self.study.work_len(),
        })
    }
    fn warnings(&self) -> Vec<String> {
        self.study.warnings()
    }
    fn inputs(&self) -> Vec<String> {
        self.study.inputs()
    }
    fn run<'a>(&'a self, env: &Env) -> anyhow::Result<Box<dyn Finished + 'a>> {
        let output = self.study.run(env)?;
        let extras = self.study.extras(&output, env);
        Ok(Box::new(Ran {
            study: &self.study,
            seed: self.study.seed(env),
            output,
            extras,
        }))
    }
}

impl<K: StudyKind> Finished for Ran<'_, K> {
    fn evaluations(&self) -> usize {
        self.study.evaluations(&self.output)
    }
    fn seed(&self) -> Option<u64> {
        self.seed
    }
    fn reason(&self) -> Option<String> {
        self.study.reason(&self.output)
    }
    fn done(&self) -> Option<String> {
        self.study.done(&self.output)
    }
    fn summary(&self) -> String {
        self.study.summary(&self.output)
    }
    fn charts(&self) -> anyhow::Result<Vec<Figure>> {
        self.study.charts(&self.output)
    }
    fn extras(&self) -> &Extras {
        &self.extras
    }
    fn no_figures(&self) -> String {
        self.study.no_figures(&self.output)
    }
    fn write_output(&self, doc: &Doc) -> Result<(), RunError> {
        doc.fields(&self.output)
    }
}

/// Parses and validates a study from its text.
pub type ParseFn = fn(&str, &Ctx) -> Result<Box<dyn Study>, StudyError>;

/// One line of the registry: a kind's name, parser and schema.
pub struct Entry {
    /// The `"kind"` value.
    pub name: &'static str,
    /// Parses and validates a study of this kind from its text.
    pub parse: ParseFn,
    /// The JSON Schema of its files.
    pub schema: fn() -> serde_json::Value,
    /// How its shards merge ([`StudyKind::SHARDING`]).
    pub sharding: Sharding,
    /// Whether it writes a Markdown page ([`StudyKind::MARKDOWN`]).
    pub markdown: bool,
    /// Its fields summed by a merge ([`StudyKind::SUMMED`]).
    pub summed: &'static [&'static str],
}

/// The registry entry of kind K.
pub const fn entry<K: StudyKind>() -> Entry {
    Entry {
        name: K::NAME,
        parse: parse_kind::<K>,
        schema: schema_of::<K>,
        sharding: K::SHARDING,
        markdown: K::MARKDOWN,
        summed: K::SUMMED,
    }
}

fn parse_kind<K: StudyKind>(text: &str, ctx: &Ctx) -> Result<Box<dyn Study>, StudyError> {
    let keyed: Keyed<K::File> = ctx.typed(text)?;
    Ok(Box::new(Parsed {
        header: keyed.header,
        study: K::validate(keyed.file, ctx)?,
    }))
}

fn schema_of<K: StudyKind>() -> serde_json::Value {
    let own = serde_json::to_value(schemars::schema_for!(K::File)).unwrap_or_default();
    with_shared_keys(own, K::NAME)
}

//! # optimize
//!
//! Everything a user touches: study files (JSON, unknown keys are errors),
//! the jobs they select, result files written atomically, and the CLI; and
//! the suspension put to a constrained multi-objective search engine that
//! knows nothing of suspensions (the `pareto-search` crate, [`pareto_search`]).
//!
//! The data flow: a study file is parsed by its kind's file type and
//! validated into the kind's study ([`study`], [`kinds`]); running it gives
//! the kind's typed result, which is serialised once into the result
//! document with the common envelope (kind, description, completeness,
//! provenance); figures and CSV are made from the same typed result.

pub mod batch;
pub mod cli;
pub mod error;
pub mod interrupt;
pub mod kinds;
pub mod merge;
pub mod named;
pub mod output;
pub mod paper;
pub mod plot;
pub mod problem;
pub mod progress;
pub mod report;
pub mod sensitivity;
pub mod shard;
pub mod study;
pub mod verdict;
pub mod verify;

use error::StudyError;
use output::{Doc, Target};
use shard::{Shard, ShardRecord};
use std::path::{Path, PathBuf};
use study::kind::{Envelope, Finished, Head, Provenance, Tail};
use study::{Env, Figure, Study};

/// How a run reports progress and which overrides apply.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// No progress bars (they also hide themselves when stderr is not a terminal).
    pub quiet: bool,
    /// Overrides the study's seed (search studies).
    pub seed: Option<u64>,
    /// Forces CSV output of fronts (search studies).
    pub csv: bool,
    /// Runs only this piece of the study's work list (kinds that have one).
    pub shard: Option<Shard>,
}

/// What a run produced: the kind's typed result and the envelope around it.
pub struct Outcome<'a> {
    finished: Box<dyn Finished + 'a>,
    envelope: Envelope,
    written: output::doc::Written,
    csv_path: Option<PathBuf>,
    csv_dropped: bool,
}

impl Outcome<'_> {
    /// The result document as a JSON value, for a run into memory ([`run`];
    /// `Null` after [`run_into`] files).
    pub fn json(&self) -> serde_json::Value {
        self.written
            .json
            .as_deref()
            .and_then(|b| serde_json::from_slice(b).ok())
            .unwrap_or(serde_json::Value::Null)
    }

    /// The result document's text, for a run into memory.
    pub fn text(&self) -> Option<&str> {
        self.written
            .json
            .as_deref()
            .and_then(|b| std::str::from_utf8(b).ok())
    }

    /// The study's kind.
    pub fn kind(&self) -> &'static str {
        self.envelope.kind
    }

    /// True unless the run was interrupted.
    pub fn complete(&self) -> bool {
        self.envelope.complete
    }

    /// Human-readable summary for stdout.
    pub fn summary(&self) -> String {
        self.finished.summary()
    }

    /// The Markdown page (reproduce studies).
    pub fn markdown(&self) -> Option<&str> {
        self.finished.extras().markdown.as_deref()
    }

    /// The CSV table of a run into memory.
    pub fn csv(&self) -> Option<&str> {
        self.written
            .csv
            .as_deref()
            .and_then(|b| std::str::from_utf8(b).ok())
    }

    /// Where the CSV table was written, for a run into files that has one.
    pub fn csv_path(&self) -> Option<&Path> {
        self.csv_path.as_deref()
    }

    /// True when the run had a CSV table and its target (a stream) has no
    /// place for one.
    pub fn csv_dropped(&self) -> bool {
        self.csv_dropped
    }

    /// The figures.
    pub fn figures(&self) -> anyhow::Result<Vec<Figure>> {
        self.finished.charts()
    }

    /// Why there are no figures, when [`Outcome::figures`] is empty.
    pub fn no_figures(&self) -> String {
        self.finished.no_figures()
    }
}

/// Runs a parsed study into memory (tests and tools): the result document
/// and CSV are in the [`Outcome`].
pub fn run<'a>(
    study: &'a dyn Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
) -> anyhow::Result<Outcome<'a>> {
    run_into(study, study_text, path, opts, Target::Memory)
}

/// Runs a parsed study, writing its result document (and CSV) to `target`
/// as it goes; nothing appears there unless the run ends, complete or
/// interrupted. `study_text` is hashed into the provenance; `path` names
/// the study in errors.
pub fn run_into<'a>(
    study: &'a dyn Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
    target: Target,
) -> anyhow::Result<Outcome<'a>> {
    let progress = progress::Progress::new(opts.quiet);
    run_observed(study, study_text, path, opts, target, &progress, &|| false)
}

/// The steps of [`run_into`] with `observer` watching the run and
/// `stopped` saying whether its caller asked it to stop (besides Ctrl-C,
/// which every run heeds): a stopped run ends marked incomplete with the
/// reason an interrupted one gives.
pub(crate) fn run_observed<'a>(
    study: &'a dyn Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
    target: Target,
    observer: &dyn pareto_search::Observer,
    stopped: &dyn Fn() -> bool,
) -> anyhow::Result<Outcome<'a>> {
    let started = std::time::Instant::now();
    let doc = Doc::new(target)?;
    let env = Env {
        path,
        observer,
        seed: opts.seed,
        csv: opts.csv,
        shard: opts.shard,
        doc: &doc,
    };
    let shard = shard_record(study, path, opts.shard)?;
    doc.fields(&Head {
        kind: study.kind(),
        description: study.header().description.as_deref(),
    })?;
    let finished = study.run(&env)?;
    finished.write_output(&doc)?;
    if let Some(csv) = &finished.extras().csv {
        doc.csv(csv)?;
    }
    let interrupted = interrupt::interrupted() || stopped();
    let envelope = envelope(
        study,
        finished.as_ref(),
        study_text,
        started,
        shard,
        interrupted,
    );
    let complete = envelope.complete;
    doc.fields(&Tail {
        complete,
        reason: envelope.reason.as_deref(),
        provenance: &envelope.provenance,
    })?;
    let csv_path = doc.csv_path().map(Path::to_path_buf);
    let csv_dropped = doc.csv_dropped();
    let written = doc.finish()?;
    Ok(Outcome {
        finished,
        envelope,
        written,
        csv_path,
        csv_dropped,
    })
}

/// The provenance's record of the piece of the work list a sharded run
/// did (none unsharded); an error for a kind that runs whole.
fn shard_record(
    study: &dyn Study,
    path: &Path,
    shard: Option<Shard>,
) -> Result<Option<ShardRecord>, StudyError> {
    match (shard, study.work()) {
        (None, _) => Ok(None),
        (Some(s), Some(w)) => Ok(Some(ShardRecord {
            index: s.index,
            count: s.count,
            rows: w.rows.into(),
            range: {
                let r = s.range(w.len);
                [r.start, r.end]
            },
            of: w.len,
        })),
        (Some(s), None) => Err(StudyError::Value {
            path: path.to_path_buf(),
            field: "--shard".into(),
            message: format!(
                "{} studies run whole; {} studies can be sharded",
                study.kind(),
                kinds::kinds_where(|k| !k.sharding.is_none())
            ),
            got: format!("{s}"),
        }),
    }
}

/// The envelope around a finished run: complete unless `interrupted`
/// (then the reason says how far it got), and its provenance.
fn envelope(
    study: &dyn Study,
    finished: &dyn Finished,
    study_text: &str,
    started: std::time::Instant,
    shard: Option<ShardRecord>,
    interrupted: bool,
) -> Envelope {
    let complete = !interrupted;
    Envelope {
        kind: study.kind(),
        description: study.header().description.clone(),
        complete,
        reason: if complete {
            finished.reason()
        } else {
            Some(match finished.done() {
                Some(done) => format!("{} ({done})", interrupt::REASON),
                None => interrupt::REASON.into(),
            })
        },
        provenance: Provenance {
            tool: "optimize",
            version: env!("CARGO_PKG_VERSION"),
            kind: study.kind(),
            study_fnv1a64: report::content_hash(study_text),
            seed: finished.seed(),
            threads: rayon::current_num_threads(),
            evaluations: finished.evaluations(),
            wall_time_s: started.elapsed().as_secs_f64(),
            shard,
            merged_shards: None,
        },
    }
}

/// Reads a study file: its text and the validated study.
pub fn load(path: &Path) -> Result<(String, Box<dyn Study>), error::StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| error::StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let study = kinds::parse(&text, path)?;
    Ok((text, study))
}

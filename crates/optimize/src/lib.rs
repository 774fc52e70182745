//! # optimize
//!
//! Everything a user touches: study files (JSON, unknown keys are errors),
//! the jobs they select, result files written atomically, and the CLI; and
//! a constrained multi-objective search engine ([`search`]) that knows
//! nothing of suspensions.
//!
//! The data flow: a study file is parsed by its kind's file type and
//! validated into the kind's study ([`study`], [`kinds`]); running it gives
//! the kind's typed result, which is serialised once into the result
//! document with the common envelope (kind, description, completeness,
//! provenance); figures and CSV are made from the same typed result.

pub mod cli;
pub mod error;
pub mod interrupt;
pub mod kinds;
pub mod output;
pub mod plot;
pub mod problem;
pub mod progress;
pub mod report;
pub mod reproduce;
pub mod search;
pub mod study;
pub mod verdict;
pub mod verify;

use std::path::Path;
use study::kind::{Envelope, Finished, Provenance};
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
}

/// What a run produced: the kind's typed result and the envelope around it.
pub struct Outcome<'a> {
    finished: Box<dyn Finished + 'a>,
    envelope: Envelope,
}

impl Outcome<'_> {
    /// The result document as a JSON value (for tests and tools; the CLI
    /// writes it with [`Outcome::write_json`]).
    pub fn json(&self) -> serde_json::Value {
        self.finished
            .to_value(&self.envelope)
            .unwrap_or(serde_json::Value::Null)
    }

    /// Writes the result document as pretty JSON.
    pub fn write_json(&self, w: &mut dyn std::io::Write) -> serde_json::Result<()> {
        self.finished.write_json(&self.envelope, w)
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

    /// The CSV table (sweeps, and fronts when asked for).
    pub fn csv(&self) -> Option<&str> {
        self.finished.extras().csv.as_deref()
    }

    /// The figures.
    pub fn figures(&self) -> anyhow::Result<Vec<Figure>> {
        self.finished.charts()
    }
}

/// Runs a parsed study. `study_text` is hashed into the provenance; `path`
/// names the study in errors.
pub fn run<'a>(
    study: &'a dyn Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
) -> anyhow::Result<Outcome<'a>> {
    let started = std::time::Instant::now();
    let progress = progress::Progress::new(opts.quiet);
    let env = Env {
        path,
        observer: &progress,
        seed: opts.seed,
        csv: opts.csv,
    };
    let finished = study.run(&env)?;
    let complete = !interrupt::interrupted();
    let envelope = Envelope {
        kind: study.kind(),
        description: study.header().description.clone(),
        complete,
        reason: if complete {
            finished.reason()
        } else {
            Some(interrupt::REASON.into())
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
        },
    };
    Ok(Outcome { finished, envelope })
}

/// Reads a study file: its text and the validated study.
pub fn load(path: &Path) -> Result<(String, Box<dyn Study>), error::StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| error::StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let study = study::parse(&text, path)?;
    Ok((text, study))
}

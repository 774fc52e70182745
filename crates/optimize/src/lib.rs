//! # optimize
//!
//! Everything a user touches: study files (JSON, unknown keys are errors),
//! the jobs they select, result files written atomically, and the CLI.
//!
//! Study kinds: `reproduce` (the paper's tables beside ours) and `evaluate`
//! (every metric of a list of designs).

pub mod cli;
pub mod error;
pub mod evaluate;
pub mod output;
pub mod report;
pub mod reproduce;
pub mod study;

use error::RunError;
use serde_json::json;
use std::path::Path;
use study::Study;

/// What a run produced: the result JSON, the terminal summary, and extra files.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The result document.
    pub json: serde_json::Value,
    /// Human-readable summary for stdout.
    pub summary: String,
    /// Markdown of the reproduction table (reproduce studies).
    pub markdown: Option<String>,
}

/// Runs a parsed study. `study_text` is hashed into the provenance.
pub fn run(study: &Study, study_text: &str) -> Result<Outcome, RunError> {
    let hash = report::content_hash(study_text);
    match study {
        Study::Reproduce(s) => {
            let table = reproduce::reproduce()?;
            Ok(Outcome {
                json: json!({
                    "kind": "reproduce",
                    "description": s.description,
                    "rows": table.rows,
                    "reproduced": table.reproduced(),
                    "total": table.rows.len(),
                    "provenance": report::provenance_json("reproduce", &hash),
                }),
                summary: table.text(),
                markdown: Some(table.markdown()),
            })
        }
        Study::Evaluate(s) => {
            let ev = evaluate::run(s);
            Ok(Outcome {
                json: json!({
                    "kind": "evaluate",
                    "description": s.description,
                    "results": ev.json(s),
                    "conventions": report::conventions_json(&s.model),
                    "evaluations": s.designs.len(),
                    "provenance": report::provenance_json("evaluate", &hash),
                }),
                summary: ev.summary(s),
                markdown: None,
            })
        }
    }
}

/// Loads a study file and runs it.
pub fn run_file(path: &Path) -> anyhow::Result<Outcome> {
    let text = std::fs::read_to_string(path).map_err(|source| error::StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let study = study::parse(&text, path)?;
    Ok(run(&study, &text)?)
}

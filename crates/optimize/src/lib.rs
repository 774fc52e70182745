//! # optimize
//!
//! Everything a user touches: study files (JSON, unknown keys are errors),
//! the jobs they select, result files written atomically, and the CLI.
//!
//! Study kinds: `reproduce` (the paper's tables beside ours) and `evaluate`
//! (every metric of a list of designs), `simulate` (the time domain).

pub mod cli;
pub mod error;
pub mod evaluate;
pub mod interrupt;
pub mod output;
pub mod plot;
pub mod report;
pub mod reproduce;
pub mod run_search;
pub mod search;
pub mod simulate;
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
    /// CSV of a front or a sweep (written beside the JSON).
    pub csv: Option<String>,
}

/// How a run reports progress.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// No progress bars (they also hide themselves when stderr is not a terminal).
    pub quiet: bool,
    /// Overrides the study's seed (search studies).
    pub seed: Option<u64>,
    /// Forces CSV output of fronts (search studies).
    pub csv: bool,
}

fn progress(opts: RunOptions) -> indicatif::ProgressBar {
    if opts.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0)
    }
}

/// Runs a parsed study. `study_text` is hashed into the provenance; `path`
/// names the study in errors.
pub fn run(
    study: &Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
) -> anyhow::Result<Outcome> {
    let started = std::time::Instant::now();
    let mut out = run_kind(study, study_text, path, opts)?;
    let evaluations = out.json["evaluations"].clone();
    let prov = &mut out.json["provenance"];
    prov["threads"] = json!(rayon::current_num_threads());
    prov["wall_time_s"] = json!(started.elapsed().as_secs_f64());
    if prov.get("evaluations").is_none() {
        prov["evaluations"] = evaluations;
    }
    out.json["complete"] = json!(!interrupt::interrupted());
    if interrupt::interrupted() {
        out.json["reason"] = json!(interrupt::REASON);
    }
    Ok(out)
}

fn run_kind(
    study: &Study,
    study_text: &str,
    path: &Path,
    opts: RunOptions,
) -> anyhow::Result<Outcome> {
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
                csv: None,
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
                csv: None,
            })
        }
        Study::Simulate(s) => {
            let road =
                suspension::time::RoadSamples::generate(&s.profile, simulate::road_spacing(s))
                    .map_err(|source| RunError::Model {
                        context: "generating the road profile".into(),
                        source,
                    })?;
            simulate::check(s, &road, path)?;
            let runs = simulate::run(s, &road, &progress(opts));
            Ok(Outcome {
                json: json!({
                    "kind": "simulate",
                    "description": s.description,
                    "results": simulate::results_json(s, &runs),
                    "conventions": report::simulate_conventions_json(s),
                    "evaluations": 2 * s.designs.len(),
                    "provenance": report::provenance_json("simulate", &hash),
                }),
                summary: simulate::summary(&runs),
                markdown: None,
                csv: None,
            })
        }
        Study::Search(s) => {
            let out = run_search::run(s, &progress(opts));
            let mut json = out.json;
            json["kind"] = json!(study.kind());
            json["description"] = json!(s.description);
            json["conventions"] = report::conventions_json(&s.model);
            json["conventions"]["spectrum"] = json!(match s.problem.evaluator {
                search::problem::Evaluator::Band(_) => "band",
                search::problem::Evaluator::Exact { .. } => "exact",
            });
            json["conventions"]["configuration"] = json!(match s.problem.configuration {
                search::problem::Configuration::Hvrs => "hvrs",
                search::problem::Configuration::Traditional => "traditional",
            });
            let mut prov = report::provenance_json(study.kind(), &hash);
            prov["evaluations"] = json!(s.problem.evaluations());
            prov["seed"] = json!(s.seed);
            json["provenance"] = prov;
            Ok(Outcome {
                json,
                summary: out.summary,
                markdown: None,
                csv: out.csv,
            })
        }
    }
}

/// Loads a study file and runs it.
pub fn run_file(path: &Path, opts: RunOptions) -> anyhow::Result<Outcome> {
    Ok(run_file_with_study(path, opts)?.1)
}

/// Loads a study file, runs it, and returns the study beside the outcome,
/// with the study's `"plots"` directory if it names one.
pub fn run_file_with_study(
    path: &Path,
    opts: RunOptions,
) -> anyhow::Result<(Study, Outcome, Option<std::path::PathBuf>)> {
    let text = std::fs::read_to_string(path).map_err(|source| error::StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut study = study::parse(&text, path)?;
    if let Study::Search(s) = &mut study {
        if let Some(seed) = opts.seed {
            s.seed = seed;
        }
        s.csv |= opts.csv;
    }
    let outcome = run(&study, &text, path, opts)?;
    Ok((study, outcome, study::plots_key(&text)))
}

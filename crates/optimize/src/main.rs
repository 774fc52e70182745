//! The `optimize` binary: parse arguments, run the study, map errors to exit
//! codes (2: bad input, 1: a failed run).

use anyhow::Context;
use clap::Parser;
use optimize::cli::Args;
use optimize::error::{RunError, StudyError};
use optimize::merge::MergeError;
use optimize::output::guard::{missing_dir, not_a_directory, refuse_inputs};
use optimize::output::{Target, TargetKind, default_output, target_kind, write_atomic};
use optimize::shard::Shard;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = Args::parse();
    // Without a handler Ctrl-C still stops the run, just without a partial result.
    let _ = optimize::interrupt::install();
    match run(&args) {
        Ok(()) if optimize::interrupt::interrupted() => ExitCode::from(130),
        Ok(()) => ExitCode::SUCCESS,
        Err(_) if optimize::interrupt::interrupted() => ExitCode::from(130),
        Err(e) => {
            // One line an error (a study's validation reports every one).
            for line in format!("{e:#}").lines() {
                eprintln!("error: {line}");
            }
            let input = matches!(
                e.downcast_ref::<MergeError>(),
                Some(
                    MergeError::Shard { .. }
                        | MergeError::Missing(_)
                        | MergeError::Write(RunError::Input { .. })
                )
            ) || matches!(e.downcast_ref::<RunError>(), Some(RunError::Input { .. }));
            if input || e.downcast_ref::<StudyError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

fn run(args: &Args) -> anyhow::Result<()> {
    match &args.command {
        Some(optimize::cli::Command::Schema) => {
            let schema = serde_json::to_string_pretty(&optimize::kinds::schema())?;
            say(&format!("{schema}\n"))
        }
        Some(optimize::cli::Command::Merge { shards, out, quiet }) => merge(shards, out, *quiet),
        None => match args.study.as_ref() {
            Some(study_path) => Invocation { args, study_path }.run(),
            None => anyhow::bail!("no study file given (see optimize --help)"),
        },
    }
}

/// A run of one study file with the command line's options.
struct Invocation<'a> {
    args: &'a Args,
    study_path: &'a std::path::PathBuf,
}

/// Where the result goes: the `--out` path and what it is.
struct Destination {
    out: std::path::PathBuf,
    kind: TargetKind,
    /// A device, FIFO or standard output: no file beside it for the CSV.
    stream: bool,
}

impl Invocation<'_> {
    /// A bad command-line value, named as the study's errors are.
    fn value_error(&self, field: &str, message: String, got: String) -> StudyError {
        StudyError::Value {
            path: self.study_path.clone(),
            field: field.into(),
            message,
            got,
        }
    }

    fn run(&self) -> anyhow::Result<()> {
        let args = self.args;
        self.check_directories()?;
        if let Some(n) = args.threads {
            rayon::ThreadPoolBuilder::new()
                .num_threads(usize::from(n))
                .build_global()
                .context("setting up the worker threads")?;
        }
        let (text, study) = optimize::load(self.study_path)?;
        if args.markdown.is_some() && !study.markdown() {
            return Err(self
                .value_error(
                    "--markdown",
                    format!(
                        "only {} studies have a Markdown table",
                        optimize::kinds::kinds_where(|k| k.markdown)
                    ),
                    format!("{:?}", study.kind()),
                )
                .into());
        }
        let shard = self.shard(study.as_ref())?;
        let dest = self.destination(shard)?;
        let plots = args.plots.as_deref().or(study.header().plots());
        self.guard_inputs(study.as_ref(), &dest, plots)?;
        if !args.quiet {
            for w in study.warnings() {
                eprintln!("warning: {}: {w}", self.study_path.display());
            }
            if args.seed.is_some() && !study.seeded() {
                eprintln!(
                    "note: --seed has no effect: {} studies draw no random numbers",
                    study.kind()
                );
            }
        }
        let outcome = optimize::run_into(
            study.as_ref(),
            &text,
            self.study_path,
            optimize::RunOptions {
                quiet: args.quiet,
                seed: args.seed,
                csv: args.format == Some(optimize::cli::Format::Csv),
                shard,
            },
            Target::Files {
                json: dest.out.clone(),
                csv: (!dest.stream).then(|| dest.out.with_extension("csv")),
            },
        )?;
        if let (Some(path), Some(md)) = (&args.markdown, outcome.markdown()) {
            write_atomic(path, md.as_bytes())?;
        }
        if let Some(dir) = plots {
            self.write_figures(&outcome, dir, &dest)?;
        }
        self.report(&outcome, study.as_ref(), &dest)
    }

    /// The directories the command line names exist (a typo must not create
    /// one) and `--out` is not one.
    fn check_directories(&self) -> anyhow::Result<()> {
        let args = self.args;
        if let Some(o) = &args.out {
            not_a_directory(o, |m, g| self.value_error("--out", m, g))?;
            missing_dir(o, "the directory", |m, g| self.value_error("--out", m, g))?;
        }
        if let Some(m) = &args.markdown {
            missing_dir(m, "the directory", |msg, g| {
                self.value_error("--markdown", msg, g)
            })?;
        }
        if let Some(p) = &args.plots {
            missing_dir(p, "the parent directory", |m, g| {
                self.value_error("--plots", m, g)
            })?;
        }
        Ok(())
    }

    /// The piece to run: --shard, else a Slurm array task's (for kinds that
    /// have pieces; others run whole, with a note).
    fn shard(&self, study: &dyn optimize::study::Study) -> anyhow::Result<Option<Shard>> {
        Ok(
            match (
                self.args.shard,
                Shard::from_slurm(|k| std::env::var(k).ok()),
            ) {
                (Some(s), _) => Some(s),
                (None, Some(slurm)) if study.work().is_some() => Some(slurm.map_err(|m| {
                    self.value_error(
                        "SLURM_ARRAY_TASK_ID",
                        m,
                        std::env::var("SLURM_ARRAY_TASK_ID").unwrap_or_default(),
                    )
                })?),
                (None, Some(_)) => {
                    if !self.args.quiet {
                        eprintln!(
                            "note: in a Slurm array job, but {} studies run whole: every task runs all of it",
                            study.kind()
                        );
                    }
                    None
                }
                (None, None) => None,
            },
        )
    }

    /// The result's path (`--out`, else the default beside `results/`) and
    /// whether the CSV can go beside it.
    fn destination(&self, shard: Option<Shard>) -> anyhow::Result<Destination> {
        let args = self.args;
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| default_output(self.study_path, shard));
        not_a_directory(&out, |m, g| self.value_error("--out", m, g))?;
        let kind = target_kind(&out);
        let stream = matches!(kind, TargetKind::Stdout | TargetKind::Stream);
        if stream && args.format == Some(optimize::cli::Format::Csv) {
            return Err(self.value_error(
                "--format",
                "the CSV is written beside --out, and --out is not a file here; give --out a file path"
                    .into(),
                format!("csv with --out {:?}", out.display().to_string()),
            )
            .into());
        }
        if !stream && out.extension().is_some_and(|e| e == "csv") {
            return Err(self
                .value_error(
                    "--out",
                    "names the result .csv, the name of the CSV table written beside it; name it .json"
                        .into(),
                    format!("{:?}", out.display().to_string()),
                )
                .into());
        }
        Ok(Destination { out, kind, stream })
    }

    /// Refuses any output that would replace an input (the study file, a
    /// measured profile it reads), then protects the inputs.
    fn guard_inputs(
        &self,
        study: &dyn optimize::study::Study,
        dest: &Destination,
        plots: Option<&Path>,
    ) -> anyhow::Result<()> {
        let mut inputs = vec![(self.study_path.clone(), "the study file".to_string())];
        for f in study.inputs() {
            inputs.push((
                optimize::study::road::profile_path(self.study_path, &f),
                format!("the measured profile {f:?} that the study reads"),
            ));
        }
        let mut outputs = Vec::new();
        if dest.kind != TargetKind::Stdout {
            outputs.push(("--out", dest.out.clone(), "the result".to_string()));
        }
        if !dest.stream {
            let csv = dest.out.with_extension("csv");
            let what = format!("the CSV beside it, {:?},", csv.display().to_string());
            outputs.push(("--out", csv, what));
        }
        if let Some(m) = &self.args.markdown {
            outputs.push(("--markdown", m.clone(), "the Markdown table".into()));
        }
        if let Some(dir) = plots {
            self.figure_outputs(dir, &mut outputs)?;
        }
        refuse_inputs(&outputs, &inputs, |f, m, g| self.value_error(f, m, g))?;
        optimize::output::protect(&inputs.into_iter().map(|i| i.0).collect::<Vec<_>>());
        Ok(())
    }

    /// The figures' directory is one, and any SVG file in it now may be
    /// written over: each is an output.
    fn figure_outputs(
        &self,
        dir: &Path,
        outputs: &mut Vec<(&'static str, std::path::PathBuf, String)>,
    ) -> anyhow::Result<()> {
        let field = if self.args.plots.is_some() {
            "--plots"
        } else {
            "plots"
        };
        if dir.exists() && !dir.is_dir() {
            return Err(self
                .value_error(
                    field,
                    "is not a directory".into(),
                    format!("{:?}", dir.display().to_string()),
                )
                .into());
        }
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "svg") {
                let what = format!(
                    "a figure written as {:?}",
                    entry.file_name().to_string_lossy()
                );
                outputs.push((field, path, what));
            }
        }
        Ok(())
    }

    /// Writes the run's figures into `dir` (none: no directory is made).
    fn write_figures(
        &self,
        outcome: &optimize::Outcome,
        dir: &Path,
        dest: &Destination,
    ) -> anyhow::Result<()> {
        let figures = outcome.figures()?;
        let text = if figures.is_empty() {
            format!(
                "no figures: {}; nothing written to {}\n",
                outcome.no_figures(),
                dir.display()
            )
        } else {
            let files = optimize::plot::write_plots(&figures, dir)?;
            format!(
                "wrote {} to {}\n",
                optimize::report::count(files.len(), "figure", "figures"),
                dir.display()
            )
        };
        if !self.args.quiet {
            say_beside(dest, &text)?;
        }
        Ok(())
    }

    /// The summary and what was written, or that the run was interrupted,
    /// and notes on a CSV asked for and not written.
    fn report(
        &self,
        outcome: &optimize::Outcome,
        study: &dyn optimize::study::Study,
        dest: &Destination,
    ) -> anyhow::Result<()> {
        let args = self.args;
        let shown = if dest.kind == TargetKind::Stdout {
            "the result to standard output".to_string()
        } else {
            dest.out.display().to_string()
        };
        if optimize::interrupt::interrupted() {
            eprintln!("interrupted: wrote the partial result to {shown}");
        } else if !args.quiet {
            say_beside(dest, &outcome.summary())?;
            match outcome.csv_path() {
                Some(c) => say_beside(dest, &format!("wrote {shown} and {}\n", c.display()))?,
                None => say_beside(dest, &format!("wrote {shown}\n"))?,
            }
        }
        if !args.quiet {
            if outcome.csv_dropped() {
                eprintln!(
                    "note: no CSV table written: it goes beside --out, and {} is not a file (give --out a file path)",
                    dest.out.display()
                );
            } else if args.format == Some(optimize::cli::Format::Csv)
                && outcome.csv_path().is_none()
            {
                eprintln!(
                    "note: --format csv: {} studies have no CSV table; wrote the JSON only",
                    study.kind()
                );
            }
        }
        Ok(())
    }
}

/// Writes `text` for the user: to standard output, or to stderr when the
/// result itself goes to standard output.
fn say_beside(dest: &Destination, text: &str) -> anyhow::Result<()> {
    if dest.kind == TargetKind::Stdout {
        eprint!("{text}");
        Ok(())
    } else {
        say(text)
    }
}

/// `optimize merge`.
fn merge(shards: &[std::path::PathBuf], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let error = |message: String, got: String| MergeError::Shard {
        path: out.to_path_buf(),
        message: format!("--out: {message} (got {got})"),
    };
    not_a_directory(out, error)?;
    missing_dir(out, "the directory", error)?;
    // The shards and their CSV tables are the inputs.
    let mut inputs = Vec::new();
    for s in shards {
        inputs.push((
            s.clone(),
            format!("the shard {:?}", s.display().to_string()),
        ));
        let csv = s.with_extension("csv");
        if csv.is_file() {
            let what = format!("the shard's CSV table {:?}", csv.display().to_string());
            inputs.push((csv, what));
        }
    }
    let kind = target_kind(out);
    let mut outputs = vec![("--out", out.to_path_buf(), "the merged result".to_string())];
    if matches!(kind, TargetKind::Stdout | TargetKind::Stream) {
        if inputs.len() > shards.len() {
            return Err(error(
                "the shards have CSV tables, written beside --out, and --out is not a file here; give --out a file path".into(),
                format!("{:?}", out.display().to_string()),
            )
            .into());
        }
    } else {
        let csv = out.with_extension("csv");
        let what = format!("the CSV beside it, {:?},", csv.display().to_string());
        outputs.push(("--out", csv, what));
    }
    refuse_inputs(&outputs, &inputs, |_, m, g| error(m, g))?;
    optimize::output::protect(&inputs.into_iter().map(|i| i.0).collect::<Vec<_>>());
    let merged = optimize::merge::merge(shards, out)?;
    if !quiet {
        let csv = merged
            .csv
            .map(|c| format!(" and {}", c.display()))
            .unwrap_or_default();
        let text = format!(
            "merged {} shards ({} rows) into {}{csv}\n",
            merged.shards,
            merged.rows,
            if kind == TargetKind::Stdout {
                "standard output".to_string()
            } else {
                out.display().to_string()
            }
        );
        if kind == TargetKind::Stdout {
            eprint!("{text}");
        } else {
            say(&text)?;
        }
    }
    Ok(())
}

/// Writes to standard output; a reader that has gone (`optimize schema |
/// head`) ends the output quietly instead of a broken-pipe panic.
fn say(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.context("writing to standard output"),
    }
}

//! The `optimize` binary: parse arguments, run the study, map errors to exit
//! codes (2: bad input, 1: a failed run).

use anyhow::Context;
use clap::Parser;
use optimize::cli::Args;
use optimize::error::StudyError;
use optimize::output::{default_output, write_atomic};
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
            eprintln!("error: {e:#}");
            if e.downcast_ref::<StudyError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

fn run(args: &Args) -> anyhow::Result<()> {
    if let Some(optimize::cli::Command::Schema) = args.command {
        let schema = serde_json::to_string_pretty(&optimize::study::schema())?;
        return say(&format!("{schema}\n"));
    }
    let Some(study_path) = args.study.as_ref() else {
        anyhow::bail!("no study file given (see optimize --help)");
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_output(study_path));
    if out.is_dir() {
        return Err(StudyError::Value {
            path: study_path.clone(),
            field: "--out".into(),
            message: "is a directory".into(),
            got: format!("{:?}", out.display().to_string()),
        }
        .into());
    }
    // A directory named on the command line must exist (a typo must not
    // create one); only the default `results/` is created as needed.
    let missing_dir = |flag: &str, path: &std::path::Path, what: &str| -> anyhow::Result<()> {
        match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(StudyError::Value {
                path: study_path.clone(),
                field: flag.into(),
                message: format!(
                    "{what} {:?} does not exist (create it first)",
                    dir.display().to_string()
                ),
                got: format!("{:?}", path.display().to_string()),
            }
            .into()),
            _ => Ok(()),
        }
    };
    if let Some(o) = &args.out {
        missing_dir("--out", o, "the directory")?;
    }
    if let Some(m) = &args.markdown {
        missing_dir("--markdown", m, "the directory")?;
    }
    if let Some(p) = &args.plots {
        missing_dir("--plots", p, "the parent directory")?;
    }
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .context("setting up the worker threads")?;
    }
    let (text, study) = optimize::load(study_path)?;
    if !args.quiet {
        for w in study.warnings() {
            eprintln!("warning: {}: {w}", study_path.display());
        }
        if args.seed.is_some() && !study.seeded() {
            eprintln!(
                "note: --seed has no effect: {} studies draw no random numbers",
                study.kind()
            );
        }
    }
    let outcome = optimize::run(
        study.as_ref(),
        &text,
        study_path,
        optimize::RunOptions {
            quiet: args.quiet,
            seed: args.seed,
            csv: args.format == Some(optimize::cli::Format::Csv),
        },
    )?;
    if args.markdown.is_some() && outcome.markdown().is_none() {
        return Err(StudyError::Value {
            path: study_path.clone(),
            field: "--markdown".into(),
            message: "only reproduce studies have a Markdown table".into(),
            got: format!("{:?}", outcome.kind()),
        }
        .into());
    }
    let mut text = Vec::new();
    outcome
        .write_json(&mut text)
        .context("serialising the result")?;
    text.push(b'\n');
    write_atomic(&out, &text)?;
    if let (Some(path), Some(md)) = (&args.markdown, outcome.markdown()) {
        write_atomic(path, md.as_bytes())?;
    }
    if let Some(csv) = outcome.csv() {
        write_atomic(&out.with_extension("csv"), csv.as_bytes())?;
    }
    if let Some(dir) = args.plots.as_deref().or(study.header().plots()) {
        let figures = outcome.figures()?;
        let files = optimize::plot::write_plots(&figures, dir)?;
        if !args.quiet {
            say(&format!(
                "wrote {} figures to {}\n",
                files.len(),
                dir.display()
            ))?;
        }
    }
    if optimize::interrupt::interrupted() {
        eprintln!("interrupted: wrote the partial result to {}", out.display());
    } else if !args.quiet {
        say(&outcome.summary())?;
        let csv = outcome.csv().map(|_| out.with_extension("csv"));
        match csv {
            Some(c) => say(&format!("wrote {} and {}\n", out.display(), c.display()))?,
            None => say(&format!("wrote {}\n", out.display()))?,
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

//! Command-line arguments.

use crate::shard::Shard;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Suspension design-space exploration: evaluate, reproduce and optimise
/// quarter-car suspensions with and without an HVRS, from one JSON study file.
///
/// Examples:
///   optimize studies/paper.json                 reproduce the paper's tables
///   optimize studies/evaluate.json --out r.json evaluate designs, write JSON
///   optimize studies/pareto.json --threads 2    the Pareto front, on 2 threads
///   optimize studies/evaluate.json --plots figs frequency responses and powers as SVG
///   optimize schema                             the JSON Schema of study files
///   optimize studies/evaluate.json --shard 0/4  the first of four pieces of an evaluation
///   optimize merge results/*-of-4.json --out r.json   the four pieces as one result
///   optimize studies/evaluate.json --out -      the result to standard output
///
/// Exit codes: 0 done; 1 a run that failed (a model error, a write that
/// failed); 2 bad input (the study, an argument, an output onto an input),
/// nothing written; 130 interrupted by Ctrl-C (the partial result written).
// clap prints these doc comments as --help, where <…> names a placeholder.
#[allow(rustdoc::invalid_html_tags)]
#[derive(Debug, Parser)]
#[command(name = "optimize", version, about, long_about, verbatim_doc_comment)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// Other jobs than running a study.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The study file (JSON); its "kind" selects the job.
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Where to write the result JSON [default: results/<study file stem>.json];
    /// `-`: standard output. Never one of the run's inputs.
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Also write the reproduction table as Markdown (reproduce studies only).
    #[arg(long, value_name = "PATH")]
    pub markdown: Option<PathBuf>,
    /// Also write fronts and sweeps as CSV beside the JSON (sweeps always do).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<Format>,
    /// Write SVG figures into this directory (created as needed).
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Print nothing but errors (and no progress bars).
    #[arg(long)]
    pub quiet: bool,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Seed of the search's sampling, overriding the study's "seed".
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    // Its help names the kinds that shard, from the registry.
    #[arg(long, value_name = "I/N", help = shard_help())]
    pub shard: Option<Shard>,
}

/// `--shard`'s help: the kinds that shard named from the registry
/// ([`crate::kinds::KINDS`]), never by a list of its own.
fn shard_help() -> String {
    format!(
        "Run only piece I (from 0) of N of the study's designs or sample points \
         ({} studies); `optimize merge` joins the pieces. In a Slurm array job the task's \
         index and count are used without it",
        crate::kinds::kinds_where(|k| !k.sharding.is_none())
    )
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the JSON Schema of study files to stdout.
    Schema,
    /// Merge the results of a study's shards (runs with --shard I/N) into
    /// the result of the whole study, as one run would have written it.
    Merge {
        /// The shards' result files, in any order, each shard once.
        #[arg(required = true, value_name = "SHARD")]
        shards: Vec<PathBuf>,
        /// Where to write the merged result (and its CSV beside it, when the
        /// shards have one).
        #[arg(long, value_name = "PATH")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
}

/// Extra output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// JSON only (the default).
    Json,
    /// JSON and CSV.
    Csv,
}

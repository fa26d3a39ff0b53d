//! The command line: one file per subcommand, each with its clap arguments (doc comments
//! are the `--help` text) and an `execute` function.

pub mod compare;
pub mod eval;
pub mod explain;
pub mod plot;
pub mod report;
pub mod run;
pub mod submit;
pub mod synth;
pub mod tune;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Exit status for a failed run (bad input, a sequence that failed, a failed check).
pub const EXIT_FAILURE: u8 = 1;

/// mottrack: Deep SORT and its occlusion variants on MOTChallenge benchmarks, with a
/// TrackEval-exact evaluator and submission packer.
#[derive(Debug, Parser)]
#[command(name = "mottrack", version, about, long_about = None, propagate_version = true)]
#[command(
    after_help = "Typical use:\n  mottrack run --mot-dir MOT16/train --detections dets/ --seq MOT16-02\n  mottrack eval --mot-dir MOT16/train --results results/\n  mottrack submit --results results/baseline --benchmark MOT16 --out baseline.zip\n\nExit status: 0 success, 1 failure (bad input, a failed sequence or check), 2 usage error."
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run tracker variants on sequences and write MOTChallenge result files.
    Run(run::RunArgs),
    /// Evaluate result files against ground truth exactly as TrackEval does.
    Eval(eval::EvalArgs),
    /// Validate a results folder and pack it into a MOTChallenge submission zip.
    Submit(submit::SubmitArgs),
    /// List every error event (IDSW, Frag, FP, FN) behind the CLEAR counts.
    Explain(explain::ExplainArgs),
    /// Compare trackers with a baseline: metric deltas, identity switches fixed and introduced.
    Compare(compare::CompareArgs),
    /// Draw one SVG plot: metric bars, alpha curves or an identity timeline.
    Plot(plot::PlotArgs),
    /// Write a self-contained HTML report: comparison table, plots, identity-switch events.
    Report(report::ReportArgs),
    /// Generate a small synthetic occlusion benchmark (sequences, gt, detections, features).
    Synth(synth::SynthArgs),
    /// Search tracker parameters over sequences (grid, random or TPE), resumable and shardable.
    Tune(tune::TuneArgs),
}

/// Runs a parsed command line.
pub fn execute(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(args) => run::execute(args),
        Command::Eval(args) => eval::execute(args),
        Command::Submit(args) => submit::execute(args),
        Command::Synth(args) => synth::execute(args),
        Command::Explain(args) => explain::execute(args),
        Command::Compare(args) => compare::execute(args),
        Command::Plot(args) => plot::execute(args),
        Command::Report(args) => report::execute(args),
        Command::Tune(args) => tune::execute(args),
    }
}

/// A rayon pool with `threads` workers (0 = one per core).
pub fn thread_pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| anyhow::anyhow!("cannot start {threads} worker threads: {e}"))
}

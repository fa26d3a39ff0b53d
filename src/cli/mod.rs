//! The command line: one file per subcommand, each with its clap arguments (doc comments
//! are the `--help` text) and an `execute` function. Options every subcommand shares
//! (`--data`, `-q`, `-v`) are in [`Common`]. To add a subcommand: a file here, a variant of
//! [`Command`], and one line in [`execute`].

// The doc comments here are `--help` text, written for a terminal: `<SEQ>.npy` is a
// placeholder there, not an HTML tag.
#![allow(rustdoc::invalid_html_tags)]

/// `println!` that returns its write error instead of panicking: a closed pipe then ends the
/// command quietly (see [`is_broken_pipe`]).
macro_rules! outln {
    () => {
        $crate::cli::print_out("\n")?
    };
    ($($arg:tt)*) => {
        $crate::cli::print_out(&format!("{}\n", format_args!($($arg)*)))?
    };
}

pub mod compare;
pub mod config;
pub mod eval;
pub mod explain;
pub mod import;
pub mod input;
pub mod plot;
pub mod postprocess;
pub mod progress;
pub mod report;
pub mod run;
pub mod run_notes;
pub mod submit;
pub mod synth;
pub mod tune;
pub mod tune_inputs;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// [`thread_pool`] for a command's own work, built once on the main thread: one worker is the
/// main thread itself, so that no thread is started for it. Use it through `install` and
/// `scope` only: the main thread never runs the pool's loop, so a detached `spawn` would wait
/// for ever.
pub fn main_thread_pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    if threads == 1
        && let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(1).use_current_thread().build()
    {
        return Ok(pool);
    }
    thread_pool(threads)
}

/// A rayon pool of `threads` workers (0 = one per core): `--threads` of every subcommand.
pub fn thread_pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    use anyhow::Context;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .with_context(|| format!("cannot start {threads} worker threads"))
}

/// The value parser of a flag that takes one of a library enum's names
/// ([`mottrack_core::named::Named`]): clap lists the names and checks them (`ignore_case`
/// is honoured).
pub fn named<T: mottrack_core::named::Named + Send + Sync>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(T::NAMES.iter().map(|(_, name)| *name))
        .map(|name| T::from_name(&name).expect("clap accepted one of the names"))
}

/// Set once standard output is found closed: nothing more is written to it.
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Writes `text` to standard output and flushes it. A closed pipe (`mottrack explain | head
/// -1`) is not an error: the reader has what it wanted, so later writes are dropped and the
/// command finishes its other work (files, reports) with the exit status it would have had.
pub fn print_out(text: &str) -> std::io::Result<()> {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        result => result,
    }
}

/// Exits as clap does for a command line it refused, except that every value the message
/// echoes (an invalid `--seq`, an unknown argument) is shortened and escaped as mottrack's
/// own messages quote a name: at most [`mottrack_core::error::QUOTE_CHARS`] characters on
/// one line, so a 100 KB argument is not printed back whole.
pub fn exit_refused(mut error: clap::Error) -> ! {
    use clap::error::ContextValue;
    use mottrack_core::error::{QUOTE_CHARS, excerpt};
    let needs = |text: &str| text.chars().count() > QUOTE_CHARS || text.chars().any(char::is_control);
    let brief = |value: &ContextValue| match value {
        ContextValue::String(text) if needs(text) => Some(ContextValue::String(excerpt(text))),
        ContextValue::Strings(texts) if texts.iter().any(|t| needs(t)) => {
            Some(ContextValue::Strings(texts.iter().map(|t| if needs(t) { excerpt(t) } else { t.clone() }).collect()))
        }
        _ => None,
    };
    let changes: Vec<_> = error.context().filter_map(|(kind, value)| brief(value).map(|v| (kind, v))).collect();
    if !changes.is_empty() {
        // Tips such as "to pass '--x...' as a value, use '-- --x...'" repeat the value whole.
        error.remove(clap::error::ContextKind::Suggested);
    }
    for (kind, value) in changes {
        error.insert(kind, value);
    }
    error.exit()
}

/// Whether `error` comes from writing into a closed pipe where [`print_out`] was not the
/// writer (e.g. `--output -`): the command then ends with status 0 and prints nothing.
pub fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error
        .chain()
        .any(|cause| cause.downcast_ref::<std::io::Error>().is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe))
}

/// Exit status for a failed run (bad input, a sequence that failed, a failed check).
pub const EXIT_FAILURE: u8 = 1;

/// The most worker threads `--threads` accepts.
pub const MAX_THREADS: u64 = 1024;

/// The parser of every `--threads`: 0 (one per core) to [`MAX_THREADS`].
pub fn threads_parser() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(0..=MAX_THREADS)
}

/// The most people `synth --crowd` accepts.
pub const MAX_CROWD: u64 = 50_000;

/// The most frames `synth --frames` accepts.
pub const MAX_CROWD_FRAMES: u32 = 10_000;

/// The most rows (people x frames) `synth --crowd` writes.
pub const MAX_CROWD_ROWS: u64 = 20_000_000;

/// The most trials `tune --trials` accepts.
pub const MAX_TRIALS: u64 = mottrack_tune::search::MAX_TRIALS;

/// mottrack: Deep SORT and its occlusion variants on MOTChallenge benchmarks
///
/// With a TrackEval-exact evaluator and submission packer.
#[derive(Debug, Parser)]
#[command(name = "mottrack", version, propagate_version = true)]
#[command(
    after_help = "Examples and details: mottrack --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # every built-in tracker on the bundled benchmark data/synth\n",
        "  mottrack run\n",
        "\n",
        "  # finds data/MOT16/train/MOT16-02\n",
        "  mottrack run --seq MOT16-02\n",
        "\n",
        "  mottrack run --benchmark MOT17 --split train --out results-mot17\n",
        "\n",
        "  mottrack eval --benchmark MOT17 --results results-mot17\n",
        "\n",
        "  mottrack submit --results results-test/dice-memory --benchmark MOT16 \\\n",
        "      --output dice-memory.zip\n",
        "\n",
        "data/ holds the MOTChallenge downloads and data/detections/ Deep SORT's .npy files ",
        "(see --data).\n",
        "\n",
        "Exit status: 0 success, 1 failure (bad input, a failed sequence or check), 2 usage error.",
    )
)]
pub struct Cli {
    /// Options of every subcommand.
    #[command(flatten)]
    pub common: Common,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Options every subcommand takes (before or after the subcommand name).
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Global options")]
pub struct Common {
    /// Data root
    ///
    /// The MOTChallenge downloads unpacked as <DIR>/MOT16/{train,test}/<SEQ>/ (also MOT15,
    /// MOT17, MOT20) and Deep SORT's feature files as <DIR>/detections/MOT16_train/<SEQ>.npy
    /// (or MOT16_POI_train). The bundled benchmark is <DIR>/synth.
    #[arg(
        long,
        global = true,
        value_name = "DIR",
        env = "MOTTRACK_DATA",
        hide_env_values = true,
        default_value = "data"
    )]
    pub data: PathBuf,
    /// No progress bar, no log lines
    ///
    /// Errors and warnings are still printed.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// More detail (timing, rules, skipped files)
    ///
    /// Per-job timing, the benchmark rules chosen, files skipped.
    #[arg(long, short, global = true, conflicts_with = "quiet")]
    pub verbose: bool,
}

/// The subcommands. Each one's arguments are built only when it is parsed or its help shown,
/// not at every start; a deferred argument struct's doc comment would then replace the
/// subcommand's about, so those structs have none (postprocess's has one: it is built at once).
#[derive(Debug, Subcommand)]
#[command(defer = true)]
pub enum Command {
    /// Run tracker variants on sequences and write MOTChallenge results
    ///
    /// One result file per variant and sequence, then (when the sequences have ground truth)
    /// the evaluation of every variant in one comparison.
    Run(run::RunArgs),
    /// `mottrack postprocess`, built at once.
    #[command(flatten)]
    Eager(EagerCommand),
    /// Evaluate result files against ground truth exactly as TrackEval
    ///
    /// HOTA, CLEAR, Identity and Count, bit for bit as the official MOTChallenge kit.
    Eval(eval::EvalArgs),
    /// Validate a results folder and pack it into a submission zip
    ///
    /// The zip is what the MOTChallenge server takes; every file is checked first.
    Submit(submit::SubmitArgs),
    /// List every IDSW, Frag, FP and FN behind the CLEAR counts
    ///
    /// One row per identity switch, fragmentation, false positive or missed target.
    Explain(explain::ExplainArgs),
    /// Compare trackers with a baseline: metric deltas, switches fixed
    ///
    /// Every metric with its Δ, and the identity switches each tracker fixed and introduced.
    Compare(compare::CompareArgs),
    /// Draw one SVG plot: metric bars, alpha curves or an ID timeline
    Plot(plot::PlotArgs),
    /// Write a self-contained HTML report
    ///
    /// Comparison table, plots, identity-switch events.
    Report(report::ReportArgs),
    /// Generate a small synthetic occlusion benchmark
    ///
    /// Sequences, gt, detections, features.
    Synth(synth::SynthArgs),
    /// Show the built-in tracker configs
    Config(config::ConfigArgs),
    /// Bring your own detections and embeddings into the feature layout
    ///
    /// From a det.txt, ByteTrack/YOLOX results or BoxMOT's cache, with an N x D embeddings file.
    Import(import::ImportArgs),
    /// Search tracker parameters over sequences (grid, random or TPE)
    ///
    /// Resumable and shardable.
    Tune(tune::TuneArgs),
}

/// The subcommands whose arguments are built at every start (see [`Command`]).
#[derive(Debug, Subcommand)]
pub enum EagerCommand {
    /// Apply a config's [postprocess] steps to written result files
    ///
    /// Linear gap interpolation and/or StrongSORT++'s GSI smoothing on a folder of result
    /// files (of `mottrack run` or another tool), written as `mottrack run` writes them.
    Postprocess(postprocess::PostprocessArgs),
}

/// Runs a parsed command line.
pub fn execute(cli: Cli) -> anyhow::Result<ExitCode> {
    let common = &cli.common;
    match cli.command {
        Command::Run(args) => run::execute(args, common),
        Command::Eager(EagerCommand::Postprocess(args)) => postprocess::execute(args, common),
        Command::Eval(args) => eval::execute(args, common),
        Command::Submit(args) => submit::execute(args, common),
        Command::Synth(args) => synth::execute(args, common),
        Command::Config(args) => config::execute(args, common),
        Command::Import(args) => import::execute(args, common),
        Command::Explain(args) => explain::execute(args, common),
        Command::Compare(args) => compare::execute(args, common),
        Command::Plot(args) => plot::execute(args, common),
        Command::Report(args) => report::execute(args, common),
        Command::Tune(args) => tune::execute(args, common),
    }
}

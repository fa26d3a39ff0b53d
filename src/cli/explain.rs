//! `mottrack explain`: every error event behind the CLEAR counts (identity switches,
//! fragmentations, false positives, missed targets), one row each, from the very matching
//! `mottrack eval` does. Also home of [`InputArgs`], the input options that `explain`,
//! `compare`, `plot` and `report` share.

use crate::cli::Common;
use crate::eval::events::{self, EventKind};
use crate::eval::{EvalConfig, MetricSet};
use crate::mot::Split;
use crate::report::explain::{EventFormat, EventSelection, render};
use anyhow::Result;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Which results to read against which ground truth (shared by explain, compare, plot and
/// report).
#[derive(Debug, Clone, Args)]
pub struct InputArgs {
    /// Results: a folder of `<SEQ>.txt` files (one tracker), or a folder of tracker folders
    /// each holding `<SEQ>.txt` (what `mottrack run` writes).
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,

    /// Override: the split folder with one folder per sequence, each holding `seqinfo.ini`
    /// and `gt/gt.txt` (e.g. MOT17/train). Default: found in the data root (--data) as
    /// `mottrack eval` finds it: the split of --benchmark/--split or of the --seq names, or the
    /// bundled benchmark's train split.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,

    /// Benchmark (any case): its split folder in the data root (without --mot-dir) and its
    /// rules (MOT15: no preprocessing; MOT16/17/20: distractors removed). Default rules:
    /// inferred from the sequence names, as `mottrack eval` does.
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,

    /// The split of --benchmark (default train).
    #[arg(long, value_enum, ignore_case = true)]
    pub split: Option<Split>,

    /// Only this sequence (repeat, or separate with commas). Default: every sequence with
    /// gt/gt.txt.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = crate::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,

    /// Only this tracker, a subfolder of --results (repeat, or separate with commas).
    /// Default: every tracker found.
    #[arg(long = "tracker", value_name = "NAME", value_delimiter = ',')]
    pub trackers: Vec<String>,

    /// Worker threads (0 = one per core). The output does not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
}

impl InputArgs {
    /// The evaluation configuration (all metric families, no progress bar), its split folder
    /// found in the data root of `common` unless --mot-dir.
    pub fn config(&self, common: &Common) -> Result<EvalConfig> {
        let (mot_dir, benchmark, sequences) = crate::cli::eval::split_dir(
            self.mot_dir.as_deref(),
            self.benchmark.as_deref(),
            self.split,
            &self.sequences,
            common,
        )?;
        Ok(EvalConfig {
            mot_dir,
            results: self.results.clone(),
            benchmark,
            sequences,
            trackers: self.trackers.clone(),
            metrics: MetricSet::ALL,
            quiet: true,
        })
    }

    /// A rayon pool of --threads workers, for the evaluation to run on.
    pub fn pool(&self) -> Result<rayon::ThreadPool> {
        Ok(crate::cli::thread_pool(self.threads)?)
    }
}

/// Writes `text` to `output` ([`crate::io::atomic::write_output`]: `-` is standard output,
/// a FIFO or device is written through), or to standard output; an output that is one of
/// the inputs of `config` is refused.
pub fn emit(text: &str, output: Option<&Path>, config: &EvalConfig) -> Result<()> {
    match output {
        Some(path) => {
            crate::cli::eval::refuse_inputs(path, config)?;
            Ok(crate::io::atomic::write_output(path, text.as_bytes())?)
        }
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes())?;
            stdout.flush()?;
            Ok(())
        }
    }
}

/// Arguments of `mottrack explain`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  mottrack explain --results results/ --tracker dice-memory --kind idsw\n  mottrack explain --mot-dir MOT17/train --results res/ --seq MOT17-09-FRCNN --format csv --output events.csv\n  mottrack explain --results results/ --summary --format json\n\nThe events are the CLEAR pass's own decisions (TrackEval's rules, after preprocessing): per sequence they add up to IDSW, Frag, FP and FN of `mottrack eval`, and every listing ends with that check. Frames are 1-based; ids are the files' ids. IDSW columns: previous_id -> tracker_id, since_last_match (frames since the gt was last matched), unmatched_between (the gt was present but unmatched in between, e.g. occluded). Frag: gap = frames between the last match and the resumed run. Boxes (x,y,w,h): the gt's, or the tracker's for an FP."
)]
pub struct ExplainArgs {
    /// Inputs.
    #[command(flatten)]
    pub input: InputArgs,

    /// Kinds of event to list, comma-separated: idsw (identity switch), frag
    /// (fragmentation), fp (false positive), fn (missed target). The totals count all.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "idsw,frag,fp,fn")]
    pub kind: Vec<EventKind>,

    /// Per-frame counts (IDSW, Frag, FP, FN of every frame) instead of the events.
    #[arg(long)]
    pub summary: bool,

    /// Output format: `table` (aligned, with totals per sequence), `csv` or `json`.
    #[arg(long, value_enum, default_value_t = EventFormat::Table)]
    pub format: EventFormat,

    /// Write to FILE instead of standard output (`-`: standard output; a FIFO or device is
    /// written through, a regular file replaced atomically; an input file is refused).
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Runs `mottrack explain`.
pub fn execute(args: ExplainArgs, common: &Common) -> Result<ExitCode> {
    let config = args.input.config(common)?;
    let explanation = args.input.pool()?.install(|| events::explain(&config))?;
    let selection = EventSelection { kinds: args.kind.clone(), summary: args.summary };
    emit(&render(&explanation, &selection, args.format), args.output.as_deref(), &config)?;
    Ok(ExitCode::SUCCESS)
}

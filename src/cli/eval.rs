//! `mottrack eval`: evaluate result files against ground truth exactly as TrackEval (the
//! official MOTChallenge kit) does, and print or write the report.

use crate::eval::{self, Benchmark, EvalConfig, Format, MetricSet};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// A metric family for `--metrics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Metric {
    /// CLEAR MOT: MOTA, MOTP, MODA, recall, precision, MT/PT/ML, IDSW, Frag.
    Clear,
    /// Identity: IDF1, IDR, IDP.
    Identity,
    /// HOTA, DetA, AssA, LocA over the 19 localisation thresholds.
    Hota,
}

/// Arguments of `mottrack eval`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  mottrack eval --mot-dir ../shared/data/MOT16/train --results results/\n  mottrack eval --mot-dir MOT17/train --results results/ --seq MOT17-09-FRCNN --format json --output eval.json\n  mottrack eval --mot-dir MOT16/train --results res/ --trackeval-dir te-out/   # TrackEval's own files\n\nThe numbers are TrackEval's (HOTA, CLEAR, Identity, Count), bit for bit."
)]
pub struct EvalArgs {
    /// Split folder with one folder per sequence, each holding `seqinfo.ini` and
    /// `gt/gt.txt` (e.g. MOT16/train).
    #[arg(long, value_name = "DIR", default_value = "data/synth/train")]
    pub mot_dir: PathBuf,

    /// Results: a folder of `<SEQ>.txt` files (one tracker), or a folder of tracker or
    /// variant folders each holding `<SEQ>.txt` (what `mottrack run` writes; TrackEval's
    /// `<tracker>/data/<SEQ>.txt` also works). Every tracker found is evaluated and they
    /// are compared in one table. Non-.txt files are ignored.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,

    /// Benchmark rules. MOT15: no preprocessing; MOT16/MOT17: tracker boxes on
    /// distractors removed, only pedestrians scored; MOT20: also non-MOT vehicles as
    /// distractors. Default: inferred from the sequence names (MOT17 rules when no name
    /// tells).
    #[arg(long, value_enum, ignore_case = true)]
    pub benchmark: Option<Benchmark>,

    /// Evaluate only this sequence (repeat for several). Default: every sequence folder of
    /// --mot-dir that has gt/gt.txt.
    #[arg(long = "seq", value_name = "NAME")]
    pub sequences: Vec<String>,

    /// Evaluate only this tracker, a subfolder of --results (repeat for several). Default:
    /// every tracker found.
    #[arg(long = "tracker", value_name = "NAME")]
    pub trackers: Vec<String>,

    /// Metric families to compute, comma-separated (TrackEval's Count is always included).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "clear,identity,hota")]
    pub metrics: Vec<Metric>,

    /// Report format: `table` (readable, percentages), `markdown`, `csv` or `json` (every
    /// TrackEval field, raw fractions, counts as integers).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Write the report to FILE (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write TrackEval's own result files, byte-identical to TrackEval's:
    /// `DIR/<tracker>/pedestrian_summary.txt` and `DIR/<tracker>/pedestrian_detailed.csv`.
    #[arg(long, value_name = "DIR")]
    pub trackeval_dir: Option<PathBuf>,

    /// Worker threads; sequences are evaluated in parallel (0 = one per core). The
    /// results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,

    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl EvalArgs {
    /// The validated configuration.
    pub fn config(&self) -> Result<EvalConfig> {
        if self.metrics.is_empty() {
            bail!("--metrics needs at least one of clear, identity, hota");
        }
        Ok(EvalConfig {
            mot_dir: self.mot_dir.clone(),
            results: self.results.clone(),
            benchmark: self.benchmark,
            sequences: self.sequences.clone(),
            trackers: self.trackers.clone(),
            metrics: MetricSet {
                hota: self.metrics.contains(&Metric::Hota),
                clear: self.metrics.contains(&Metric::Clear),
                identity: self.metrics.contains(&Metric::Identity),
            },
            threads: self.threads,
            quiet: self.quiet,
        })
    }
}

/// Runs `mottrack eval`.
pub fn execute(args: EvalArgs) -> Result<ExitCode> {
    let config = args.config()?;
    let evaluation = eval::evaluate(&config)?;
    let report = eval::render(&evaluation, args.format);
    let machine_readable = matches!(args.format, Format::Csv | Format::Json);
    if machine_readable && !args.quiet && evaluation.benchmark_source != eval::BenchmarkSource::Given {
        // The readable formats print this line themselves.
        eprintln!("note: {}", eval::report::benchmark_note(&evaluation));
    }
    // The report file first: if it cannot be written, no TrackEval file is left behind.
    if let Some(path) = &args.output {
        crate::io::atomic::write_atomic(path, report.as_bytes())?;
    }
    if let Some(dir) = &args.trackeval_dir {
        eval::trackeval_files::write(dir, &evaluation)?;
    }
    if args.output.is_none() {
        let mut stdout = std::io::stdout().lock();
        stdout.write_all(report.as_bytes())?;
        stdout.flush()?;
    }
    Ok(ExitCode::SUCCESS)
}

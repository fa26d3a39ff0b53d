//! `mottrack eval`: evaluate result files against ground truth exactly as TrackEval (the
//! official MOTChallenge kit) does, and print or write the report.

use crate::cli::Common;
use crate::cli::input::{Input, InputArgs};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use mottrack_core::error::ShowPath as _;
use mottrack_eval::report::Format;
use mottrack_eval::{self as eval, MetricSet};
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

// Arguments of `mottrack eval` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack eval --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # the bundled benchmark data/synth/train\n",
        "  mottrack eval --results results/\n",
        "\n",
        "  # data/MOT16/train\n",
        "  mottrack eval --benchmark MOT16 --results results-mot16/\n",
        "\n",
        "  # its split folder, found in the data root\n",
        "  mottrack eval --seq MOT17-09 --results results/\n",
        "\n",
        "  mottrack eval --mot-dir /data/MOT16/train --results results/\n",
        "\n",
        "  mottrack eval --mot-dir MOT17/train --results results/ --seq MOT17-09-FRCNN \\\n",
        "      --format json --output eval.json\n",
        "\n",
        "  # TrackEval's own files\n",
        "  mottrack eval --mot-dir MOT16/train --results res/ --trackeval-dir te-out/\n",
        "\n",
        "The numbers are TrackEval's (HOTA, CLEAR, Identity, Count), bit for bit.\n",
        "\n",
        "A (tracker, sequence) pair too large to evaluate (see the limits in docs/evaluation.md) fails ",
        "alone: the other pairs are evaluated and reported, that tracker gets no COMBINED row ",
        "(JSON: \"combined\": null and \"not_evaluated\") and no TrackEval files, each failure is ",
        "printed on its own error: line, and the exit status is 1. A missing or invalid file ",
        "fails the whole evaluation.",
    )
)]
pub struct EvalArgs {
    /// Which results against which ground truth.
    #[command(flatten)]
    pub input: InputArgs,

    /// Metric families
    ///
    /// Metric families to compute, comma-separated (TrackEval's Count is always included).
    /// Possible values:
    ///
    /// - clear: CLEAR MOT: MOTA, MOTP, MODA, recall, precision, MT/PT/ML, IDSW, Frag
    ///
    /// - identity: Identity: IDF1, IDR, IDP
    ///
    /// - hota: HOTA, DetA, AssA, LocA over the 19 localisation thresholds
    #[arg(long, value_enum, value_delimiter = ',', default_value = "clear,identity,hota", hide_possible_values = true)]
    pub metrics: Vec<Metric>,

    /// table, markdown, csv or json
    ///
    /// Report format. Possible values:
    ///
    /// - table: a readable console table (percentages, as papers print them)
    ///
    /// - markdown: the same table in Markdown, for a README
    ///
    /// - csv: one row per tracker and sequence with every field, raw values
    ///
    /// - json: every TrackEval field, raw fractions, counts as integers: `{"benchmark",
    ///   "trackers": [{"name", "sequences": [{"name", "metrics"}], "combined"}]}`
    #[arg(long, value_parser = crate::cli::named::<Format>(), default_value = "table", hide_possible_values = true)]
    pub format: Format,

    /// Write the report to FILE
    ///
    /// Instead of standard output (`-`: standard output). A regular file is replaced
    /// atomically; a FIFO or device is written through. The evaluation's own inputs (gt,
    /// seqinfo.ini, result files) are refused.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write TrackEval's own result files
    ///
    /// Byte-identical to TrackEval's: `DIR/<tracker>/pedestrian_summary.txt` and
    /// `DIR/<tracker>/pedestrian_detailed.csv`.
    #[arg(long, value_name = "DIR")]
    pub trackeval_dir: Option<PathBuf>,
}

impl EvalArgs {
    /// The settings these arguments give.
    pub fn resolve(&self, common: &Common) -> Result<Input> {
        if self.metrics.is_empty() {
            bail!("--metrics needs at least one of clear, identity, hota");
        }
        let mut input = self.input.resolve(common)?;
        let config = &mut input.config;
        config.metrics = MetricSet {
            hota: self.metrics.contains(&Metric::Hota),
            clear: self.metrics.contains(&Metric::Clear),
            identity: self.metrics.contains(&Metric::Identity),
        };
        config.progress = crate::cli::progress::hook(common.quiet);
        Ok(input)
    }
}

/// Runs `mottrack eval`.
pub fn execute(args: EvalArgs, common: &Common) -> Result<ExitCode> {
    let input = args.resolve(common)?;
    let pool = input.pool()?;
    let config = &input.config;
    // Pairs too large to evaluate fail alone: reported after the others, exit status 1.
    let mut evaluation = pool.install(|| eval::evaluate_partial(config))?;
    let failures = std::mem::take(&mut evaluation.failures);
    if common.verbose {
        for path in crate::cli::input::hidden_files(config) {
            eprintln!("note: ignored {} (a hidden or temporary file, never read)", path.shown());
        }
    }
    let report = eval::report::render(&evaluation, args.format);
    let machine_readable = matches!(args.format, Format::Csv | Format::Json);
    if machine_readable && !common.quiet && evaluation.benchmark_source != eval::BenchmarkSource::Given {
        // The readable formats print this line themselves.
        eprintln!("note: {}", eval::report::benchmark_note(&evaluation));
    }
    // The report file first: if it cannot be written, no TrackEval file is left behind.
    if let Some(path) = &args.output {
        crate::cli::input::refuse_inputs(path, config)?;
        mottrack_data::io::atomic::write_output(path, report.as_bytes())?;
        if !common.quiet && !mottrack_data::io::atomic::is_stdout(path) {
            eprintln!("wrote {}", path.shown());
        }
    }
    if let Some(dir) = &args.trackeval_dir {
        eval::trackeval_files::write(dir, &evaluation)?;
        if !common.quiet {
            eprintln!("wrote TrackEval's files under {}", dir.shown());
        }
    }
    if args.output.is_none() {
        crate::cli::print_out(&report)?;
    }
    if !failures.is_empty() {
        return Err(eval::PairFailure::error(failures).into());
    }
    Ok(ExitCode::SUCCESS)
}

//! `mottrack compare`: trackers against a baseline, every metric with its Δ, and the
//! identity switches each tracker fixed and introduced.

use crate::cli::Common;
use crate::cli::input::{Input, InputArgs, emit};
use anyhow::Result;
use clap::Args;
use mottrack_eval::report::Format;
use mottrack_report::compare::{Comparison, DEFAULT_WINDOW, render};
use std::path::PathBuf;
use std::process::ExitCode;

// Arguments of `mottrack compare` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack compare --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack compare --results results/ --baseline baseline\n",
        "\n",
        "  mottrack compare --results results/ --baseline baseline dice-memory \\\n",
        "      --format markdown\n",
        "\n",
        "  mottrack compare --mot-dir MOT17/train --results results-mot17 \\\n",
        "      --baseline baseline --window 5 --format json\n",
        "\n",
        "Δ = tracker - baseline: percentage points for scores, counts for counts. A baseline ",
        "identity switch is fixed when the other tracker makes no switch of the same gt id ",
        "within --window frames of it (pairs are formed one to one, closest first); a switch of ",
        "the other tracker with no such baseline switch is introduced.",
    )
)]
pub struct CompareArgs {
    /// Inputs (`--tracker` is implied by the names below when they are given).
    #[command(flatten)]
    pub input: InputArgs,

    /// The tracker the others are compared with
    #[arg(long, value_name = "NAME")]
    pub baseline: String,

    /// Trackers to compare with the baseline
    ///
    /// Default: every other tracker found.
    #[arg(value_name = "TRACKER")]
    pub others: Vec<String>,

    /// Switch matching window, in frames
    ///
    /// Two identity switches of the same gt id are the same event when their frames differ
    /// by at most this many frames.
    #[arg(long, value_name = "FRAMES", default_value_t = DEFAULT_WINDOW)]
    pub window: u32,

    /// table, markdown, csv or json
    ///
    /// Output format: `table` (a readable console table) or `markdown` (the same table in
    /// Markdown, for a README): per sequence every metric with Δ columns, then the switch
    /// counts and lists; `csv` (tracker, sequence, field, value, baseline, delta) or `json`.
    #[arg(long, value_parser = crate::cli::named::<Format>(), default_value = "table", hide_possible_values = true)]
    pub format: Format,

    /// Write to FILE instead of standard output
    ///
    /// `-`: standard output; a FIFO or device is written through, a regular file replaced
    /// atomically; an input file is refused.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Fields of the table, or `all`
    ///
    /// TrackEval field names, comma-separated (e.g. HOTA,IDF1,IDSW,CLR_FP); `all` shows
    /// every field. Default: HOTA,DetA,AssA,MOTA,IDF1,IDSW,CLR_FP,CLR_FN,Frag. The table and
    /// markdown formats only: csv and json always hold every field.
    #[arg(long, value_name = "FIELDS", value_delimiter = ',', default_value = DEFAULT_FIELDS, hide_default_value = true)]
    pub fields: Vec<String>,

    /// `eval`'s metric families: refused here, with a pointer to --fields.
    #[arg(long, hide = true, value_name = "FAMILIES")]
    pub metrics: Option<String>,
}

/// Evaluates and compares the trackers `input` selects (restricted to `baseline` and
/// `others` when `others` is not empty).
pub fn comparison(input: &Input, baseline: &str, others: &[String], window: u32) -> Result<Comparison> {
    let mut config = input.config.clone();
    if !others.is_empty() {
        config.trackers = std::iter::once(baseline.to_string()).chain(others.iter().cloned()).collect();
    } else if !config.trackers.is_empty() && !config.trackers.iter().any(|t| t == baseline) {
        config.trackers.push(baseline.to_string());
    }
    let (evaluation, explanation) = input.pool()?.install(|| mottrack_eval::evaluate_and_explain(&config))?;
    Ok(Comparison::new(evaluation, explanation, baseline, window)?)
}

/// The fields `compare` shows by default.
const DEFAULT_FIELDS: &str = "HOTA,DetA,AssA,MOTA,IDF1,IDSW,CLR_FP,CLR_FN,Frag";

/// Runs `mottrack compare`.
pub fn execute(args: CompareArgs, common: &Common) -> Result<ExitCode> {
    if args.metrics.is_some() {
        anyhow::bail!(
            "compare shows every metric family; choose the table's columns with --fields (e.g. --fields HOTA,IDF1,IDSW)"
        );
    }
    let input = args.input.resolve(common)?;
    let mut comparison = comparison(&input, &args.baseline, &args.others, args.window)?;
    if !args.fields.iter().any(|m| m.eq_ignore_ascii_case("all")) {
        let known: Vec<&str> = comparison
            .evaluation()
            .trackers
            .first()
            .map(|t| mottrack_eval::report::fields(&t.combined).into_iter().map(|(name, _)| name).collect())
            .unwrap_or_default();
        if let Some(unknown) = args.fields.iter().find(|m| !known.contains(&m.as_str())) {
            anyhow::bail!("--fields: no field {unknown}; the fields are {} (or all)", known.join(", "));
        }
        comparison = comparison.showing(args.fields.clone());
    }
    emit(&render(&comparison, args.format), args.output.as_deref(), &input.config)?;
    Ok(ExitCode::SUCCESS)
}

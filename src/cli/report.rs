//! `mottrack report`: one self-contained HTML page (inline SVG and CSS, no network) with
//! the comparison table, the plots of every sequence and the top identity-switch events.

use crate::cli::Common;
use crate::cli::compare::comparison;
use crate::cli::input::{Input, InputArgs};
use anyhow::{Context, Result};
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_report::compare::{Comparison, DEFAULT_WINDOW};
use mottrack_report::html;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Arguments of `mottrack report` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack report --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # then open report/index.html\n",
        "  mottrack report --results results/ --out report/\n",
        "\n",
        "  mottrack report --mot-dir MOT17/train --results results-mot17 \\\n",
        "      --baseline baseline --out report-mot17\n",
        "\n",
        "The page needs nothing but itself: open it from disk, attach it to a paper's supplement.",
    )
)]
pub struct ReportArgs {
    /// Inputs.
    #[command(flatten)]
    pub input: InputArgs,

    /// The folder to write `index.html` into
    ///
    /// Created if missing.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// The tracker the others are compared with
    ///
    /// Default: `baseline` if there is one, else the first tracker.
    #[arg(long, value_name = "NAME")]
    pub baseline: Option<String>,

    /// Switch matching window, in frames
    ///
    /// Matching window of identity switches, in frames (see `mottrack compare --help`).
    #[arg(long, value_name = "FRAMES", default_value_t = DEFAULT_WINDOW)]
    pub window: u32,
}

/// The tracker the report compares the others with: `baseline` if given, else `baseline`
/// if `input` has one, else its first tracker.
pub fn baseline_of(input: &Input, baseline: Option<&str>) -> Result<String> {
    Ok(match baseline {
        Some(name) => name.to_string(),
        None => {
            let trackers = mottrack_eval::Inputs::find(&input.config)?.trackers;
            let names: Vec<&str> = trackers.iter().map(|t| t.name.as_str()).collect();
            if names.contains(&"baseline") { "baseline".to_string() } else { names.first().unwrap_or(&"").to_string() }
        }
    })
}

/// Writes `DIR/index.html` for the trackers `input` selects; returns its path.
pub fn write_report(input: &Input, out: &Path, baseline: Option<&str>, window: u32) -> Result<PathBuf> {
    let comparison = comparison(input, &baseline_of(input, baseline)?, &[], window)?;
    write_page(&comparison, input, out)
}

/// Writes `comparison` as `DIR/index.html`; returns its path.
pub fn write_page(comparison: &Comparison, input: &Input, out: &Path) -> Result<PathBuf> {
    let page = html::page(comparison)?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.shown()))?;
    let path = out.join("index.html");
    crate::cli::input::refuse_inputs(&path, &input.config)?;
    mottrack_data::io::atomic::write_output(&path, page.as_bytes())?;
    Ok(path)
}

/// Runs `mottrack report`.
pub fn execute(args: ReportArgs, common: &Common) -> Result<ExitCode> {
    let input = args.input.resolve(common)?;
    let path = write_report(&input, &args.out, args.baseline.as_deref(), args.window)?;
    if !common.quiet {
        eprintln!("wrote {}", path.shown());
    }
    Ok(ExitCode::SUCCESS)
}

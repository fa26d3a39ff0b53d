//! `mottrack plot`: one SVG plot (bars, alpha curves or an identity timeline).

use crate::cli::Common;
use crate::cli::input::{InputArgs, emit};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use mottrack_eval as eval;
use mottrack_report::plot;
use std::path::PathBuf;
use std::process::ExitCode;

/// A kind of plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlotKind {
    /// Grouped bars of HOTA, MOTA and IDF1, one bar per tracker.
    Bars,
    /// HOTA, DetA and AssA against the localisation threshold alpha, one line per tracker.
    Alpha,
    /// One tracker's identity timeline on one sequence: frames on x, a row per gt id,
    /// coloured by the covering tracker id, switches marked, missed stretches grey.
    Timeline,
}

// Arguments of `mottrack plot` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack plot --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # all sequences combined\n",
        "  mottrack plot --results results/ --kind bars --output bars.svg\n",
        "\n",
        "  mottrack plot --results results/ --kind alpha --seq SYNTH-01 --output alpha.svg\n",
        "\n",
        "  mottrack plot --mot-dir MOT17/train --results results-mot17 --kind timeline \\\n",
        "      --seq MOT17-05-FRCNN --tracker dice-memory --output tl.svg\n",
        "\n",
        "--seq: the sequence to plot (bars and alpha: none = all combined; timeline: required ",
        "unless there is one). --tracker: for a timeline, the tracker (required unless there is ",
        "one).",
    )
)]
pub struct PlotArgs {
    /// Inputs. `--seq`: the sequence to plot (bars and alpha: none = all combined;
    /// timeline: required unless there is one). `--tracker`: for a timeline, the tracker
    /// (required unless there is one).
    #[command(flatten)]
    pub input: InputArgs,

    /// What to draw
    #[arg(long, value_enum)]
    pub kind: PlotKind,

    /// The SVG file to write (`-`: standard output)
    ///
    /// A FIFO or device is written through, a regular file replaced atomically; an input
    /// file is refused.
    #[arg(long, value_name = "FILE.svg")]
    pub output: PathBuf,
}

/// Runs `mottrack plot`.
pub fn execute(args: PlotArgs, common: &Common) -> Result<ExitCode> {
    if args.input.sequences.len() > 1 {
        bail!("--seq: one sequence per plot (got {})", args.input.sequences.join(", "));
    }
    let input = args.input.resolve(common)?;
    let pool = input.pool()?;
    let svg = match args.kind {
        PlotKind::Bars | PlotKind::Alpha => {
            // Only the sequence plotted is evaluated (none: what the results hold).
            let config = &input.config;
            if config.sequences.len() > 1 {
                bail!("--seq: one sequence per plot (got {})", config.sequences.join(", "));
            }
            let evaluation = pool.install(|| eval::evaluate(config))?;
            let sequence = (!config.what_is_there).then(|| config.sequences.first().map(String::as_str)).flatten();
            if args.kind == PlotKind::Bars {
                plot::bars(&evaluation, sequence)?
            } else {
                plot::alpha(&evaluation, sequence)?
            }
        }
        PlotKind::Timeline => {
            let explanation = pool.install(|| eval::explain(&input.config))?;
            let [tracker] = explanation.trackers.as_slice() else {
                let names: Vec<&str> = explanation.trackers.iter().map(|t| t.name.as_str()).collect();
                bail!("--kind timeline draws one tracker: pick one with --tracker ({})", names.join(", "));
            };
            let [events] = tracker.sequences.as_slice() else {
                let names: Vec<&str> = tracker.sequences.iter().map(|s| s.sequence.as_str()).collect();
                bail!("--kind timeline draws one sequence: pick one with --seq ({})", names.join(", "));
            };
            plot::timeline(events, &tracker.name)?.svg
        }
    };
    emit(&svg, Some(args.output.as_path()), &input.config)?;
    Ok(ExitCode::SUCCESS)
}

//! `mottrack explain`: every error event behind the CLEAR counts (identity switches,
//! fragmentations, false positives, missed targets), one row each, from the very matching
//! `mottrack eval` does.

use crate::cli::Common;
use crate::cli::input::{InputArgs, emit};
use anyhow::Result;
use clap::Args;
use mottrack_eval::events::EventKind;
use mottrack_report::explain::{EventFormat, EventSelection, render};
use std::path::PathBuf;
use std::process::ExitCode;

// Arguments of `mottrack explain` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack explain --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack explain --results results/ --tracker dice-memory --kind idsw\n",
        "\n",
        "  mottrack explain --mot-dir MOT17/train --results res/ --seq MOT17-09-FRCNN \\\n",
        "      --format csv --output events.csv\n",
        "\n",
        "  mottrack explain --results results/ --summary --format json\n",
        "\n",
        "The events are the CLEAR pass's own decisions (TrackEval's rules, after preprocessing): ",
        "per sequence they add up to IDSW, Frag, FP and FN of `mottrack eval`, and every listing ",
        "ends with that check. Frames are 1-based; ids are the files' ids.\n",
        "\n",
        "IDSW columns: previous_id -> tracker_id, since_last_match (frames since the gt was last ",
        "matched), unmatched_between (the gt was present but unmatched in between, e.g. ",
        "occluded). Frag: gap = frames between the last match and the resumed run. Boxes ",
        "(x,y,w,h): the gt's, or the tracker's for an FP.",
    )
)]
pub struct ExplainArgs {
    /// Inputs.
    #[command(flatten)]
    pub input: InputArgs,

    /// Event kinds to list
    ///
    /// Kinds of event to list, comma-separated. The totals count all. Possible values:
    ///
    /// - idsw: identity switch: a gt is matched to another tracker id than at its last match
    ///
    /// - frag: fragmentation: a gt's tracked run resumes after it was not matched
    ///
    /// - fp: false positive: a tracker box matched to no gt
    ///
    /// - fn: missed target (false negative): a gt box matched to no tracker box
    #[arg(long, value_parser = crate::cli::named::<EventKind>(), value_delimiter = ',', default_value = "idsw,frag,fp,fn", hide_possible_values = true)]
    pub kind: Vec<EventKind>,

    /// Per-frame counts instead of the events
    ///
    /// IDSW, Frag, FP, FN of every frame.
    #[arg(long)]
    pub summary: bool,

    /// table, csv or json
    ///
    /// Output format. Possible values:
    ///
    /// - table: aligned columns, one event per line, with totals per sequence
    ///
    /// - csv: one row per event, with the columns tracker, sequence, kind, frame, gt_id,
    ///   tracker_id, previous_id, since_last_match, unmatched_between, gap, x, y, w, h
    ///
    /// - json: `{"benchmark", "trackers": [{"name", "sequences": [{"name", "frames",
    ///   "totals", "clear", "events"}]}]}`
    #[arg(long, value_parser = crate::cli::named::<EventFormat>(), default_value = "table", hide_possible_values = true)]
    pub format: EventFormat,

    /// Write to FILE instead of standard output
    ///
    /// `-`: standard output; a FIFO or device is written through, a regular file replaced
    /// atomically; an input file is refused.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Runs `mottrack explain`.
pub fn execute(args: ExplainArgs, common: &Common) -> Result<ExitCode> {
    let input = args.input.resolve(common)?;
    let config = &input.config;
    let explanation = input.pool()?.install(|| mottrack_eval::explain(config))?;
    let selection = EventSelection { kinds: args.kind.clone(), summary: args.summary };
    emit(&render(&explanation, &selection, args.format), args.output.as_deref(), config)?;
    Ok(ExitCode::SUCCESS)
}

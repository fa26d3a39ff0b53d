//! `mottrack explain`: every error event behind the CLEAR counts (identity switches,
//! fragmentations, false positives, missed targets), one row each, from the very matching
//! `mottrack eval` does.

use crate::cli::Common;
use crate::cli::input::{InputArgs, emit};
use mottrack_eval::events::EventKind;
use mottrack_report::explain::{EventFormat, EventSelection, render};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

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
    let input = args.input.resolve(common)?;
    let config = &input.config;
    let explanation = input.pool()?.install(|| mottrack_eval::explain(config))?;
    let selection = EventSelection { kinds: args.kind.clone(), summary: args.summary };
    emit(&render(&explanation, &selection, args.format), args.output.as_deref(), config)?;
    Ok(ExitCode::SUCCESS)
}

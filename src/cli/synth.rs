//! `mottrack synth`: generate the synthetic occlusion benchmark.

use crate::cli::Common;
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_synth::{DEFAULT_SEED, write_benchmark};
use std::path::PathBuf;
use std::process::ExitCode;

// Arguments of `mottrack synth` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack synth --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack synth --out /tmp/synth-demo\n",
        "\n",
        "  # regenerate the committed benchmark (no change with the default seed)\n",
        "  mottrack synth --out data/synth --force\n",
        "\n",
        "  # one crowded sequence instead of the benchmark\n",
        "  mottrack synth --out /tmp/crowd --crowd 200 --frames 300\n",
        "\n",
        "The committed data/synth is `mottrack synth` with the default seed; a test checks that ",
        "a fresh generation equals it byte for byte.",
    )
)]
pub struct SynthArgs {
    /// Output folder (required)
    ///
    /// Writes train/<SEQ>/{seqinfo.ini,gt/gt.txt,det/det.txt}, detections/<SEQ>.npy and
    /// README.md for SYNTH-01..03. A folder that already holds files is refused unless
    /// --force.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into a folder that already holds files
    ///
    /// Replacing the benchmark's files.
    #[arg(long)]
    pub force: bool,
    /// Seed of the detector noise and features
    ///
    /// Seed of the detector noise and appearance features (the scene geometry is fixed);
    /// the same seed gives the same bytes on every platform.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Write one crowded sequence of K people instead
    ///
    /// Instead of the benchmark, write one crowded sequence CROWD-K: K people in every frame
    /// of 1920x1080, walking at constant velocity, new ones entering as others leave (gt,
    /// det.txt and Deep SORT .npy in the same layout), e.g. `--crowd 200 --frames 300`.
    /// At most 50 000 people, and at most 20 000 000 rows (people x frames).
    #[arg(long, value_name = "K", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=crate::cli::MAX_CROWD))]
    pub crowd: Option<usize>,
    /// Frames of the crowd sequence (1 to 10 000)
    ///
    /// With --crowd.
    #[arg(long, value_name = "N", default_value_t = 300, requires = "crowd", value_parser = clap::value_parser!(u32).range(1..=i64::from(crate::cli::MAX_CROWD_FRAMES)))]
    pub frames: u32,
}

/// Runs `mottrack synth`.
pub fn execute(args: SynthArgs, common: &Common) -> anyhow::Result<ExitCode> {
    let holds_files = std::fs::read_dir(&args.out).map(|mut entries| entries.next().is_some()).unwrap_or(false);
    if holds_files && !args.force {
        anyhow::bail!(
            "{} already holds files: choose an empty or new --out folder, or pass --force to replace the benchmark files in it",
            args.out.shown()
        );
    }
    if let Some(people) = args.crowd {
        let rows = people as u64 * u64::from(args.frames);
        if rows > crate::cli::MAX_CROWD_ROWS {
            anyhow::bail!(
                "--crowd {people} --frames {} would write {rows} rows per file; at most {} (people x frames)",
                args.frames,
                crate::cli::MAX_CROWD_ROWS
            );
        }
        let spec = mottrack_synth::crowd::CrowdSpec { people, frames: args.frames, seed: args.seed };
        let (s, files) = mottrack_synth::crowd::write_crowd(&args.out, spec)?;
        let bytes: usize = files.iter().map(|(_, size)| size).sum();
        if !common.quiet {
            outln!(
                "{}: {} frames, {} gt rows, {} ids, {} detections ({} missed, {} false pos, {} score<0.3); {} bytes under {} (seed {})",
                s.name,
                s.frames,
                s.gt_rows,
                s.ids,
                s.detections,
                s.missed,
                s.false_positives,
                s.low_scores,
                bytes,
                args.out.shown(),
                args.seed
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let written = write_benchmark(&args.out, args.seed)?;
    if common.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    outln!("sequence   frames  gt rows  eval boxes  ids  detections  false pos  score<0.3  gaps 1-4  5-29  30-59  60+");
    for s in &written.sequences {
        outln!(
            "{:<10} {:>6} {:>8} {:>11} {:>4} {:>11} {:>10} {:>10} {:>9} {:>5} {:>6} {:>4}",
            s.name,
            s.frames,
            s.gt_rows,
            s.evaluated_boxes,
            s.evaluated_ids,
            s.detections,
            s.false_positives,
            s.low_scores,
            s.gaps.flicker,
            s.gaps.short,
            s.gaps.medium,
            s.gaps.long
        );
    }
    let bytes: usize = written.files.iter().map(|(_, size)| size).sum();
    outln!("wrote {} files, {} bytes, under {} (seed {})", written.files.len(), bytes, args.out.shown(), args.seed);
    Ok(ExitCode::SUCCESS)
}

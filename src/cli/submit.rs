//! `mottrack submit`: validate a results folder and pack it into a MOTChallenge
//! submission zip.

use crate::cli::Common;
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::benchmark::Split;
use mottrack_data::mot::catalog::DataRoot;
use mottrack_submit::{SubmitConfig, pack, tracker_folder};
use std::path::PathBuf;
use std::process::ExitCode;

// Arguments of `mottrack submit` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    override_usage = concat!(
        "mottrack submit [OPTIONS] --results <DIR> --benchmark <BENCHMARK> \\\n",
        "       --output <FILE.zip>",
    ),
    after_help = "Examples and details: mottrack submit --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack submit --results results-test/dice-memory --benchmark MOT16 \\\n",
        "      --output dice-memory-MOT16.zip\n",
        "\n",
        "  # the one tracker in results-test\n",
        "  mottrack submit --results results-test --benchmark mot20 --output mot20.zip\n",
        "\n",
        "Every file is checked before anything is written (the evaluator's reader, then the ",
        "server's rules); a failed check writes no zip. Frames are checked against ",
        "<data>/<BENCH>/test/<SEQ>/seqinfo.ini when that folder exists (or --mot-dir).",
    )
)]
pub struct SubmitArgs {
    /// Results folder of one tracker
    ///
    /// One `<SEQ>.txt` per test sequence (MOTChallenge format `frame,id,x,y,w,h,conf,x,y,z`,
    /// comma or space separated), or a folder holding one such tracker folder (what
    /// `mottrack run` writes with one variant). Files that are not `.txt` (such as the
    /// tracker's config.toml) are skipped; other `.txt` files are refused.
    #[arg(long, value_name = "DIR")]
    pub results: PathBuf,
    /// MOT15, MOT16, MOT17 or MOT20 (any case)
    ///
    /// MOT16 expects MOT16-{01,03,06,07,08,12,14}.txt; MOT17
    /// MOT17-{01,03,06,07,08,12,14}-{DPM,FRCNN,SDP}.txt; MOT20 MOT20-{04,06,07,08}.txt;
    /// MOT15 its 11 test sequences (ADL-Rundle-1.txt, ..., Venice-1.txt). Possible values:
    ///
    /// - MOT15: 2D MOT 2015: no distractor preprocessing, no class filter
    ///
    /// - MOT16: distractor removal, pedestrians (class 1) only
    ///
    /// - MOT17: same rules as MOT16
    ///
    /// - MOT20: as MOT17, with class 6 (non_mot_vehicle) also a distractor
    #[arg(long, value_parser = crate::cli::named::<Benchmark>(), ignore_case = true, hide_possible_values = true)]
    pub benchmark: Benchmark,
    /// Test split folder, to check frame counts
    ///
    /// The test split folder holding `<SEQ>/seqinfo.ini`: frames are then checked against
    /// each sequence's seqLength. Default: <data>/<BENCH>/test when it exists.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,
    /// MOT17: also pack the train files from DIR
    ///
    /// MOT17 only: also pack the 21 train files MOT17-{02,04,05,09,10,11,13}-{DPM,FRCNN,SDP}.txt
    /// from this folder (it may be the --results folder).
    #[arg(long, value_name = "DIR")]
    pub with_train: Option<PathBuf>,
    /// Pack even if expected sequences are missing
    ///
    /// Pack the files that are there even if expected sequences are missing (for partial
    /// checks; the server refuses incomplete submissions). Missing ones are listed.
    #[arg(long)]
    pub allow_missing: bool,
    /// The zip to write (`-`: standard output)
    ///
    /// Written atomically; replaced if it exists. With `-` it goes to standard output, and a
    /// FIFO or device is written through. One of the files it packs is refused.
    #[arg(long, value_name = "FILE.zip")]
    pub output: PathBuf,
}

impl SubmitArgs {
    /// Turns the arguments into one validated config.
    fn config(self, results_dir: PathBuf, common: &Common) -> anyhow::Result<SubmitConfig> {
        if self.with_train.is_some() && self.benchmark != Benchmark::Mot17 {
            anyhow::bail!("--with-train is for MOT17 only: a {} submission holds the test sequences", self.benchmark);
        }
        let mot_dir = self.mot_dir.or_else(|| {
            let root = DataRoot::new(&common.data);
            let folder = root.benchmark(self.benchmark.name()).ok()?;
            let dir = root.dir.join(folder).join(Split::Test.folder());
            dir.is_dir().then_some(dir)
        });
        if common.verbose
            && let Some(dir) = &mot_dir
        {
            eprintln!("note: frames are checked against the seqinfo.ini files of {}", dir.shown());
        }
        Ok(SubmitConfig {
            results_dir,
            benchmark: self.benchmark,
            mot_dir,
            train_results_dir: self.with_train,
            allow_missing: self.allow_missing,
            out: self.output,
        })
    }
}

/// Runs `mottrack submit`.
pub fn execute(args: SubmitArgs, common: &Common) -> anyhow::Result<ExitCode> {
    let (results_dir, tracker) = tracker_folder(&args.results)?;
    let config = args.config(results_dir, common)?;
    if let Some(tracker) = tracker.as_ref().filter(|_| !common.quiet) {
        eprintln!(
            "packing {} (the one tracker in {})",
            tracker,
            config.results_dir.parent().unwrap_or(&config.results_dir).shown()
        );
    }
    let packed = pack(&config)?;
    if !common.quiet {
        for (path, reason) in &packed.skipped {
            let hidden = *reason != "not a .txt result file";
            if !hidden || common.verbose {
                eprintln!("note: skipped {} ({reason})", path.shown());
            }
        }
    }
    // With `--output -` the zip is standard output: the listing goes to standard error.
    let to_stdout = mottrack_data::io::atomic::is_stdout(&config.out);
    let say = |line: String| -> std::io::Result<()> {
        if to_stdout {
            eprintln!("{line}");
            Ok(())
        } else {
            crate::cli::print_out(&format!("{line}\n"))
        }
    };
    if !packed.missing.is_empty() && !common.quiet {
        eprintln!(
            "note: {} expected sequence{} missing and not packed (--allow-missing): {}",
            packed.missing.len(),
            if packed.missing.len() == 1 { " is" } else { "s are" },
            packed.missing.join(", ")
        );
    }
    let width = packed.sequences.iter().map(|s| s.sequence.len()).max().unwrap_or(0) + 4;
    for sequence in packed.sequences.iter().filter(|_| !common.quiet) {
        let summary = &sequence.summary;
        let frames = match sequence.sequence_length {
            Some(length) => format!("{} of {length} frames", summary.frames),
            None => format!("{} frames", summary.frames),
        };
        say(format!(
            "  {:<width$} {:>8} rows  {:>5} ids  {frames}",
            mottrack_submit::entry_name(&sequence.sequence),
            summary.rows,
            summary.ids
        ))?;
    }
    say(format!(
        "packed {} {} sequence{}, {} rows, into {} ({} bytes)",
        packed.sequences.len(),
        config.benchmark,
        if packed.sequences.len() == 1 { "" } else { "s" },
        packed.total_rows(),
        if to_stdout { "standard output".to_string() } else { packed.out.shown() },
        packed.zip_bytes
    ))?;
    Ok(ExitCode::SUCCESS)
}

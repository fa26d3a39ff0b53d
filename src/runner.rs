//! The batch runner of `mottrack run`: every (variant, sequence) pair is one job in a
//! rayon pool. A failed job is reported and the others finish; results are written
//! atomically and reported in a fixed order, so output never depends on the thread count.

use crate::io::atomic::write_atomic;
use crate::io::detections::DetectionFile;
use crate::io::sequences::Sequence;
use crate::track::config::OutputFormat;
use crate::track::output::format_output;
use crate::track::peers::run::track_peer_sequence;
use crate::track::sequence::track_sequence;
use crate::track::variant::VariantConfig;
use anyhow::{Context, Result, anyhow};
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// What to run.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The sequences, in report order.
    pub sequences: Vec<Sequence>,
    /// The variants, in report order.
    pub configs: Vec<VariantConfig>,
    /// Folder of `<SEQ>.npy` detection files.
    pub detections_dir: PathBuf,
    /// Results go to `<out_dir>/<variant>/<SEQ>.txt`.
    pub out_dir: PathBuf,
    /// Feature dimension D of the detection files.
    pub feature_dim: usize,
    /// Hide progress and logs.
    pub quiet: bool,
}

/// The outcome of one (variant, sequence) job.
#[derive(Debug, Clone)]
pub struct JobReport {
    /// Variant name.
    pub variant: String,
    /// Sequence name.
    pub sequence: String,
    /// Frames tracked.
    pub frames: u32,
    /// Detections in the file.
    pub detections: usize,
    /// Rows written.
    pub rows: usize,
    /// Distinct ids written.
    pub ids_written: usize,
    /// Ids created by the tracker (including tentative tracks that died).
    pub ids_created: u64,
    /// Memory re-identifications (0 without memory).
    pub reidentifications: u64,
    /// Of those, tracks restored after Deep SORT deleted them.
    pub restored: u64,
    /// Seconds spent tracking (excluding file reading and writing).
    pub seconds: f64,
    /// The result file, or the error that stopped this job.
    pub outcome: Result<PathBuf, String>,
    /// True when the error is the sequence's input (shared by all its variants).
    pub input_error: bool,
}

/// Runs the plan on the current rayon pool; returns one report per job in plan order
/// (variants, then sequences).
pub fn run(plan: &RunPlan) -> Result<Vec<JobReport>> {
    let names: BTreeSet<&str> = plan.configs.iter().map(|c| c.name()).collect();
    if names.len() != plan.configs.len() {
        return Err(anyhow!("two configs share a name; each variant needs its own name (its results folder)"));
    }
    for loaded in &plan.configs {
        let dir = plan.out_dir.join(loaded.name());
        refuse_mixed_results(&dir, loaded.text())?;
    }
    for loaded in &plan.configs {
        let dir = plan.out_dir.join(loaded.name());
        write_atomic(&dir.join("config.toml"), loaded.text().as_bytes())
            .with_context(|| format!("cannot write the config copy for {}", loaded.name()))?;
    }

    let float64 = plan.configs.iter().any(VariantConfig::needs_float64_features);
    // Box-only trackers do not need the features: then they are not converted or kept.
    let keep = plan.configs.iter().any(VariantConfig::needs_features);
    let loaded: Vec<Result<Arc<DetectionFile>, String>> = plan
        .sequences
        .par_iter()
        .map(|sequence| {
            let path = plan.detections_dir.join(format!("{}.npy", sequence.name));
            let read = if float64 {
                DetectionFile::read_with_float64
            } else if keep {
                DetectionFile::read
            } else {
                DetectionFile::read_boxes
            };
            read(&path, sequence.info.length, plan.feature_dim).map(Arc::new).map_err(|e| e.to_string())
        })
        .collect();
    if !plan.quiet {
        for (sequence, file) in plan.sequences.iter().zip(&loaded) {
            if let Ok(file) = file {
                eprintln!(
                    "{}: {} detections in {} frames, {}",
                    sequence.name,
                    file.len(),
                    sequence.info.length,
                    file.layout.describe()
                );
            }
        }
    }

    let jobs: Vec<(usize, usize)> =
        (0..plan.configs.len()).flat_map(|c| (0..plan.sequences.len()).map(move |s| (c, s))).collect();
    let total_frames: u64 = jobs.iter().map(|&(_, s)| u64::from(plan.sequences[s].info.length)).sum();
    let bar = crate::progress::bar(total_frames, "frames", plan.quiet);
    let reports: Vec<JobReport> = jobs
        .par_iter()
        .map(|&(c, s)| {
            let variant = &plan.configs[c];
            let name = variant.name();
            let sequence = &plan.sequences[s];
            bar.set_message(format!("{} / {}", name, sequence.name));
            let mut report = JobReport {
                variant: name.to_string(),
                sequence: sequence.name.clone(),
                frames: sequence.info.length,
                detections: 0,
                rows: 0,
                ids_written: 0,
                ids_created: 0,
                reidentifications: 0,
                restored: 0,
                seconds: 0.0,
                outcome: Err(String::new()),
                input_error: false,
            };
            let file = match &loaded[s] {
                Ok(file) => file,
                Err(error) => {
                    // A stale file from an earlier run must not pass for this run's result.
                    let _ = std::fs::remove_file(result_path(&plan.out_dir, name, &sequence.name));
                    bar.inc(u64::from(sequence.info.length));
                    report.outcome = Err(error.clone());
                    report.input_error = true;
                    return report;
                }
            };
            report.detections = file.len();
            let start = Instant::now();
            let mut last = 0;
            let on_frame = |frame: u32| {
                if frame - last >= 64 || frame == sequence.info.length {
                    bar.inc(u64::from(frame - last));
                    last = frame;
                }
            };
            let path = result_path(&plan.out_dir, name, &sequence.name);
            let (output, format) = match variant {
                VariantConfig::DeepSort(loaded) => match track_sequence(file, &loaded.config, on_frame) {
                    Ok(output) => {
                        report.ids_created = output.stats.ids_created;
                        report.reidentifications = output.stats.reidentifications;
                        report.restored = output.stats.restored;
                        (output.rows, loaded.config.output.format)
                    }
                    Err(error) => {
                        let _ = std::fs::remove_file(&path);
                        report.seconds = start.elapsed().as_secs_f64();
                        report.outcome = Err(format!("{error:#}"));
                        return report;
                    }
                },
                VariantConfig::Peer { variant, .. } => match track_peer_sequence(file, &variant.peer, on_frame) {
                    Ok(output) => {
                        report.ids_created = output.ids_created;
                        (output.rows, OutputFormat::Fixed2)
                    }
                    Err(error) => {
                        let _ = std::fs::remove_file(&path);
                        report.seconds = start.elapsed().as_secs_f64();
                        report.outcome = Err(format!("{error:#}"));
                        return report;
                    }
                },
            };
            report.seconds = start.elapsed().as_secs_f64();
            report.rows = output.len();
            report.ids_written = output.iter().map(|r| r.id).collect::<BTreeSet<_>>().len();
            report.outcome = write_atomic(&path, format_output(&output, format).as_bytes())
                .map(|()| path)
                .map_err(|e| format!("{e:#}"));
            report
        })
        .collect();
    bar.finish_and_clear();
    Ok(reports)
}

/// A results folder must not end up holding files of two different configs: if `dir` has
/// result files and a `config.toml` that differs from `text`, the run is refused.
fn refuse_mixed_results(dir: &Path, text: &str) -> Result<()> {
    let Ok(existing) = std::fs::read_to_string(dir.join("config.toml")) else { return Ok(()) };
    if existing == text {
        return Ok(());
    }
    let has_results = std::fs::read_dir(dir)
        .map(|entries| entries.filter_map(|e| e.ok()).any(|e| e.path().extension().is_some_and(|x| x == "txt")))
        .unwrap_or(false);
    if has_results {
        return Err(anyhow!(
            "{} holds results of a different config (its config.toml differs); remove the folder or choose another --out",
            dir.display()
        ));
    }
    Ok(())
}

/// `<out>/<variant>/<SEQ>.txt`.
pub fn result_path(out_dir: &Path, variant: &str, sequence: &str) -> PathBuf {
    out_dir.join(variant).join(format!("{sequence}.txt"))
}

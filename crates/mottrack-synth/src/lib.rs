//! The synthetic occlusion benchmark: three small MOTChallenge-style sequences scripted to
//! exercise what the tracker variants differ in (people hidden by pillars, parked vehicles
//! and each other for fewer than 30, 30 to 59, and 60 or more frames at constant velocity;
//! crossings; a small crowd; small and partly visible boxes; look-alikes), with gt that
//! carries distractor classes and zero-marked rows, noisy detections, and Deep SORT `.npy`
//! features.
//!
//! `scene` scripts the geometry, `ground_truth` and `visibility` compute the gt, `detector`
//! and `appearance` simulate detections and features from the seed's
//! [`Random`](mottrack_core::random::Random) stream, `files` formats them, `gaps` measures
//! what the benchmark holds, `readme` describes it; [`crowd`] makes the crowded sequences.
//! Output for a seed is the same, byte for byte, on every platform.

mod appearance;
pub mod crowd;
mod detector;
mod files;
mod gaps;
mod ground_truth;
mod readme;
mod scene;
mod visibility;

pub use gaps::GapCounts;

use detector::Detection;
use gaps::Gap;
use ground_truth::GtRow;
use mottrack_core::random::Random;
use mottrack_data::io::atomic::write_atomic;
use scene::Scene;
use std::path::{Path, PathBuf};

/// The seed of the committed `data/synth`.
pub const DEFAULT_SEED: u64 = 2024;
/// Detections scored below this are dropped by Deep SORT's default `min_confidence`.
pub const MIN_CONFIDENCE: f64 = 0.3;

/// One generated sequence.
#[derive(Debug, Clone)]
struct SyntheticSequence {
    pub scene: Scene,
    pub gt: Vec<GtRow>,
    /// Its detections, in file order.
    pub detections: Vec<Detection>,
    /// The detection gaps of its evaluated pedestrians.
    pub gaps: Vec<Gap>,
}

/// Numbers that describe one generated sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceStats {
    pub name: String,
    pub frames: u32,
    /// Rows of gt.txt (all classes).
    pub gt_rows: usize,
    /// gt boxes the evaluation scores (conf 1, class 1).
    pub evaluated_boxes: usize,
    /// Evaluated identities.
    pub evaluated_ids: usize,
    /// Rows of det.txt (and of the .npy).
    pub detections: usize,
    /// Detections that come from no gt row.
    pub false_positives: usize,
    /// Detections scored below [`MIN_CONFIDENCE`].
    pub low_scores: usize,
    pub gaps: GapCounts,
}

impl SyntheticSequence {
    /// The numbers that describe this sequence.
    pub fn stats(&self) -> SequenceStats {
        let evaluated: Vec<&GtRow> = self.gt.iter().filter(|r| r.considered && r.class == 1).collect();
        let mut ids: Vec<u32> = evaluated.iter().map(|r| r.id).collect();
        ids.sort();
        ids.dedup();
        SequenceStats {
            name: self.scene.name.to_string(),
            frames: self.scene.frames,
            gt_rows: self.gt.len(),
            evaluated_boxes: evaluated.len(),
            evaluated_ids: ids.len(),
            detections: self.detections.len(),
            false_positives: self.detections.iter().filter(|d| d.source.is_none()).count(),
            low_scores: self.detections.iter().filter(|d| d.score < MIN_CONFIDENCE).count(),
            gaps: GapCounts::of(&self.gaps),
        }
    }
}

/// Generates the benchmark for `seed`.
fn generate(seed: u64) -> Vec<SyntheticSequence> {
    scene::scenes()
        .into_iter()
        .enumerate()
        .map(|(index, scene)| {
            let mut random = Random::derived(seed, index as u64 + 1);
            let gt = ground_truth::ground_truth(&scene);
            let detections = detector::detect(&scene, &gt, &mut random);
            let gaps = gaps::detection_gaps(&gt, &detections);
            SyntheticSequence { scene, gt, detections, gaps }
        })
        .collect()
}

/// Every file of the benchmark as (path relative to the output folder, bytes), sorted.
fn benchmark_files(seed: u64, sequences: &[SyntheticSequence]) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = vec![(PathBuf::from("README.md"), readme::readme_text(seed, sequences).into_bytes())];
    for sequence in sequences {
        let name = sequence.scene.name;
        let dir = Path::new("train").join(name);
        files.push((dir.join("seqinfo.ini"), files::seqinfo_text(&sequence.scene).into_bytes()));
        files.push((dir.join("gt/gt.txt"), files::gt_text(&sequence.gt).into_bytes()));
        files.push((dir.join("det/det.txt"), files::det_text(&sequence.detections).into_bytes()));
        files.push((Path::new("detections").join(format!("{name}.npy")), files::npy_bytes(&sequence.detections)));
    }
    files.sort_by(|a, b| a.0.cmp(&b.0));
    files
}

/// Why a synthetic benchmark or crowd was not written.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// The requested crowd is empty (no people or no frames).
    #[error("a crowd needs at least one person and one frame (got {people} people, {frames} frames)")]
    Empty {
        /// People per frame asked for.
        people: usize,
        /// Frames asked for.
        frames: u32,
    },
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] mottrack_data::io::atomic::WriteError),
}

/// What [`write_benchmark`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub sequences: Vec<SequenceStats>,
    /// Every file written, with its size.
    pub files: Vec<(PathBuf, usize)>,
}

/// Generates the benchmark for `seed` and writes it under `out` (each file atomically).
pub fn write_benchmark(out: &Path, seed: u64) -> Result<Written, SynthError> {
    let sequences = generate(seed);
    let mut written = Vec::new();
    for (relative, bytes) in benchmark_files(seed, &sequences) {
        let path = out.join(&relative);
        write_atomic(&path, &bytes)?;
        written.push((path, bytes.len()));
    }
    Ok(Written { sequences: sequences.iter().map(SyntheticSequence::stats).collect(), files: written })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_seed_gives_gaps_for_each_tracker_limit() {
        for seed in [DEFAULT_SEED, 1, 2, 3, 99] {
            let sequences = generate(seed);
            let counts: Vec<GapCounts> = sequences.iter().map(|s| s.stats().gaps).collect();
            for (sequence, count) in sequences.iter().zip(&counts) {
                assert!(count.short >= 3, "seed {seed} {}: {count:?}", sequence.scene.name);
                assert!(count.medium >= 1, "seed {seed} {}: {count:?}", sequence.scene.name);
            }
            assert!(counts.iter().map(|c| c.long).sum::<usize>() >= 2, "seed {seed}: {counts:?}");
        }
    }

    #[test]
    fn the_benchmark_has_distractors_zero_marked_rows_and_low_scores() {
        for sequence in generate(DEFAULT_SEED) {
            let stats = sequence.stats();
            assert!(sequence.gt.iter().any(|r| r.class == 7), "{}: a static person", stats.name);
            assert!(sequence.gt.iter().any(|r| !r.considered), "{}: zero-marked rows", stats.name);
            assert!(stats.low_scores > 10 && stats.false_positives > 10, "{stats:?}");
            assert!(sequence.detections.iter().all(|d| (0.0..=1.0).contains(&d.score)));
            assert!(sequence.detections.iter().all(|d| d.tlwh.w > 0.0 && d.tlwh.h > 0.0));
            assert!(sequence.gt.iter().any(|r| r.considered && r.tlwh.h < 90.0), "{}: small boxes", stats.name);
        }
    }
}

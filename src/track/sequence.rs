//! Running one tracker configuration over one whole sequence.

use crate::io::detections::DetectionFile;
pub use crate::mot::rows::{ResultRow, format_rows, push_fixed2};
use crate::track::config::TrackerConfig;
use crate::track::detection::Detection;
use crate::track::preprocess::select;
use crate::track::stages::TrackerStats;
use crate::track::tracker::Tracker;

/// The output of one sequence run.
#[derive(Debug, Clone, Default)]
pub struct SequenceOutput {
    /// Rows in frame order, then track-list order.
    pub rows: Vec<ResultRow>,
    /// Tracker counters.
    pub stats: TrackerStats,
}

/// A sequence that could not be tracked: a stage's solver failed on a frame (a cost matrix
/// it cannot solve, or one over the size limit).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: frame {frame}: {message}", .path.display())]
pub struct TrackError {
    /// The detection file of the sequence.
    pub path: std::path::PathBuf,
    /// The 1-based frame.
    pub frame: u32,
    /// What failed.
    pub message: String,
}

/// Tracks every frame `1..=length` of `detections` with `config`; `on_frame` is called
/// after each frame (for progress). Fails when a stage's solver fails (a cost matrix it
/// cannot solve), naming the file and frame.
pub fn track_sequence(
    detections: &DetectionFile,
    config: &TrackerConfig,
    mut on_frame: impl FnMut(u32),
) -> Result<SequenceOutput, TrackError> {
    let mut tracker = Tracker::new(config.clone());
    let mut rows = Vec::new();
    for (index, frame_rows) in detections.frames.iter().enumerate() {
        let frame = index as u32 + 1;
        if config.detections.skip_empty_frames && frame_rows.is_empty() {
            on_frame(frame);
            continue;
        }
        let selected = select(frame_rows, &config.detections);
        let frame_detections: Vec<Detection<'_>> = selected
            .iter()
            .map(|row| Detection {
                tlwh: row.tlwh,
                xyah: row.tlwh.to_xyah(),
                confidence: row.confidence,
                feature: detections.feature(row.feature_index),
                feature64: detections.feature64(row.feature_index),
            })
            .collect();
        for output in tracker.step(frame, &frame_detections) {
            rows.push(ResultRow { frame, id: output.id, tlwh: output.tlwh });
        }
        if let Some(failure) = tracker.failure() {
            return Err(TrackError { path: detections.path.clone(), frame, message: failure.to_string() });
        }
        on_frame(frame);
    }
    Ok(SequenceOutput { rows, stats: tracker.stats() })
}

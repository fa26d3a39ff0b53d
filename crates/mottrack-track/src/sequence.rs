//! Running one tracker configuration over one whole sequence.

use mottrack_core::error::InputError;
use mottrack_data::io::detections::FrameSource;
use mottrack_data::mot::rows::ResultRow;
use crate::config::TrackerConfig;
use crate::detection::Detection;
use crate::matching::SolverError;
use crate::preprocess::select_into;
use crate::stages::TrackerStats;
use crate::tracker::Tracker;

/// The output of one sequence run.
#[derive(Debug, Clone, Default)]
pub struct SequenceOutput {
    /// Rows in frame order, then track-list order.
    pub rows: Vec<ResultRow>,
    pub stats: TrackerStats,
}

/// A sequence that could not be tracked: a stage's solver failed on a frame (a cost matrix
/// it cannot solve, or one over the size limit), or its detections could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// A stage's solver failed.
    #[error("{}: frame {frame}: {error}", .path.display())]
    Solver {
        /// The detection file of the sequence.
        path: std::path::PathBuf,
        /// The 1-based frame.
        frame: u32,
        error: SolverError,
    },
    /// A frame's detections could not be read (a file changed after it was checked).
    #[error(transparent)]
    Input(#[from] InputError),
}

/// Tracks every frame `1..=length` of `source` with `config`, handing each frame's output
/// rows to `emit` as soon as the frame is tracked (so that a sequence's rows need not be
/// held whole; `emit` returns false to stop, e.g. when its output failed); `on_frame` is
/// called after each frame (for progress). Fails when a stage's solver fails (naming the
/// file and frame) or a frame cannot be read, or the source changed while it was read.
pub fn track_frames(
    mut source: impl FrameSource,
    config: &TrackerConfig,
    mut on_frame: impl FnMut(u32),
    mut emit: impl FnMut(&[ResultRow]) -> bool,
) -> Result<TrackerStats, TrackError> {
    let mut tracker = Tracker::new(config.clone());
    let mut rows = Vec::new();
    let mut selected = Vec::new();
    for frame in 1..=source.length() {
        let read = source.frame(frame)?;
        if config.detections.skip_empty_frames && read.rows.is_empty() {
            on_frame(frame);
            continue;
        }
        select_into(read.rows, &config.detections, &mut selected);
        let frame_detections: Vec<Detection<'_>> = selected
            .iter()
            .map(|row| Detection {
                tlwh: row.tlwh,
                xyah: row.tlwh.to_xyah(),
                confidence: row.confidence,
                feature: read.feature(row),
                feature64: read.feature64(row),
            })
            .collect();
        let boxes = tracker
            .step(frame, &frame_detections)
            .map_err(|error| TrackError::Solver { path: source.path().to_path_buf(), frame, error })?;
        rows.clear();
        rows.extend(boxes.into_iter().map(|output| ResultRow { frame, id: output.id, tlwh: output.tlwh }));
        if !emit(&rows) {
            return Ok(tracker.stats());
        }
        on_frame(frame);
    }
    source.finish()?;
    Ok(tracker.stats())
}

/// [`track_frames`], collecting every row.
pub fn track_sequence(
    source: impl FrameSource,
    config: &TrackerConfig,
    on_frame: impl FnMut(u32),
) -> Result<SequenceOutput, TrackError> {
    let mut rows = Vec::new();
    let stats = track_frames(source, config, on_frame, |frame| {
        rows.extend_from_slice(frame);
        true
    })?;
    Ok(SequenceOutput { rows, stats })
}

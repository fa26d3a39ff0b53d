//! Running one tracker configuration over one whole sequence.

use crate::camera::CameraMotion;
use crate::config::{CameraMotionSource, TrackerConfig};
use crate::detection::Detection;
use crate::matching::SolverError;
use crate::preprocess::select_into;
use crate::stages::TrackerStats;
use crate::tracker::Tracker;
use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_data::io::detections::{DetectionRow, Frame, FrameSource};
use mottrack_data::mot::rows::ResultRow;
use std::sync::Arc;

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
    #[error("{}: frame {frame}: {error}", .path.shown())]
    Solver {
        /// The detection file of the sequence.
        path: std::path::PathBuf,
        /// The 1-based frame.
        frame: u32,
        error: SolverError,
    },
    /// A frame's detections could not be read (a file changed after it was checked), or
    /// the camera-motion file does not cover the sequence.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The config compensates camera motion and no camera-motion file was given.
    #[error("{}: the config has motion.cmc = \"file\" and no camera-motion file was given", .path.shown())]
    NoCameraMotion {
        /// The detection file of the sequence.
        path: std::path::PathBuf,
    },
}

/// The tracker of one sequence, fed one frame at a time: the per-frame steps of
/// [`track_frames`] (which drives one over a [`FrameSource`]) for callers that hold the
/// detections themselves (the Python binding). Each [`OnlineTracker::step`] takes a frame's
/// detections in file order, selects them as the config says (filters, NMS order, empty
/// frames skipped) and returns the rows `mottrack run` writes for the frame, in order,
/// before any `[postprocess]` (see [`crate::postprocess::result_text`]).
#[derive(Debug)]
pub struct OnlineTracker {
    tracker: Tracker,
    /// The frame's selected detections (reused between frames).
    selected: Vec<DetectionRow>,
    /// Per row of the latest step: the input row (file position) it was matched to.
    detections: Vec<Option<usize>>,
}

impl OnlineTracker {
    /// A tracker with no tracks; ids start at 1.
    pub fn new(config: TrackerConfig) -> Self {
        Self::with_camera(config, None)
    }

    /// [`OnlineTracker::new`] with the sequence's camera motion (line `k` is the warp of the
    /// `k`-th step), used when the config has `motion.cmc = "file"`; a step past the end of
    /// the file fails with [`SolverError::NoCameraMotion`].
    pub fn with_camera(config: TrackerConfig, camera: Option<Arc<CameraMotion>>) -> Self {
        Self { tracker: Tracker::with_camera(config, camera), selected: Vec::new(), detections: Vec::new() }
    }

    pub fn config(&self) -> &TrackerConfig {
        self.tracker.config()
    }

    pub fn stats(&self) -> TrackerStats {
        self.tracker.stats()
    }

    /// The camera's warp for the next frame given to [`OnlineTracker::step`] (frame by
    /// frame, instead of a camera-motion file's line): see [`Tracker::set_next_warp`]. A frame
    /// the config skips (empty, under `skip_empty_frames`) is no tracker step and drops it, as
    /// a file's lines are one per step.
    pub fn set_next_warp(&mut self, warp: crate::camera::Warp) {
        self.tracker.set_next_warp(warp);
    }

    /// Tracks frame `frame` (1-based; a run steps through every frame of its sequence, in
    /// order, empty ones included) of `detections` (file order, features as
    /// [`FrameSource`]s lend them: L2-normalised, float64 ones only for configs that need
    /// them), replacing `rows` with the frame's output rows. Returns false, with `rows`
    /// empty, when the config skips the frame (empty frames under `skip_empty_frames`).
    /// [`OnlineTracker::matched_detections`] then tells, per row, the detection it came from.
    /// Fails when a stage's solver fails (the tracker is then unusable).
    pub fn step(&mut self, frame: u32, detections: &Frame<'_>, rows: &mut Vec<ResultRow>) -> Result<bool, SolverError> {
        rows.clear();
        self.detections.clear();
        let config = self.tracker.config();
        if config.detections.skip_empty_frames && detections.rows.is_empty() {
            self.tracker.discard_next_warp();
            return Ok(false);
        }
        select_into(detections.rows, &config.detections, &mut self.selected);
        // BoT-SORT embeds only the detections above its high threshold.
        let embedded = match config.appearance {
            crate::config::AppearanceConfig::EmaAbove { score_above, .. } => score_above,
            _ => f64::NEG_INFINITY,
        };
        let frame_detections: Vec<Detection<'_>> = self
            .selected
            .iter()
            .map(|row| {
                let keep = row.confidence > embedded;
                Detection {
                    tlwh: row.tlwh,
                    xyah: row.tlwh.to_xyah(),
                    confidence: row.confidence,
                    feature: if keep { detections.feature(row) } else { &[] },
                    feature64: if keep { detections.feature64(row) } else { &[] },
                }
            })
            .collect();
        let boxes = self.tracker.step(frame, &frame_detections)?;
        rows.extend(boxes.iter().map(|output| ResultRow { frame, id: output.id, tlwh: output.tlwh }));
        let selected = &self.selected;
        self.detections.extend(boxes.iter().map(|output| output.detection.map(|d| selected[d].feature_index)));
        Ok(true)
    }

    /// Per row of the latest [`OnlineTracker::step`]: the detection the row's track was
    /// updated with or started from in that frame (its [`DetectionRow::feature_index`], the
    /// position in the frame's rows), or `None` (a track written from its prediction).
    pub fn matched_detections(&self) -> &[Option<usize>] {
        &self.detections
    }
}

/// Tracks every frame `1..=length` of `source` with `config`, handing each frame's output
/// rows to `emit` as soon as the frame is tracked (so that a sequence's rows need not be
/// held whole; `emit` returns false to stop, e.g. when its output failed); `on_frame` is
/// called after each frame (for progress). Fails when a stage's solver fails (naming the
/// file and frame) or a frame cannot be read, or the source changed while it was read.
/// Each frame is one [`OnlineTracker::step`].
pub fn track_frames(
    source: impl FrameSource,
    config: &TrackerConfig,
    on_frame: impl FnMut(u32),
    emit: impl FnMut(&[ResultRow]) -> bool,
) -> Result<TrackerStats, TrackError> {
    track_frames_with_camera(source, config, None, on_frame, emit)
}

/// [`track_frames`] with the sequence's camera motion, which a config with
/// `motion.cmc = "file"` needs (it must have a line per frame; the others ignore it).
pub fn track_frames_with_camera(
    mut source: impl FrameSource,
    config: &TrackerConfig,
    camera: Option<Arc<CameraMotion>>,
    mut on_frame: impl FnMut(u32),
    mut emit: impl FnMut(&[ResultRow]) -> bool,
) -> Result<TrackerStats, TrackError> {
    if config.motion.cmc() == CameraMotionSource::File {
        match &camera {
            Some(camera) => camera.check_covers(source.length())?,
            None => return Err(TrackError::NoCameraMotion { path: source.path().to_path_buf() }),
        }
    }
    let mut tracker = OnlineTracker::with_camera(config.clone(), camera);
    let mut rows = Vec::new();
    for frame in 1..=source.length() {
        let read = source.frame(frame)?;
        let tracked = tracker.step(frame, &read, &mut rows).map_err(|error| TrackError::Solver {
            path: source.path().to_path_buf(),
            frame,
            error,
        })?;
        if tracked && !emit(&rows) {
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
    track_sequence_with_camera(source, config, None, on_frame)
}

/// [`track_frames_with_camera`], collecting every row.
pub fn track_sequence_with_camera(
    source: impl FrameSource,
    config: &TrackerConfig,
    camera: Option<Arc<CameraMotion>>,
    on_frame: impl FnMut(u32),
) -> Result<SequenceOutput, TrackError> {
    let mut rows = Vec::new();
    let stats = track_frames_with_camera(source, config, camera, on_frame, |frame| {
        rows.extend_from_slice(frame);
        true
    })?;
    Ok(SequenceOutput { rows, stats })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::VariantConfig;
    use mottrack_core::geometry::Tlwh;
    use std::path::Path;

    /// Frames held in memory, without features.
    struct Frames(Vec<Vec<DetectionRow>>);

    impl FrameSource for Frames {
        fn path(&self) -> &Path {
            Path::new("memory")
        }
        fn length(&self) -> u32 {
            self.0.len() as u32
        }
        fn frame(&mut self, frame: u32) -> Result<Frame<'_>, InputError> {
            Ok(Frame::new(&self.0[frame as usize - 1], &[], &[], 0))
        }
    }

    /// Two people walking apart, listed in alternating order, and an empty frame 4.
    fn frames() -> Vec<Vec<DetectionRow>> {
        (1..=8)
            .map(|f| {
                let x = 3.0 * f64::from(f);
                let mut people = vec![
                    DetectionRow { tlwh: Tlwh::new(100.0 + x, 100.0, 40.0, 100.0), confidence: 0.9, feature_index: 0 },
                    DetectionRow { tlwh: Tlwh::new(500.0 - x, 120.0, 40.0, 100.0), confidence: 0.8, feature_index: 1 },
                ];
                if f % 2 == 0 {
                    people.reverse();
                    for (i, p) in people.iter_mut().enumerate() {
                        p.feature_index = i;
                    }
                }
                if f == 4 { Vec::new() } else { people }
            })
            .collect()
    }

    #[test]
    fn track_frames_is_online_tracker_stepped_over_every_frame() {
        for name in ["sort", "bytetrack", "ocsort"] {
            let config = VariantConfig::built_in(name).unwrap().config;
            let whole = track_sequence(Frames(frames()), &config, |_| {}).unwrap();
            let mut online = OnlineTracker::new(config.clone());
            let (mut rows, mut all) = (Vec::new(), Vec::new());
            let mut skipped = Vec::new();
            for (f, detections) in frames().iter().enumerate() {
                let frame = f as u32 + 1;
                if !online.step(frame, &Frame::new(detections, &[], &[], 0), &mut rows).unwrap() {
                    skipped.push(frame);
                }
                assert_eq!(online.matched_detections().len(), rows.len());
                all.extend_from_slice(&rows);
            }
            assert_eq!(all, whole.rows, "{name}");
            assert_eq!(online.stats(), whole.stats, "{name}");
            let expect_skip: &[u32] = if config.detections.skip_empty_frames { &[4] } else { &[] };
            assert_eq!(skipped, expect_skip, "{name}");
        }
    }

    #[test]
    fn matched_detections_name_the_input_row_of_each_output_row() {
        let config = VariantConfig::built_in("ocsort").unwrap().config;
        let mut online = OnlineTracker::new(config);
        let mut rows = Vec::new();
        for (f, detections) in frames().iter().enumerate() {
            online.step(f as u32 + 1, &Frame::new(detections, &[], &[], 0), &mut rows).unwrap();
            for (row, detection) in rows.iter().zip(online.matched_detections()) {
                // OC-SORT writes a matched track's last observation: the detection's box.
                let d = detection.expect("every track is matched in every frame");
                let b = detections[d].tlwh;
                assert!((row.tlwh.x - b.x).abs() < 1e-6 && (row.tlwh.y - b.y).abs() < 1e-6, "frame {}", f + 1);
            }
            if f >= 4 {
                assert_eq!(rows.len(), 2, "frame {}", f + 1);
            }
        }
    }
}

//! Association stages: each stage takes the tracks and detections that earlier stages left
//! unmatched and matches some of them, by its own rule. The config's `[[stages]]` list
//! chooses the stages and their order ([`build`]); the tracker runs them in that order every
//! frame on one [`Association`].
//!
//! - `cascade` ([`cascade`]): Deep SORT's appearance matching cascade;
//! - `appearance` ([`appearance`]): one global appearance matching (StrongSORT `--woC`,
//!   with the `--MC` cost mix);
//! - `overlap` ([`overlap`](mod@overlap)): Deep SORT's IoU (or Dice) stage;
//! - `memory` ([`memory`]): the occlusion memory of `dice-memory`, whose policy also hooks
//!   into the frame (prediction of remembered tracks, remembering on a miss, parking deleted
//!   tracks, forgetting) through the [`Stage`] callbacks;
//! - `sort-iou` ([`sort_iou`]): SORT's IoU association (OC-SORT's first round with its
//!   velocity-direction term); `sort-iou-reid` is Deep OC-SORT's, with its embedding term;
//! - `ocr` ([`ocr`]): OC-SORT's observation-centric recovery;
//! - `byte` ([`byte`]): one of ByteTrack's three associations (score band, track set);
//!   `byte-reid` is BoT-SORT's, with its appearance term.
//!
//! Adding a stage: a file here with a type implementing [`Stage`], a [`StageConfig`] variant
//! with its parameters, and a line in [`build`].

pub mod appearance;
pub mod box_costs;
pub mod byte;
pub mod cascade;
pub mod lap;
pub mod memory;
pub mod ocr;
pub mod overlap;
pub mod sort_iou;

use crate::config::{StageConfig, TrackerConfig};
use crate::detection::Detection;
use crate::matching::{Association, SolverError, Workspace};
use crate::track::Track;

/// Counters a run reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TrackerStats {
    /// Detections matched by the occlusion memory (identities given back).
    pub reidentifications: u64,
    /// Of those, tracks that the lifecycle had already deleted and that were restored.
    pub restored: u64,
    /// Track ids handed out.
    pub ids_created: u64,
}

/// What a stage may see and change while it associates.
#[derive(Debug)]
pub struct StageContext<'c, 'd> {
    /// The live tracks (a stage may append restored tracks).
    pub tracks: &'c mut Vec<Track>,
    /// This frame's detections.
    pub detections: &'c [Detection<'d>],
    /// Solver scratch space.
    pub workspace: &'c mut Workspace,
    pub stats: &'c mut TrackerStats,
}

/// One association stage. Only [`Stage::associate`] is required; the other methods are
/// hooks into the frame loop for stages with state of their own (the memory).
pub trait Stage: std::fmt::Debug + Send {
    /// Called once per frame after every live track was predicted.
    fn begin_frame(&mut self, _frame: u32) {}

    /// The camera moved by `warp` in this frame (after [`Stage::begin_frame`]; the live
    /// tracks are warped already): a stage warps the tracks it keeps.
    fn camera_moved(&mut self, _warp: &crate::camera::Warp) {}

    /// Matches some of `association`'s unmatched tracks and detections; fails when its
    /// solver cannot (the run of the sequence fails with the error).
    fn associate(
        &mut self,
        context: &mut StageContext<'_, '_>,
        association: &mut Association,
    ) -> Result<(), SolverError>;

    /// A track was updated with a detection (after all stages ran).
    fn track_matched(&mut self, _track: &Track) {}

    /// No stage matched the track in this frame (called before the lifecycle's rule).
    fn track_missed(&mut self, _track: &Track) {}

    /// The lifecycle deleted the track: a stage may keep it (return `None`).
    fn track_deleted(&mut self, track: Track) -> Option<Track> {
        Some(track)
    }

    /// The occlusion memory, for a memory stage.
    #[cfg(test)]
    fn memory(&self) -> Option<&memory::OcclusionMemory> {
        None
    }
}

/// The stages of a config, in order.
pub fn build(config: &TrackerConfig) -> Vec<Box<dyn Stage>> {
    config
        .stages
        .iter()
        .map(|stage| -> Box<dyn Stage> {
            match *stage {
                StageConfig::Cascade { max_cosine_distance, gating_threshold, cascade_depth, solver } => {
                    Box::new(cascade::Cascade { max_cosine_distance, gating_threshold, cascade_depth, solver })
                }
                StageConfig::Appearance { max_cosine_distance, gating_threshold, appearance_weight, solver } => {
                    Box::new(appearance::GlobalAppearance {
                        max_cosine_distance,
                        gating_threshold,
                        appearance_weight,
                        solver,
                    })
                }
                StageConfig::Overlap { metric, max_distance, solver } => {
                    Box::new(overlap::Overlap { metric, max_distance, solver })
                }
                StageConfig::Memory {
                    max_age,
                    metric,
                    max_distance,
                    max_cosine_distance,
                    gating_threshold,
                    solver,
                } => Box::new(memory::MemoryStage::new(memory::MemoryRule {
                    max_age,
                    metric,
                    max_distance,
                    max_cosine_distance: max_cosine_distance.0,
                    gating_threshold: gating_threshold.0,
                    solver,
                })),
                StageConfig::SortIou { iou_threshold, inertia } => {
                    Box::new(sort_iou::SortIou { iou_threshold, inertia: inertia.0, reid: None })
                }
                StageConfig::SortIouReid { iou_threshold, inertia, appearance_weight, max_bonus } => {
                    Box::new(sort_iou::SortIou {
                        iou_threshold,
                        inertia: inertia.0,
                        reid: Some(sort_iou::EmbeddingWeights { weight: appearance_weight, max_bonus: max_bonus.0 }),
                    })
                }
                StageConfig::Ocr { iou_threshold } => Box::new(ocr::Ocr { iou_threshold }),
                StageConfig::Byte { tracks, scores, track_thresh, fuse_score, match_thresh } => {
                    Box::new(byte::ByteStage {
                        tracks,
                        scores,
                        track_thresh,
                        fuse_score,
                        match_thresh,
                        reid: None,
                        buffers: Default::default(),
                    })
                }
                StageConfig::ByteReid {
                    tracks,
                    scores,
                    track_thresh,
                    fuse_score,
                    match_thresh,
                    proximity_thresh,
                    appearance_thresh,
                } => Box::new(byte::ByteStage {
                    tracks,
                    scores,
                    track_thresh,
                    fuse_score,
                    match_thresh,
                    reid: Some(byte::Reid { proximity_thresh, appearance_thresh }),
                    buffers: Default::default(),
                }),
            }
        })
        .collect()
}

/// `overlap(a, b)` by the metric.
#[inline]
pub fn overlap(
    metric: crate::config::OverlapMetric,
    a: &mottrack_core::geometry::Tlwh,
    b: &mottrack_core::geometry::Tlwh,
) -> f64 {
    match metric {
        crate::config::OverlapMetric::Iou => mottrack_core::geometry::iou(a, b),
        crate::config::OverlapMetric::Dice => mottrack_core::geometry::dice(a, b),
    }
}

/// Splits `association.unmatched_tracks` into (confirmed, others), each in order.
pub fn split_confirmed(tracks: &[Track], association: &Association) -> (Vec<usize>, Vec<usize>) {
    association.unmatched_tracks.iter().partition(|&&k| tracks[k].is_confirmed())
}

/// True when `distance <= gate` (a NaN distance counts as gated).
#[inline]
pub fn within(distance: f64, gate: f64) -> bool {
    distance <= gate
}

//! The config schema: plain serde types, one per table of a config file (the stages' in
//! `stage.rs`). Unknown keys are errors and no key has a default.

use super::stage::{OptionalGate, StageConfig};
use super::units::{
    AnyScore, AnyScoreOrOff, Area, AspectRatio, Epsilon, FeatureBudget, Frames, FramesFromOne, Hits, HitsFromOne,
    IouDistance, LengthScale, Overlap, PixelsOrOff, Rows, Score, TrustScore, Weight,
};
use serde::{Deserialize, Serialize};

/// A complete tracker configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerConfig {
    /// The variant name; results go to `<out>/<name>/`.
    pub name: String,
    /// Which detections enter the tracker.
    pub detections: DetectionConfig,
    pub motion: MotionConfig,
    /// The per-track appearance state (used by appearance stages).
    pub appearance: AppearanceConfig,
    /// The association stages, in order.
    pub stages: Vec<StageConfig>,
    /// Track birth and death.
    pub lifecycle: LifecycleConfig,
    /// What is written.
    pub output: OutputConfig,
    /// What is done to a sequence's rows before they are written or evaluated.
    pub postprocess: PostprocessConfig,
}

/// Post-processing of one sequence's rows (the config's `[postprocess]` table), applied
/// before the rows are written or evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostprocessConfig {
    /// Linear interpolation equal to ByteTrack's `dti`: fill gaps of at most this many
    /// missing frames inside a track (`n_dti - 2` in dti's terms); 0 turns it off.
    #[serde(serialize_with = "Frames::serialize")]
    pub interpolate_max_gap: u32,
    /// Only in tracks with at least this many rows (`n_min + 1` in dti's terms).
    #[serde(serialize_with = "Rows::serialize")]
    pub interpolate_min_track_len: u32,
    /// `"none"`, or `"gsi"`: StrongSORT's Gaussian-smoothed interpolation, after the linear
    /// interpolation.
    pub smoothing: Smoothing,
    /// GSI's `interval`: gaps with `f_pre + 1 < f < f_pre + interval` are filled first.
    #[serde(serialize_with = "FramesFromOne::serialize")]
    pub gsi_interval: u32,
    /// GSI's `tau`: the RBF length scale is `clip(tau ln(tau^3 / n), 1 / tau, tau^2)`.
    #[serde(serialize_with = "LengthScale::serialize")]
    pub gsi_tau: f64,
}

/// The smoothing of `[postprocess]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Smoothing {
    /// None (`"none"`).
    #[serde(rename = "none")]
    Off,
    /// StrongSORT's GSI (`postprocess/gsi.rs`).
    Gsi,
}

impl PostprocessConfig {
    /// True when a sequence's rows must all be known before any is written.
    pub fn needs_all_rows(&self) -> bool {
        self.interpolate_max_gap > 0 || self.smoothing != Smoothing::Off
    }
}

/// Detection filtering (deep_sort_app's command-line options).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Keep detections with `confidence >= min_confidence`.
    #[serde(serialize_with = "AnyScoreOrOff::serialize")]
    pub min_confidence: f64,
    /// Non-maximum suppression: drop a box whose overlap with a higher-scored box, over
    /// its own "+1" pixel area, exceeds this (1.0 keeps everything, but still sorts).
    #[serde(serialize_with = "Overlap::serialize")]
    pub nms_max_overlap: f64,
    /// Drop boxes with height `< min_height` pixels.
    #[serde(serialize_with = "PixelsOrOff::serialize")]
    pub min_height: f64,
    /// `"off"`, or keep only detections with `confidence > score_above` (strict: OC-SORT's
    /// `det_thresh`).
    #[serde(serialize_with = "AnyScore::serialize_or_off")]
    pub score_above: OptionalGate,
    /// The order detections enter the tracker (and so the order of new ids).
    pub order: DetectionOrder,
    /// True: a frame without any detection rows is not passed to the tracker at all (no
    /// prediction, no frame count; ByteTrack's and OC-SORT's evaluators). False: every
    /// frame is a step (Deep SORT, SORT).
    pub skip_empty_frames: bool,
}

/// The order of a frame's detections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DetectionOrder {
    /// Deep SORT's NMS order: descending confidence, ties by descending file position.
    Confidence,
    /// File order, no NMS (SORT, OC-SORT, ByteTrack).
    File,
}

/// The motion model (`motion/`). Every model takes `cmc`: `"none"`, or `"file"` to warp the
/// track states by the sequence's precomputed camera motion after each prediction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", deny_unknown_fields)]
pub enum MotionConfig {
    /// Deep SORT's constant-velocity Kalman filter in `(cx, cy, a, h)`.
    #[serde(rename = "deepsort")]
    DeepSort { cmc: CameraMotionSource },
    /// StrongSORT's NSA Kalman filter: Deep SORT's, with the measurement noise scaled by
    /// `(1 - confidence)^2` in the update (gating keeps the unscaled noise).
    #[serde(rename = "deepsort-nsa")]
    DeepSortNsa { cmc: CameraMotionSource },
    /// SORT's filterpy Kalman filter in `[x, y, s, r]` (`motion/xysr.rs`).
    #[serde(rename = "xysr")]
    Xysr {
        /// `r = w / (h + ratio_epsilon)` in `convert_bbox_to_z` (SORT 0).
        #[serde(serialize_with = "Epsilon::serialize")]
        ratio_epsilon: f64,
        cmc: CameraMotionSource,
    },
    /// OC-SORT's filter: SORT's with observation-centric re-update (ORU) after a gap, and
    /// the observation history that VDC, OCR and the output read (`motion/ocsort.rs`).
    #[serde(rename = "ocsort")]
    OcSort {
        /// `r = w / (h + ratio_epsilon)` (OC-SORT 1e-6).
        #[serde(serialize_with = "Epsilon::serialize")]
        ratio_epsilon: f64,
        /// Velocity measured from the observation `delta_t` ages back.
        #[serde(serialize_with = "FramesFromOne::serialize")]
        delta_t: u64,
        cmc: CameraMotionSource,
    },
    /// ByteTrack's: Deep SORT's xyah filter fed the corner round trip of a detection
    /// (`[x1, y1, x2 - x1, y2 - y1]` with `x2 = x + w`), as `STrack` builds it.
    #[serde(rename = "bytetrack")]
    ByteTrack { cmc: CameraMotionSource },
    /// BoT-SORT's: a constant-velocity Kalman filter in `(cx, cy, w, h)` with noise scaled
    /// by width and height, fed the corner round trip of a detection (`motion/xywh.rs`).
    #[serde(rename = "botsort")]
    BotSort { cmc: CameraMotionSource },
    /// Deep OC-SORT's "new" filter: `(cx, cy, w, h)` with noise scaled by width and height,
    /// OC-SORT's re-update after a gap and observation record (`motion/deepocsort.rs`); the
    /// camera motion moves the tracks before the prediction, by the frame's line.
    #[serde(rename = "deepocsort")]
    DeepOcSort {
        /// Velocity measured from the observation `delta_t` ages back.
        #[serde(serialize_with = "FramesFromOne::serialize")]
        delta_t: u64,
        cmc: CameraMotionSource,
    },
}

/// Where a motion model's camera-motion compensation comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CameraMotionSource {
    /// No compensation (`"none"`).
    #[serde(rename = "none")]
    Off,
    /// The sequence's `GMC-<VIDEO>.txt` (one 2x3 warp per tracker step, BoT-SORT's files).
    File,
}

impl MotionConfig {
    /// The camera-motion setting.
    pub fn cmc(&self) -> CameraMotionSource {
        match *self {
            Self::DeepSort { cmc }
            | Self::DeepSortNsa { cmc }
            | Self::Xysr { cmc, .. }
            | Self::OcSort { cmc, .. }
            | Self::ByteTrack { cmc }
            | Self::BotSort { cmc }
            | Self::DeepOcSort { cmc, .. } => cmc,
        }
    }

    /// True for the models that keep OC-SORT's observation record (VDC, OCR and the
    /// last-observation output read it).
    pub fn has_observations(&self) -> bool {
        matches!(self, Self::OcSort { .. } | Self::DeepOcSort { .. })
    }

    /// True for the families whose state is Deep SORT's xyah filter (Mahalanobis gates).
    pub fn is_xyah(&self) -> bool {
        matches!(self, Self::DeepSort { .. } | Self::DeepSortNsa { .. } | Self::ByteTrack { .. })
    }
}

/// The appearance state a track keeps (`appearance.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum AppearanceConfig {
    /// No appearance: no stage may use it, and features are not needed.
    None {},
    /// Deep SORT: the last `nn_budget` float32 normalised features of a confirmed track;
    /// the distance is the smallest cosine distance to any of them.
    Nearest {
        /// Samples kept per track (Deep SORT's `nn_budget`).
        #[serde(serialize_with = "FeatureBudget::serialize")]
        nn_budget: usize,
    },
    /// StrongSORT's EMA: one float64 feature per track, `alpha * old + (1 - alpha) * new`,
    /// renormalised after each update.
    Ema {
        /// Weight of the old feature.
        #[serde(serialize_with = "Weight::serialize")]
        alpha: f64,
    },
    /// BoT-SORT's: the EMA of [`AppearanceConfig::Ema`], fed only the features of
    /// detections with `confidence > score_above` (BoT-SORT embeds the high-score boxes
    /// only; a track matched to another detection keeps its feature).
    #[serde(rename = "ema-above")]
    EmaAbove {
        /// Weight of the old feature.
        #[serde(serialize_with = "Weight::serialize")]
        alpha: f64,
        /// Features of detections with a confidence at most this are not used.
        #[serde(serialize_with = "AnyScore::serialize")]
        score_above: f64,
    },
    /// Deep OC-SORT's dynamic EMA: one float64 feature per track, the first detection's,
    /// then `a * old + (1 - a) * new`, renormalised, with `a = alpha + (1 - alpha) (1 -
    /// trust)` and `trust = (confidence - trust_from) / (1 - trust_from)`: the less
    /// confident the detection, the less it changes the feature.
    #[serde(rename = "ema-trust")]
    EmaTrust {
        /// Weight of the old feature for a detection of confidence 1 (`alpha_fixed_emb`).
        #[serde(serialize_with = "Weight::serialize")]
        alpha: f64,
        /// The confidence of zero trust (`det_thresh`), below 1.
        #[serde(serialize_with = "TrustScore::serialize")]
        trust_from: f64,
    },
}

/// Track birth, confirmation and deletion (`lifecycle.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum LifecycleConfig {
    /// Deep SORT: every unmatched detection starts a tentative track (ids 1, 2, ... per
    /// sequence); confirmed after `n_init` hits; a tentative track dies on its first miss,
    /// a confirmed one when missed for more than `max_age` frames.
    #[serde(rename = "deepsort")]
    DeepSort {
        /// A track is deleted when it has not been updated for more than this many frames.
        #[serde(serialize_with = "Frames::serialize")]
        max_age: u32,
        /// A tentative track is confirmed once it has this many hits.
        #[serde(serialize_with = "HitsFromOne::serialize")]
        n_init: u32,
    },
    /// SORT and OC-SORT: every unmatched detection starts a track; a track counts as
    /// confirmed in a frame when its hit streak (consecutive updates) reaches `min_hits`,
    /// or in the first `min_hits` steps of the sequence; deleted when not updated for more
    /// than `max_age` steps.
    Sort {
        /// Deleted when `time_since_update > max_age`.
        #[serde(serialize_with = "Frames::serialize")]
        max_age: u32,
        /// Hit streak needed (and the number of initial steps in which any track counts).
        #[serde(serialize_with = "Hits::serialize")]
        min_hits: u32,
    },
    /// ByteTrack (`lifecycle.rs`, `byte_lists.rs`): unmatched high-score detections with
    /// `score >= birth_score` start tracks (activated at once only in the first step);
    /// an activated track missed by every stage is lost, an unconfirmed one removed; a lost
    /// track is removed after more than `max_time_lost` steps (and lingers one step in the
    /// lost list); tracked/lost duplicates are removed at the end of each step.
    #[serde(rename = "bytetrack")]
    ByteTrack {
        /// Steps a lost track is kept (`int(frame_rate / 30 * track_buffer)`).
        #[serde(serialize_with = "Frames::serialize")]
        max_time_lost: u64,
        /// New tracks need `score >= birth_score` (`det_thresh = track_thresh + 0.1`).
        #[serde(serialize_with = "Score::serialize")]
        birth_score: f64,
        /// Tracked and lost tracks with `1 - IoU` below this are duplicates.
        #[serde(serialize_with = "IouDistance::serialize")]
        duplicate_distance: f64,
    },
}

/// Which tracks are written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputTracks {
    /// Confirmed tracks only.
    Confirmed,
    /// ByteTrack's evaluator: activated tracked tracks whose box passes the filter.
    Activated {
        /// Written only when `w * h > min_box_area` ...
        #[serde(serialize_with = "Area::serialize")]
        min_box_area: f64,
        /// ... and not `w / h > max_aspect_ratio`.
        #[serde(serialize_with = "AspectRatio::serialize")]
        max_aspect_ratio: f64,
    },
    /// BoT-SORT's evaluator: every track in the tracked state, activated or not, whose box
    /// passes the same filter.
    Tracked {
        /// Written only when `w * h > min_box_area` ...
        #[serde(serialize_with = "Area::serialize")]
        min_box_area: f64,
        /// ... and not `w / h > max_aspect_ratio`.
        #[serde(serialize_with = "AspectRatio::serialize")]
        max_aspect_ratio: f64,
    },
    /// Deep OC-SORT's `filter_targets`: the confirmed tracks whose written box passes the
    /// same filter.
    #[serde(rename = "confirmed-filtered")]
    ConfirmedFiltered {
        /// Written only when `w * h > min_box_area` ...
        #[serde(serialize_with = "Area::serialize")]
        min_box_area: f64,
        /// ... and not `w / h > max_aspect_ratio`.
        #[serde(serialize_with = "AspectRatio::serialize")]
        max_aspect_ratio: f64,
    },
}

/// Which box of a written track.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputBox {
    /// The motion model's current box (the Kalman mean: updated, or predicted when missed).
    Kalman,
    /// OC-SORT: the last matched detection, or the motion box while the last observation
    /// is the placeholder (its coordinate-and-score `sum() < 0`).
    #[serde(rename = "last-observation")]
    LastObservation,
}

/// The order of a frame's rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputOrder {
    /// Track-list order (creation order).
    Tracks,
    /// Reversed track-list order (SORT's and OC-SORT's `reversed(self.trackers)`).
    Reversed,
}

/// How numbers are printed in result files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutputFormat {
    /// `frame,id,x,y,w,h,1,-1,-1,-1` with C's `%.2f` boxes.
    #[serde(rename = "%.2f")]
    Fixed2,
}

/// The output rule (`output.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    pub tracks: OutputTracks,
    /// Write a track only if it was updated at most this many frames ago (Deep SORT: 1,
    /// a track missed in this frame is written with its predicted box).
    #[serde(serialize_with = "Frames::serialize")]
    pub max_time_since_update: u32,
    #[serde(rename = "box")]
    pub box_: OutputBox,
    /// Row order within a frame.
    pub order: OutputOrder,
    pub format: OutputFormat,
}

impl TrackerConfig {
    /// True when any stage (or the output) uses appearance features; a config without
    /// runs on detections without features.
    pub fn needs_features(&self) -> bool {
        self.stages.iter().any(StageConfig::uses_appearance)
    }

    /// True when the appearance state is float64 (StrongSORT's EMA) rather than Deep SORT's
    /// normalised float32.
    pub fn needs_float64_features(&self) -> bool {
        self.needs_features()
            && matches!(
                self.appearance,
                AppearanceConfig::Ema { .. } | AppearanceConfig::EmaAbove { .. } | AppearanceConfig::EmaTrust { .. }
            )
    }
}

//! The config schema: plain serde types, one per table of a config file. Unknown keys are
//! errors and no key has a default.

use super::units::{
    AnyScore, AnyScoreOrOff, AppearanceCost, Area, AspectRatio, CosineDistance, Epsilon, FeatureBudget, Frames,
    FramesFromOne, HalfCosineDistance, Hits, HitsFromOne, Inertia, Iou, IouDistance, LengthScale, Mahalanobis,
    MatchCost, Overlap, OverlapDistance, PixelsOrOff, Rows, Score, Weight,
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
        #[serde(serialize_with = "Weight::serialize")]
        trust_from: f64,
    },
}

/// The overlap measure of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OverlapMetric {
    /// Intersection over union (Deep SORT; continuous areas, no +1 pixel convention).
    Iou,
    /// Sørensen–Dice coefficient (the thesis).
    Dice,
}

/// The linear-assignment solver of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// `scipy.optimize.linear_sum_assignment` (tie-breaking included; Deep SORT).
    Scipy,
    /// lap 0.4.0's `lapjv(cost, extend_cost=True)` (SORT, OC-SORT).
    Lapjv,
    /// scikit-learn 0.22's `linear_assignment` (Munkres; StrongSORT).
    Munkres,
}

/// One association stage (`stages/`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum StageConfig {
    /// Deep SORT's matching cascade over the confirmed tracks: tracks missed for 1, 2, ...,
    /// `cascade_depth` frames choose in turn; cost = the appearance distance, gated by the
    /// squared Mahalanobis distance.
    Cascade {
        /// Pairs with an appearance distance above this are not matched.
        #[serde(serialize_with = "CosineDistance::serialize")]
        max_cosine_distance: f64,
        /// Squared-Mahalanobis gate (chi-square 95 % quantile, 4 dof: 9.4877).
        #[serde(serialize_with = "Mahalanobis::serialize")]
        gating_threshold: f64,
        /// Number of cascade levels (Deep SORT passes `max_age`).
        #[serde(serialize_with = "FramesFromOne::serialize")]
        cascade_depth: u32,
        solver: SolverKind,
    },
    /// One global appearance matching over the confirmed tracks (StrongSORT `--woC`), cost
    /// `appearance_weight * appearance + (1 - appearance_weight) * mahalanobis` (StrongSORT
    /// `--MC` with 0.98; 1.0 is pure appearance), pairs beyond the Mahalanobis gate excluded.
    Appearance {
        /// Pairs with a cost above this are not matched.
        #[serde(serialize_with = "AppearanceCost::serialize")]
        max_cosine_distance: f64,
        /// Squared-Mahalanobis gate.
        #[serde(serialize_with = "Mahalanobis::serialize")]
        gating_threshold: f64,
        /// Weight of the appearance distance in the cost.
        #[serde(serialize_with = "Weight::serialize")]
        appearance_weight: f64,
        solver: SolverKind,
    },
    /// Deep SORT's overlap stage: the tentative tracks and the tracks missed only in this
    /// frame (in the previous stage's order) against the detections left, cost
    /// `1 - overlap(predicted box, detection)`.
    Overlap {
        /// IoU or Dice.
        metric: OverlapMetric,
        /// Pairs with a cost above this are not matched.
        #[serde(serialize_with = "OverlapDistance::serialize")]
        max_distance: f64,
        solver: SolverKind,
    },
    /// The occlusion memory of `dice-memory` (`stages/memory.rs`): confirmed tracks that
    /// stopped matching are remembered (whole state) and matched against the detections
    /// left by `1 - overlap(predicted box, detection)`, giving back their identity.
    Memory {
        /// An entry leaves when `frame - last_seen > max_age`.
        #[serde(serialize_with = "Frames::serialize")]
        max_age: u32,
        /// IoU or Dice.
        metric: OverlapMetric,
        /// Pairs with cost above this are not matched.
        #[serde(serialize_with = "OverlapDistance::serialize")]
        max_distance: f64,
        /// `"off"`, or a cosine-distance gate against the remembered appearance.
        #[serde(serialize_with = "CosineDistance::serialize_or_off")]
        max_cosine_distance: OptionalGate,
        /// `"off"`, or a squared-Mahalanobis gate on memory candidates.
        #[serde(serialize_with = "Mahalanobis::serialize_or_off")]
        gating_threshold: OptionalGate,
        solver: SolverKind,
    },
    /// SORT's IoU association (`stages/sort_iou.rs`) of all tracks' predicted boxes and the
    /// detections: the one-to-one `iou > threshold` shortcut, else `lapjv(-(iou + vdc))`;
    /// pairs with `iou < iou_threshold` rejected. With `inertia`, OC-SORT's first round
    /// (velocity-direction consistency term).
    #[serde(rename = "sort-iou")]
    SortIou {
        /// Minimum IoU of a match.
        #[serde(serialize_with = "Iou::serialize")]
        iou_threshold: f64,
        /// `"off"` (SORT), or the weight of OC-SORT's velocity-direction cost.
        #[serde(serialize_with = "Inertia::serialize_or_off")]
        inertia: OptionalGate,
    },
    /// Deep OC-SORT's first round (`stages/sort_iou.rs`): `sort-iou` whose solver objective
    /// adds the embedding similarity `det . track` (float64) weighted by
    /// `appearance_weight`, plus with `max_bonus` the adaptive bonus: per row and per column,
    /// half of `min(best - second best similarity, max_bonus)`.
    #[serde(rename = "sort-iou-reid")]
    SortIouReid {
        /// Minimum IoU of a match.
        #[serde(serialize_with = "Iou::serialize")]
        iou_threshold: f64,
        /// `"off"`, or the weight of OC-SORT's velocity-direction cost.
        #[serde(serialize_with = "Inertia::serialize_or_off")]
        inertia: OptionalGate,
        /// The weight of the embedding similarity (`w_association_emb`).
        #[serde(serialize_with = "Weight::serialize")]
        appearance_weight: f64,
        /// `"off"` (`aw_off`), or the largest similarity gap that counts (`aw_param`).
        #[serde(serialize_with = "CosineDistance::serialize_or_off")]
        max_bonus: OptionalGate,
    },
    /// OC-SORT's observation-centric recovery (`stages/ocr.rs`): the leftovers by IoU
    /// against each track's last observation, `lapjv(-iou)`.
    Ocr {
        /// Minimum IoU of a match (the stage runs only if the best IoU exceeds it).
        #[serde(serialize_with = "Iou::serialize")]
        iou_threshold: f64,
    },
    /// One of ByteTrack's three associations (`stages/byte.rs`): the chosen tracks against
    /// the unmatched detections of one score band, cost `1 - IoU` (+1 pixel convention),
    /// optionally fused with the score (`1 - IoU * score`), `lapjv` with `cost_limit`.
    Byte {
        /// Which tracks take part.
        tracks: ByteTracks,
        /// Which detections: `"high"` (`score > track_thresh`) or `"low"` (`score < track_thresh`).
        scores: ScoreBand,
        /// The band boundary (exactly this score is in neither band).
        #[serde(serialize_with = "Score::serialize")]
        track_thresh: f64,
        /// Fuse the detection score into the distance (ByteTrack's `not mot20`).
        fuse_score: bool,
        /// `lapjv`'s `cost_limit`: pairs are kept only below it.
        #[serde(serialize_with = "MatchCost::serialize")]
        match_thresh: f64,
    },
    /// BoT-SORT's ReID association: a `byte` stage whose cost is
    /// `min(byte cost, appearance)` with appearance the cosine distance of the track's EMA
    /// feature and the detection's, halved, set to 1 above `appearance_thresh` or where
    /// `1 - IoU > proximity_thresh`.
    #[serde(rename = "byte-reid")]
    ByteReid {
        tracks: ByteTracks,
        scores: ScoreBand,
        #[serde(serialize_with = "Score::serialize")]
        track_thresh: f64,
        fuse_score: bool,
        #[serde(serialize_with = "MatchCost::serialize")]
        match_thresh: f64,
        /// Pairs with `1 - IoU` above this take no appearance cost.
        #[serde(serialize_with = "IouDistance::serialize")]
        proximity_thresh: f64,
        /// Halved cosine distances above this count as 1.
        #[serde(serialize_with = "HalfCosineDistance::serialize")]
        appearance_thresh: f64,
    },
}

/// The tracks of a ByteTrack association.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ByteTracks {
    /// Activated tracked tracks, then the lost list (`joint_stracks(tracked, lost)`).
    TrackedAndLost,
    /// Activated tracks still in the tracked state (the first association's leftovers).
    Tracked,
    /// Tracks not activated yet (born after the first frame, never matched since).
    Unconfirmed,
}

/// A detection score band of a ByteTrack association.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ScoreBand {
    /// `score > track_thresh`.
    High,
    /// `score < track_thresh`.
    Low,
}

impl StageConfig {
    /// The `kind` value, as written in a config.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Cascade { .. } => "cascade",
            Self::Appearance { .. } => "appearance",
            Self::Overlap { .. } => "overlap",
            Self::Memory { .. } => "memory",
            Self::SortIou { .. } => "sort-iou",
            Self::SortIouReid { .. } => "sort-iou-reid",
            Self::Ocr { .. } => "ocr",
            Self::Byte { .. } => "byte",
            Self::ByteReid { .. } => "byte-reid",
        }
    }

    /// True when the stage compares appearance features.
    pub fn uses_appearance(&self) -> bool {
        match self {
            Self::Cascade { .. } | Self::Appearance { .. } | Self::ByteReid { .. } | Self::SortIouReid { .. } => true,
            Self::Overlap { .. } | Self::SortIou { .. } | Self::Ocr { .. } | Self::Byte { .. } => false,
            Self::Memory { max_cosine_distance, .. } => max_cosine_distance.0.is_some(),
        }
    }

    /// True when the stage needs the Mahalanobis gating distance of a Kalman filter.
    pub fn uses_mahalanobis(&self) -> bool {
        match self {
            Self::Cascade { .. } | Self::Appearance { .. } => true,
            Self::Overlap { .. } | Self::SortIou { .. } | Self::Ocr { .. } | Self::Byte { .. } => false,
            Self::ByteReid { .. } | Self::SortIouReid { .. } => false,
            Self::Memory { gating_threshold, .. } => gating_threshold.0.is_some(),
        }
    }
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

/// A threshold that can be switched off: the string `"off"` or a number in a config file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptionalGate(pub Option<f64>);

impl Serialize for OptionalGate {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Some(value) => serializer.serialize_f64(value),
            None => serializer.serialize_str("off"),
        }
    }
}

impl<'de> Deserialize<'de> for OptionalGate {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(deserializer)? {
            Raw::Number(value) => Ok(Self(Some(value))),
            Raw::Text(text) if text == "off" => Ok(Self(None)),
            Raw::Text(text) => Err(serde::de::Error::custom(format!(
                "expected a number or \"off\", found {}",
                mottrack_core::error::quote_str(&text)
            ))),
        }
    }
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

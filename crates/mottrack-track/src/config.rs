//! Tracker configuration as data: a config file (`configs/*.toml`) chooses every part of the
//! tracker and records every parameter. Parsing is strict: unknown keys are errors and no key
//! has a default, so a config records everything that ran and a results folder (which keeps
//! a copy of the exact text) can be reproduced from it.
//!
//! # Schema
//!
//! ```toml
//! name = "baseline"                 # the variant name: results go to <out>/<name>/
//!
//! [detections]                      # which detections of a frame enter the tracker
//! min_confidence = 0.3              # keep conf >= this
//! nms_max_overlap = 1.0             # Deep SORT NMS (1.0: no suppression, still sorts)
//! min_height = 0.0                  # drop boxes lower than this (-inf: no filter)
//! score_above = "off"               # or keep conf > this (strict; OC-SORT)
//! order = "confidence"              # "confidence" (NMS order) | "file"
//! skip_empty_frames = false         # true: frames without rows are no tracker step
//!
//! [motion]                          # the motion model of every track
//! kind = "deepsort"                 # "deepsort" | "deepsort-nsa" | "xysr" | "ocsort" | "bytetrack"
//!
//! [appearance]                      # the appearance state of every track
//! kind = "nearest"                  # "none" | "nearest" (nn_budget) | "ema" (alpha)
//! nn_budget = 100
//!
//! [[stages]]                        # association stages, run in this order
//! kind = "cascade"                  # "cascade" | "appearance" | "overlap" | "memory" | "sort-iou" | "ocr" | "byte"
//! ...                               # the stage's own parameters (see StageConfig)
//!
//! [lifecycle]                       # birth, confirmation, deletion
//! kind = "deepsort"                 # "deepsort" (n_init) | "sort" (min_hits) | "bytetrack"
//! max_age = 30
//! n_init = 3
//!
//! [output]                          # which tracks are written, and how
//! tracks = "confirmed"              # or a [output.tracks.activated] table (ByteTrack)
//! max_time_since_update = 1
//! box = "kalman"                    # "kalman" | "last-observation"
//! order = "tracks"                  # "tracks" | "reversed"
//! format = "%.2f"
//!
//! [postprocess]                     # applied to a sequence's rows before writing/evaluating
//! interpolate_max_gap = 0           # dti gap filling: gaps of at most this many frames; 0 = off
//! interpolate_min_track_len = 0     # only in tracks with at least this many rows
//! ```
//!
//! # Parameter paths
//!
//! Every parameter has a dotted path (used by [`set_parameter`], e.g. for tuning):
//! `section.key` for the tables (`detections.min_confidence`, `motion.kind`,
//! `appearance.nn_budget`, `lifecycle.max_age`, `output.max_time_since_update`), and
//! `stages.<stage>.key` for a stage, where `<stage>` is the stage's `kind` when exactly one
//! stage has that kind (`stages.cascade.max_cosine_distance`, `stages.overlap.max_distance`,
//! `stages.memory.max_age`) or its 0-based position (`stages.1.max_distance`).
//!
//! Adding a part: add a variant to the matching enum here ([`MotionConfig`],
//! [`AppearanceConfig`], [`StageConfig`], [`LifecycleConfig`], or a value of an
//! [`OutputConfig`] field), implement it in its own file under `src/track/`, and build it in
//! `motion::MotionModel::new` / `stages::build`.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// Why a config, or a parameter path into one, is invalid: one line naming the source and,
/// for TOML syntax and type errors, the line and column (`file:line:col: message`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError(pub String);

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConfigError {}

impl From<mottrack_core::error::InputError> for ConfigError {
    fn from(error: mottrack_core::error::InputError) -> Self {
        Self(error.to_string())
    }
}

/// The result type of this module.
pub type Result<T, E = ConfigError> = std::result::Result<T, E>;

/// `return Err(ConfigError(format!(...)))`.
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err(ConfigError(format!($($arg)*)))
    };
}

/// The longest config name accepted, in bytes (it is a folder name).
pub const MAX_NAME_BYTES: usize = 100;

/// A complete tracker configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerConfig {
    /// The variant name; results go to `<out>/<name>/`.
    pub name: String,
    /// Which detections enter the tracker.
    pub detections: DetectionConfig,
    /// The motion model.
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
/// before the rows are written or evaluated ([`crate::output::result_text`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostprocessConfig {
    /// Linear interpolation equal to ByteTrack's `dti`: fill gaps of at most this many
    /// missing frames inside a track (`n_dti - 2` in dti's terms); 0 turns it off.
    pub interpolate_max_gap: u32,
    /// Only in tracks with at least this many rows (`n_min + 1` in dti's terms).
    pub interpolate_min_track_len: u32,
}

/// The largest `postprocess.interpolate_max_gap` accepted.
pub const MAX_INTERPOLATION_GAP: u32 = 10_000;

/// The largest frame count a config may name (ages, depths, `delta_t`): 10 000 frames.
pub const MAX_FRAMES: u32 = 10_000;

/// The accepted values of a numeric config key: `low..=high`, optionally also `-inf` (a
/// filter switched off); integers are checked the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The lowest value.
    pub low: f64,
    /// The highest value.
    pub high: f64,
    /// Whether the low end is exclusive (`(0, high]`: must be positive).
    pub low_exclusive: bool,
    /// Whether `-inf` (no filter) is accepted too.
    pub minus_infinity: bool,
}

impl Range {
    const fn closed(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, minus_infinity: false }
    }

    const fn positive(high: f64) -> Self {
        Self { low: 0.0, high, low_exclusive: true, minus_infinity: false }
    }

    const fn or_off(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, minus_infinity: true }
    }

    /// Whether `value` is accepted (NaN never is).
    pub fn contains(&self, value: f64) -> bool {
        (self.minus_infinity && value == f64::NEG_INFINITY)
            || (value <= self.high && (value > self.low || (!self.low_exclusive && value == self.low)))
    }

    /// The range as the error messages and the README write it, e.g. `0..=1`, `(0, 1e6]`.
    pub fn describe(&self) -> String {
        let number = |v: f64| if v.abs() >= 1e5 { format!("{v:e}") } else { format!("{v}") };
        let mut text = if self.low_exclusive {
            format!("({}, {}]", number(self.low), number(self.high))
        } else {
            format!("{}..={}", number(self.low), number(self.high))
        };
        if self.minus_infinity {
            text.push_str(" (or -inf: off)");
        }
        text
    }
}

/// One numeric config key and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyRange {
    /// The key's path; a stage key is `stages.<kind>.<key>`.
    pub key: &'static str,
    /// The accepted values.
    pub range: Range,
    /// What the value is, for the documentation.
    pub unit: &'static str,
}

const F: f64 = MAX_FRAMES as f64;

/// The documented range of every numeric config key, checked by [`TrackerConfig::validate`]
/// (so also for `--set` and both ends of every tune range). Frames and ages are at most
/// [`MAX_FRAMES`]; IoUs, overlaps and `1 - IoU` distances lie in 0..=1; cosine distances in
/// 0..=2; detection scores are any value up to 1e9 in magnitude.
pub const RANGES: &[KeyRange] = &[
    KeyRange { key: "detections.min_confidence", range: Range::or_off(-1e9, 1e9), unit: "score" },
    KeyRange { key: "detections.nms_max_overlap", range: Range::closed(0.0, 1.0), unit: "overlap" },
    KeyRange { key: "detections.min_height", range: Range::or_off(-1e9, 1e9), unit: "pixels" },
    KeyRange { key: "detections.score_above", range: Range::closed(-1e9, 1e9), unit: "score (or \"off\")" },
    KeyRange { key: "motion.ratio_epsilon", range: Range::closed(0.0, 1.0), unit: "pixels" },
    KeyRange { key: "motion.delta_t", range: Range::closed(1.0, F), unit: "frames" },
    KeyRange { key: "appearance.nn_budget", range: Range::closed(1.0, 1000.0), unit: "features per track" },
    KeyRange { key: "appearance.alpha", range: Range::closed(0.0, 1.0), unit: "weight" },
    KeyRange { key: "stages.cascade.max_cosine_distance", range: Range::closed(0.0, 2.0), unit: "cosine distance" },
    KeyRange { key: "stages.cascade.gating_threshold", range: Range::positive(1e6), unit: "squared Mahalanobis" },
    KeyRange { key: "stages.cascade.cascade_depth", range: Range::closed(1.0, F), unit: "frames" },
    KeyRange { key: "stages.appearance.max_cosine_distance", range: Range::closed(0.0, 2.0), unit: "cost" },
    KeyRange { key: "stages.appearance.gating_threshold", range: Range::positive(1e6), unit: "squared Mahalanobis" },
    KeyRange { key: "stages.appearance.appearance_weight", range: Range::closed(0.0, 1.0), unit: "weight" },
    KeyRange { key: "stages.overlap.max_distance", range: Range::closed(0.0, 1.0), unit: "1 - overlap" },
    KeyRange { key: "stages.memory.max_age", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "stages.memory.max_distance", range: Range::closed(0.0, 1.0), unit: "1 - overlap" },
    KeyRange {
        key: "stages.memory.max_cosine_distance",
        range: Range::closed(0.0, 2.0),
        unit: "cosine distance (or \"off\")",
    },
    KeyRange {
        key: "stages.memory.gating_threshold",
        range: Range::positive(1e6),
        unit: "squared Mahalanobis (or \"off\")",
    },
    KeyRange { key: "stages.sort-iou.iou_threshold", range: Range::closed(0.0, 1.0), unit: "IoU" },
    KeyRange { key: "stages.sort-iou.inertia", range: Range::closed(0.0, 10.0), unit: "weight (or \"off\")" },
    KeyRange { key: "stages.ocr.iou_threshold", range: Range::closed(0.0, 1.0), unit: "IoU" },
    KeyRange { key: "stages.byte.track_thresh", range: Range::closed(0.0, 2.0), unit: "score" },
    KeyRange { key: "stages.byte.match_thresh", range: Range::closed(0.0, 2.0), unit: "cost" },
    KeyRange { key: "lifecycle.max_age", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "lifecycle.n_init", range: Range::closed(1.0, F), unit: "hits" },
    KeyRange { key: "lifecycle.min_hits", range: Range::closed(0.0, F), unit: "hits" },
    KeyRange { key: "lifecycle.max_time_lost", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "lifecycle.birth_score", range: Range::closed(0.0, 2.0), unit: "score" },
    KeyRange { key: "lifecycle.duplicate_distance", range: Range::closed(0.0, 1.0), unit: "1 - IoU" },
    KeyRange { key: "output.max_time_since_update", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "output.tracks.activated.min_box_area", range: Range::closed(0.0, 1e12), unit: "square pixels" },
    KeyRange { key: "output.tracks.activated.max_aspect_ratio", range: Range::positive(1e6), unit: "w / h" },
    KeyRange {
        key: "postprocess.interpolate_max_gap",
        range: Range::closed(0.0, MAX_INTERPOLATION_GAP as f64),
        unit: "frames",
    },
    KeyRange { key: "postprocess.interpolate_min_track_len", range: Range::closed(0.0, 1e6), unit: "rows" },
];

/// Detection filtering (deep_sort_app's command-line options).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Keep detections with `confidence >= min_confidence`.
    pub min_confidence: f64,
    /// Non-maximum suppression: drop a box whose overlap with a higher-scored box, over
    /// its own "+1" pixel area, exceeds this (1.0 keeps everything, but still sorts).
    pub nms_max_overlap: f64,
    /// Drop boxes with height `< min_height` pixels.
    pub min_height: f64,
    /// `"off"`, or keep only detections with `confidence > score_above` (strict: OC-SORT's
    /// `det_thresh`).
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

/// The motion model (`src/track/motion/`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", deny_unknown_fields)]
pub enum MotionConfig {
    /// Deep SORT's constant-velocity Kalman filter in `(cx, cy, a, h)`.
    #[serde(rename = "deepsort")]
    DeepSort {},
    /// StrongSORT's NSA Kalman filter: Deep SORT's, with the measurement noise scaled by
    /// `(1 - confidence)^2` in the update (gating keeps the unscaled noise).
    #[serde(rename = "deepsort-nsa")]
    DeepSortNsa {},
    /// SORT's filterpy Kalman filter in `[x, y, s, r]` (`motion/xysr.rs`).
    #[serde(rename = "xysr")]
    Xysr {
        /// `r = w / (h + ratio_epsilon)` in `convert_bbox_to_z` (SORT 0).
        ratio_epsilon: f64,
    },
    /// OC-SORT's filter: SORT's with observation-centric re-update (ORU) after a gap, and
    /// the observation history that VDC, OCR and the output read (`motion/ocsort.rs`).
    #[serde(rename = "ocsort")]
    OcSort {
        /// `r = w / (h + ratio_epsilon)` (OC-SORT 1e-6).
        ratio_epsilon: f64,
        /// Velocity measured from the observation `delta_t` ages back.
        delta_t: u64,
    },
    /// ByteTrack's: Deep SORT's xyah filter fed the corner round trip of a detection
    /// (`[x1, y1, x2 - x1, y2 - y1]` with `x2 = x + w`), as `STrack` builds it.
    #[serde(rename = "bytetrack")]
    ByteTrack {},
}

/// The appearance state a track keeps (`src/track/appearance.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum AppearanceConfig {
    /// No appearance: no stage may use it, and features are not needed.
    None {},
    /// Deep SORT: the last `nn_budget` float32 normalised features of a confirmed track;
    /// the distance is the smallest cosine distance to any of them.
    Nearest {
        /// Samples kept per track (Deep SORT's `nn_budget`).
        nn_budget: usize,
    },
    /// StrongSORT's EMA: one float64 feature per track, `alpha * old + (1 - alpha) * new`,
    /// renormalised after each update.
    Ema {
        /// Weight of the old feature.
        alpha: f64,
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

/// One association stage (`src/track/stages/`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum StageConfig {
    /// Deep SORT's matching cascade over the confirmed tracks: tracks missed for 1, 2, ...,
    /// `cascade_depth` frames choose in turn; cost = the appearance distance, gated by the
    /// squared Mahalanobis distance.
    Cascade {
        /// Pairs with an appearance distance above this are not matched.
        max_cosine_distance: f64,
        /// Squared-Mahalanobis gate (chi-square 95 % quantile, 4 dof: 9.4877).
        gating_threshold: f64,
        /// Number of cascade levels (Deep SORT passes `max_age`).
        cascade_depth: u32,
        /// Assignment solver.
        solver: SolverKind,
    },
    /// One global appearance matching over the confirmed tracks (StrongSORT `--woC`), cost
    /// `appearance_weight * appearance + (1 - appearance_weight) * mahalanobis` (StrongSORT
    /// `--MC` with 0.98; 1.0 is pure appearance), pairs beyond the Mahalanobis gate excluded.
    Appearance {
        /// Pairs with a cost above this are not matched.
        max_cosine_distance: f64,
        /// Squared-Mahalanobis gate.
        gating_threshold: f64,
        /// Weight of the appearance distance in the cost.
        appearance_weight: f64,
        /// Assignment solver.
        solver: SolverKind,
    },
    /// Deep SORT's overlap stage: the tentative tracks and the tracks missed only in this
    /// frame (in the previous stage's order) against the detections left, cost
    /// `1 - overlap(predicted box, detection)`.
    Overlap {
        /// IoU or Dice.
        metric: OverlapMetric,
        /// Pairs with a cost above this are not matched.
        max_distance: f64,
        /// Assignment solver.
        solver: SolverKind,
    },
    /// The occlusion memory of `dice-memory` (`stages/memory.rs`): confirmed tracks that
    /// stopped matching are remembered (whole state) and matched against the detections
    /// left by `1 - overlap(predicted box, detection)`, giving back their identity.
    Memory {
        /// An entry leaves when `frame - last_seen > max_age`.
        max_age: u32,
        /// IoU or Dice.
        metric: OverlapMetric,
        /// Pairs with cost above this are not matched.
        max_distance: f64,
        /// `"off"`, or a cosine-distance gate against the remembered appearance.
        max_cosine_distance: OptionalGate,
        /// `"off"`, or a squared-Mahalanobis gate on memory candidates.
        gating_threshold: OptionalGate,
        /// Assignment solver.
        solver: SolverKind,
    },
    /// SORT's IoU association (`stages/sort_iou.rs`) of all tracks' predicted boxes and the
    /// detections: the one-to-one `iou > threshold` shortcut, else `lapjv(-(iou + vdc))`;
    /// pairs with `iou < iou_threshold` rejected. With `inertia`, OC-SORT's first round
    /// (velocity-direction consistency term).
    #[serde(rename = "sort-iou")]
    SortIou {
        /// Minimum IoU of a match.
        iou_threshold: f64,
        /// `"off"` (SORT), or the weight of OC-SORT's velocity-direction cost.
        inertia: OptionalGate,
    },
    /// OC-SORT's observation-centric recovery (`stages/ocr.rs`): the leftovers by IoU
    /// against each track's last observation, `lapjv(-iou)`.
    Ocr {
        /// Minimum IoU of a match (the stage runs only if the best IoU exceeds it).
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
        track_thresh: f64,
        /// Fuse the detection score into the distance (ByteTrack's `not mot20`).
        fuse_score: bool,
        /// `lapjv`'s `cost_limit`: pairs are kept only below it.
        match_thresh: f64,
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
            Self::Ocr { .. } => "ocr",
            Self::Byte { .. } => "byte",
        }
    }

    /// True when the stage compares appearance features.
    pub fn uses_appearance(&self) -> bool {
        match self {
            Self::Cascade { .. } | Self::Appearance { .. } => true,
            Self::Overlap { .. } | Self::SortIou { .. } | Self::Ocr { .. } | Self::Byte { .. } => false,
            Self::Memory { max_cosine_distance, .. } => max_cosine_distance.0.is_some(),
        }
    }

    /// True when the stage needs the Mahalanobis gating distance of a Kalman filter.
    pub fn uses_mahalanobis(&self) -> bool {
        match self {
            Self::Cascade { .. } | Self::Appearance { .. } => true,
            Self::Overlap { .. } | Self::SortIou { .. } | Self::Ocr { .. } | Self::Byte { .. } => false,
            Self::Memory { gating_threshold, .. } => gating_threshold.0.is_some(),
        }
    }
}

/// Track birth, confirmation and deletion (`src/track/lifecycle.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum LifecycleConfig {
    /// Deep SORT: every unmatched detection starts a tentative track (ids 1, 2, ... per
    /// sequence); confirmed after `n_init` hits; a tentative track dies on its first miss,
    /// a confirmed one when missed for more than `max_age` frames.
    #[serde(rename = "deepsort")]
    DeepSort {
        /// A track is deleted when it has not been updated for more than this many frames.
        max_age: u32,
        /// A tentative track is confirmed once it has this many hits.
        n_init: u32,
    },
    /// SORT and OC-SORT: every unmatched detection starts a track; a track counts as
    /// confirmed in a frame when its hit streak (consecutive updates) reaches `min_hits`,
    /// or in the first `min_hits` steps of the sequence; deleted when not updated for more
    /// than `max_age` steps.
    Sort {
        /// Deleted when `time_since_update > max_age`.
        max_age: u32,
        /// Hit streak needed (and the number of initial steps in which any track counts).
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
        max_time_lost: u64,
        /// New tracks need `score >= birth_score` (`det_thresh = track_thresh + 0.1`).
        birth_score: f64,
        /// Tracked and lost tracks with `1 - IoU` below this are duplicates.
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
        min_box_area: f64,
        /// ... and not `w / h > max_aspect_ratio`.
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

/// The output rule (`src/track/output.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Which tracks.
    pub tracks: OutputTracks,
    /// Write a track only if it was updated at most this many frames ago (Deep SORT: 1,
    /// a track missed in this frame is written with its predicted box).
    pub max_time_since_update: u32,
    /// Which box.
    #[serde(rename = "box")]
    pub box_: OutputBox,
    /// Row order within a frame.
    pub order: OutputOrder,
    /// Number format.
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

/// The built-in variants: (name, TOML text), the files in `configs/`.
pub const BUILT_IN: [(&str, &str); 7] = [
    ("baseline", include_str!("../../../configs/baseline.toml")),
    ("dice", include_str!("../../../configs/dice.toml")),
    ("dice-memory", include_str!("../../../configs/dice-memory.toml")),
    ("strongsort", include_str!("../../../configs/strongsort.toml")),
    ("sort", include_str!("../../../configs/sort.toml")),
    ("ocsort", include_str!("../../../configs/ocsort.toml")),
    ("bytetrack", include_str!("../../../configs/bytetrack.toml")),
];

/// The names of the built-in variants, in [`BUILT_IN`] order.
pub fn built_in_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(name, _)| *name).collect()
}

/// A config together with the exact text it was read from (copied into results folders).
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    /// The parsed config.
    pub config: TrackerConfig,
    /// The TOML text as read.
    pub text: String,
}

impl TrackerConfig {
    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        if text.contains('\0') {
            bail!("invalid tracker config {origin}: binary data (a NUL byte), not a TOML file");
        }
        let config: TrackerConfig = toml::from_str(text).map_err(|e| toml_error(&e, text, origin))?;
        config.validate().map_err(|e| ConfigError(format!("invalid tracker config {origin}: {e}")))?;
        Ok(config)
    }

    /// True when any stage (or the output) uses appearance features; a config without
    /// runs on detections without features.
    pub fn needs_features(&self) -> bool {
        self.stages.iter().any(StageConfig::uses_appearance)
    }

    /// True when the appearance state is float64 (StrongSORT's EMA) rather than Deep SORT's
    /// normalised float32.
    pub fn needs_float64_features(&self) -> bool {
        self.needs_features() && matches!(self.appearance, AppearanceConfig::Ema { .. })
    }

    /// Checks value ranges (see [`RANGES`]) and that the parts fit together.
    pub fn validate(&self) -> Result<()> {
        if self.name.is_empty()
            || self.name.contains(['/', '\\'])
            || self.name.starts_with('.')
            || self.name.chars().any(char::is_control)
            || self.name.len() > MAX_NAME_BYTES
        {
            bail!(
                "name {} must be a plain folder name (no '/', '\\', leading '.', control characters; at most {MAX_NAME_BYTES} bytes)",
                mottrack_core::error::quote_str(&self.name)
            );
        }
        self.check_ranges()?;
        if self.stages.is_empty() {
            bail!("no [[stages]]: a tracker needs at least one association stage");
        }
        let kalman = matches!(
            self.motion,
            MotionConfig::DeepSort {} | MotionConfig::DeepSortNsa {} | MotionConfig::ByteTrack {}
        );
        for (index, stage) in self.stages.iter().enumerate() {
            if stage.uses_appearance() && self.appearance == (AppearanceConfig::None {}) {
                bail!("stage {index} ({}) compares appearance, but appearance.kind is \"none\"", stage.kind());
            }
            if stage.uses_mahalanobis() && !kalman {
                bail!("stage {index} ({}) needs a Mahalanobis gate, which this motion model has not", stage.kind());
            }
            let ocsort = matches!(self.motion, MotionConfig::OcSort { .. });
            match stage {
                StageConfig::SortIou { inertia: OptionalGate(Some(_)), .. } if !ocsort => {
                    bail!("stages.{index}.inertia (sort-iou) needs the observation history of motion.kind = \"ocsort\"")
                }
                StageConfig::Ocr { .. } if !ocsort => {
                    bail!("stage {index} (ocr) needs the last observations of motion.kind = \"ocsort\"")
                }
                StageConfig::Byte { .. } if !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) => {
                    bail!("stage {index} (byte) needs the track states of lifecycle.kind = \"bytetrack\"")
                }
                _ => {}
            }
        }
        if self.stages.iter().filter(|s| matches!(s, StageConfig::Memory { .. })).count() > 1 {
            bail!("at most one memory stage");
        }
        if matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) && self.motion != (MotionConfig::ByteTrack {}) {
            bail!("lifecycle.kind = \"bytetrack\" needs motion.kind = \"bytetrack\"");
        }
        if matches!(self.output.tracks, OutputTracks::Activated { .. })
            && !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
        {
            bail!("output.tracks.activated needs lifecycle.kind = \"bytetrack\"");
        }
        if self.output.box_ == OutputBox::LastObservation && !matches!(self.motion, MotionConfig::OcSort { .. }) {
            bail!("output.box = \"last-observation\" needs motion.kind = \"ocsort\"");
        }
        Ok(())
    }

    /// Checks every value against its range in [`RANGES`].
    fn check_ranges(&self) -> Result<()> {
        let mut checks: Vec<(String, f64)> = Vec::new();
        let mut add = |key: &str, value: f64| checks.push((key.to_string(), value));
        let d = &self.detections;
        add("detections.min_confidence", d.min_confidence);
        add("detections.nms_max_overlap", d.nms_max_overlap);
        add("detections.min_height", d.min_height);
        if let Some(value) = d.score_above.0 {
            add("detections.score_above", value);
        }
        match self.motion {
            MotionConfig::Xysr { ratio_epsilon } => add("motion.ratio_epsilon", ratio_epsilon),
            MotionConfig::OcSort { ratio_epsilon, delta_t } => {
                add("motion.ratio_epsilon", ratio_epsilon);
                add("motion.delta_t", delta_t as f64);
            }
            MotionConfig::DeepSort {} | MotionConfig::DeepSortNsa {} | MotionConfig::ByteTrack {} => {}
        }
        match self.appearance {
            AppearanceConfig::None {} => {}
            AppearanceConfig::Nearest { nn_budget } => add("appearance.nn_budget", nn_budget as f64),
            AppearanceConfig::Ema { alpha } => add("appearance.alpha", alpha),
        }
        for (index, stage) in self.stages.iter().enumerate() {
            let kind = stage.kind();
            let mut add_stage = |key: &str, value: f64| add(&format!("stages.{index}.{key} ({kind})"), value);
            match *stage {
                StageConfig::Cascade { max_cosine_distance, gating_threshold, cascade_depth, .. } => {
                    add_stage("max_cosine_distance", max_cosine_distance);
                    add_stage("gating_threshold", gating_threshold);
                    add_stage("cascade_depth", f64::from(cascade_depth));
                }
                StageConfig::Appearance { max_cosine_distance, gating_threshold, appearance_weight, .. } => {
                    add_stage("max_cosine_distance", max_cosine_distance);
                    add_stage("gating_threshold", gating_threshold);
                    add_stage("appearance_weight", appearance_weight);
                }
                StageConfig::Overlap { max_distance, .. } => add_stage("max_distance", max_distance),
                StageConfig::Memory { max_age, max_distance, max_cosine_distance, gating_threshold, .. } => {
                    add_stage("max_age", f64::from(max_age));
                    add_stage("max_distance", max_distance);
                    if let Some(value) = max_cosine_distance.0 {
                        add_stage("max_cosine_distance", value);
                    }
                    if let Some(value) = gating_threshold.0 {
                        add_stage("gating_threshold", value);
                    }
                }
                StageConfig::SortIou { iou_threshold, inertia } => {
                    add_stage("iou_threshold", iou_threshold);
                    if let Some(value) = inertia.0 {
                        add_stage("inertia", value);
                    }
                }
                StageConfig::Ocr { iou_threshold } => add_stage("iou_threshold", iou_threshold),
                StageConfig::Byte { track_thresh, match_thresh, .. } => {
                    add_stage("track_thresh", track_thresh);
                    add_stage("match_thresh", match_thresh);
                }
            }
        }
        match self.lifecycle {
            LifecycleConfig::DeepSort { max_age, n_init } => {
                add("lifecycle.max_age", f64::from(max_age));
                add("lifecycle.n_init", f64::from(n_init));
            }
            LifecycleConfig::Sort { max_age, min_hits } => {
                add("lifecycle.max_age", f64::from(max_age));
                add("lifecycle.min_hits", f64::from(min_hits));
            }
            LifecycleConfig::ByteTrack { max_time_lost, birth_score, duplicate_distance } => {
                add("lifecycle.max_time_lost", max_time_lost as f64);
                add("lifecycle.birth_score", birth_score);
                add("lifecycle.duplicate_distance", duplicate_distance);
            }
        }
        add("output.max_time_since_update", f64::from(self.output.max_time_since_update));
        if let OutputTracks::Activated { min_box_area, max_aspect_ratio } = self.output.tracks {
            add("output.tracks.activated.min_box_area", min_box_area);
            add("output.tracks.activated.max_aspect_ratio", max_aspect_ratio);
        }
        add("postprocess.interpolate_max_gap", f64::from(self.postprocess.interpolate_max_gap));
        add("postprocess.interpolate_min_track_len", f64::from(self.postprocess.interpolate_min_track_len));
        for (key, value) in checks {
            // "stages.0.max_age (memory)" -> "stages.memory.max_age" in RANGES.
            let generic = match key.strip_prefix("stages.") {
                Some(rest) => {
                    let (_, rest) = rest.split_once('.').unwrap_or(("", rest));
                    let (field, kind) = rest.split_once(" (").unwrap_or((rest, ""));
                    format!("stages.{}.{field}", kind.trim_end_matches(')'))
                }
                None => key.clone(),
            };
            let Some(&KeyRange { range, unit, .. }) = RANGES.iter().find(|r| r.key == generic) else {
                bail!("{key}: no documented range (a bug: add it to RANGES)");
            };
            if !range.contains(value) {
                if unit == "frames" {
                    bail!("{key} = {value} must be from {} to {} frames", range.low, range.high);
                }
                bail!("{key} = {value} is outside {} ({unit})", range.describe());
            }
        }
        Ok(())
    }

    /// The built-in config called `name`.
    pub fn built_in(name: &str) -> Result<LoadedConfig> {
        let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) else {
            bail!(
                "unknown variant {}; built-in variants are {}",
                mottrack_core::error::quote_str(name),
                built_in_names().join(", ")
            );
        };
        let config = Self::from_toml(text, &format!("configs/{name}.toml (built in)"))?;
        Ok(LoadedConfig { config, text: text.to_string() })
    }

    /// Reads a config file (binary data and lines over 1 MiB are refused as they are read,
    /// see [`mottrack_data::mot::text`]).
    pub fn read(path: &Path) -> Result<LoadedConfig> {
        let text = mottrack_data::mot::text::read_string(path, |e| format!("cannot read config: {e}"))?;
        let config = Self::from_toml(&text, &path.display().to_string())?;
        Ok(LoadedConfig { config, text })
    }
}

/// A TOML error as one line: `origin:line:col: message` (the 1-based position of the error's
/// span in `text`), the message cut to its first line and quoting at most a short excerpt.
pub fn toml_error(error: &toml::de::Error, text: &str, origin: &str) -> ConfigError {
    let message = error.message().lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join(" ");
    let message = if message.chars().count() > 200 {
        let head: String = message.chars().take(200).collect();
        format!("{head}...")
    } else {
        message
    };
    match error.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let before = &text.as_bytes()[..start];
            let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
            let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
            let column = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
            ConfigError(format!("{origin}:{line}:{column}: invalid tracker config: {message}"))
        }
        None => ConfigError(format!("{origin}: invalid tracker config: {message}")),
    }
}

/// One step of a resolved parameter path: a table key or an array position.
enum Step {
    Key(String),
    Index(usize),
}

/// Resolves a dotted `path` (see the module doc) against a parsed config document into the
/// steps that reach an existing leaf value. Errors say which segment is missing and what is
/// there instead. Every reader and writer of parameter paths (`--set`, `mottrack tune`) goes
/// through here, so a path means the same everywhere.
fn route(document: &toml::Table, path: &str) -> Result<Vec<Step>> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        bail!("{path:?} is not a parameter path (expected e.g. lifecycle.max_age or stages.overlap.max_distance)");
    }
    let mut steps = Vec::new();
    let mut table = document;
    let mut i = 0;
    while i < parts.len() {
        let part = parts[i];
        let here = parts[..i].join(".");
        let Some(entry) = table.get(part) else {
            let place = if here.is_empty() { "at the top".to_string() } else { format!("in {here}") };
            let keys: Vec<&str> = table.keys().map(String::as_str).collect();
            bail!("unknown key {path}: no {part:?} {place} (keys there: {})", keys.join(", "));
        };
        steps.push(Step::Key(part.to_string()));
        i += 1;
        let value = match entry {
            toml::Value::Array(items) => {
                let Some(selector) = parts.get(i) else {
                    bail!("{path} is an array of tables; name an entry by its kind or 0-based index, then a key");
                };
                i += 1;
                let index = match selector.parse::<usize>() {
                    Ok(index) if index < items.len() => index,
                    Ok(index) => {
                        bail!(
                            "{path}: there is no {part} entry {index} (indices 0 to {})",
                            items.len().saturating_sub(1)
                        )
                    }
                    Err(_) => {
                        let found: Vec<usize> = (0..items.len())
                            .filter(|&k| items[k].get("kind").and_then(|v| v.as_str()) == Some(*selector))
                            .collect();
                        match found[..] {
                            [index] => index,
                            [] => {
                                let kinds: Vec<&str> =
                                    items.iter().filter_map(|item| item.get("kind").and_then(|v| v.as_str())).collect();
                                bail!("{path}: no {part} entry has kind {selector:?} (kinds: {})", kinds.join(", "))
                            }
                            _ => bail!("{path}: several {part} entries have kind {selector:?}; use the index"),
                        }
                    }
                };
                steps.push(Step::Index(index));
                &items[index]
            }
            other => other,
        };
        match value {
            toml::Value::Table(inner) => {
                if i == parts.len() {
                    bail!("{path} is a table; name one of its keys");
                }
                table = inner;
            }
            toml::Value::Array(_) => bail!("{path}: nested lists are not parameters"),
            _ if i == parts.len() => return Ok(steps),
            _ => bail!("unknown key {path}: {} is a value, not a table", parts[..i].join(".")),
        }
    }
    bail!("empty parameter path")
}

/// The parameter at a dotted `path` (see the module doc) of a parsed config document.
pub fn parameter<'a>(document: &'a toml::Table, path: &str) -> Result<&'a toml::Value> {
    let steps = route(document, path)?;
    let mut value: Option<&toml::Value> = None;
    for step in &steps {
        value = Some(match (value, step) {
            (None, Step::Key(key)) => &document[key.as_str()],
            (Some(toml::Value::Table(table)), Step::Key(key)) => &table[key.as_str()],
            (Some(toml::Value::Array(items)), Step::Index(index)) => &items[*index],
            _ => bail!("{path}: inconsistent path"),
        });
    }
    value.ok_or_else(|| ConfigError("empty parameter path".into()))
}

/// Sets the parameter at a dotted `path` (see the module doc) in a parsed config document,
/// e.g. `set_parameter(&mut table, "stages.cascade.max_cosine_distance", 0.3.into())`. The
/// key must already exist (so a typo cannot add a new one); parse the result with
/// `TrackerConfig::deserialize` / [`TrackerConfig::from_toml`] to validate it.
pub fn set_parameter(document: &mut toml::Table, path: &str, value: toml::Value) -> Result<()> {
    let steps = route(document, path)?;
    let (Some(Step::Key(first)), rest) = (steps.first(), &steps[1..]) else { bail!("empty parameter path") };
    let resolved = || ConfigError(format!("{path}: inconsistent path"));
    let mut slot = document.get_mut(first.as_str()).ok_or_else(resolved)?;
    for step in rest {
        slot = match (slot, step) {
            (toml::Value::Table(table), Step::Key(key)) => table.get_mut(key.as_str()).ok_or_else(resolved)?,
            (toml::Value::Array(items), Step::Index(index)) => items.get_mut(*index).ok_or_else(resolved)?,
            _ => bail!("{path}: inconsistent path"),
        };
    }
    *slot = value;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(name: &str) -> TrackerConfig {
        TrackerConfig::built_in(name).unwrap().config
    }

    #[test]
    fn built_in_configs_parse_and_carry_the_spec_values() {
        let baseline = config("baseline");
        assert_eq!(baseline.detections.min_confidence, 0.3);
        assert_eq!(baseline.detections.nms_max_overlap, 1.0);
        assert_eq!(baseline.motion, MotionConfig::DeepSort {});
        assert_eq!(baseline.appearance, AppearanceConfig::Nearest { nn_budget: 100 });
        assert_eq!(
            baseline.stages,
            vec![
                StageConfig::Cascade {
                    max_cosine_distance: 0.2,
                    gating_threshold: 9.4877,
                    cascade_depth: 30,
                    solver: SolverKind::Scipy
                },
                StageConfig::Overlap { metric: OverlapMetric::Iou, max_distance: 0.7, solver: SolverKind::Scipy },
            ]
        );
        assert_eq!(baseline.lifecycle, LifecycleConfig::DeepSort { max_age: 30, n_init: 3 });
        assert_eq!(
            baseline.output,
            OutputConfig {
                tracks: OutputTracks::Confirmed,
                max_time_since_update: 1,
                box_: OutputBox::Kalman,
                order: OutputOrder::Tracks,
                format: OutputFormat::Fixed2
            }
        );
        assert_eq!(baseline.detections.order, DetectionOrder::Confidence);
        assert!(baseline.needs_features() && !baseline.needs_float64_features());
        let sort = config("sort");
        assert_eq!(sort.motion, MotionConfig::Xysr { ratio_epsilon: 0.0 });
        assert_eq!(sort.stages, vec![StageConfig::SortIou { iou_threshold: 0.3, inertia: OptionalGate(None) }]);
        assert_eq!(sort.lifecycle, LifecycleConfig::Sort { max_age: 1, min_hits: 3 });
        assert_eq!((sort.detections.order, sort.detections.skip_empty_frames), (DetectionOrder::File, false));
        assert_eq!(sort.detections.min_confidence, f64::NEG_INFINITY);
        assert_eq!(sort.output.order, OutputOrder::Reversed);
        assert!(!sort.needs_features());
        let oc = config("ocsort");
        assert_eq!(oc.motion, MotionConfig::OcSort { ratio_epsilon: 1e-6, delta_t: 3 });
        assert_eq!(
            oc.stages,
            vec![
                StageConfig::SortIou { iou_threshold: 0.3, inertia: OptionalGate(Some(0.2)) },
                StageConfig::Ocr { iou_threshold: 0.3 }
            ]
        );
        assert_eq!(oc.lifecycle, LifecycleConfig::Sort { max_age: 30, min_hits: 3 });
        assert_eq!((oc.detections.score_above, oc.detections.skip_empty_frames), (OptionalGate(Some(0.6)), true));
        assert_eq!(oc.output.box_, OutputBox::LastObservation);
        let dice = config("dice");
        assert_eq!(
            dice.stages[1],
            StageConfig::Overlap { metric: OverlapMetric::Dice, max_distance: 0.7, solver: SolverKind::Scipy }
        );
        assert_eq!(dice.stages.len(), 2);
        let memory = config("dice-memory");
        assert_eq!(
            memory.stages[2],
            StageConfig::Memory {
                max_age: 60,
                metric: OverlapMetric::Dice,
                max_distance: 0.7,
                max_cosine_distance: OptionalGate(None),
                gating_threshold: OptionalGate(None),
                solver: SolverKind::Scipy
            }
        );
        for (name, _) in BUILT_IN {
            assert_eq!(config(name).name, name);
        }
    }

    #[test]
    fn missing_and_unknown_keys_are_errors() {
        let text: String =
            BUILT_IN[0].1.lines().filter(|l| !l.starts_with("n_init")).map(|l| format!("{l}\n")).collect();
        let error = format!("{:#}", TrackerConfig::from_toml(&text, "x.toml").unwrap_err());
        assert!(error.contains("n_init"), "{error}");
        let text = format!("extra = 1\n{}", BUILT_IN[0].1);
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
        // An unknown key in a stage, or a key of another stage kind, is an error.
        let text = BUILT_IN[0].1.replace("metric = \"iou\"", "metric = \"iou\"\nmax_age = 60");
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
        let text = BUILT_IN[2].1.replace("max_cosine_distance = \"off\"", "max_cosine_distance = 0.3 ");
        let config = TrackerConfig::from_toml(&text, "x.toml").unwrap();
        assert!(
            matches!(config.stages[2], StageConfig::Memory { max_cosine_distance: OptionalGate(Some(v)), .. } if v == 0.3)
        );
        let text = BUILT_IN[2].1.replace("max_cosine_distance = \"off\"", "max_cosine_distance = \"of\"");
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
        let text = BUILT_IN[0].1.replace("kind = \"overlap\"", "kind = \"overlapp\"");
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
    }

    #[test]
    fn sort_family_parts_need_the_ocsort_motion_model() {
        let sort = BUILT_IN.iter().find(|(n, _)| *n == "sort").unwrap().1;
        let vdc = sort.replace("inertia = \"off\"", "inertia = 0.2");
        let error = format!("{:#}", TrackerConfig::from_toml(&vdc, "x.toml").unwrap_err());
        assert!(error.contains("inertia") && error.contains("ocsort"), "{error}");
        let last = sort.replace("box = \"kalman\"", "box = \"last-observation\"");
        assert!(TrackerConfig::from_toml(&last, "x.toml").is_err());
        let oc = BUILT_IN.iter().find(|(n, _)| *n == "ocsort").unwrap().1;
        let plain = oc.replace("kind = \"ocsort\"", "kind = \"xysr\"").replace("delta_t = 3", "");
        let error = format!("{:#}", TrackerConfig::from_toml(&plain, "x.toml").unwrap_err());
        assert!(error.contains("ocsort"), "{error}");
        let nan = sort.replace("min_confidence = -inf", "min_confidence = nan");
        assert!(TrackerConfig::from_toml(&nan, "x.toml").is_err());
    }

    #[test]
    fn parts_must_fit_together() {
        let text: String = BUILT_IN[0]
            .1
            .replace("kind = \"nearest\"", "kind = \"none\"")
            .lines()
            .filter(|l| !l.starts_with("nn_budget"))
            .map(|l| format!("{l}\n"))
            .collect();
        let error = format!("{:#}", TrackerConfig::from_toml(&text, "x.toml").unwrap_err());
        assert!(error.contains("compares appearance"), "{error}");
    }

    #[test]
    fn parameters_are_addressed_by_dotted_paths() {
        let mut table: toml::Table = toml::from_str(BUILT_IN[2].1).unwrap();
        set_parameter(&mut table, "lifecycle.max_age", 20.into()).unwrap();
        set_parameter(&mut table, "stages.cascade.max_cosine_distance", 0.3.into()).unwrap();
        set_parameter(&mut table, "stages.1.max_distance", 0.6.into()).unwrap();
        set_parameter(&mut table, "stages.memory.max_age", 90.into()).unwrap();
        assert!(set_parameter(&mut table, "lifecycle.max_agee", 1.into()).is_err());
        assert!(set_parameter(&mut table, "stages.7.max_distance", 1.into()).is_err());
        assert!(set_parameter(&mut table, "stages.nothing.max_distance", 1.into()).is_err());
        let config = TrackerConfig::from_toml(&toml::to_string(&table).unwrap(), "x").unwrap();
        assert_eq!(config.lifecycle, LifecycleConfig::DeepSort { max_age: 20, n_init: 3 });
        assert!(matches!(config.stages[0], StageConfig::Cascade { max_cosine_distance: 0.3, .. }));
        assert!(matches!(config.stages[1], StageConfig::Overlap { max_distance: 0.6, .. }));
        assert!(matches!(config.stages[2], StageConfig::Memory { max_age: 90, .. }));
    }
}

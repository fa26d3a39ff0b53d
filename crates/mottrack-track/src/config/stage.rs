//! The config schema of the association stages (`[[stages]]`) and of a gate that can be
//! switched off ([`OptionalGate`]), split from `schema.rs`.

use super::units::{
    AppearanceCost, CosineDistance, Frames, FramesFromOne, HalfCosineDistance, Inertia, Iou, IouDistance, Mahalanobis,
    MatchCost, OverlapDistance, Score, Weight,
};
use serde::{Deserialize, Serialize};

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

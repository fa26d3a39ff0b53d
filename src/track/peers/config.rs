//! Configs of the peer trackers (SORT, OC-SORT, ByteTrack): every parameter of the
//! reference, including the constants fixed in its code, is a key.

use serde::{Deserialize, Serialize};

/// Which box a SORT-family track writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputBox {
    /// The Kalman posterior (SORT).
    Filter,
    /// The last matched detection, or the Kalman box while the last observation is
    /// OC-SORT's placeholder (its `sum() < 0`).
    LastObservation,
}

/// OC-SORT's velocity-direction consistency term of the first association.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityDirectionConfig {
    /// Ages back to the observation the direction is measured from.
    pub delta_t: u64,
    /// Weight of the angle term (`vdc_weight`).
    pub inertia: f64,
}

/// SORT and OC-SORT.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SortFamilyConfig {
    /// Keep detections with `score > min_score` (OC-SORT's det_thresh); absent: all.
    #[serde(default)]
    pub min_score: Option<f64>,
    /// IoU threshold of the association (and of OCR).
    pub iou_threshold: f64,
    /// A track is deleted when `time_since_update > max_age`.
    pub max_age: u32,
    /// Output once `hit_streak >= min_hits`, or in the first `min_hits` update calls.
    pub min_hits: u32,
    /// `r = w / (h + ratio_epsilon)` in the measurement (SORT 0, OC-SORT 1e-6).
    pub ratio_epsilon: f64,
    /// The VDC term; absent: plain IoU (SORT).
    #[serde(default)]
    pub velocity_direction: Option<VelocityDirectionConfig>,
    /// OCR: second round against the tracks' last observations.
    pub observation_recovery: bool,
    /// ORU: re-update the filter along a virtual path after a gap.
    pub observation_centric_update: bool,
    /// Which box is written.
    pub output_box: OutputBox,
}

/// ByteTrack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ByteTrackConfig {
    /// High-score detections: `score > track_thresh`.
    pub track_thresh: f64,
    /// Low-score detections: `low_thresh < score < track_thresh`.
    pub low_thresh: f64,
    /// New tracks need `score >= track_thresh + birth_margin`.
    pub birth_margin: f64,
    /// Cost limit of the first association (fused `1 - IoU * score`).
    pub match_thresh: f64,
    /// Cost limit of the low-score association (`1 - IoU`).
    pub second_match_thresh: f64,
    /// Cost limit of the unconfirmed-track association (fused).
    pub unconfirmed_match_thresh: f64,
    /// Fuse the detection score into the IoU distance (ByteTrack's `not mot20`).
    pub fuse_score: bool,
    /// Frames a lost track is kept, at 30 fps.
    pub track_buffer: f64,
    /// The frame rate given to the tracker: `max_time_lost = int(frame_rate / 30 * track_buffer)`.
    pub frame_rate: f64,
    /// Tracked and lost tracks closer than this IoU distance are duplicates.
    pub duplicate_distance: f64,
    /// Rows are written for boxes with `w h > min_box_area` ...
    pub min_box_area: f64,
    /// ... and not `w / h > max_aspect_ratio`.
    pub max_aspect_ratio: f64,
}

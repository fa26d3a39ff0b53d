//! Configs of the peer trackers (SORT, OC-SORT, ByteTrack): every parameter of the
//! reference, including the constants fixed in its code, is a key.

use serde::{Deserialize, Serialize};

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

//! The output rule (the config's `[output]` table): which tracks are written in a frame and
//! with which box.

use crate::config::{OutputBox, OutputConfig, OutputOrder, OutputTracks};
use crate::corners::corners_tlwh;
use crate::track::{ByteStatus, Track};
use mottrack_core::geometry::Tlwh;

/// One output row: a track's box in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBox {
    pub id: u64,
    /// The box written.
    pub tlwh: Tlwh,
    /// The detection (index into the step's detections) that updated or started the track
    /// in this step, if any.
    pub detection: Option<usize>,
}

/// The rows of one frame, in track-list order (or reversed).
pub fn frame_rows(config: &OutputConfig, tracks: &[Track]) -> Vec<TrackBox> {
    // `vertical = w / h > max_aspect_ratio` (a NaN ratio is not vertical).
    let passes = |b: &Tlwh, min_box_area: f64, max_aspect_ratio: f64| {
        let vertical = b.w / b.h > max_aspect_ratio;
        b.w * b.h > min_box_area && !vertical
    };
    let written = |t: &&Track| {
        (match config.tracks {
            OutputTracks::Confirmed => t.is_confirmed(),
            OutputTracks::Activated { min_box_area, max_aspect_ratio } => {
                t.byte.status == ByteStatus::Tracked
                    && t.byte.activated
                    && passes(&t.tlwh(), min_box_area, max_aspect_ratio)
            }
            OutputTracks::Tracked { min_box_area, max_aspect_ratio } => {
                t.byte.status == ByteStatus::Tracked && passes(&t.tlwh(), min_box_area, max_aspect_ratio)
            }
            OutputTracks::ConfirmedFiltered { min_box_area, max_aspect_ratio } => {
                t.is_confirmed() && passes(&written_box(config, t), min_box_area, max_aspect_ratio)
            }
        }) && t.time_since_update <= config.max_time_since_update
    };
    let row = |t: &Track| TrackBox { id: t.id, detection: t.detection, tlwh: written_box(config, t) };
    match config.order {
        OutputOrder::Tracks => tracks.iter().filter(written).map(row).collect(),
        OutputOrder::Reversed => tracks.iter().rev().filter(written).map(row).collect(),
    }
}

/// The box written for a track.
fn written_box(config: &OutputConfig, t: &Track) -> Tlwh {
    match config.box_ {
        OutputBox::Kalman => t.tlwh(),
        OutputBox::LastObservation => t
            .motion
            .observations()
            .and_then(|r| r.last_observation_box())
            .map_or_else(|| t.tlwh(), |c| corners_tlwh(&c)),
    }
}

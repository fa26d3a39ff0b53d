//! The output rule (the config's `[output]` table): which tracks are written in a frame and
//! with which box.

use crate::geometry::Tlwh;
use crate::track::config::{OutputBox, OutputConfig, OutputFormat, OutputTracks};
use crate::track::sequence::{ResultRow, format_rows};
use crate::track::track::Track;

/// One output row: a track's box in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBox {
    /// Track identity.
    pub id: u64,
    /// The box written.
    pub tlwh: Tlwh,
}

/// The rows of one frame, in track-list order.
pub fn frame_rows(config: &OutputConfig, tracks: &[Track]) -> Vec<TrackBox> {
    tracks
        .iter()
        .filter(|t| match config.tracks {
            OutputTracks::Confirmed => t.is_confirmed(),
        })
        .filter(|t| t.time_since_update <= config.max_time_since_update)
        .map(|t| TrackBox {
            id: t.id,
            tlwh: match config.box_ {
                OutputBox::Kalman => t.tlwh(),
            },
        })
        .collect()
}

/// A sequence's result file text in the config's number format.
pub fn format_output(rows: &[ResultRow], format: OutputFormat) -> String {
    match format {
        OutputFormat::Fixed2 => format_rows(rows),
    }
}

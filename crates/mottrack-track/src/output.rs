//! The output rule (the config's `[output]` table): which tracks are written in a frame and
//! with which box.

use mottrack_core::geometry::Tlwh;
use crate::postprocess::interpolate::{Interpolation, format_output_rows, interpolate};
use crate::config::{OutputBox, OutputConfig, OutputFormat, OutputOrder, OutputTracks, TrackerConfig};
use crate::motion::corners_tlwh;
use crate::sequence::{ResultRow, format_rows, push_fixed2};
use crate::track::{ByteStatus, Track};

/// One output row: a track's box in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBox {
    /// Track identity.
    pub id: u64,
    /// The box written.
    pub tlwh: Tlwh,
}

/// The rows of one frame, in track-list order (or reversed).
pub fn frame_rows(config: &OutputConfig, tracks: &[Track]) -> Vec<TrackBox> {
    let written = |t: &&Track| {
        (match config.tracks {
            OutputTracks::Confirmed => t.is_confirmed(),
            OutputTracks::Activated { min_box_area, max_aspect_ratio } => {
                let b = t.tlwh();
                // `vertical = w / h > max_aspect_ratio` (a NaN ratio is not vertical).
                let vertical = b.w / b.h > max_aspect_ratio;
                t.byte.status == ByteStatus::Tracked && t.byte.activated && b.w * b.h > min_box_area && !vertical
            }
        }) && t.time_since_update <= config.max_time_since_update
    };
    let row = |t: &Track| TrackBox {
        id: t.id,
        tlwh: match config.box_ {
            OutputBox::Kalman => t.tlwh(),
            OutputBox::LastObservation => match t.motion.observations() {
                Some(record) => corners_tlwh(&record.last_observation_box()),
                None => t.tlwh(),
            },
        },
    };
    match config.order {
        OutputOrder::Tracks => tracks.iter().filter(written).map(row).collect(),
        OutputOrder::Reversed => tracks.iter().rev().filter(written).map(row).collect(),
    }
}

/// A sequence's result file text in the config's number format.
pub fn format_output(rows: &[ResultRow], format: OutputFormat) -> String {
    match format {
        OutputFormat::Fixed2 => format_rows(rows),
    }
}

/// The box as the `%.2f` writer prints it, read back.
fn as_written(tlwh: Tlwh) -> Tlwh {
    let mut text = String::with_capacity(16);
    let mut value = |v: f64| {
        text.clear();
        push_fixed2(&mut text, v);
        text.parse::<f64>().unwrap_or(v)
    };
    Tlwh::new(value(tlwh.x), value(tlwh.y), value(tlwh.w), value(tlwh.h))
}

/// A sequence's result file text as `config` writes it: the `[postprocess]` stage (linear
/// gap interpolation, when `interpolate_max_gap > 0`) applied to `rows`, then formatted.
/// Original rows keep the `[output]` format; interpolated rows carry every digit of their
/// float64 values (see [`format_output_rows`]). Returns the text and the number of rows.
/// `mottrack run` and `mottrack tune` both write through here, so both score the same rows.
pub fn result_text(rows: &[ResultRow], config: &TrackerConfig) -> (String, usize) {
    let post = config.postprocess;
    if post.interpolate_max_gap == 0 {
        return (format_output(rows, config.output.format), rows.len());
    }
    let params =
        Interpolation { max_gap: post.interpolate_max_gap, min_track_len: post.interpolate_min_track_len as usize };
    // dti reads the written file: interpolate between the boxes as written (`%.2f`), so
    // the new rows are exactly dti's on `mottrack run`'s un-interpolated output.
    let written: Vec<ResultRow> = rows.iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..*r }).collect();
    let out = interpolate(&written, params);
    (format_output_rows(&out), out.len())
}

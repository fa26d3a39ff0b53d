//! What is done to a finished sequence's result rows before they are written (the config's
//! `[postprocess]` table) and the result file text: linear gap interpolation, equal to
//! ByteTrack's `dti` (also used by OC-SORT), and a writer that keeps interpolated boxes at
//! full precision.

mod interpolate;

pub use interpolate::{Interpolation, OutputRow, format_output_rows, interpolate};

use crate::config::{OutputFormat, TrackerConfig};
use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::rows::{ResultRow, format_rows, push_fixed2};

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

//! What is done to a finished sequence's result rows before they are written (the config's
//! `[postprocess]` table) and the result file text: linear gap interpolation, equal to
//! ByteTrack's `dti` (also used by OC-SORT), and a writer that keeps interpolated boxes at
//! full precision.

mod gsi;
mod interpolate;

pub use gsi::{Gsi, smooth};
pub use interpolate::{Interpolation, OutputRow, format_output_rows, interpolate};

use crate::config::{OutputFormat, Smoothing, TrackerConfig};
use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::rows::{ResultRow, fixed2_value, format_rows};

/// A sequence's result file text in the config's number format.
pub fn format_output(rows: &[ResultRow], format: OutputFormat) -> String {
    match format {
        OutputFormat::Fixed2 => format_rows(rows),
    }
}

/// The box as the `%.2f` writer prints it, read back.
fn as_written(tlwh: Tlwh) -> Tlwh {
    Tlwh::new(fixed2_value(tlwh.x), fixed2_value(tlwh.y), fixed2_value(tlwh.w), fixed2_value(tlwh.h))
}

/// The `[postprocess]` stage applied to `rows` as `mottrack run` writes them, or `None` when
/// both steps are off. dti reads the written file, so it interpolates between the boxes as
/// written (`%.2f`): the new rows are exactly dti's on `mottrack run`'s un-interpolated output.
fn interpolated(rows: &[ResultRow], config: &TrackerConfig) -> Option<Vec<OutputRow>> {
    if !config.postprocess.needs_all_rows() {
        return None;
    }
    let written: Vec<ResultRow> = rows.iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..*r }).collect();
    postprocess_written(&written, config)
}

/// The `[postprocess]` stage (linear gap interpolation, when `interpolate_max_gap > 0`,
/// then GSI smoothing, when `smoothing = "gsi"`) applied to the rows of a result file as a
/// reader gets them back (file order, every number the double its text parses to), or
/// `None` when both steps are off.
fn postprocess_written(written: &[ResultRow], config: &TrackerConfig) -> Option<Vec<OutputRow>> {
    let post = config.postprocess;
    if !post.needs_all_rows() {
        return None;
    }
    let params =
        Interpolation { max_gap: post.interpolate_max_gap, min_track_len: post.interpolate_min_track_len as usize };
    let out = interpolate(written, params);
    if post.smoothing == Smoothing::Off {
        return Some(out);
    }
    // GSI reads the file written so far (every value as written: the interpolated rows'
    // shortest decimals read back exactly); its rows carry every digit, in frame order.
    let input: Vec<ResultRow> = out.iter().map(|r| r.row).collect();
    let mut smoothed = smooth(&input, Gsi { interval: post.gsi_interval, tau: post.gsi_tau });
    smoothed.sort_by_key(|r| (r.frame, r.id));
    Some(smoothed.into_iter().map(|row| OutputRow { row, interpolated: true }).collect())
}

/// The `[postprocess]` stage applied to the rows of a result file already written (by
/// `mottrack run` or another tool, as a reader gets them back, in file order), and the
/// result file text it gives with the number of rows; `None` when both steps are off. On the
/// rows of a file `mottrack run` wrote without post-processing this is, byte for byte, the
/// text [`result_text`] gives for the same tracker with it: kept rows are written with two
/// decimals, new and smoothed rows with every digit (see [`format_output_rows`]).
pub fn postprocess_text(rows: &[ResultRow], config: &TrackerConfig) -> Option<(String, usize)> {
    postprocess_written(rows, config).map(|out| (format_output_rows(&out), out.len()))
}

/// A sequence's result file text as `config` writes it: the `[postprocess]` stage applied
/// to `rows`, then formatted. Original rows keep the `[output]` format; interpolated rows
/// carry every digit of their float64 values (see [`format_output_rows`]). Returns the text
/// and the number of rows. `mottrack run` writes through here; [`result_rows`] gives the
/// same rows without the text.
pub fn result_text(rows: &[ResultRow], config: &TrackerConfig) -> (String, usize) {
    match interpolated(rows, config) {
        None => (format_output(rows, config.output.format), rows.len()),
        Some(out) => (format_output_rows(&out), out.len()),
    }
}

/// The rows of [`result_text`]'s file as a reader gets them back, in file order, without
/// formatting them: every number is the double its text parses to (`%.2f` boxes rounded
/// as written; interpolated boxes keep every digit). `mottrack tune` scores these.
pub fn result_rows(rows: &[ResultRow], config: &TrackerConfig) -> Vec<ResultRow> {
    match interpolated(rows, config) {
        None => match config.output.format {
            OutputFormat::Fixed2 => rows.iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..*r }).collect(),
        },
        Some(out) => out.into_iter().map(|r| r.row).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::VariantConfig;

    /// `result_rows` equals the text of `result_text` parsed back, bit for bit, with and
    /// without interpolation, on boxes near two-decimal ties.
    #[test]
    fn result_rows_are_the_text_read_back() {
        let mut rows = Vec::new();
        for id in 1..4_u64 {
            for frame in (1..40_u32).filter(|f| f % (id as u32 + 1) != 0 || *f < 3) {
                let v = f64::from(frame) * 1.005 + id as f64 * 0.125 - 0.0049999;
                rows.push(ResultRow { frame, id, tlwh: Tlwh::new(v, -v / 3.0, 10.0 + v / 7.0, 2.675 * v) });
            }
        }
        rows.sort_by_key(|r| (r.frame, r.id));
        for gap in [0, 5] {
            let mut config = VariantConfig::built_in("bytetrack").unwrap().config;
            config.postprocess.interpolate_max_gap = gap;
            config.postprocess.interpolate_min_track_len = 2;
            let (text, count) = result_text(&rows, &config);
            let back = result_rows(&rows, &config);
            assert_eq!(count, back.len());
            assert!(gap == 0 || count > rows.len(), "interpolation added rows");
            for (line, row) in text.lines().zip(&back) {
                let fields: Vec<&str> = line.split(',').collect();
                assert_eq!(fields[0].parse::<u32>().unwrap(), row.frame);
                assert_eq!(fields[1].parse::<u64>().unwrap(), row.id);
                let b = row.tlwh;
                for (field, value) in fields[2..6].iter().zip([b.x, b.y, b.w, b.h]) {
                    assert_eq!(field.parse::<f64>().unwrap().to_bits(), value.to_bits(), "{line}");
                }
            }
        }
    }

    /// Applying the stage to a written result file read back gives the text `run` writes
    /// with the stage on, byte for byte (dti, GSI, both).
    #[test]
    fn the_stage_on_a_written_file_equals_the_stage_in_the_run() {
        let mut rows = Vec::new();
        for id in 1..5_u64 {
            for frame in (1..60_u32).filter(|f| f % (id as u32 + 2) != 0 || *f < 4) {
                let v = f64::from(frame) * 1.005 + id as f64 * 7.125 - 0.0049999;
                rows.push(ResultRow { frame, id, tlwh: Tlwh::new(v, -v / 3.0, 10.0 + v / 7.0, 2.675 * v) });
            }
        }
        rows.sort_by_key(|r| (r.frame, r.id));
        let plain = VariantConfig::built_in("strongsort").unwrap().config;
        let file = format_output(&rows, plain.output.format);
        let read_back: Vec<ResultRow> = file
            .lines()
            .map(|line| {
                let f: Vec<&str> = line.split(',').collect();
                let v = |k: usize| f[k].parse::<f64>().unwrap();
                ResultRow {
                    frame: f[0].parse().unwrap(),
                    id: f[1].parse().unwrap(),
                    tlwh: Tlwh::new(v(2), v(3), v(4), v(5)),
                }
            })
            .collect();
        assert!(postprocess_text(&read_back, &plain).is_none(), "no step, no text");
        for (gap, smoothing) in [(5, Smoothing::Off), (0, Smoothing::Gsi), (18, Smoothing::Gsi)] {
            let mut config = plain.clone();
            config.postprocess.interpolate_max_gap = gap;
            config.postprocess.interpolate_min_track_len = 2;
            config.postprocess.smoothing = smoothing;
            let (text, count) = postprocess_text(&read_back, &config).unwrap();
            assert_eq!((text, count), result_text(&rows, &config), "gap {gap}, {smoothing:?}");
            assert!(count > rows.len() || smoothing == Smoothing::Gsi);
        }
    }
}

//! What is done to a finished sequence's result rows before they are written (the config's
//! `[postprocess]` table) and the result file text: linear gap interpolation, equal to
//! ByteTrack's `dti` (also used by OC-SORT), GSI smoothing, and a writer that keeps the
//! boxes of the linear interpolation alone at full precision, as `dti` prints them.

mod gsi;
mod interpolate;

pub use gsi::{Gsi, smooth};
pub use interpolate::{Interpolation, OutputRow, format_output_rows, interpolate};

use gsi::{counting_sorted, smooth_into, sorted_order};
use interpolate::{interpolate_by_id, push_output_row};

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

/// The rows of a sequence's result file after the `[postprocess]` stage, in file order
/// ([`postprocess_rows`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PostprocessedRows(Rows);

#[derive(Debug, Clone, PartialEq)]
enum Rows {
    /// Linear interpolation only: kept rows (`%.2f`) and new ones (every digit).
    Interpolated(Vec<OutputRow>),
    /// GSI's: every row smoothed, its box printed with two decimals as `GSI.py` prints it
    /// (`np.savetxt` with `%.2f`).
    Smoothed(Vec<ResultRow>),
}

impl PostprocessedRows {
    /// The number of rows.
    pub fn len(&self) -> usize {
        match &self.0 {
            Rows::Interpolated(rows) => rows.len(),
            Rows::Smoothed(rows) => rows.len(),
        }
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The result file's text, in pieces of at least `chunk` bytes (the last one shorter),
    /// each given to `write` in order; nothing for no rows. The same bytes as [`Self::text`].
    pub fn write_text<E>(&self, chunk: usize, write: impl FnMut(&str) -> Result<(), E>) -> Result<(), E> {
        match &self.0 {
            Rows::Interpolated(rows) => write_chunks(rows.iter().map(|r| (&r.row, r.interpolated)), chunk, write),
            Rows::Smoothed(rows) => write_chunks(rows.iter().map(|r| (r, false)), chunk, write),
        }
    }

    /// The result file's text: kept and smoothed rows with two decimals, new rows of the
    /// linear interpolation alone with every digit (see [`format_output_rows`]).
    pub fn text(&self) -> String {
        match &self.0 {
            Rows::Interpolated(rows) => format_output_rows(rows),
            Rows::Smoothed(rows) => format_rows(rows),
        }
    }

    /// The rows as a reader of the text gets them back (every number the double its text
    /// parses to).
    fn into_rows(self) -> Vec<ResultRow> {
        match self.0 {
            Rows::Interpolated(rows) => rows.into_iter().map(|r| r.row).collect(),
            Rows::Smoothed(rows) => rows.into_iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..r }).collect(),
        }
    }
}

/// [`PostprocessedRows::write_text`] of `rows` (each with whether it has every digit).
fn write_chunks<'a, E>(
    rows: impl Iterator<Item = (&'a ResultRow, bool)>,
    chunk: usize,
    mut write: impl FnMut(&str) -> Result<(), E>,
) -> Result<(), E> {
    let mut text = String::with_capacity(chunk + 512);
    for (row, full) in rows {
        push_output_row(&mut text, row, full);
        if text.len() >= chunk {
            write(&text)?;
            text.clear();
        }
    }
    if !text.is_empty() {
        write(&text)?;
    }
    Ok(())
}

/// The `[postprocess]` stage applied to `rows` as `mottrack run` writes them, or `None` when
/// both steps are off. dti reads the written file, so it interpolates between the boxes as
/// written (`%.2f`): the new rows are exactly dti's on `mottrack run`'s un-interpolated output.
fn interpolated(rows: &[ResultRow], config: &TrackerConfig) -> Option<PostprocessedRows> {
    if !config.postprocess.needs_all_rows() {
        return None;
    }
    let written: Vec<ResultRow> = rows.iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..*r }).collect();
    postprocess_rows(&written, config)
}

/// The `[postprocess]` stage (linear gap interpolation, when `interpolate_max_gap > 0`,
/// then GSI smoothing, when `smoothing = "gsi"`) applied to the rows of a result file as a
/// reader gets them back (by `mottrack run` or another tool, in file order, every number the
/// double its text parses to), or `None` when both steps are off. On the rows of a file
/// `mottrack run` wrote without post-processing, its text is, byte for byte, the text
/// [`result_text`] gives for the same tracker with it: kept rows are written with two
/// decimals, and so are smoothed rows; new rows of the linear interpolation alone carry every
/// digit (see [`format_output_rows`]).
pub fn postprocess_rows(written: &[ResultRow], config: &TrackerConfig) -> Option<PostprocessedRows> {
    let post = config.postprocess;
    if !post.needs_all_rows() {
        return None;
    }
    let params =
        Interpolation { max_gap: post.interpolate_max_gap, min_track_len: post.interpolate_min_track_len as usize };
    if post.smoothing == Smoothing::Off {
        return Some(PostprocessedRows(Rows::Interpolated(interpolate(written, params))));
    }
    // GSI reads the file written so far (every value as written: the interpolated rows'
    // shortest decimals read back exactly) and orders each id's rows by frame, keeping the
    // order of a frame's rows: dti's rows by id give it the same order as the file would.
    let gsi = Gsi { interval: post.gsi_interval, tau: post.gsi_tau };
    let mut smoothed = Vec::new();
    let by_frame = if params.max_gap == 0 {
        smooth_into(written, gsi, true, &mut smoothed)
    } else {
        let mut input = Vec::with_capacity(written.len() + written.len() / 8);
        interpolate_by_id(written, params, |row, _| input.push(row));
        smooth_into(&input, gsi, true, &mut smoothed)
    };
    if by_frame {
        return Some(PostprocessedRows(Rows::Smoothed(smoothed)));
    }
    // Its rows in frame order (ids ascending; ties in GSI's order):
    // sorted by frame, stably, as GSI's rows are by id already.
    let rows = counting_sorted(smoothed.iter().copied(), |r| u64::from(r.frame)).unwrap_or_else(|| {
        // (frame, id) packed as (frame << 32 | id >> 32, id as u32): the same order.
        let order = sorted_order(smoothed.len(), |i| {
            let (frame, id) = (u64::from(smoothed[i].frame), smoothed[i].id);
            (frame << 32 | id >> 32, id as u32)
        });
        order.into_iter().map(|i| smoothed[i]).collect()
    });
    Some(PostprocessedRows(Rows::Smoothed(rows)))
}

/// [`postprocess_rows`] and its result file text with the number of rows.
#[cfg(test)]
fn postprocess_text(rows: &[ResultRow], config: &TrackerConfig) -> Option<(String, usize)> {
    postprocess_rows(rows, config).map(|out| (out.text(), out.len()))
}

/// A sequence's result file text as `config` writes it: the `[postprocess]` stage applied
/// to `rows`, then formatted. Original rows keep the `[output]` format, smoothed rows are
/// printed with two decimals, and rows the linear interpolation alone adds carry every
/// digit of their float64 values (see [`format_output_rows`]). Returns the text
/// and the number of rows. `mottrack run` writes through here; [`result_rows`] gives the
/// same rows without the text.
pub fn result_text(rows: &[ResultRow], config: &TrackerConfig) -> (String, usize) {
    match interpolated(rows, config) {
        None => (format_output(rows, config.output.format), rows.len()),
        Some(out) => (out.text(), out.len()),
    }
}

/// The rows of [`result_text`]'s file as a reader gets them back, in file order, without
/// formatting them: every number is the double its text parses to (`%.2f` boxes rounded
/// as written, smoothed ones too; boxes the linear interpolation alone adds keep every
/// digit). `mottrack tune` scores these.
pub fn result_rows(rows: &[ResultRow], config: &TrackerConfig) -> Vec<ResultRow> {
    match interpolated(rows, config) {
        None => match config.output.format {
            OutputFormat::Fixed2 => rows.iter().map(|r| ResultRow { tlwh: as_written(r.tlwh), ..*r }).collect(),
        },
        Some(out) => out.into_rows(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::VariantConfig;

    /// `result_rows` equals the text of `result_text` parsed back, bit for bit, with and
    /// without interpolation and GSI, on boxes near two-decimal ties; GSI's boxes have two
    /// decimals.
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
        for (gap, smoothing) in [(0, Smoothing::Off), (5, Smoothing::Off), (0, Smoothing::Gsi), (5, Smoothing::Gsi)] {
            let mut config = VariantConfig::built_in("bytetrack").unwrap().config;
            config.postprocess.interpolate_max_gap = gap;
            config.postprocess.interpolate_min_track_len = 2;
            config.postprocess.smoothing = smoothing;
            let (text, count) = result_text(&rows, &config);
            let back = result_rows(&rows, &config);
            assert_eq!((count, text.lines().count()), (back.len(), back.len()));
            assert!(gap == 0 || count > rows.len(), "interpolation added rows");
            for (line, row) in text.lines().zip(&back) {
                let fields: Vec<&str> = line.split(',').collect();
                if smoothing == Smoothing::Gsi {
                    assert!(fields[2..6].iter().all(|f| f.split('.').nth(1).is_some_and(|d| d.len() == 2)), "{line}");
                }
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
            let out = postprocess_rows(&read_back, &config).unwrap();
            for chunk in [1, 100, 1 << 16] {
                let mut pieces = Vec::new();
                out.write_text(chunk, |piece| {
                    pieces.push(piece.to_string());
                    Ok::<(), ()>(())
                })
                .unwrap();
                assert!(pieces.iter().rev().skip(1).all(|p| p.len() >= chunk), "pieces of at least {chunk} bytes");
                assert_eq!(pieces.concat(), text, "chunk {chunk}");
            }
            assert_eq!((text, count), result_text(&rows, &config), "gap {gap}, {smoothing:?}");
            assert!(count > rows.len() || smoothing == Smoothing::Gsi);
        }
    }
}

//! Reading MOTChallenge text files (gt.txt and tracker results) the way TrackEval's
//! `_load_simple_text_file` / `_load_raw_file` read them (evaluation.md §1.1), with a
//! hand-written parser that does not allocate per line.
//!
//! * The delimiter is taken from the first line (`,` if it has one, else tab, else space;
//!   TrackEval's `csv.Sniffer` picks the same for MOTChallenge files); initial spaces in a
//!   field are skipped, a trailing empty field is dropped, a space-delimited line may use
//!   runs of spaces. An empty line is an error, as in TrackEval.
//! * Every field must be a number (numpy converts whole rows). Frame = `int(float(col0))`,
//!   id = `int(col1)`, box = columns 2..6 (`Tlwh`), column 6 = confidence (gt: the
//!   zero-marked flag, `int(col6) != 0`), column 7 = class (`int`), if present.
//! * Frames must lie in `1..=seqLength`; ground truth needs 8 columns, results 7 (TrackEval
//!   reads the confidence column unconditionally); rows of one frame must have the same
//!   number of columns (numpy cannot convert a ragged frame).

mod fields;

pub(crate) use fields::parse_number;

use crate::mot::text;
use fields::{LineProblem, fast_line, memchr_newline, split_line};
use mottrack_core::error::{InputError, quote};
use mottrack_core::geometry::Tlwh;
use std::path::Path;

/// Which kind of file is read: the checks and messages differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// `SEQ/gt/gt.txt`.
    GroundTruth,
    /// A tracker's `SEQ.txt`.
    Tracker,
}

impl FileKind {
    /// The minimum number of columns of a row.
    fn min_columns(self) -> usize {
        match self {
            Self::GroundTruth => 8,
            Self::Tracker => 7,
        }
    }

    fn noun(self) -> &'static str {
        match self {
            Self::GroundTruth => "ground-truth",
            Self::Tracker => "tracker",
        }
    }
}

/// One parsed row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// 1-based frame number (`int(float(col0))`).
    pub frame: u32,
    /// Object id (`int(col1)`, truncated toward zero).
    pub id: i64,
    /// The box, MOTChallenge columns 2..6 `(x, y, w, h)`.
    pub tlwh: Tlwh,
    /// Column 7 truncated to an integer (saturating), or 1 (pedestrian) when a tracker row
    /// has 7 columns.
    pub class: i32,
    /// 1-based line number in the file.
    pub line: u32,
    /// gt: TrackEval's `zero_marked = int(col6) != 0` (rows with 0 are not scored); the
    /// tracker's confidence is never used.
    pub considered: bool,
}

impl Row {
    /// gt: whether the row is scored (`int(col6) != 0`).
    pub fn is_considered(&self) -> bool {
        self.considered
    }
}

/// A parsed file: rows in file order, and the same rows grouped by frame (file order
/// kept inside each frame, which fixes the row/column order of every per-frame matrix).
#[derive(Debug, Clone, Default)]
pub struct FrameTable {
    /// Rows grouped by frame: frame `f` (1-based) is `rows[offsets[f - 1]..offsets[f]]`.
    pub rows: Vec<Row>,
    /// `num_frames + 1` offsets into `rows`.
    pub offsets: Vec<usize>,
}

impl FrameTable {
    /// Number of frames (the sequence length).
    pub fn num_frames(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// The rows of frame index `t` (0-based, i.e. frame `t + 1`).
    pub fn frame(&self, t: usize) -> &[Row] {
        &self.rows[self.offsets[t]..self.offsets[t + 1]]
    }

    /// Row index range of frame index `t`.
    pub fn range(&self, t: usize) -> std::ops::Range<usize> {
        self.offsets[t]..self.offsets[t + 1]
    }

    /// Keeps the frames of `window` only, renumbered from 1 (`val-half`); the rows keep
    /// their line numbers. A window of every frame changes nothing.
    pub fn keep(&mut self, window: crate::mot::benchmark::FrameWindow) {
        let frames = self.num_frames() as u32;
        if window.first <= 1 && window.last >= frames {
            return;
        }
        let last = window.last.min(frames) as usize;
        let first = (window.first.max(1) as usize).min(last + 1);
        let (start, end) = (self.offsets[first - 1], self.offsets[last]);
        self.rows.truncate(end);
        self.rows.drain(..start);
        let shift = first as u32 - 1;
        for row in &mut self.rows {
            row.frame -= shift;
        }
        self.offsets = self.offsets[first - 1..=last].iter().map(|o| o - start).collect();
    }
}

/// Reads and parses a file of `kind` for a sequence of `length` frames.
pub fn read(path: &Path, kind: FileKind, sequence: &str, length: u32) -> Result<FrameTable, InputError> {
    let mut buffer = Vec::new();
    let mut table = FrameTable::default();
    let mut scratch = Vec::new();
    read_into(path, kind, sequence, length, &mut buffer, &mut table, &mut scratch)?;
    Ok(table)
}

/// [`read`], reusing the allocations of `buffer` (the file's bytes), `table` (the result)
/// and `scratch` (see [`parse_with_scratch`]), so that a worker evaluating many files does
/// not fault in fresh memory each time. The file is read in chunks and refused at the first
/// NUL byte or over-long line ([`crate::mot::text`]), before the rest is read.
pub fn read_into(
    path: &Path,
    kind: FileKind,
    sequence: &str,
    length: u32,
    buffer: &mut Vec<u8>,
    table: &mut FrameTable,
    scratch: &mut Vec<Row>,
) -> Result<(), InputError> {
    text::read_into(path, buffer, |e| format!("cannot read the {} file of sequence {sequence}: {e}", kind.noun()))?;
    // `text::read_into` has refused NUL bytes already.
    parse_scratch(path, buffer, kind, sequence, length, table, scratch, Nul::Checked)
}

/// Whether the bytes given to [`scan`] still need the NUL-byte check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Nul {
    /// Refuse a NUL byte (bytes from anywhere).
    Check,
    /// The bytes passed [`text::read_into`]'s checks.
    Checked,
}

/// Parses the bytes of a file (see the module documentation).
pub fn parse(path: &Path, bytes: &[u8], kind: FileKind, sequence: &str, length: u32) -> Result<FrameTable, InputError> {
    let mut table = FrameTable::default();
    parse_with_scratch(path, bytes, kind, sequence, length, &mut table, &mut Vec::new())?;
    Ok(table)
}

/// [`parse`] into `table`, parsing into the allocation of `scratch` when it has one (else into
/// `table`'s); the table's previous allocation is then left in `scratch` for the next file.
/// Rows out of frame order (gt files sorted by id) are regrouped in place.
pub fn parse_with_scratch(
    path: &Path,
    bytes: &[u8],
    kind: FileKind,
    sequence: &str,
    length: u32,
    table: &mut FrameTable,
    scratch: &mut Vec<Row>,
) -> Result<(), InputError> {
    parse_scratch(path, bytes, kind, sequence, length, table, scratch, Nul::Check)
}

#[allow(clippy::too_many_arguments)]
fn parse_scratch(
    path: &Path,
    bytes: &[u8],
    kind: FileKind,
    sequence: &str,
    length: u32,
    table: &mut FrameTable,
    scratch: &mut Vec<Row>,
    nul: Nul,
) -> Result<(), InputError> {
    let mut rows = if scratch.capacity() > 0 { std::mem::take(scratch) } else { std::mem::take(&mut table.rows) };
    let result = scan(path, bytes, kind, sequence, length, &mut rows, nul, |_, _| Ok(()));
    match result {
        Ok((frame_rows, in_order)) => {
            let previous = std::mem::take(&mut table.rows);
            *table = group_by_frame(rows, frame_rows, in_order);
            if scratch.capacity() == 0 {
                *scratch = previous;
            }
            Ok(())
        }
        Err(error) => {
            *scratch = rows;
            Err(error)
        }
    }
}

/// The numbers of one row as written in the file, for rules added on top of the reader
/// (the submission server's, `mottrack_submit::results_file`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawRow {
    /// The first 8 columns (0 beyond the row's columns).
    pub values: [f64; 8],
    /// The number of columns of the row (a trailing empty field is not one).
    pub columns: usize,
}

/// [`parse`], calling `check` with every row as it is read (file order); an `Err(rule)`
/// from `check` stops the reading with an error naming the file, that row's line and the rule.
pub fn parse_checked<E: std::fmt::Display>(
    path: &Path,
    bytes: &[u8],
    kind: FileKind,
    sequence: &str,
    length: u32,
    mut check: impl FnMut(&Row, &RawRow) -> Result<(), E>,
) -> Result<FrameTable, InputError> {
    let mut rows = Vec::new();
    let (frame_rows, in_order) = scan(path, bytes, kind, sequence, length, &mut rows, Nul::Check, |row, raw| {
        check(row, raw).map_err(|rule| InputError::line(path, row.line as usize, rule.to_string()))
    })?;
    Ok(group_by_frame(rows, frame_rows, in_order))
}

/// Reads every row of `bytes` into `rows` (file order), calling `check` after each; returns
/// the number of rows of every frame (index = frame, 0 unused) and whether the frames are in
/// non-decreasing order.
#[allow(clippy::too_many_arguments)]
fn scan(
    path: &Path,
    bytes: &[u8],
    kind: FileKind,
    sequence: &str,
    length: u32,
    rows: &mut Vec<Row>,
    nul: Nul,
    mut check: impl FnMut(&Row, &RawRow) -> Result<(), InputError>,
) -> Result<(Vec<usize>, bool), InputError> {
    rows.clear();
    if nul == Nul::Check
        && let Some(offset) = text::memchr0(bytes)
    {
        return Err(text::nul_error(path, bytes, offset));
    }
    // One row a line (a line end is `\n`, or `\r` alone): sized once, no larger.
    let lines = match count_byte(bytes, b'\n') {
        0 => count_byte(bytes, b'\r'),
        lines => lines,
    };
    rows.reserve(lines + 1);
    let mut frame_rows = vec![0usize; length as usize + 1];
    let mut frame_columns = vec![0u16; length as usize + 1];
    let mut in_order = true;
    let mut last_frame = 0u32;
    let delimiter = sniff_delimiter(bytes);
    let mut line_number = 0u32;
    let mut position = 0;
    let mut fields = [0.0f64; 8];
    while position < bytes.len() {
        line_number += 1;
        let line_error =
            |message: String| InputError::line(path, line_number as usize, format!("sequence {sequence}: {message}"));
        let line_start = position;
        let split = match fast_line(bytes, position, delimiter, &mut fields) {
            Some((columns, end)) => {
                position = end;
                Ok(columns)
            }
            None => split_line(bytes, &mut position, delimiter, &mut fields),
        };
        if position - line_start > text::MAX_LINE_BYTES && content_length(bytes, line_start, position, &split) {
            return Err(InputError::line(
                path,
                line_number as usize,
                format!("line longer than {} bytes (1 MiB), not a MOTChallenge text file", text::MAX_LINE_BYTES),
            ));
        }
        let columns = match split {
            Ok(columns) => columns,
            Err(LineProblem::Empty) => {
                return Err(line_error("empty line (TrackEval cannot read the file)".into()));
            }
            Err(LineProblem::NotANumber(column, range)) => {
                return Err(line_error(format!(
                    "column {} is not a number: {}",
                    column + 1,
                    quote(bytes[range].trim_ascii())
                )));
            }
        };
        if columns < kind.min_columns() {
            return Err(line_error(match kind {
                FileKind::GroundTruth => format!(
                    "ground-truth rows need at least 8 columns (frame, id, x, y, w, h, consider, class), found {columns}"
                ),
                FileKind::Tracker => {
                    format!("tracker rows need at least 7 columns (frame, id, x, y, w, h, conf), found {columns}")
                }
            }));
        }
        let [frame, id, x, y, w, h, confidence, class] = fields;
        if !(frame.is_finite() && id.is_finite() && x.is_finite() && y.is_finite() && w.is_finite() && h.is_finite()) {
            let (value, what) = [(frame, "frame"), (id, "id"), (x, "x"), (y, "y"), (w, "width"), (h, "height")]
                .into_iter()
                .find(|(value, _)| !value.is_finite())
                .unwrap_or((frame, "frame"));
            return Err(line_error(format!("the {what} must be a finite number, found {value}")));
        }
        // `as` truncates toward zero, like Python's int().
        let frame_number = frame as i64;
        if frame_number < 1 || frame_number > length as i64 {
            // Without a seqinfo.ini (`submit` of unknown sequences) the bound is the largest
            // seqLength accepted.
            let bound =
                if length == super::seqinfo::MAX_LENGTH { "the largest seqLength accepted" } else { "seqLength" };
            return Err(line_error(format!(
                "frame {} is outside 1..={length} ({bound}); TrackEval: {} data contains invalid timesteps in seq {sequence}",
                frame_number,
                match kind {
                    FileKind::GroundTruth => "Ground-truth",
                    FileKind::Tracker => "Tracking",
                }
            )));
        }
        let class = if columns >= 8 {
            if !class.is_finite() {
                return Err(line_error(format!("the class (column 8) must be a finite number, found {class}")));
            }
            class as i32
        } else {
            1
        };
        if kind == FileKind::GroundTruth && !confidence.is_finite() {
            return Err(line_error(format!(
                "the consider flag (column 7) must be a finite number, found {confidence}"
            )));
        }
        if id.abs() >= 9.0e15 {
            return Err(line_error(format!("the id {id} is too large")));
        }
        let frame_number = frame_number as u32;
        let stored_columns = columns.min(u16::MAX as usize) as u16;
        let width = &mut frame_columns[frame_number as usize];
        if *width == 0 {
            *width = stored_columns;
        } else if *width != stored_columns {
            let first = rows.iter().find(|r: &&Row| r.frame == frame_number).map_or(0, |r| r.line);
            return Err(line_error(format!(
                "frame {frame_number} mixes rows of {} columns (line {first}) and {columns} columns; TrackEval cannot convert the frame to numbers",
                *width
            )));
        }
        frame_rows[frame_number as usize] += 1;
        in_order &= frame_number >= last_frame;
        last_frame = frame_number;
        let row = Row {
            frame: frame_number,
            id: id as i64,
            tlwh: Tlwh::new(x, y, w, h),
            considered: confidence as i64 != 0,
            class,
            line: line_number,
        };
        // Rules on top (submit's) first: they may say more than "negative".
        check(&row, &RawRow { values: fields, columns })?;
        if row.id < 0 {
            return Err(line_error(format!(
                "the id {} is negative; mottrack refuses negative ids (as the MOTChallenge server does)",
                row.id
            )));
        }
        rows.push(row);
        // The fields of a shorter row must not keep the values of a longer one.
        if columns < fields.len() {
            fields = [0.0; 8];
        }
    }
    Ok((frame_rows, in_order))
}

/// The number of bytes of `bytes` equal to `byte` (counted in blocks of 255 in byte-wide
/// lanes, which vectorises).
fn count_byte(bytes: &[u8], byte: u8) -> usize {
    bytes.chunks(255).map(|block| usize::from(block.iter().fold(0_u8, |n, &b| n + u8::from(b == byte)))).sum()
}

/// Whether the line `bytes[start..end]` (`end` after its line end) is longer than
/// [`text::MAX_LINE_BYTES`] without its line end. A line with a bad field is measured up to
/// the next `\n` only, so it is not measured at all (its quote is short anyway).
#[cold]
fn content_length(bytes: &[u8], start: usize, end: usize, split: &Result<usize, LineProblem>) -> bool {
    if matches!(split, Err(LineProblem::NotANumber(..))) {
        return false;
    }
    let mut content_end = end;
    if content_end > start && bytes[content_end - 1] == b'\n' {
        content_end -= 1;
    }
    if content_end > start && bytes[content_end - 1] == b'\r' {
        content_end -= 1;
    }
    content_end - start > text::MAX_LINE_BYTES
}

/// Stable counting sort of rows by frame; `offsets[f]` holds the number of rows of frame
/// `f` (1-based; `offsets[0]` is 0).
fn group_by_frame(rows: Vec<Row>, mut offsets: Vec<usize>, in_order: bool) -> FrameTable {
    for f in 1..offsets.len() {
        offsets[f] += offsets[f - 1];
    }
    let mut rows = rows;
    if !in_order {
        // Each row's place, then the permutation applied in place, cycle by cycle: no
        // second copy of the rows is written.
        let mut cursor = offsets.clone();
        let mut destination: Vec<u32> = rows
            .iter()
            .map(|row| {
                let slot = &mut cursor[row.frame as usize - 1];
                *slot += 1;
                (*slot - 1) as u32
            })
            .collect();
        for index in 0..rows.len() {
            loop {
                let to = destination[index] as usize;
                if to == index {
                    break;
                }
                rows.swap(index, to);
                destination.swap(index, to);
            }
        }
    }
    FrameTable { rows, offsets }
}

/// The delimiter of the first line: `,`, else tab, else space.
fn sniff_delimiter(bytes: &[u8]) -> u8 {
    let first = &bytes[..memchr_newline(bytes)];
    if first.contains(&b',') {
        b','
    } else if first.contains(&b'\t') {
        b'\t'
    } else {
        b' '
    }
}

#[cfg(test)]
mod tests;

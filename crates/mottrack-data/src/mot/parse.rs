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

use mottrack_core::error::InputError;
use mottrack_core::geometry::Tlwh;
use crate::mot::text;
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
    pub fn min_columns(self) -> usize {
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

/// Why a line could not be split into numbers.
enum LineProblem {
    /// Nothing but spaces.
    Empty,
    /// The 0-based column holds this text, which is not a number.
    NotANumber(usize, std::ops::Range<usize>),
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

/// [`parse`], calling `check` with every row as it is read (file order); an `Err(message)`
/// from `check` stops the reading with an error naming the file and that row's line.
pub fn parse_checked(
    path: &Path,
    bytes: &[u8],
    kind: FileKind,
    sequence: &str,
    length: u32,
    mut check: impl FnMut(&Row, &RawRow) -> Result<(), String>,
) -> Result<FrameTable, InputError> {
    let mut rows = Vec::new();
    let (frame_rows, in_order) = scan(path, bytes, kind, sequence, length, &mut rows, Nul::Check, |row, raw| {
        check(row, raw).map_err(|message| InputError::line(path, row.line as usize, message))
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
    // Generous: untouched capacity costs nothing.
    rows.reserve(bytes.len() / 16 + 16);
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
                    text::quote(bytes[range].trim_ascii())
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
            return Err(line_error(format!(
                "frame {} is outside 1..={length} (seqLength); TrackEval: {} data contains invalid timesteps in seq {sequence}",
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

/// Splits the line starting at `*position` into numbers (the first 8 go to `out`), moves
/// `*position` past its end, and returns the number of fields. Follows Python's csv
/// reader with `skipinitialspace`: spaces before a field are skipped, a trailing empty
/// field is dropped, and with the space delimiter runs of spaces separate fields.
#[inline]
fn split_line(bytes: &[u8], position: &mut usize, delimiter: u8, out: &mut [f64; 8]) -> Result<usize, LineProblem> {
    let n = bytes.len();
    let mut p = *position;
    let mut column = 0usize;
    loop {
        while p < n && bytes[p] == b' ' {
            p += 1;
        }
        if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
            // End of line right after a delimiter (or on a blank line).
            *position = skip_line_end(bytes, p);
            return if column == 0 { Err(LineProblem::Empty) } else { Ok(column) };
        }
        let start = p;
        let value = match fast_number(bytes, &mut p) {
            Some(value) => value,
            None => {
                p = start;
                while p < n && bytes[p] != delimiter && bytes[p] != b'\n' && bytes[p] != b'\r' {
                    p += 1;
                }
                match parse_number(&bytes[start..p]) {
                    Some(value) => value,
                    None => {
                        *position = skip_line_end(bytes, memchr_newline(&bytes[p..]) + p);
                        return Err(LineProblem::NotANumber(column, start..p));
                    }
                }
            }
        };
        if column < out.len() {
            out[column] = value;
        }
        column += 1;
        // The common case first: a delimiter directly followed by the next number.
        if delimiter != b' '
            && p + 1 < n
            && bytes[p] == delimiter
            && (bytes[p + 1].is_ascii_digit() || bytes[p + 1] == b'-')
        {
            p += 1;
            continue;
        }
        // Whitespace after a number is part of the field (float() strips it) or, with the
        // space delimiter, the delimiter itself.
        while p < n && (bytes[p] == b' ' || bytes[p] == b'\t') && bytes[p] != delimiter {
            p += 1;
        }
        if delimiter == b' ' {
            let before = p;
            while p < n && bytes[p] == b' ' {
                p += 1;
            }
            if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
                *position = skip_line_end(bytes, p);
                return Ok(column);
            }
            if p == before {
                // A number directly followed by something else.
                let end = p + memchr_newline(&bytes[p..]);
                *position = skip_line_end(bytes, end);
                return Err(LineProblem::NotANumber(column - 1, start..end));
            }
            continue;
        }
        if p >= n || bytes[p] == b'\n' || bytes[p] == b'\r' {
            *position = skip_line_end(bytes, p);
            return Ok(column);
        }
        if bytes[p] != delimiter {
            let mut end = p;
            while end < n && bytes[end] != delimiter && bytes[end] != b'\n' && bytes[end] != b'\r' {
                end += 1;
            }
            *position = skip_line_end(bytes, end + memchr_newline(&bytes[end..]));
            return Err(LineProblem::NotANumber(column - 1, start..end));
        }
        p += 1;
        // A delimiter at the end of the line: the trailing empty field is dropped.
        let mut q = p;
        while q < n && bytes[q] == b' ' {
            q += 1;
        }
        if q >= n || bytes[q] == b'\n' || bytes[q] == b'\r' {
            *position = skip_line_end(bytes, q);
            return Ok(column);
        }
    }
}

/// [`split_line`] for the common line only: numbers of at most 15 digits (`-` sign,
/// optional `.` and fraction) separated by single `delimiter`s (not a space), ending in
/// `\n`, `\r\n` or at the end of the data. Returns the number of fields and the position after the
/// line, or `None` (the line is then read by [`split_line`]); where it returns a value,
/// `out` and the result are those of [`split_line`].
#[inline]
fn fast_line(bytes: &[u8], start: usize, delimiter: u8, out: &mut [f64; 8]) -> Option<(usize, usize)> {
    if delimiter == b' ' {
        return None;
    }
    let line = &bytes[start..];
    let mut i = 0usize;
    let mut column = 0usize;
    loop {
        let negative = line.get(i) == Some(&b'-');
        i += negative as usize;
        // The commonest field, one digit (a class, a flag, an id): no digit run to find.
        if let Some(&[first, next]) = line.get(i..i + 2).map(|pair| <&[u8; 2]>::try_from(pair).unwrap_or(&[0, 0])) {
            let digit = first.wrapping_sub(b'0');
            let crlf = next == b'\r' && line.get(i + 2) == Some(&b'\n');
            if digit <= 9 && (next == delimiter || next == b'\n' || crlf) {
                if column < out.len() {
                    let value = digit as f64;
                    out[column] = if negative { -value } else { value };
                }
                column += 1;
                i += 2 + crlf as usize;
                if next != delimiter {
                    return Some((column, start + i));
                }
                continue;
            }
        }
        let (integer, integer_digits) = digit_run(line, i);
        if integer_digits == 0 {
            return None;
        }
        i += integer_digits;
        let (mut mantissa, mut fraction) = (integer, 0usize);
        if line.get(i) == Some(&b'.') {
            let (value, digits) = digit_run(line, i + 1);
            i += 1 + digits;
            if integer_digits + digits > 15 {
                return None;
            }
            mantissa = integer * U64_POWERS_OF_TEN[digits] + value;
            fraction = digits;
        }
        // At most 15 digits: the mantissa (the digits read as one integer) is below 2^53
        // and exact before the one correctly rounded division, as in `fast_number`.
        if integer_digits + fraction > 15 {
            return None;
        }
        let value = mantissa as i64 as f64;
        let value = if fraction == 0 { value } else { value / POWERS_OF_TEN[fraction] };
        if column < out.len() {
            out[column] = if negative { -value } else { value };
        }
        column += 1;
        match line.get(i) {
            None => return Some((column, bytes.len())),
            Some(&b'\n') => return Some((column, start + i + 1)),
            Some(&b'\r') if line.get(i + 1) == Some(&b'\n') => return Some((column, start + i + 2)),
            Some(&c) if c == delimiter => i += 1,
            Some(_) => return None,
        }
    }
}

/// `10^k` for `k` in `0..=15`.
const U64_POWERS_OF_TEN: [u64; 16] = {
    let mut powers = [1u64; 16];
    let mut k = 1;
    while k < 16 {
        powers[k] = powers[k - 1] * 10;
        k += 1;
    }
    powers
};

/// The run of ASCII digits at `line[i..]`: its value (wrapping beyond 19 digits) and its
/// length. Up to 7 digits are found and converted with a few word operations when 8 bytes
/// are there; longer runs and the end of the data go digit by digit.
#[inline]
fn digit_run(line: &[u8], i: usize) -> (u64, usize) {
    if let Some(chunk) = line.get(i..i + 8) {
        let word = u64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]));
        // Digits become their values 0..=9; every other byte becomes 10 or more (the map is
        // one to one and sends exactly b'0'..=b'9' to 0..=9).
        let values = word ^ 0x3030_3030_3030_3030;
        // The high bit of each byte that is 10 or more (a carry out of such a byte can only
        // mark a byte after it, so the lowest mark is exact).
        let not_digit = (values.wrapping_add(0x7676_7676_7676_7676) | values) & 0x8080_8080_8080_8080;
        let count = (not_digit.trailing_zeros() / 8) as usize;
        if count < 8 {
            if count == 0 {
                return (0, 0);
            }
            // The digits moved to the top bytes: leading zeros below them.
            return (eight_digits(values << (8 * (8 - count))), count);
        }
    }
    let mut value = 0u64;
    let mut k = i;
    while let Some(&c) = line.get(k) {
        let digit = c.wrapping_sub(b'0');
        if digit > 9 {
            break;
        }
        value = value.wrapping_mul(10).wrapping_add(digit as u64);
        k += 1;
    }
    (value, k - i)
}

/// The value of 8 decimal digits held one per byte (0..=9 each), the first (most
/// significant) in the lowest byte: pairs, then quadruples, then the whole.
#[inline]
fn eight_digits(digits: u64) -> u64 {
    let pairs = (digits.wrapping_mul(10)).wrapping_add(digits >> 8);
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const HIGH: u64 = 100 + (1_000_000 << 32);
    const LOW: u64 = 1 + (10_000 << 32);
    ((pairs & MASK).wrapping_mul(HIGH).wrapping_add(((pairs >> 16) & MASK).wrapping_mul(LOW))) >> 32
}

/// The position after the line end at `p` (`\n`, `\r\n`, `\r`, or the end of the data).
#[inline]
fn skip_line_end(bytes: &[u8], mut p: usize) -> usize {
    if p < bytes.len() && bytes[p] == b'\r' {
        p += 1;
    }
    if p < bytes.len() && bytes[p] == b'\n' {
        p += 1;
    }
    p
}

/// A plain decimal (`-12`, `3.25`) at `*p`, converted exactly (at most 2^53 as an integer
/// mantissa, at most 22 fraction digits: one correctly rounded division), if the text
/// there is one and is followed by a separator; moves `*p` past it.
#[inline]
fn fast_number(bytes: &[u8], p: &mut usize) -> Option<f64> {
    let n = bytes.len();
    let mut i = *p;
    let negative = i < n && bytes[i] == b'-';
    if negative || (i < n && bytes[i] == b'+') {
        i += 1;
    }
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    while i < n && bytes[i].is_ascii_digit() {
        mantissa = mantissa.wrapping_mul(10).wrapping_add((bytes[i] - b'0') as u64);
        digits += 1;
        i += 1;
    }
    let mut fraction_digits = 0usize;
    if i < n && bytes[i] == b'.' {
        i += 1;
        while i < n && bytes[i].is_ascii_digit() {
            mantissa = mantissa.wrapping_mul(10).wrapping_add((bytes[i] - b'0') as u64);
            fraction_digits += 1;
            i += 1;
        }
    }
    digits += fraction_digits;
    if digits == 0 || digits > 19 || mantissa > (1u64 << 53) || fraction_digits > 22 {
        return None;
    }
    if i < n && !matches!(bytes[i], b',' | b' ' | b'\t' | b'\n' | b'\r') {
        return None;
    }
    *p = i;
    let value = mantissa as f64;
    let value = if fraction_digits == 0 { value } else { value / POWERS_OF_TEN[fraction_digits] };
    Some(if negative { -value } else { value })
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

fn memchr_newline(bytes: &[u8]) -> usize {
    bytes.iter().position(|&b| b == b'\n').unwrap_or(bytes.len())
}

/// Exact powers of ten representable in f64.
const POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// Parses a decimal number as Python's `float()` does (correctly rounded; surrounding
/// whitespace allowed). Plain decimals with at most 15 significant digits take an exact
/// fast path (one correctly rounded multiplication or division by an exact power of ten);
/// everything else goes through the standard library's correctly rounded parser.
pub fn parse_number(field: &[u8]) -> Option<f64> {
    let field = field.trim_ascii();
    if field.is_empty() {
        return None;
    }
    let (negative, body) = match field[0] {
        b'-' => (true, &field[1..]),
        b'+' => (false, &field[1..]),
        _ => (false, field),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    let mut fraction_digits = 0usize;
    let mut seen_point = false;
    let mut simple = !body.is_empty();
    for &b in body {
        match b {
            b'0'..=b'9' => {
                if mantissa == 0 && b == b'0' {
                    // leading zeros do not count as significant digits
                } else {
                    digits += 1;
                }
                mantissa = mantissa.wrapping_mul(10).wrapping_add((b - b'0') as u64);
                if seen_point {
                    fraction_digits += 1;
                }
            }
            b'.' if !seen_point => seen_point = true,
            _ => {
                simple = false;
                break;
            }
        }
    }
    if simple && digits <= 15 && fraction_digits <= 22 && body != b"." {
        let value = mantissa as f64;
        let value = if fraction_digits == 0 { value } else { value / POWERS_OF_TEN[fraction_digits] };
        return Some(if negative { -value } else { value });
    }
    std::str::from_utf8(field).ok()?.parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str, kind: FileKind, length: u32) -> Result<FrameTable, InputError> {
        parse(Path::new("f.txt"), text.as_bytes(), kind, "SEQ", length)
    }

    #[test]
    fn fast_number_path_agrees_with_the_standard_parser() {
        for text in [
            "0",
            "1",
            "-1",
            "440.55",
            "1418.85009765625",
            "0.1",
            ".5",
            "5.",
            "-0.0",
            "+3.25",
            "123456789012345",
            "0.000000000000000000001",
        ] {
            let expected: f64 = text.parse().unwrap();
            assert_eq!(parse_number(text.as_bytes()).unwrap().to_bits(), expected.to_bits(), "{text}");
        }
        assert_eq!(parse_number(b"1e-3"), Some(1e-3));
        assert_eq!(parse_number(b" 7 "), Some(7.0));
        assert_eq!(parse_number(b"12345678901234567890.5"), Some(12345678901234567890.5));
        assert_eq!(parse_number(b"abc"), None);
        assert_eq!(parse_number(b"."), None);
        assert_eq!(parse_number(b"-"), None);
        assert_eq!(parse_number(b""), None);
    }

    proptest::proptest! {
        /// Where the fast line reader takes a line, it reads what `split_line` reads: the
        /// same fields, bit for bit, the same count and the same end.
        #[test]
        fn the_fast_line_reader_agrees_with_split_line(
            tokens in proptest::collection::vec(proptest::sample::select(vec![
                "0", "7", "1015", "-", ".", "31", "000", "9999999", ",", ",", ",", "\t", " ", "\n", "\r", "\r\n", "x", "+", "e",
            ]), 0..40),
            delimiter in proptest::sample::select(b",\t ".to_vec()),
            start in 0usize..8,
        ) {
            let text = tokens.concat().into_bytes();
            let start = start.min(text.len());
            let (mut fast, mut general) = ([7.5f64; 8], [7.5f64; 8]);
            if let Some((columns, end)) = fast_line(&text, start, delimiter, &mut fast) {
                let mut position = start;
                let split = split_line(&text, &mut position, delimiter, &mut general);
                proptest::prop_assert!(matches!(split, Ok(c) if c == columns), "{:?}", String::from_utf8_lossy(&text));
                proptest::prop_assert_eq!(position, end);
                proptest::prop_assert_eq!(fast.map(f64::to_bits), general.map(f64::to_bits));
            }
        }
    }

    #[test]
    fn digit_runs_read_as_words_give_what_one_digit_at_a_time_gives() {
        let mut seed = 12345u64;
        for _ in 0..20000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let length = (seed >> 60) as usize;
            let mut text: Vec<u8> = (0..length).map(|k| b'0' + ((seed >> (4 * k % 56)) % 10) as u8).collect();
            text.push([b',', b'.', b'\n', b'x', b'/', b':', 0x89, 0xff][(seed >> 33) as usize % 8]);
            text.extend(b"12345678".iter().take((seed >> 40) as usize % 9));
            for i in 0..text.len() {
                let mut value = 0u64;
                let count = text[i..].iter().take_while(|b| b.is_ascii_digit()).count();
                for &b in &text[i..i + count] {
                    value = value.wrapping_mul(10).wrapping_add((b - b'0') as u64);
                }
                assert_eq!(digit_run(&text, i), (value, count), "{:?} at {i}", String::from_utf8_lossy(&text));
            }
        }
    }

    #[test]
    fn the_fast_line_reader_takes_the_common_lines() {
        let mut out = [0.0; 8];
        let line = b"3,1,1015.31,-854.91,44.86,107.07,1,-1,-1,-1\n2";
        assert_eq!(fast_line(line, 0, b',', &mut out), Some((10, line.len() - 1)));
        assert_eq!(out, [3.0, 1.0, 1015.31, -854.91, 44.86, 107.07, 1.0, -1.0]);
        assert_eq!(fast_line(b"1\t2.", 0, b'\t', &mut out), Some((2, 4)));
        assert_eq!(fast_line(b"1,2\r\n", 0, b',', &mut out), Some((2, 5)));
        assert_eq!(fast_line(b"1,2.5\r\n3", 0, b',', &mut out), Some((2, 7)));
        for other in [
            &b"1,2\r"[..],
            b"1,2\rx",
            b"1,2.5\r3\n",
            b"1,2,\n",
            b".5,1\n",
            b"1, 2\n",
            b"1234567890123456\n",
            b"\n",
            b"",
        ] {
            assert_eq!(fast_line(other, 0, b',', &mut out), None, "{}", String::from_utf8_lossy(other));
        }
    }

    #[test]
    fn groups_rows_by_frame_in_file_order() {
        let text = "2,5,1,2,3,4,1,-1,-1,-1\n1,7,1,2,3,4,1,-1,-1,-1\n2,3,1,2,3,4,1,-1,-1,-1\n";
        let table = parse_str(text, FileKind::Tracker, 3).unwrap();
        assert_eq!(table.num_frames(), 3);
        assert_eq!(table.frame(0).iter().map(|r| r.id).collect::<Vec<_>>(), vec![7]);
        assert_eq!(table.frame(1).iter().map(|r| r.id).collect::<Vec<_>>(), vec![5, 3]);
        assert!(table.frame(2).is_empty());
        assert_eq!(table.frame(1)[1].line, 3);
    }

    #[test]
    fn space_delimited_crlf_and_trailing_comma_are_read() {
        let table = parse_str("1  2 10 20 30 40 1 1 1\r\n", FileKind::GroundTruth, 1).unwrap();
        assert_eq!(table.rows[0].tlwh, Tlwh::new(10.0, 20.0, 30.0, 40.0));
        let table = parse_str("1 2 1e1 20 30 40 1 1 1   \n", FileKind::GroundTruth, 1).unwrap();
        assert_eq!(table.rows[0].tlwh, Tlwh::new(10.0, 20.0, 30.0, 40.0));
        let table = parse_str("1,2,10 ,20,30,40,1,1,1\r\n2,3,1e1,20,30,40,1,1,1", FileKind::GroundTruth, 2).unwrap();
        assert_eq!(table.rows.len(), 2);
        assert_eq!(table.rows[1].tlwh.x, 10.0);
        let table = parse_str("1.0, 2.7, 10, 20, 30, 40, 0.5,\n", FileKind::Tracker, 1).unwrap();
        assert_eq!((table.rows[0].frame, table.rows[0].id, table.rows[0].class,), (1, 2, 1));
        let gt = parse_str("1,2,10,20,30,40,0.5,1\n", FileKind::GroundTruth, 1).unwrap();
        assert!(!gt.rows[0].is_considered(), "int(0.5) == 0");
    }

    #[test]
    fn bad_rows_name_the_line() {
        let error = parse_str("1,2,3,4,5,6,1,1\n0,2,3,4,5,6,1,1\n", FileKind::GroundTruth, 5).unwrap_err();
        assert_eq!(error.location, mottrack_core::error::Location::Line(2));
        assert!(error.message.contains("frame 0 is outside 1..=5"), "{}", error.message);
        let error = parse_str("1,2,3,4,5,6,1\n", FileKind::GroundTruth, 5).unwrap_err();
        assert!(error.message.contains("at least 8 columns"), "{}", error.message);
        let error = parse_str("1,2,3,x,5,6,1,1\n", FileKind::Tracker, 5).unwrap_err();
        assert!(error.message.contains("column 4 is not a number: \"x\""), "{}", error.message);
        let error = parse_str("1,2,3,4,5,6,1\n\n", FileKind::Tracker, 5).unwrap_err();
        assert!(error.to_string().starts_with("f.txt:2: sequence SEQ: empty line"), "{error}");
        let error = parse_str("1,2,3,4,5,6,1,-1,-1,-1\n1,3,3,4,5,6,1\n", FileKind::Tracker, 5).unwrap_err();
        assert!(error.message.contains("mixes rows of 10 columns (line 1) and 7 columns"), "{}", error.message);
    }

    #[test]
    fn empty_file_has_empty_frames() {
        let table = parse_str("", FileKind::Tracker, 4).unwrap();
        assert_eq!(table.num_frames(), 4);
        assert!(table.rows.is_empty());
    }
}

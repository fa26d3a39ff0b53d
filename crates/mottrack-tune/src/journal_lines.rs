//! The journal's lines on disk. Every line is one JSON value of at most
//! [`MAX_LINE_BYTES`]; a longer JSON text (a header or a trial over thousands of sequences)
//! is written as consecutive part lines, `{"part":"<text>"}` ... `{"part":"<text>","end":true}`,
//! whose strings joined give it back. [`scan`] reads a file line by line with bounded memory
//! and hands each whole JSON text on; an unterminated last line, or part lines without their
//! last part at the end, of any size, are a torn tail: where it starts is returned, and the
//! writer cuts it there.

use crate::error::{Result, TuneError};
use mottrack_core::error::InputError;
use mottrack_data::mot::text::MAX_LINE_BYTES;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// The most text of one part line (its JSON string at most doubles it).
const PART_BYTES: usize = 256 * 1024;

/// The longest JSON text of split lines (a header over about 100 000 sequences).
pub(crate) const MAX_TEXT_BYTES: usize = 256 << 20;

/// How a part line starts.
const PART_START: &[u8] = b"{\"part\":";

#[derive(Serialize, Deserialize)]
struct Part<'a> {
    #[serde(borrow)]
    part: Cow<'a, str>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    end: bool,
}

/// The bytes of `json` as journal lines: itself and a line end, or part lines if longer than
/// [`MAX_LINE_BYTES`].
pub(crate) fn encode(json: &str) -> Result<Vec<u8>> {
    let mut bytes = Vec::with_capacity(json.len() + 1);
    if json.len() <= MAX_LINE_BYTES {
        bytes.extend_from_slice(json.as_bytes());
        bytes.push(b'\n');
        return Ok(bytes);
    }
    let mut rest = json;
    while !rest.is_empty() {
        let mut cut = rest.len().min(PART_BYTES);
        while !rest.is_char_boundary(cut) {
            cut -= 1;
        }
        let (part, tail) = rest.split_at(cut);
        let line = serde_json::to_string(&Part { part: Cow::Borrowed(part), end: tail.is_empty() })
            .map_err(TuneError::JournalEncode)?;
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        rest = tail;
    }
    Ok(bytes)
}

/// What [`scan`] found after the last whole JSON text.
#[derive(Debug)]
pub(crate) struct Tail {
    /// Byte length of the whole lines (a torn tail starts there).
    pub complete_len: u64,
    /// Whether a torn tail follows.
    pub torn: bool,
    /// The file's first bytes (at most 64), to tell a torn header from another kind of file.
    pub head: Vec<u8>,
}

/// Reads `reader` line by line, calling `each(text, line)` for every whole JSON text with the
/// number of its first line. A complete line with a NUL byte, over [`MAX_LINE_BYTES`], or
/// not UTF-8, is an error naming it; so is a part line that is not one, or a line that
/// interrupts split lines.
pub(crate) fn scan(path: &Path, reader: impl Read, mut each: impl FnMut(&str, usize) -> Result<()>) -> Result<Tail> {
    let io = |e: std::io::Error| TuneError::Journal(InputError::file(path, format!("cannot read journal: {e}")));
    let bad = |line: usize, message: String| TuneError::Journal(InputError::line(path, line, message));
    let mut reader = BufReader::with_capacity(64 * 1024, reader);
    let mut head = Vec::new();
    // The current line: its bytes while within the limit, its start and length.
    let mut line = Vec::new();
    let (mut line_start, mut line_len, mut number) = (0_u64, 0_usize, 1_usize);
    // Split lines read so far: their text, first line and start.
    let mut joined = String::new();
    let (mut joined_line, mut joined_start) = (0_usize, None::<u64>);
    let mut offset = 0_u64;
    loop {
        let buffer = reader.fill_buf().map_err(io)?;
        if buffer.is_empty() {
            break;
        }
        if head.len() < 64 {
            head.extend_from_slice(&buffer[..buffer.len().min(64 - head.len())]);
        }
        let (taken, ended) = match buffer.iter().position(|&b| b == b'\n') {
            Some(end) => (end + 1, true),
            None => (buffer.len(), false),
        };
        let piece = &buffer[..taken - usize::from(ended)];
        if line_len + piece.len() <= MAX_LINE_BYTES {
            line.extend_from_slice(piece);
        }
        line_len += piece.len();
        reader.consume(taken);
        offset += taken as u64;
        if !ended {
            continue;
        }
        if line_len > MAX_LINE_BYTES {
            return Err(bad(number, format!("a line longer than {MAX_LINE_BYTES} bytes: not a mottrack tune journal")));
        }
        if line.contains(&0) {
            return Err(TuneError::Journal(mottrack_data::mot::text::binary_line_error(path, number)));
        }
        let text = std::str::from_utf8(&line).map_err(|_| {
            bad(
                number,
                "not a mottrack tune journal (not UTF-8 text); choose another --journal or delete the file".into(),
            )
        })?;
        if line.starts_with(PART_START) {
            let part: Part<'_> =
                serde_json::from_str(text).map_err(|e| bad(number, format!("not a journal part line: {e}")))?;
            if joined_start.is_none() {
                (joined_line, joined_start) = (number, Some(line_start));
            }
            if joined.len() + part.part.len() > MAX_TEXT_BYTES {
                return Err(bad(joined_line, format!("split lines of more than {MAX_TEXT_BYTES} bytes")));
            }
            joined.push_str(&part.part);
            if part.end {
                each(&joined, joined_line)?;
                joined.clear();
                joined_start = None;
            }
        } else if joined_start.is_some() {
            return Err(bad(number, format!("the split lines from line {joined_line} end without their last part")));
        } else {
            each(text, number)?;
        }
        line.clear();
        line_len = 0;
        line_start = offset;
        number += 1;
    }
    // Whole lines end at `line_start`; split lines without their end start earlier.
    let complete_len = joined_start.unwrap_or(line_start);
    Ok(Tail { complete_len, torn: complete_len < offset, head })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(bytes: &[u8]) -> Result<(Vec<(String, usize)>, Tail)> {
        let mut seen = Vec::new();
        let tail = scan(Path::new("j"), bytes, |text, line| {
            seen.push((text.to_string(), line));
            Ok(())
        })?;
        Ok((seen, tail))
    }

    #[test]
    fn long_texts_are_split_into_bounded_lines_and_read_back_whole() {
        let long = format!("{{\"x\":\"{}é\\\"\"}}", "ab\\\"".repeat(MAX_LINE_BYTES / 2));
        let mut bytes = encode("{\"header\":1}").unwrap();
        bytes.extend(encode(&long).unwrap());
        bytes.extend(encode("{\"trial\":0}").unwrap());
        assert!(bytes.split(|&b| b == b'\n').all(|l| l.len() <= MAX_LINE_BYTES));
        let (seen, tail) = texts(&bytes).unwrap();
        assert_eq!(seen.len(), 3);
        assert_eq!(seen[1].0, long);
        assert_eq!((seen[0].1, seen[1].1), (1, 2));
        assert!(!tail.torn && tail.complete_len == bytes.len() as u64);
        // Short texts are written as they are.
        assert_eq!(encode("{\"a\":1}").unwrap(), b"{\"a\":1}\n");
    }

    #[test]
    fn torn_tails_of_any_size_start_where_the_whole_lines_end() {
        let mut whole = encode("{\"header\":1}").unwrap();
        whole.extend(encode("{\"trial\":0}").unwrap());
        let split = encode(&format!("{{\"x\":\"{}\"}}", "y".repeat(MAX_LINE_BYTES + 10))).unwrap();
        let garbage = vec![b'z'; MAX_LINE_BYTES + 5];
        let first_part = split.iter().position(|&b| b == b'\n').unwrap() + 1;
        for tail in [&b"{"[..], &b"{\"trial\":1,\"par"[..], &garbage, &split[..first_part], &split[..split.len() - 1]] {
            let bytes = [whole.as_slice(), tail].concat();
            let (seen, found) = texts(&bytes).unwrap();
            assert_eq!(seen.len(), 2);
            assert!(found.torn);
            assert_eq!(found.complete_len, whole.len() as u64);
        }
        // A whole line over the limit, a NUL byte in a whole line and an interrupted split are errors.
        let long_line = [whole.as_slice(), &garbage, b"\n"].concat();
        assert!(texts(&long_line).unwrap_err().to_string().starts_with("j:3: a line longer than"));
        assert!(texts(b"{\"a\":1}\n\0\n").unwrap_err().to_string().starts_with("j:2: binary data"));
        let interrupted = [&split[..first_part], b"{\"trial\":0}\n"].concat();
        assert!(texts(&interrupted).unwrap_err().to_string().contains("j:2: the split lines from line 1"));
    }
}

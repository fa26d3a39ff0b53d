//! The journal's lines on disk. Every line is one JSON value of at most
//! [`MAX_LINE_BYTES`]; a longer JSON text (a header over many thousands of sequences) is
//! written as consecutive part lines, `{"part":"<text>"}` ... `{"part":"<text>","end":true}`,
//! whose strings joined give it back, up to [`MAX_TEXT_BYTES`] in all. [`Texts`] reads a file
//! line by line and parses each JSON text as it streams, split lines included, so memory
//! holds one line and what is parsed, never the joined text. An unterminated last line, or
//! part lines without their last part at the end, of any size, are a torn tail: where it
//! starts is returned, and the writer cuts it there.

use crate::error::{Result, TuneError};
use mottrack_core::error::InputError;
use mottrack_data::mot::text::MAX_LINE_BYTES;
use serde::de::{DeserializeOwned, DeserializeSeed};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// The most text of one part line (its JSON string at most doubles it).
const PART_BYTES: usize = 256 * 1024;

/// The longest JSON text of one journal record, header or trial (32 MiB: room for a header of
/// over 30 000 sequences with 200-character names). Split lines joining to more are refused
/// (the writer never writes them). Parsed, a header can take about 25 times its text (one list
/// of small numbers); a trial is decoded within its header's lengths ([`crate::journal_decode`]).
pub(crate) const MAX_TEXT_BYTES: usize = 32 << 20;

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
/// [`MAX_LINE_BYTES`]; `None` when it is longer than [`MAX_TEXT_BYTES`].
pub(crate) fn encode(json: &str) -> Result<Option<Vec<u8>>> {
    if json.len() > MAX_TEXT_BYTES {
        return Ok(None);
    }
    let mut bytes = Vec::with_capacity(json.len() + 1);
    if json.len() <= MAX_LINE_BYTES {
        bytes.extend_from_slice(json.as_bytes());
        bytes.push(b'\n');
        return Ok(Some(bytes));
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
    Ok(Some(bytes))
}

/// What [`Texts`] found after the last whole JSON text.
#[derive(Debug)]
pub(crate) struct Tail {
    /// Byte length of the whole texts (a torn tail starts there).
    pub complete_len: u64,
    /// Whether a torn tail follows.
    pub torn: bool,
    /// The file's first bytes (at most 64), to tell a torn header from another kind of file.
    pub head: Vec<u8>,
}

/// The JSON texts of a journal, read and parsed one at a time ([`Texts::next`]).
pub(crate) struct Texts<'p, R> {
    path: &'p Path,
    reader: BufReader<R>,
    head: Vec<u8>,
    /// The last line read (without its line end), while within the limit.
    line: Vec<u8>,
    /// Lines read so far.
    lines: usize,
    /// Bytes read so far.
    offset: u64,
    /// Where the last whole text ends.
    complete_len: u64,
    /// Whether the end of the file was reached.
    ended: bool,
}

impl<'p, R: Read> Texts<'p, R> {
    pub(crate) fn new(path: &'p Path, reader: R) -> Self {
        Self {
            path,
            reader: BufReader::with_capacity(64 * 1024, reader),
            head: Vec::new(),
            line: Vec::new(),
            lines: 0,
            offset: 0,
            complete_len: 0,
            ended: false,
        }
    }

    /// The next JSON text parsed as `T`, with the number of its first line: `None` at the end
    /// of the file or at a torn tail. A complete line with a NUL byte, over
    /// [`MAX_LINE_BYTES`] or not UTF-8 is an error naming it; so is a part line that is not
    /// one, a line that interrupts split lines, or split lines over [`MAX_TEXT_BYTES`]. A text
    /// that is not a `T` is returned as its parse error, for the caller to word.
    pub(crate) fn next<T: DeserializeOwned>(&mut self) -> Result<Option<(usize, serde_json::Result<T>)>> {
        self.next_seed(std::marker::PhantomData::<T>)
    }

    /// [`Texts::next`], the text parsed with `seed` as it streams.
    pub(crate) fn next_seed<S, T>(&mut self, seed: S) -> Result<Option<(usize, serde_json::Result<T>)>>
    where
        S: for<'de> DeserializeSeed<'de, Value = T>,
    {
        if !self.read_line()? {
            return Ok(None);
        }
        let number = self.lines;
        if !self.line.starts_with(PART_START) {
            let mut deserializer = serde_json::Deserializer::from_str(self.text()?);
            let parsed = seed.deserialize(&mut deserializer).and_then(|value| deserializer.end().map(|()| value));
            self.complete_len = self.offset;
            return Ok(Some((number, parsed)));
        }
        let mut parts =
            Parts { texts: self, first_line: number, text: String::new(), at: 0, total: 0, state: State::Open };
        parts.load()?;
        let parsed = {
            let mut deserializer = serde_json::Deserializer::from_reader(&mut parts);
            seed.deserialize(&mut deserializer).and_then(|value| deserializer.end().map(|()| value))
        };
        // What the parser left of the split lines (all of them after an error) is read too.
        while let State::Open = parts.state {
            parts.at = parts.text.len();
            parts.advance();
        }
        match std::mem::replace(&mut parts.state, State::Open) {
            State::Failed(error) => Err(error),
            State::Torn => Ok(None),
            State::Open | State::Ended => {
                self.complete_len = self.offset;
                Ok(Some((number, parsed)))
            }
        }
    }

    /// Where the whole texts end, and whether a torn tail follows (after [`Texts::next`]
    /// returned `None`).
    pub(crate) fn tail(self) -> Tail {
        Tail { complete_len: self.complete_len, torn: self.complete_len < self.offset, head: self.head }
    }

    fn bad(&self, line: usize, message: String) -> TuneError {
        TuneError::Journal(InputError::line(self.path, line, message))
    }

    /// The last line as text.
    fn text(&self) -> Result<&str> {
        std::str::from_utf8(&self.line).map_err(|_| {
            self.bad(
                self.lines,
                "not a mottrack tune journal (not UTF-8 text); choose another --journal or delete the file".into(),
            )
        })
    }

    /// Reads the next complete line into `line`; `false` at the end of the file (an
    /// unterminated last line, of any size, is left unread as a torn tail).
    fn read_line(&mut self) -> Result<bool> {
        let path = self.path;
        let io = |e: std::io::Error| TuneError::Journal(InputError::file(path, format!("cannot read journal: {e}")));
        self.line.clear();
        let mut length = 0_usize;
        loop {
            if self.ended {
                return Ok(false);
            }
            let buffer = self.reader.fill_buf().map_err(io)?;
            if buffer.is_empty() {
                self.ended = true;
                return Ok(false);
            }
            if self.head.len() < 64 {
                self.head.extend_from_slice(&buffer[..buffer.len().min(64 - self.head.len())]);
            }
            let (taken, ended) = match buffer.iter().position(|&b| b == b'\n') {
                Some(end) => (end + 1, true),
                None => (buffer.len(), false),
            };
            let piece = &buffer[..taken - usize::from(ended)];
            if length + piece.len() <= MAX_LINE_BYTES {
                self.line.extend_from_slice(piece);
            }
            length += piece.len();
            self.reader.consume(taken);
            self.offset += taken as u64;
            if ended {
                break;
            }
        }
        self.lines += 1;
        if length > MAX_LINE_BYTES {
            let message = format!("a line longer than {MAX_LINE_BYTES} bytes: not a mottrack tune journal");
            return Err(self.bad(self.lines, message));
        }
        if self.line.contains(&0) {
            return Err(TuneError::Journal(mottrack_data::mot::text::binary_line_error(self.path, self.lines)));
        }
        Ok(true)
    }
}

/// Where a run of split lines stands.
enum State {
    /// More parts follow.
    Open,
    /// The last part was read.
    Ended,
    /// The file ended before the last part.
    Torn,
    /// A line that is no part, or too much text.
    Failed(TuneError),
}

/// The text of split lines as a stream, one part line at a time.
struct Parts<'t, 'p, R> {
    texts: &'t mut Texts<'p, R>,
    first_line: usize,
    /// The current part's text and how much of it was read.
    text: String,
    at: usize,
    /// Text of all parts so far.
    total: usize,
    state: State,
}

impl<R: Read> Parts<'_, '_, R> {
    /// Takes the part of the last line read.
    fn load(&mut self) -> Result<()> {
        let texts = &*self.texts;
        let part: Part<'_> = serde_json::from_str(texts.text()?)
            .map_err(|e| texts.bad(texts.lines, format!("not a journal part line: {e}")))?;
        self.total += part.part.len();
        if self.total > MAX_TEXT_BYTES {
            return Err(texts.bad(
                self.first_line,
                format!("split lines of more than {MAX_TEXT_BYTES} bytes, the most one journal record holds"),
            ));
        }
        self.text.clear();
        self.text.push_str(&part.part);
        self.at = 0;
        if part.end {
            self.state = State::Ended;
        }
        Ok(())
    }

    /// Moves on to the next part line once the current part is read.
    fn advance(&mut self) {
        while self.at == self.text.len() && matches!(self.state, State::Open) {
            self.state = match self.texts.read_line() {
                Err(error) => State::Failed(error),
                Ok(false) => State::Torn,
                Ok(true) if !self.texts.line.starts_with(PART_START) => {
                    let message = format!("the split lines from line {} end without their last part", self.first_line);
                    State::Failed(self.texts.bad(self.texts.lines, message))
                }
                Ok(true) => match self.load() {
                    Ok(()) => continue,
                    Err(error) => State::Failed(error),
                },
            };
        }
    }
}

impl<R: Read> Read for Parts<'_, '_, R> {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        self.advance();
        let rest = &self.text.as_bytes()[self.at..];
        let count = rest.len().min(buffer.len());
        buffer[..count].copy_from_slice(&rest[..count]);
        self.at += count;
        Ok(count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(bytes: &[u8]) -> Result<(Vec<(serde_json::Value, usize)>, Tail)> {
        let mut seen = Vec::new();
        let mut reader = Texts::new(Path::new("j"), bytes);
        while let Some((line, value)) = reader.next::<serde_json::Value>()? {
            seen.push((value.unwrap(), line));
        }
        Ok((seen, reader.tail()))
    }

    fn encoded(json: &str) -> Vec<u8> {
        encode(json).unwrap().unwrap()
    }

    #[test]
    fn long_texts_are_split_into_bounded_lines_and_read_back_whole() {
        let long = format!("{{\"x\":\"{}é\\\"\"}}", "ab\\\"".repeat(MAX_LINE_BYTES / 2));
        let mut bytes = encoded("{\"header\":1}");
        bytes.extend(encoded(&long));
        bytes.extend(encoded("{\"trial\":0}"));
        assert!(bytes.split(|&b| b == b'\n').all(|l| l.len() <= MAX_LINE_BYTES));
        let (seen, tail) = texts(&bytes).unwrap();
        assert_eq!(seen.len(), 3);
        assert_eq!(seen[1].0, serde_json::from_str::<serde_json::Value>(&long).unwrap());
        let long_lines = encoded(&long).iter().filter(|&&b| b == b'\n').count();
        assert!(long_lines > 1);
        assert_eq!((seen[0].1, seen[1].1, seen[2].1), (1, 2, 2 + long_lines));
        assert!(!tail.torn && tail.complete_len == bytes.len() as u64);
        // Short texts are written as they are; a text over the bound is not written.
        assert_eq!(encoded("{\"a\":1}"), b"{\"a\":1}\n");
        assert!(encode(&" ".repeat(MAX_TEXT_BYTES + 1)).unwrap().is_none());
    }

    #[test]
    fn torn_tails_of_any_size_start_where_the_whole_lines_end() {
        let mut whole = encoded("{\"header\":1}");
        whole.extend(encoded("{\"trial\":0}"));
        let split = encoded(&format!("{{\"x\":\"{}\"}}", "y".repeat(MAX_LINE_BYTES + 10)));
        let garbage = vec![b'z'; MAX_LINE_BYTES + 5];
        let first_part = split.iter().position(|&b| b == b'\n').unwrap() + 1;
        let broken = encoded(&format!("{{\"x\":\"{}\"]]]", "y".repeat(MAX_LINE_BYTES + 10)));
        let tails = [&b"{"[..], &b"{\"trial\":1,\"par"[..], &garbage, &split[..first_part], &split[..split.len() - 1]];
        for tail in tails.into_iter().chain([&broken[..broken.len() - 1]]) {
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
        // Whole split lines that are not JSON are the parse error of their first line.
        let mut reader = Texts::new(Path::new("j"), &broken[..]);
        let (line, parsed) = reader.next::<serde_json::Value>().unwrap().unwrap();
        assert!(line == 1 && parsed.is_err());
    }

    #[test]
    fn split_lines_over_the_record_bound_are_refused_naming_their_first_line() {
        let part = format!("{{\"part\":\"{}\"}}\n", "y".repeat(PART_BYTES));
        let count = MAX_TEXT_BYTES / PART_BYTES + 1;
        let bytes = [b"{\"header\":1}\n".as_slice(), &part.repeat(count).into_bytes()].concat();
        let error = texts(&bytes).unwrap_err().to_string();
        assert!(error.starts_with("j:2: split lines of more than 33554432 bytes"), "{error}");
        // Within the bound, the same lines without their last part are a torn tail.
        let bytes = [b"{\"header\":1}\n".as_slice(), &part.repeat(3).into_bytes()].concat();
        assert!(texts(&bytes).unwrap().1.torn);
    }
}

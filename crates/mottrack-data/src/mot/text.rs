//! The limits every text reader applies (gt.txt, det.txt, result files, `seqinfo.ini`,
//! tracker configs): binary data (a NUL byte) and lines longer than [`MAX_LINE_BYTES`] are
//! refused at once, naming the file and line, and an error quotes at most
//! `mottrack_core::error::QUOTE_CHARS` characters of a bad field, on one line
//! (`mottrack_core::error::quote`). [`read`] checks while it reads, in chunks, so a
//! huge file of zeros or one endless line fails after the first megabyte, not after the
//! whole file is in memory.

use mottrack_core::error::InputError;
use std::io::Read;
use std::path::Path;

/// The longest line accepted, in bytes (without its line end): 1 MiB.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The size of the chunks [`read`] reads and checks.
const CHUNK: usize = 64 * 1024;

/// How much [`read_into`] reads before it trusts the file's size enough to allocate it all.
const EARLY_BYTES: usize = 2 << 20;

/// The 1-based line holding byte `offset` of `bytes` (line ends: `\n`, `\r\n`, `\r`).
pub fn line_of(bytes: &[u8], offset: usize) -> usize {
    let before = &bytes[..offset.min(bytes.len())];
    let mut line = 1;
    for (index, &byte) in before.iter().enumerate() {
        if byte == b'\n' || (byte == b'\r' && before.get(index + 1) != Some(&b'\n')) {
            line += 1;
        }
    }
    line
}

/// The error for the NUL byte at `offset` of `bytes`: binary data, naming the line.
pub(crate) fn nul_error(path: &Path, bytes: &[u8], offset: usize) -> InputError {
    InputError::line(path, line_of(bytes, offset), "binary data (a NUL byte), not a text file")
}

/// [`check`]'s error for binary data (a NUL byte) on line `line`, for a reader that counts
/// its own lines.
pub fn binary_line_error(path: &Path, line: usize) -> InputError {
    InputError::line(path, line, "binary data (a NUL byte), not a text file")
}

fn long_line_error(path: &Path, bytes: &[u8], line_start: usize) -> InputError {
    InputError::line(
        path,
        line_of(bytes, line_start),
        format!("line longer than {MAX_LINE_BYTES} bytes (1 MiB), not a MOTChallenge text file"),
    )
}

fn is_line_end(byte: &u8) -> bool {
    *byte == b'\n' || *byte == b'\r'
}

/// Tracks the length of the current line over consecutive chunks of a file.
#[derive(Debug, Default)]
struct LineLength {
    /// Offset of the first byte of the current (unfinished) line.
    start: usize,
}

impl LineLength {
    /// Checks the chunk `bytes[from..]` (the bytes before `from` were checked already).
    fn check(&mut self, path: &Path, bytes: &[u8], from: usize) -> Result<(), InputError> {
        let chunk = &bytes[from..];
        if let Some(offset) = memchr0(chunk) {
            return Err(nul_error(path, bytes, from + offset));
        }
        match chunk.iter().position(is_line_end) {
            None => {
                if bytes.len() - self.start > MAX_LINE_BYTES {
                    return Err(long_line_error(path, bytes, self.start));
                }
            }
            Some(first) => {
                if from + first - self.start > MAX_LINE_BYTES {
                    return Err(long_line_error(path, bytes, self.start));
                }
                // Lines wholly inside the chunk are shorter than a chunk, and so than the limit.
                let last = chunk.iter().rposition(is_line_end).unwrap_or(first);
                self.start = from + last + 1;
            }
        }
        Ok(())
    }
}

/// The offset of the first NUL byte.
pub(crate) fn memchr0(bytes: &[u8]) -> Option<usize> {
    if bytes.contains(&0) { bytes.iter().position(|&b| b == 0) } else { None }
}

/// Checks bytes already in memory: no NUL byte, no line longer than [`MAX_LINE_BYTES`].
pub fn check(path: &Path, bytes: &[u8]) -> Result<(), InputError> {
    if let Some(offset) = memchr0(bytes) {
        return Err(nul_error(path, bytes, offset));
    }
    if bytes.len() <= MAX_LINE_BYTES {
        return Ok(());
    }
    let mut start = 0;
    for (offset, _) in bytes.iter().enumerate().filter(|(_, b)| is_line_end(b)) {
        if offset - start > MAX_LINE_BYTES {
            return Err(long_line_error(path, bytes, start));
        }
        start = offset + 1;
    }
    if bytes.len() - start > MAX_LINE_BYTES {
        return Err(long_line_error(path, bytes, start));
    }
    Ok(())
}

/// Reads the file at `path` into `buffer` (cleared first), checking each chunk as it comes
/// ([`check`]'s rules), so a bad file fails after at most about 1 MiB. `io_message` makes
/// the message of an I/O error (a missing file, a folder).
pub fn read_into(
    path: &Path,
    buffer: &mut Vec<u8>,
    io_message: impl Fn(&std::io::Error) -> String,
) -> Result<(), InputError> {
    buffer.clear();
    let io_error = |e: std::io::Error| InputError::file(path, io_message(&e));
    let mut file = crate::io::entry::open_input(path).map_err(io_error)?;
    let mut size_hint = 0;
    if let Ok(metadata) = file.metadata() {
        size_hint = usize::try_from(metadata.len()).unwrap_or(usize::MAX);
    }
    // The first 2 MiB at most until they have passed the checks, then the rest in one go:
    // a bad file costs little memory, a good one is not copied while the buffer grows.
    buffer.reserve(size_hint.saturating_add(1).min(EARLY_BYTES));
    let mut line = LineLength::default();
    loop {
        let from = buffer.len();
        if from >= EARLY_BYTES && from < size_hint && buffer.capacity() < size_hint + 1 {
            buffer.reserve(size_hint + 1 - from);
        }
        // Into the spare capacity, which is not zeroed first (`read_to_end` reads into
        // uninitialised memory); at most a chunk, so that each chunk is checked as it comes.
        let spare = buffer.capacity() - from;
        let limit = if spare > 0 { spare.min(CHUNK) } else { CHUNK };
        let read = match (&mut file).take(limit as u64).read_to_end(buffer) {
            Ok(read) => read,
            Err(e) => {
                buffer.truncate(from);
                return Err(io_error(e));
            }
        };
        buffer.truncate(from + read);
        if read == 0 {
            return Ok(());
        }
        line.check(path, buffer, from)?;
    }
}

/// [`read_into`] a new buffer.
pub fn read(path: &Path, io_message: impl Fn(&std::io::Error) -> String) -> Result<Vec<u8>, InputError> {
    let mut buffer = Vec::new();
    read_into(path, &mut buffer, io_message)?;
    Ok(buffer)
}

/// [`read`] as UTF-8 text, without a leading UTF-8 byte-order mark.
pub fn read_string(path: &Path, io_message: impl Fn(&std::io::Error) -> String) -> Result<String, InputError> {
    let bytes = read(path, io_message)?;
    utf8_text(path, bytes)
}

/// [`read_string`] of a file that is small when it is the one expected (a run's
/// `config.toml`): one over `max_bytes` is refused (`is over N bytes`) after reading at most
/// one byte more, so a file that never ends costs no more memory than that.
pub fn read_small_string(
    path: &Path,
    max_bytes: u64,
    io_message: impl Fn(&std::io::Error) -> String,
) -> Result<String, InputError> {
    let io_error = |e: std::io::Error| InputError::file(path, io_message(&e));
    let file = crate::io::entry::open_input(path).map_err(io_error)?;
    let mut bytes = Vec::new();
    file.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(io_error)?;
    if bytes.len() as u64 > max_bytes {
        return Err(InputError::file(path, format!("is over {max_bytes} bytes, too large to be read")));
    }
    check(path, &bytes)?;
    utf8_text(path, bytes)
}

fn utf8_text(path: &Path, bytes: Vec<u8>) -> Result<String, InputError> {
    match String::from_utf8(bytes) {
        Ok(text) => Ok(match text.strip_prefix('\u{feff}') {
            Some(rest) => rest.to_string(),
            None => text,
        }),
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            Err(InputError::line(path, line_of(&bytes, offset), "not UTF-8 text"))
        }
    }
}

/// The fields of a (trimmed) line of a MOT text file: split at commas, each trimmed, when it
/// has one, else at whitespace (BoxMOT's `frame x1 y1 x2 y2 conf cls`).
pub fn fields(line: &str) -> Vec<&str> {
    if line.contains(',') { line.split(',').map(str::trim).collect() } else { line.split_whitespace().collect() }
}

/// The first `N` of `fields` (at least `N`) as finite numbers, or the 1-based column and the
/// text of the first that is not one (each reader words its own message).
pub fn finite_numbers<'a, const N: usize>(fields: &[&'a str]) -> Result<[f64; N], (usize, &'a str)> {
    assert!(fields.len() >= N, "finite_numbers: {} fields, {N} wanted", fields.len());
    let mut values = [0.0; N];
    for (column, (slot, field)) in values.iter_mut().zip(fields).enumerate() {
        *slot = field.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or((column + 1, *field))?;
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::error::{QUOTE_CHARS, quote};

    #[test]
    fn a_small_file_is_read_whole_and_a_larger_one_refused_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("config.toml");
        std::fs::write(&path, "\u{feff}a = 1\n").unwrap();
        let read = |max| read_small_string(&path, max, |e| e.to_string());
        assert_eq!(read(9).unwrap(), "a = 1\n", "9 bytes with the byte-order mark");
        let error = read(8).unwrap_err().to_string();
        assert!(error.contains("config.toml") && error.ends_with("is over 8 bytes, too large to be read"), "{error}");
        std::fs::write(&path, b"a\0").unwrap();
        assert!(read(9).unwrap_err().to_string().contains("binary data"));
        let error = read_small_string(Path::new("/dev/zero"), 9, |e| e.to_string()).unwrap_err().to_string();
        assert!(error.ends_with("is a device, not a file"), "{error}");
    }

    #[test]
    fn quotes_are_short_and_one_line() {
        assert_eq!(quote(b"abc"), "\"abc\"");
        assert_eq!(quote(b"a\nb"), "\"a\\nb\"");
        let long = "x".repeat(1000);
        let quoted = quote(long.as_bytes());
        assert_eq!(quoted, format!("\"{}\"...", "x".repeat(QUOTE_CHARS)));
    }

    #[test]
    fn fields_split_at_commas_or_whitespace_and_numbers_must_be_finite() {
        assert_eq!(fields("1, 2 ,3"), ["1", "2", "3"]);
        assert_eq!(fields("1  2\t3"), ["1", "2", "3"]);
        assert_eq!(fields("1,,3"), ["1", "", "3"]);
        assert_eq!(finite_numbers::<2>(&["1", "2.5", "x"]), Ok([1.0, 2.5]));
        assert_eq!(finite_numbers::<3>(&["1", "inf", "x"]), Err((2, "inf")));
        assert_eq!(finite_numbers::<2>(&["NaN", "1"]), Err((1, "NaN")));
    }

    #[test]
    fn line_numbers_count_every_line_end() {
        assert_eq!(line_of(b"a\nb\r\nc\rd", 7), 4);
        assert_eq!(line_of(b"a\r\nb", 1), 1);
        assert_eq!(line_of(b"a\r\nb", 3), 2);
    }

    #[test]
    fn nul_bytes_and_long_lines_are_refused_in_memory() {
        let path = Path::new("f.txt");
        assert!(check(path, b"1,2\n3,4\n").is_ok());
        assert_eq!(
            check(path, b"1,2\n3\0").unwrap_err().to_string(),
            "f.txt:2: binary data (a NUL byte), not a text file"
        );
        let mut long = b"1,2\n".to_vec();
        long.extend(std::iter::repeat_n(b'7', MAX_LINE_BYTES + 1));
        assert!(check(path, &long).unwrap_err().to_string().starts_with("f.txt:2: line longer than 1048576 bytes"));
        long.truncate(4 + MAX_LINE_BYTES);
        long.extend(b"\r\n");
        assert!(check(path, &long).is_ok(), "exactly the limit is fine");
    }
}

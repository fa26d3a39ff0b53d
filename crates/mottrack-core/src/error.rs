//! Typed input errors: every problem found in a file names the file and, where it
//! applies, the 1-based line (text files) or row (`.npy` files).

use std::fmt;
use std::path::{Path, PathBuf};

/// The most characters of a bad field (or a name the user gave) that a message quotes.
pub const QUOTE_CHARS: usize = 80;

/// At most [`QUOTE_CHARS`] characters of `text`, escaped as Rust escapes a string (so on one
/// line whatever it holds), without quotes, then `...` if it was longer.
pub fn excerpt(text: &str) -> String {
    let (escaped, more) = escaped_head(text);
    if more { format!("{escaped}...") } else { escaped }
}

/// [`excerpt`] of `text` (read as UTF-8, lossily) in double quotes: the one way an error
/// message quotes a field of an input file or a name the user gave.
pub fn quote(text: &[u8]) -> String {
    quote_str(&String::from_utf8_lossy(text))
}

/// [`quote`] of a string.
pub fn quote_str(text: &str) -> String {
    let (escaped, more) = escaped_head(text);
    if more { format!("\"{escaped}\"...") } else { format!("\"{escaped}\"") }
}

/// The first [`QUOTE_CHARS`] characters of `text` escaped as `{:?}` escapes them, without
/// the quotes, and whether `text` had more.
fn escaped_head(text: &str) -> (String, bool) {
    let mut chars = text.chars();
    let head: String = chars.by_ref().take(QUOTE_CHARS).collect();
    let more = chars.next().is_some();
    let debug = format!("{head:?}");
    (debug[1..debug.len() - 1].to_string(), more)
}

/// Where in a file a problem was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// The file as a whole (missing, empty, bad header).
    File,
    /// A 1-based line of a text file.
    Line(usize),
    /// A 1-based data row of a `.npy` matrix.
    Row(usize),
}

/// An error in a user-supplied input file.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    pub path: PathBuf,
    pub location: Location,
    /// What is wrong, in one sentence without trailing period.
    pub message: String,
}

impl InputError {
    /// A problem with the file as a whole.
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        Self { path: path.to_path_buf(), location: Location::File, message: message.into() }
    }

    /// A problem on a 1-based line of a text file.
    pub fn line(path: &Path, line: usize, message: impl Into<String>) -> Self {
        Self { path: path.to_path_buf(), location: Location::Line(line), message: message.into() }
    }

    /// A problem in a 1-based row of a `.npy` matrix.
    pub fn row(path: &Path, row: usize, message: impl Into<String>) -> Self {
        Self { path: path.to_path_buf(), location: Location::Row(row), message: message.into() }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Location::File => write!(f, "{}: {}", self.path.display(), self.message),
            Location::Line(line) => write!(f, "{}:{}: {}", self.path.display(), line, self.message),
            Location::Row(row) => write!(f, "{}: row {}: {}", self.path.display(), row, self.message),
        }
    }
}

impl std::error::Error for InputError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_are_short_and_one_line() {
        assert_eq!(quote_str("a\nb"), "\"a\\nb\"");
        assert_eq!(excerpt("a\nb"), "a\\nb");
        let long = "x".repeat(200);
        assert_eq!(quote_str(&long), format!("\"{}\"...", "x".repeat(QUOTE_CHARS)));
        assert_eq!(excerpt(&long), format!("{}...", "x".repeat(QUOTE_CHARS)));
    }

    #[test]
    fn display_names_file_and_line() {
        let error = InputError::line(Path::new("a/det.txt"), 7, "expected 7 to 10 columns, found 3");
        assert_eq!(error.to_string(), "a/det.txt:7: expected 7 to 10 columns, found 3");
        let error = InputError::row(Path::new("x.npy"), 2, "NaN in column 4");
        assert_eq!(error.to_string(), "x.npy: row 2: NaN in column 4");
    }
}

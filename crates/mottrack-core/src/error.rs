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

/// The most characters of a path that a message shows.
pub const PATH_CHARS: usize = 256;

/// A path as every message shows it (a path the user gave may be 100 KB long or hold a
/// newline): its control and invisible layout characters escaped as names are
/// (`names::visible`), so on one line; one longer than [`PATH_CHARS`] characters
/// keeps its first and last halves around `...`, so that the file name stays.
/// `Path::display` is for files the program writes, not for messages.
pub trait ShowPath {
    /// The path shown in a message.
    fn shown(&self) -> String;
}

impl ShowPath for Path {
    fn shown(&self) -> String {
        let text = self.to_string_lossy();
        let count = text.chars().count();
        if count <= PATH_CHARS {
            return crate::visible::escape(&text);
        }
        let head: String = text.chars().take(PATH_CHARS / 2).collect();
        let tail: String = text.chars().skip(count - PATH_CHARS / 2).collect();
        format!("{}...{}", crate::visible::escape(&head), crate::visible::escape(&tail))
    }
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
            Location::File => write!(f, "{}: {}", self.path.shown(), self.message),
            Location::Line(line) => write!(f, "{}:{}: {}", self.path.shown(), line, self.message),
            Location::Row(row) => write!(f, "{}: row {}: {}", self.path.shown(), row, self.message),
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
    fn paths_are_shown_short_and_on_one_line_with_their_file_name() {
        assert_eq!(Path::new("a/det.txt").shown(), "a/det.txt");
        assert_eq!(Path::new("a\nb/det.txt").shown(), "a\\nb/det.txt");
        assert_eq!(Path::new("results[\"a\"]").shown(), "results[\"a\"]");
        let long = format!("/{}/det.txt", "x".repeat(100_000));
        let shown = Path::new(&long).shown();
        let half = PATH_CHARS / 2;
        assert_eq!(shown, format!("/{}...{}/det.txt", "x".repeat(half - 1), "x".repeat(half - 8)));
        let error = InputError::line(Path::new(&long), 3, "bad");
        assert_eq!(error.to_string(), format!("{shown}:3: bad"));
    }

    #[test]
    fn display_names_file_and_line() {
        let error = InputError::line(Path::new("a/det.txt"), 7, "expected 7 to 10 columns, found 3");
        assert_eq!(error.to_string(), "a/det.txt:7: expected 7 to 10 columns, found 3");
        let error = InputError::row(Path::new("x.npy"), 2, "NaN in column 4");
        assert_eq!(error.to_string(), "x.npy: row 2: NaN in column 4");
    }
}

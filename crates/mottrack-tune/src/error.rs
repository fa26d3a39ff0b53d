//! The one error type of `mottrack tune`'s library side: what went wrong, by kind, with a
//! message that names the file and line where there is one. `cli` formats it.

use std::fmt::Display;
use std::path::{Path, PathBuf};

/// A failed search, by the part that failed.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A file could not be read, created or written.
    /// The system's error is part of the message, not a `source` (it would print twice).
    #[error("{action} {}: {reason}", .path.display())]
    Io {
        /// What was attempted, e.g. "cannot read search space".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The system's error.
        reason: std::io::Error,
    },
    /// The search-space file is invalid (`file:line: what`).
    #[error("{0}")]
    Space(String),
    /// A config (the base, or one a trial's parameters give) is invalid.
    #[error("{0}")]
    Config(String),
    /// The journal is not a journal of this search, or is damaged.
    #[error("{0}")]
    Journal(String),
    /// An objective on the command line is unknown or repeated.
    #[error("{0}")]
    Objective(String),
    /// The tuning sequences could not be read: one message per file.
    #[error("{}", .0.join("\nerror: "))]
    Data(Vec<String>),
    /// Tracking or scoring a trial failed.
    #[error("{0}")]
    Trial(String),
    /// An output file (`best.toml`, `trials.csv`, ...) could not be written.
    #[error("{0}")]
    Output(String),
    /// The sampler refused a range or a value.
    #[error("{0}")]
    Sampler(String),
}

impl TuneError {
    /// An I/O failure on `path`.
    pub fn io<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> Self + 'a {
        move |reason| Self::Io { action, path: path.to_path_buf(), reason }
    }

    /// A config error from another module, with its whole cause chain on one line.
    pub fn config(error: impl Display) -> Self {
        Self::Config(format!("{error:#}"))
    }
}

/// `Result` with [`TuneError`].
pub type Result<T, E = TuneError> = std::result::Result<T, E>;

/// Returns early with `TuneError::$kind(format!(...))`.
macro_rules! fail {
    ($kind:ident, $($arg:tt)*) => {
        return Err($crate::error::TuneError::$kind(format!($($arg)*)))
    };
}
pub(crate) use fail;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_io_error_gives_its_reason_once() {
        let error = TuneError::io("cannot read journal", Path::new("jd"))(std::io::Error::other("Is a directory"));
        assert!(std::error::Error::source(&error).is_none());
        let shown = error.to_string();
        assert_eq!(shown, "cannot read journal jd: Is a directory");
    }

    #[test]
    fn each_failure_has_its_kind() {
        let known = vec!["HOTA".to_string()];
        assert!(matches!(crate::objective::parse_objectives("HOTTA", &known), Err(TuneError::Objective(_))));
        let space = crate::space::Space::parse("base = 3\n", "s.toml", Path::new("."));
        assert!(matches!(&space, Err(TuneError::Space(m)) if m.starts_with("s.toml:1: base must be a string")));
        let missing = crate::space::Space::read(Path::new("/nonexistent/space.toml"));
        assert!(matches!(&missing, Err(TuneError::Space(m)) if m.contains("cannot read search space")));
        let zeros = std::env::temp_dir().join(format!("mottrack-space-{}.toml", std::process::id()));
        std::fs::write(&zeros, vec![0u8; 4096]).unwrap();
        let binary = crate::space::Space::read(&zeros);
        std::fs::remove_file(&zeros).unwrap();
        assert!(matches!(&binary, Err(TuneError::Space(m)) if m.contains(":1: binary data")), "{binary:?}");
        let journal = std::env::temp_dir().join(format!("mottrack-journal-{}.jsonl", std::process::id()));
        std::fs::write(&journal, "not json\n").unwrap();
        let read = crate::journal::read(&journal);
        std::fs::remove_file(&journal).unwrap();
        assert!(matches!(&read, Err(TuneError::Journal(m)) if m.contains(":1: not a mottrack tune journal")));
    }
}

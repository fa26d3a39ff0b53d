//! The one error type of `mottrack tune`'s library side: what went wrong, by kind, with the
//! file and line where there is one. `cli` formats it.

use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_data::io::atomic::WriteError;
use mottrack_data::mot::benchmark::InferError;
use mottrack_data::mot::sequences::SequenceError;
use mottrack_eval::EvalError;
use mottrack_track::TrackError;
use mottrack_track::config::ConfigError;
use std::path::{Path, PathBuf};

/// A failed search, by the part that failed.
///
/// Wrapped errors are part of the message, never a `source` (the command line prints the
/// source chain, so they would print twice).
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A file could not be read, created or written.
    #[error("{action} {}: {reason}", .path.shown())]
    Io {
        /// What was attempted, e.g. "cannot read search space".
        action: &'static str,
        path: PathBuf,
        reason: std::io::Error,
    },
    /// The search-space file is invalid (or unreadable): its file, line and problem.
    #[error("{0}")]
    Space(InputError),
    /// A config (the base, or one a trial's parameters give) is invalid, or a parameter
    /// path names nothing in it.
    #[error("{0}")]
    Config(ConfigError),
    /// A config's TOML does not read as a config (`origin` names it).
    #[error("{origin}: {}", one_line(&.reason.to_string()))]
    ConfigToml { origin: String, reason: toml::de::Error },
    /// A config could not be written as TOML.
    #[error("cannot write the config as TOML: {0}")]
    ConfigWrite(toml::ser::Error),
    /// A config's TOML text does not read back to the same config.
    #[error("the config does not read back from its TOML text unchanged")]
    NotRoundTrip,
    /// A trial's parameters give an invalid config.
    #[error("trial {trial}: the parameters {params} give an invalid config: {reason}")]
    TrialConfig {
        trial: u64,
        /// The parameters as JSON.
        params: String,
        reason: Box<TuneError>,
    },
    /// The base config a space names is unreadable or invalid: the file (the space file,
    /// at its `base` line, or the base config file) and the problem.
    #[error("{0}")]
    BaseConfig(InputError),
    /// The journal file is unreadable, damaged or not a journal: its file, line and problem.
    #[error("{0}")]
    Journal(InputError),
    /// The journal is that of a search with another header.
    #[error(
        "{} is the journal of another search (its {differs} differs); choose another --journal or --out, or remove it",
        .journal.shown()
    )]
    OtherSearch {
        journal: PathBuf,
        /// The header field that differs.
        differs: &'static str,
    },
    /// A grid search without `--trials` whose grid has more points than a search runs.
    #[error(
        "{origin}: the grid has {points} points, more than the {max} trials a search runs at most; give --trials N to run its first N points (with --time-budget SECONDS to stop by time), fewer values per range, or --sampler random or tpe"
    )]
    GridTooLarge {
        /// The space file.
        origin: String,
        /// Grid points (`u128::MAX`: at least that many).
        points: u128,
        /// The most trials of a search.
        max: u64,
    },
    /// Another process holds the journal's lock (a search is writing it).
    #[error(
        "{} is the journal of a search that is running ({holder}): wait for it to finish, or give this search another --journal (or --out)",
        .journal.shown()
    )]
    JournalInUse {
        journal: PathBuf,
        /// Who holds it ("pid 1234"), as far as known.
        holder: String,
    },
    /// A path the search writes (the journal, an output file) is a link, a folder or a
    /// special file (a FIFO, a device).
    #[error("{}: is {what}, not a {expected} (a link is never followed); {fix}", .path.shown())]
    NotAFile {
        path: PathBuf,
        /// "a link", "a FIFO", ...
        what: &'static str,
        /// "regular file" or "folder".
        expected: &'static str,
        /// What to do, e.g. "a journal must be one: give another --journal".
        fix: &'static str,
    },
    /// A journal trial holds other parameters than this search draws for its id.
    #[error(
        "{}: trial {trial} has other parameters than this search draws; the journal is not of this search",
        .journal.shown()
    )]
    OtherParameters { journal: PathBuf, trial: u64 },
    /// A journal trial has no value for a parameter of the space.
    #[error("journal trial {trial} has no value for {param}")]
    MissingValue { trial: u64, param: String },
    /// A journal trial's value of a parameter is not a config value.
    #[error("journal trial {trial}: {param} = {value}: {reason}")]
    BadValue {
        trial: u64,
        param: String,
        /// The value as the journal holds it (JSON).
        value: String,
        reason: serde_json::Error,
    },
    /// A journal value lies outside its parameter's range.
    #[error("a journal value of {param} does not fit its range")]
    OutOfRange { param: String },
    /// A journal line could not be encoded.
    #[error("cannot encode a journal line: {0}")]
    JournalEncode(serde_json::Error),
    /// A journal record longer than the reader reads back: it is not written.
    #[error(
        "{}: {what} would take {bytes} bytes, over the {max} bytes one journal record may hold; tune fewer sequences, or shorten the space file",
        .journal.shown()
    )]
    JournalRecordTooLarge {
        journal: PathBuf,
        /// Which record.
        what: String,
        bytes: usize,
        max: usize,
    },
    /// An objective on the command line is not a TrackEval field.
    #[error(
        "unknown objective {objective:?}: use TrackEval field names, e.g. HOTA, IDF1, MOTA, AssA, -IDSW (known: {})",
        .known.join(", ")
    )]
    UnknownObjective {
        /// As given (with its `-`).
        objective: String,
        /// The valid field names.
        known: Vec<String>,
    },
    /// An objective is given twice.
    #[error("objective {field} is given twice")]
    RepeatedObjective { field: String },
    /// The tuning sequences could not be read: one error per file.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\nerror: "))]
    Data(Vec<InputError>),
    /// A search was given no tuning sequences.
    #[error("no tuning sequences")]
    NoSequences,
    /// The tuning sequences could not be found.
    #[error("{0}")]
    Sequences(Box<SequenceError>),
    /// The sequence names mix benchmarks, so no one set of evaluation rules applies.
    #[error("{0}")]
    Benchmark(Box<InferError>),
    /// Tracking or scoring a trial's config on a sequence failed.
    #[error("{config} / {sequence}: {reason}")]
    Trial { config: String, sequence: String, reason: Box<TrialFailure> },
    /// An output file (`best.toml`, `trials.csv`, ...) could not be written.
    #[error("{0:#}")]
    Output(WriteError),
    /// The TPE sampler refused a parameter's range.
    #[error("tpe range: {0:?}")]
    TpeRange(tpe::range::RangeError),
    /// The TPE sampler refused a journal value.
    #[error("tpe: {0:?}")]
    TpeTell(tpe::TellError),
}

impl TuneError {
    /// An I/O failure on `path`.
    pub fn io<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> Self + 'a {
        move |reason| Self::Io { action, path: path.to_path_buf(), reason }
    }

    /// A config error of the config module.
    pub fn config(error: ConfigError) -> Self {
        Self::Config(error)
    }
}

/// Why a trial's config could not be tracked or scored on a sequence.
#[derive(Debug, thiserror::Error)]
pub enum TrialFailure {
    #[error("{}", one_line(&format!("{0:#}", .0)))]
    Track(TrackError),
    #[error("{0}")]
    Eval(EvalError),
}

/// `text` on one line (TOML errors quote the offending line over several).
pub(crate) fn one_line(text: &str) -> String {
    text.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join(" ")
}

/// `Result` with [`TuneError`].
pub type Result<T, E = TuneError> = std::result::Result<T, E>;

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
        assert!(matches!(crate::objective::parse_objectives("HOTTA", &known), Err(TuneError::UnknownObjective { .. })));
        let space = crate::space::Space::parse("base = 3\n", "s.toml", Path::new("."));
        assert!(
            matches!(&space, Err(TuneError::Space(e)) if e.to_string().starts_with("s.toml:1: base must be a string"))
        );
        let missing = crate::space::Space::read(Path::new("/nonexistent/space.toml"));
        assert!(matches!(&missing, Err(TuneError::Space(e)) if e.to_string().contains("cannot read search space")));
        let zeros = std::env::temp_dir().join(format!("mottrack-space-{}.toml", std::process::id()));
        std::fs::write(&zeros, vec![0u8; 4096]).unwrap();
        let binary = crate::space::Space::read(&zeros);
        std::fs::remove_file(&zeros).unwrap();
        assert!(matches!(&binary, Err(TuneError::Space(e)) if e.to_string().contains(":1: binary data")), "{binary:?}");
        let journal = std::env::temp_dir().join(format!("mottrack-journal-{}.jsonl", std::process::id()));
        std::fs::write(&journal, "not json\n").unwrap();
        let read = crate::journal::read(&journal);
        std::fs::remove_file(&journal).unwrap();
        assert!(
            matches!(&read, Err(TuneError::Journal(e)) if e.to_string().contains(":1: not a mottrack tune journal"))
        );
    }
}

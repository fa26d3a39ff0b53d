//! The journal: a JSON-lines file, a header line describing the search and then one line
//! per finished trial, each written whole with one `write` and flushed. The header lists the
//! parameters, TrackEval fields and sequences once; a trial line holds its id and values
//! ([`crate::journal_format`]); a line over 1 MiB is written as part lines
//! ([`crate::journal_lines`]), and no record is over 32 MiB. A search holds a lock on the
//! journal itself while it writes it ([`lock`]), so two searches never write one journal.
//! Re-running the same command reads it back: finished trials are not run again, and a torn
//! tail (a run killed while writing) is ignored and cut off before new lines are appended. A
//! journal of another search (space, base config, sampler, seed, sequences, objectives or
//! shard) is refused.

use crate::error::{Result, TuneError};
use crate::journal_format::{self, HeaderLine, Layout};
use crate::journal_lines::{self, Texts};
pub use crate::journal_records::{Fields, Header, Scores, TrialRecord};
use mottrack_core::error::InputError;
use mottrack_data::io::lock::{LockError, LockedFile, lock_file};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Format version of the journals written (format 1 is still read).
pub(crate) const VERSION: u32 = journal_format::FORMAT;

/// The contents of a journal file.
#[derive(Debug, Clone)]
pub struct Contents {
    pub header: Header,
    /// Finished trials, by id.
    pub records: BTreeMap<u64, TrialRecord>,
    /// Byte length of the complete lines (a torn tail starts there).
    pub complete_len: u64,
    /// Whether a torn last line was found.
    pub torn: bool,
    /// How its trials are written.
    layout: Layout,
}

/// Reads the journal at `path` for merging: [`read_file`]'s rules, on a file opened without
/// following a link or blocking on a FIFO; `None` when it does not exist.
pub fn read(path: &Path) -> Result<Option<Contents>> {
    let metadata = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(reason) => return Err(TuneError::Io { action: "cannot read journal", path: path.to_path_buf(), reason }),
        Ok(metadata) => metadata,
    };
    refuse_special(path, &metadata)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(mottrack_data::io::lock::NO_FOLLOW_FLAGS);
    }
    let file = options.open(path).map_err(TuneError::io("cannot read journal", path))?;
    refuse_special(path, &file.metadata().map_err(TuneError::io("cannot read journal", path))?)?;
    read_file(&file, path)
}

/// What to do about a journal path that is not a regular file.
const JOURNAL_FIX: &str = "a journal must be one: give another --journal";

/// A journal must be a regular file: a link, folder, FIFO or device is refused.
fn refuse_special(path: &Path, metadata: &std::fs::Metadata) -> Result<()> {
    if metadata.file_type().is_file() {
        return Ok(());
    }
    Err(TuneError::NotAFile {
        path: path.to_path_buf(),
        what: mottrack_data::io::entry::what_is(&metadata.file_type()),
        expected: "regular file",
        fix: JOURNAL_FIX,
    })
}

/// The journal at `path` opened and locked for this search alone ([`lock_file`]'s rules):
/// another search holding it, or a path that is not a regular file, is an error at once.
pub(crate) fn lock(path: &Path) -> Result<LockedFile> {
    lock_file(path).map_err(|error| match error {
        LockError::FileHeld { path, holder } => TuneError::JournalInUse { journal: path, holder },
        LockError::NotAFile { path, what } => {
            TuneError::NotAFile { path, what, expected: "regular file", fix: JOURNAL_FIX }
        }
        LockError::Held { path, .. } => TuneError::JournalInUse { journal: path, holder: "holder unknown".into() },
        LockError::Io { action, path, reason } => TuneError::Io {
            action: if action == "lock" { "cannot lock journal" } else { "cannot open journal" },
            path,
            reason,
        },
    })
}

/// Reads a journal from `file` (at its start); `None` when it is empty or holds only the torn
/// start of a header (a run killed while creating it). Any other file that is not a journal
/// is an error, so `--journal notes.txt` never replaces a user's file. The complete lines
/// follow the text readers' rules (no NUL byte, none over 1 MiB); a torn tail of any size (a
/// run killed mid-write, often padded with NUL bytes after a power loss) is not read, and is
/// cut when the search appends.
pub(crate) fn read_file(file: &std::fs::File, path: &Path) -> Result<Option<Contents>> {
    let not_a_journal = |line: usize, why: &dyn std::fmt::Display| {
        TuneError::Journal(InputError::line(
            path,
            line,
            format!("not a mottrack tune journal ({why}); choose another --journal or delete the file"),
        ))
    };
    let mut texts = Texts::new(path, file);
    let Some((line, first)) = texts.next::<HeaderLine>()? else {
        return empty_or_torn_header(texts.tail().head, &not_a_journal);
    };
    let header = first
        .map_err(|e| not_a_journal(line, &format!("its first line is not a header: {e}")))?
        .header()
        .map_err(|why| TuneError::Journal(InputError::line(path, line, why)))?;
    let layout = Layout::of(&header);
    let mut records = BTreeMap::new();
    let seed = layout.seed();
    while let Some((line, json)) = texts.next_seed(&seed)? {
        let record = layout.decode(&seed, json).map_err(|why| TuneError::Journal(InputError::line(path, line, why)))?;
        if let Some(previous) = records.get(&record.trial) {
            if previous != &record {
                return Err(TuneError::Journal(InputError::line(
                    path,
                    line,
                    format!("trial {} appears twice with different contents", record.trial),
                )));
            }
            continue;
        }
        records.insert(record.trial, record);
    }
    let tail = texts.tail();
    Ok(Some(Contents { header, records, complete_len: tail.complete_len, torn: tail.torn, layout }))
}

/// `None` for a file that is empty or holds only the torn start of a header this program
/// writes first (whole or as the first part line, in either format); else an error.
fn empty_or_torn_header(
    head: Vec<u8>,
    not_a_journal: &dyn Fn(usize, &dyn std::fmt::Display) -> TuneError,
) -> Result<Option<Contents>> {
    let torn_header = [journal_format::FORMAT_1, journal_format::FORMAT].iter().any(|version| {
        let start = format!("{{\"header\":{{\"mottrack_tune\":{version},");
        let quoted = serde_json::Value::from(start.as_str()).to_string();
        let part_start = format!("{{\"part\":{}", &quoted[..quoted.len() - 1]);
        head.len() > 2
            && [start.as_bytes(), part_start.as_bytes()].iter().any(|s| s.starts_with(&head) || head.starts_with(s))
    });
    if head.is_empty() || torn_header {
        return Ok(None);
    }
    Err(not_a_journal(1, &"its first line is not a header"))
}

/// An open, locked journal that trial lines are appended to.
#[derive(Debug)]
pub(crate) struct Writer {
    file: std::fs::File,
    path: PathBuf,
    layout: Layout,
}

impl Writer {
    /// Starts the journal in `file` (emptied) with `header`.
    pub(crate) fn start(file: std::fs::File, path: &Path, header: &Header) -> Result<Self> {
        let line = journal_format::header_json(header).map_err(encode_error)?;
        let bytes =
            encoded(path, "the header (the space and base config texts, the sequence names and base scores)", &line)?;
        file.set_len(0).map_err(TuneError::io("cannot create journal", path))?;
        let mut writer = Self { file, path: path.to_path_buf(), layout: Layout::of(header) };
        writer.seek(0)?;
        writer.write(&bytes)?;
        Ok(writer)
    }

    /// Appends to `file`, read as `contents`, after its complete lines (a torn tail is cut),
    /// in its format.
    pub(crate) fn resume(file: std::fs::File, path: &Path, contents: &Contents) -> Result<Self> {
        let complete_len = contents.complete_len;
        file.set_len(complete_len).map_err(TuneError::io("cannot cut the torn line of", path))?;
        let mut writer = Self { file, path: path.to_path_buf(), layout: contents.layout.clone() };
        writer.seek(complete_len)?;
        Ok(writer)
    }

    fn seek(&mut self, offset: u64) -> Result<()> {
        use std::io::Seek;
        self.file.seek(std::io::SeekFrom::Start(offset)).map_err(TuneError::io("cannot open journal", &self.path))?;
        Ok(())
    }

    /// Appends one trial.
    pub(crate) fn record(&mut self, record: &TrialRecord) -> Result<()> {
        let line = self.layout.encode(record).map_err(encode_error)?;
        let bytes = encoded(&self.path, &format!("trial {}", record.trial), &line)?;
        self.write(&bytes)
    }

    /// Writes the lines of one record with one `write`.
    fn write(&mut self, bytes: &[u8]) -> Result<()> {
        self.file
            .write_all(bytes)
            .and_then(|()| self.file.flush())
            .map_err(TuneError::io("cannot write journal", &self.path))
    }
}

fn encode_error(why: String) -> TuneError {
    TuneError::JournalEncode(<serde_json::Error as serde::ser::Error>::custom(why))
}

/// The lines of `json`, the record `what`; one over the bound the reader reads is refused.
fn encoded(path: &Path, what: &str, json: &str) -> Result<Vec<u8>> {
    journal_lines::encode(json)?.ok_or_else(|| TuneError::JournalRecordTooLarge {
        journal: path.to_path_buf(),
        what: what.to_string(),
        bytes: json.len(),
        max: journal_lines::MAX_TEXT_BYTES,
    })
}

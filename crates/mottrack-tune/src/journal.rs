//! The journal: a JSON-lines file, a header line describing the search and then one line
//! per finished trial (id, parameters, per-sequence and combined metrics), each written
//! whole with one `write` and flushed. Re-running the same command reads it back: finished
//! trials are not run again, and a torn last line (a run killed while writing) is ignored and
//! cut off before new lines are appended. A journal of another search (space, base config,
//! sampler, seed, sequences, objectives or shard) is refused.

use crate::error::{Result, TuneError};
use mottrack_core::error::InputError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// TrackEval field name to value (counts are JSON integers).
pub type Fields = serde_json::Map<String, serde_json::Value>;

/// Format version of the header.
pub(crate) const VERSION: u32 = 1;

/// Metrics of one configuration: COMBINED and per sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    /// Every field of the combined result.
    pub combined: Fields,
    /// Every field per sequence.
    pub sequences: BTreeMap<String, Fields>,
}

/// What a search is: two journals can be merged (or resumed) only when these agree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`VERSION`].
    pub mottrack_tune: u32,
    /// Where the space was read from.
    pub space_origin: String,
    /// The space file's text.
    pub space: String,
    /// The base config's text.
    pub base_config: String,
    /// `grid`, `random` or `tpe`.
    pub sampler: String,
    pub seed: u64,
    /// The tpe batch size.
    pub tpe_batch: u64,
    /// Objective labels (`HOTA`, `-IDSW`).
    pub objectives: Vec<String>,
    /// The tuning sequences, sorted.
    pub sequences: Vec<String>,
    /// This journal's shard `[index, count]`.
    pub shard: [u64; 2],
    /// The base config's scores on the tuning sequences (a check that the data are the same).
    pub base_scores: Scores,
}

impl Header {
    /// The first field in which `self` and `other` describe different searches (the shard
    /// index excepted when `ignore_shard_index`).
    pub fn difference(&self, other: &Header, ignore_shard_index: bool) -> Option<&'static str> {
        if self.mottrack_tune != other.mottrack_tune {
            Some("format version")
        } else if self.space != other.space {
            Some("search space")
        } else if self.base_config != other.base_config {
            Some("base config")
        } else if self.sampler != other.sampler {
            Some("sampler")
        } else if self.seed != other.seed {
            Some("seed")
        } else if self.sampler == "tpe" && self.tpe_batch != other.tpe_batch {
            Some("tpe batch size")
        } else if self.objectives != other.objectives {
            Some("objectives")
        } else if self.sequences != other.sequences {
            Some("tuning sequences")
        } else if self.shard[1] != other.shard[1] || (!ignore_shard_index && self.shard[0] != other.shard[0]) {
            Some("shard")
        } else if self.base_scores != other.base_scores {
            Some("data (the base config scores differently)")
        } else {
            None
        }
    }
}

/// One finished trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Trial id (0-based over the whole search).
    pub trial: u64,
    /// Dotted path to value.
    pub params: serde_json::Map<String, serde_json::Value>,
    #[serde(flatten)]
    pub scores: Scores,
}

#[derive(Serialize, Deserialize)]
struct HeaderLine {
    header: Header,
}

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
}

/// Reads a journal; `None` when the file does not exist, is empty, or holds only the torn
/// start of a header line (a run killed while creating it). Any other file that is not a
/// journal is an error, so `--journal notes.txt` never replaces a user's file. The file is
/// read with the text readers' limits (a NUL byte or an endless line fails at once).
pub fn read(path: &Path) -> Result<Option<Contents>> {
    if std::fs::symlink_metadata(path).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound) {
        return Ok(None);
    }
    let bytes = read_bounded(path)?;
    let complete_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    // The text readers' rules apply to the complete lines; a torn last line (a run killed
    // mid-write, often padded with NUL bytes after a power loss) is cut, not refused.
    mottrack_data::mot::text::check(path, &bytes[..complete_len]).map_err(TuneError::Journal)?;
    let torn = complete_len < bytes.len();
    let not_a_journal = |line: usize, why: &dyn std::fmt::Display| {
        TuneError::Journal(InputError::line(
            path,
            line,
            format!("not a mottrack tune journal ({why}); choose another --journal or delete the file"),
        ))
    };
    if complete_len == 0 {
        // Nothing, or the torn start of the header this program writes first.
        let start = format!("{{\"header\":{{\"mottrack_tune\":{VERSION},");
        let torn_header =
            bytes.len() > 2 && (start.as_bytes().starts_with(&bytes) || bytes.starts_with(start.as_bytes()));
        if bytes.is_empty() || torn_header {
            return Ok(None);
        }
        return Err(not_a_journal(1, &"its first line is not a header"));
    }
    let text = std::str::from_utf8(&bytes[..complete_len])
        .map_err(|e| not_a_journal(mottrack_data::mot::text::line_of(&bytes, e.valid_up_to()), &"not UTF-8 text"))?;
    let mut lines = text.lines().enumerate();
    let Some((_, first)) = lines.next() else { return Ok(None) };
    let header: HeaderLine =
        serde_json::from_str(first).map_err(|e| not_a_journal(1, &format!("its first line is not a header: {e}")))?;
    let mut records = BTreeMap::new();
    for (index, line) in lines {
        let record: TrialRecord = serde_json::from_str(line)
            .map_err(|e| TuneError::Journal(InputError::line(path, index + 1, format!("not a trial record: {e}"))))?;
        if let Some(previous) = records.get(&record.trial) {
            if previous != &record {
                return Err(TuneError::Journal(InputError::line(
                    path,
                    index + 1,
                    format!("trial {} appears twice with different contents", record.trial),
                )));
            }
            continue;
        }
        records.insert(record.trial, record);
    }
    Ok(Some(Contents { header: header.header, records, complete_len: complete_len as u64, torn }))
}

/// The bytes of the journal at `path`, read in chunks: an unfinished last line longer than
/// [`mottrack_data::mot::text::MAX_LINE_BYTES`] (an endless line, `/dev/zero`) fails at once.
fn read_bounded(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let io = |e: std::io::Error| TuneError::Journal(InputError::file(path, format!("cannot read journal: {e}")));
    if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(TuneError::Journal(InputError::file(path, "cannot read journal: is a folder, not a file")));
    }
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    let mut chunk = vec![0_u8; 64 * 1024];
    let mut line_start = 0;
    loop {
        let n = file.read(&mut chunk).map_err(io)?;
        if n == 0 {
            return Ok(bytes);
        }
        let from = bytes.len();
        bytes.extend_from_slice(&chunk[..n]);
        if let Some(last) = bytes[from..].iter().rposition(|&b| b == b'\n') {
            line_start = from + last + 1;
        }
        if bytes.len() - line_start > mottrack_data::mot::text::MAX_LINE_BYTES {
            return Err(TuneError::Journal(InputError::line(
                path,
                mottrack_data::mot::text::line_of(&bytes, line_start),
                format!(
                    "a line longer than {} bytes: not a mottrack tune journal",
                    mottrack_data::mot::text::MAX_LINE_BYTES
                ),
            )));
        }
    }
}

/// An open journal that trial lines are appended to.
#[derive(Debug)]
pub(crate) struct Writer {
    file: std::fs::File,
    path: PathBuf,
}

impl Writer {
    /// Creates (or replaces) a journal with `header`.
    pub(crate) fn create(path: &Path, header: &Header) -> Result<Self> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(TuneError::io("cannot create", dir))?;
        }
        let file = std::fs::File::create(path).map_err(TuneError::io("cannot create journal", path))?;
        let mut writer = Self { file, path: path.to_path_buf() };
        let line = serde_json::to_string(&HeaderLine { header: header.clone() }).map_err(TuneError::JournalEncode)?;
        writer.write_line(&line)?;
        Ok(writer)
    }

    /// Opens an existing journal for appending after its complete lines (a torn tail is cut).
    pub(crate) fn append(path: &Path, complete_len: u64) -> Result<Self> {
        let file =
            std::fs::OpenOptions::new().write(true).open(path).map_err(TuneError::io("cannot open journal", path))?;
        file.set_len(complete_len).map_err(TuneError::io("cannot cut the torn line of", path))?;
        let mut writer = Self { file, path: path.to_path_buf() };
        use std::io::Seek;
        writer.file.seek(std::io::SeekFrom::End(0)).map_err(TuneError::io("cannot open journal", path))?;
        Ok(writer)
    }

    /// Appends one trial.
    pub(crate) fn record(&mut self, record: &TrialRecord) -> Result<()> {
        let line = serde_json::to_string(record).map_err(TuneError::JournalEncode)?;
        self.write_line(&line)
    }

    fn write_line(&mut self, line: &str) -> Result<()> {
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        self.file
            .write_all(&bytes)
            .and_then(|()| self.file.flush())
            .map_err(TuneError::io("cannot write journal", &self.path))
    }
}

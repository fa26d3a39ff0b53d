//! Submission zips for the MOTChallenge server: find the result files a benchmark expects
//! in a results folder, validate every one of them before anything is written, and pack
//! them at the zip root in a deterministic zip, written atomically.
//!
//! Which sequences a submission holds is [`Benchmark`]'s; [`results_file`] validates one
//! file, `archive` makes the deterministic zip bytes; [`pack`] ties them together.

mod archive;
pub mod results_file;

pub use archive::{ArchiveError, ArchiveReason};

use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_data::io::atomic::{WriteError, refuse_input, write_output};
use mottrack_data::io::entry::{Entry, is_hidden};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::seqinfo::SeqInfo;
use results_file::ResultsFileSummary;
use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

/// The file name of a sequence's results (`<SEQ>.txt`), in a results folder and at the zip root.
pub fn entry_name(sequence: &str) -> String {
    format!("{sequence}.txt")
}

/// One validated request to pack a submission.
#[derive(Debug, Clone)]
pub struct SubmitConfig {
    /// The folder holding the test-split result files `<SEQ>.txt`.
    pub results_dir: PathBuf,
    /// The benchmark whose sequences are expected.
    pub benchmark: Benchmark,
    /// The test split folder with `<SEQ>/seqinfo.ini`, to check frames against seqLength.
    pub mot_dir: Option<PathBuf>,
    /// The folder holding train-split result files to include too (MOT17 only).
    pub train_results_dir: Option<PathBuf>,
    /// Pack what is there instead of refusing when expected files are missing.
    pub allow_missing: bool,
    pub out: PathBuf,
}

/// One result file that went into the zip.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedSequence {
    /// The sequence name (the zip entry is `<name>.txt`).
    pub sequence: String,
    /// The file it came from.
    pub source: PathBuf,
    pub summary: ResultsFileSummary,
    /// The seqLength its frames were checked against, when a seqinfo.ini was found.
    pub sequence_length: Option<u32>,
}

/// What [`pack`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Packed {
    /// The packed files in zip order.
    pub sequences: Vec<PackedSequence>,
    /// Expected sequences that were absent (only with `allow_missing`).
    pub missing: Vec<String>,
    /// Files and folders in the results folders that are not result files (`config.toml`,
    /// hidden and temporary files, ...), each with the reason.
    pub skipped: Vec<(PathBuf, &'static str)>,
    pub out: PathBuf,
    /// The zip's size in bytes.
    pub zip_bytes: usize,
}

impl Packed {
    /// Rows over all packed files.
    pub fn total_rows(&self) -> usize {
        self.sequences.iter().map(|s| s.summary.rows).sum()
    }
}

/// Why nothing was written: every problem found, not just the first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rejection {
    /// Expected sequences without a result file.
    pub missing: Vec<String>,
    /// `.txt` files that are not an expected sequence, with the reason.
    pub unexpected: Vec<(PathBuf, String)>,
    /// Problems inside files (first problem per file), and unreadable seqinfo files.
    pub problems: Vec<InputError>,
}

impl Rejection {
    fn is_empty(&self) -> bool {
        self.missing.is_empty() && self.unexpected.is_empty() && self.problems.is_empty()
    }

    fn count(&self) -> usize {
        usize::from(!self.missing.is_empty()) + self.unexpected.len() + self.problems.len()
    }
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let count = self.count();
        write!(
            f,
            "the results do not validate ({count} problem{}), no zip written:",
            if count == 1 { "" } else { "s" }
        )?;
        if !self.missing.is_empty() {
            write!(
                f,
                "\n  missing {} result file{}: {} (pass --allow-missing to pack the others)",
                self.missing.len(),
                if self.missing.len() == 1 { "" } else { "s" },
                self.missing.join(", ")
            )?;
        }
        for (path, reason) in &self.unexpected {
            write!(f, "\n  {}: unexpected result file: {reason}", path.shown())?;
        }
        for problem in &self.problems {
            write!(f, "\n  {problem}")?;
        }
        Ok(())
    }
}

/// Why [`pack`] failed.
#[derive(Debug, thiserror::Error)]
pub enum SubmitError {
    /// The inputs do not validate; nothing was written.
    #[error("{0}")]
    Rejected(Rejection),
    /// `--results` holds several trackers' folders.
    #[error(
        "{} holds the results of {} trackers ({}); a submission is one tracker: pass --results {}",
        dir.shown(),
        names.len(),
        names.join(", "),
        dir.join(&names[0]).shown()
    )]
    SeveralTrackers {
        dir: PathBuf,
        /// The tracker folders in it.
        names: Vec<String>,
    },
    /// A results folder could not be listed.
    #[error("cannot read the results folder {}: {reason}", dir.shown())]
    Unreadable {
        dir: PathBuf,
        /// The operating system's reason.
        reason: std::io::Error,
    },
    /// No expected result file was found.
    #[error("no {benchmark} result files in {}, nothing to pack", dir.shown())]
    NothingToPack {
        benchmark: Benchmark,
        /// The results folder.
        dir: PathBuf,
    },
    /// The zip could not be made.
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    /// The zip could not be written, or would replace one of the files packed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// The folder of one tracker's result files that `dir` means: `dir` itself when it holds
/// `.txt` files, else its one subfolder that does (a results folder of `mottrack run` with
/// one variant), returned with that subfolder's name. Several such subfolders are an error
/// that names them.
pub fn tracker_folder(dir: &Path) -> Result<(PathBuf, Option<String>), SubmitError> {
    let has_txt = |folder: &Path| {
        std::fs::read_dir(folder)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .any(|e| e.path().is_file() && e.path().extension().is_some_and(|x| x == "txt"))
            })
            .unwrap_or(false)
    };
    if !dir.is_dir() || has_txt(dir) {
        return Ok((dir.to_path_buf(), None));
    }
    let trackers: Vec<(String, PathBuf)> =
        mottrack_data::mot::catalog::subfolders(dir).into_iter().filter(|(_, path)| has_txt(path)).collect();
    match trackers.as_slice() {
        [] => Ok((dir.to_path_buf(), None)),
        [(name, path)] => Ok((path.clone(), Some(name.clone()))),
        several => {
            let names: Vec<&str> = several.iter().map(|(n, _)| n.as_str()).collect();
            Err(SubmitError::SeveralTrackers {
                dir: dir.to_path_buf(),
                names: names.iter().map(|n| n.to_string()).collect(),
            })
        }
    }
}

/// A folder to take result files from, and the sequences expected in it.
struct Source {
    dir: PathBuf,
    expected: Vec<String>,
    split: Split,
}

/// The split a result file belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Split {
    Test,
    Train,
}

/// Validates the result files of `config` and, if all is well, writes the zip.
pub fn pack(config: &SubmitConfig) -> Result<Packed, SubmitError> {
    let mut sources = vec![Source {
        dir: config.results_dir.clone(),
        expected: config.benchmark.test_sequences(),
        split: Split::Test,
    }];
    if let Some(train_dir) = &config.train_results_dir {
        let train =
            Source { dir: train_dir.clone(), expected: config.benchmark.train_sequences(), split: Split::Train };
        if same_folder(train_dir, &config.results_dir) {
            sources[0].expected.extend(train.expected);
        } else {
            sources.push(train);
        }
    }

    let mut rejection = Rejection::default();
    let mut skipped = Vec::new();
    let mut found: Vec<(String, PathBuf, Split)> = Vec::new();
    let mut missing = Vec::new();
    for source in &sources {
        let listing = list_folder(&source.dir)?;
        let mut present = BTreeSet::new();
        for path in listing {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            if is_hidden(&name) {
                skipped.push((path, "a hidden or temporary file"));
                continue;
            }
            if path.extension().is_none_or(|e| e != "txt") {
                skipped.push((path, "not a .txt result file"));
                continue;
            }
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            if !source.expected.contains(&stem) {
                let reason = unexpected_reason(config, &stem);
                rejection.unexpected.push((path, reason));
                continue;
            }
            // Present, whatever it is: a folder, FIFO or link out of the folder named
            // `SEQ.txt` is reported as what it is, not as missing.
            present.insert(stem.clone());
            if let Some(problem) = Entry::of(&path, &source.dir).problem() {
                rejection.problems.push(InputError::file(&path, problem));
                continue;
            }
            let split = if config.benchmark.train_sequences().contains(&stem) { Split::Train } else { source.split };
            found.push((stem, path, split));
        }
        missing.extend(source.expected.iter().filter(|name| !present.contains(*name)).cloned());
    }
    missing.sort();
    if !config.allow_missing {
        rejection.missing = missing.clone();
    }

    let mut sequences = Vec::new();
    let mut entries = Vec::new();
    // The seqinfo.ini files read: inputs the zip may not replace.
    let mut infos_read: Vec<(PathBuf, String)> = Vec::new();
    for (sequence, path, split) in found {
        let sequence_length = match sequence_length(config, &sequence, split) {
            Ok(Some((length, info))) => {
                infos_read.push((info, format!("the seqinfo.ini of {sequence}")));
                Some(length)
            }
            Ok(None) => None,
            Err(problem) => {
                rejection.problems.push(problem);
                continue;
            }
        };
        // Bounded: a binary or huge file fails at its first NUL or over-long line.
        let mut bytes = Vec::new();
        if let Err(problem) = mottrack_data::mot::text::read_into(&path, &mut bytes, |e| format!("cannot read: {e}")) {
            rejection.problems.push(problem);
            continue;
        }
        let Ok(text) = std::str::from_utf8(&bytes) else {
            rejection.problems.push(InputError::file(&path, "not a text file (invalid UTF-8)"));
            continue;
        };
        match results_file::validate(&path, text, sequence_length) {
            Ok(summary) => {
                // The names come from the benchmark's list; the zip rule still checks them.
                match mottrack_core::names::zip_entry(&sequence, ".txt") {
                    Ok(name) => entries.push((name, bytes)),
                    Err(problem) => {
                        rejection.problems.push(InputError::file(&path, problem.to_string()));
                        continue;
                    }
                }
                sequences.push(PackedSequence { sequence, source: path, summary, sequence_length });
            }
            Err(problem) => rejection.problems.push(problem),
        }
    }
    if !rejection.is_empty() {
        return Err(SubmitError::Rejected(rejection));
    }
    if sequences.is_empty() {
        return Err(SubmitError::NothingToPack { benchmark: config.benchmark, dir: config.results_dir.clone() });
    }
    sequences.sort_by(|a, b| a.sequence.cmp(&b.sequence));
    refuse_input(
        &config.out,
        sequences
            .iter()
            .map(|s| (s.source.as_path(), format!("the result file of {}", s.sequence)))
            .chain(infos_read.iter().map(|(path, what)| (path.as_path(), what.clone()))),
    )?;
    let zip = archive::zip_bytes(&entries)?;
    write_output(&config.out, &zip)?;
    Ok(Packed { sequences, missing, skipped, out: config.out.clone(), zip_bytes: zip.len() })
}

/// The entries of a folder, sorted by name.
fn list_folder(dir: &Path) -> Result<Vec<PathBuf>, SubmitError> {
    let unreadable = |reason| SubmitError::Unreadable { dir: dir.to_path_buf(), reason };
    let reader = std::fs::read_dir(dir).map_err(unreadable)?;
    let mut paths = Vec::new();
    for entry in reader {
        paths.push(entry.map_err(unreadable)?.path());
    }
    paths.sort();
    Ok(paths)
}

/// Whether two paths name the same folder.
fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// Why a `.txt` file is not expected, in a few words that help fix it.
fn unexpected_reason(config: &SubmitConfig, stem: &str) -> String {
    let benchmark = config.benchmark;
    if benchmark.train_sequences().iter().any(|s| s == stem) {
        return match (benchmark, &config.train_results_dir) {
            (mottrack_data::mot::benchmark::Benchmark::Mot17, None) => {
                format!("{stem} is a {benchmark} train sequence (pass --with-train DIR to include train results)")
            }
            _ => format!("{stem} is a {benchmark} train sequence, not expected in this folder"),
        };
    }
    format!("{stem} is not a {benchmark} sequence a submission holds")
}

/// The seqLength of a sequence, from `--mot-dir`: `<mot-dir>/<SEQ>/seqinfo.ini` for test
/// sequences (required once `--mot-dir` is given); train sequences are looked up in the
/// sibling `train/` folder when it exists, and go unchecked otherwise.
/// Returns the length with the seqinfo.ini it was read from.
fn sequence_length(config: &SubmitConfig, sequence: &str, split: Split) -> Result<Option<(u32, PathBuf)>, InputError> {
    let Some(mot_dir) = &config.mot_dir else {
        return Ok(None);
    };
    let dir = match split {
        Split::Test => mot_dir.join(sequence),
        Split::Train => {
            let dir = mot_dir.parent().unwrap_or(Path::new(".")).join("train").join(sequence);
            if !dir.join("seqinfo.ini").is_file() {
                return Ok(None);
            }
            dir
        }
    };
    SeqInfo::read(&dir).map(|info| Some((info.length, dir.join("seqinfo.ini"))))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROW: &str = "1,1,10,20,30,60,1,-1,-1,-1\n";

    fn config(dir: &Path, benchmark: Benchmark) -> SubmitConfig {
        SubmitConfig {
            results_dir: dir.join("results"),
            benchmark,
            mot_dir: None,
            train_results_dir: None,
            allow_missing: false,
            out: dir.join("out.zip"),
        }
    }

    fn write_results(dir: &Path, names: &[String]) {
        std::fs::create_dir_all(dir).unwrap();
        for name in names {
            std::fs::write(dir.join(entry_name(name)), ROW).unwrap();
        }
    }

    #[test]
    fn every_problem_is_reported_at_once() {
        let temp = tempfile::tempdir().unwrap();
        let config = config(temp.path(), Benchmark::Mot16);
        let mut names = Benchmark::Mot16.test_sequences();
        names.retain(|n| n != "MOT16-03" && n != "MOT16-12");
        write_results(&config.results_dir, &names);
        std::fs::write(config.results_dir.join("MOT16-01.txt"), "1,1,0,0,-5,5,1\n").unwrap();
        std::fs::write(config.results_dir.join("MOT16-02.txt"), ROW).unwrap();
        let Err(SubmitError::Rejected(rejection)) = pack(&config) else { panic!("must be rejected") };
        assert_eq!(rejection.missing, ["MOT16-03", "MOT16-12"]);
        assert_eq!(rejection.unexpected.len(), 1);
        assert!(rejection.unexpected[0].1.contains("MOT16-02 is a MOT16 train sequence"));
        assert_eq!(rejection.problems.len(), 1);
        let text = rejection.to_string();
        assert!(text.starts_with("the results do not validate (3 problems), no zip written:"), "{text}");
        assert!(!config.out.exists());
    }

    #[test]
    fn mot17_with_train_packs_42_files_from_two_folders() {
        let temp = tempfile::tempdir().unwrap();
        let mut config = config(temp.path(), Benchmark::Mot17);
        let train_dir = temp.path().join("train-results");
        write_results(&config.results_dir, &Benchmark::Mot17.test_sequences());
        write_results(&train_dir, &Benchmark::Mot17.train_sequences());
        config.train_results_dir = Some(train_dir);
        let packed = pack(&config).unwrap();
        assert_eq!(packed.sequences.len(), 42);
        assert_eq!(packed.total_rows(), 42);
        assert_eq!(packed.sequences[0].sequence, "MOT17-01-DPM");
        assert_eq!(packed.sequences[3].sequence, "MOT17-02-DPM");
    }

    #[test]
    fn train_results_in_the_results_folder_itself_are_accepted_with_with_train() {
        let temp = tempfile::tempdir().unwrap();
        let mut config = config(temp.path(), Benchmark::Mot17);
        write_results(&config.results_dir, &Benchmark::Mot17.test_sequences());
        write_results(&config.results_dir, &Benchmark::Mot17.train_sequences());
        assert!(matches!(pack(&config), Err(SubmitError::Rejected(r)) if r.unexpected.len() == 21));
        config.train_results_dir = Some(config.results_dir.clone());
        assert_eq!(pack(&config).unwrap().sequences.len(), 42);
    }

    /// `dir/seqinfo.ini` of a 5-frame sequence.
    fn seqinfo_of_five_frames(dir: &Path) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("seqinfo.ini"), "[Sequence]\nseqLength=5\n").unwrap();
    }

    #[test]
    fn train_frames_are_checked_against_the_sibling_train_split_when_it_exists() {
        let temp = tempfile::tempdir().unwrap();
        let mut config = config(temp.path(), Benchmark::Mot17);
        let train_dir = temp.path().join("train-results");
        write_results(&config.results_dir, &Benchmark::Mot17.test_sequences());
        write_results(&train_dir, &Benchmark::Mot17.train_sequences());
        let mot17 = temp.path().join("MOT17");
        for (split, names) in [("test", Benchmark::Mot17.test_sequences()), ("train", vec!["MOT17-02-SDP".to_string()])]
        {
            for name in names {
                seqinfo_of_five_frames(&mot17.join(split).join(&name));
            }
        }
        config.mot_dir = Some(mot17.join("test"));
        config.train_results_dir = Some(train_dir.clone());
        let packed = pack(&config).unwrap();
        let length_of = |name: &str| packed.sequences.iter().find(|s| s.sequence == name).unwrap().sequence_length;
        assert_eq!(length_of("MOT17-01-DPM"), Some(5));
        assert_eq!(length_of("MOT17-02-SDP"), Some(5));
        assert_eq!(length_of("MOT17-02-DPM"), None, "no seqinfo.ini there: unchecked");
        std::fs::write(train_dir.join("MOT17-02-SDP.txt"), "6,1,0,0,1,1,1\n").unwrap();
        let Err(SubmitError::Rejected(rejection)) = pack(&config) else { panic!("frame 6 > seqLength 5") };
        assert!(
            rejection.problems[0]
                .to_string()
                .ends_with("MOT17-02-SDP.txt:1: sequence MOT17-02-SDP: frame 6 is outside 1..=5 (seqLength); TrackEval: Tracking data contains invalid timesteps in seq MOT17-02-SDP")
        );
    }

    #[test]
    fn the_seqinfo_files_read_are_inputs_too() {
        let temp = tempfile::tempdir().unwrap();
        let mut config = config(temp.path(), Benchmark::Mot17);
        let train_dir = temp.path().join("train-results");
        write_results(&config.results_dir, &Benchmark::Mot17.test_sequences());
        write_results(&train_dir, &Benchmark::Mot17.train_sequences());
        let mot17 = temp.path().join("MOT17");
        for (split, name) in [("test", "MOT17-01-DPM"), ("train", "MOT17-02-SDP")] {
            seqinfo_of_five_frames(&mot17.join(split).join(name));
        }
        for name in Benchmark::Mot17.test_sequences().iter().skip(1) {
            seqinfo_of_five_frames(&mot17.join("test").join(name));
        }
        config.mot_dir = Some(mot17.join("test"));
        config.train_results_dir = Some(train_dir);
        for seqinfo in ["test/MOT17-01-DPM/seqinfo.ini", "train/MOT17-02-SDP/seqinfo.ini"] {
            config.out = mot17.join(seqinfo);
            let Err(SubmitError::Write(WriteError::IsInput { what, .. })) = pack(&config) else { panic!("{seqinfo}") };
            assert!(what.starts_with("the seqinfo.ini of MOT17-0"), "{what}");
            assert_eq!(std::fs::read_to_string(&config.out).unwrap(), "[Sequence]\nseqLength=5\n");
        }
    }
}

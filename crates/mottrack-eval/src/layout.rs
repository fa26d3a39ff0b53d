//! Finding the trackers of a results folder, with TrackEval's missing-file checks done before
//! any file is parsed (the sequences come from the data layer,
//! [`mottrack_data::mot::sequences`]), and which of the sequences the results hold.
//!
//! A results folder is one tracker when it holds `<SEQ>.txt` files itself (or TrackEval's
//! `data/<SEQ>.txt`); otherwise every subfolder that holds `.txt` files (directly or in
//! `data/`) is a tracker, e.g. `mottrack run`'s `results/<variant>/<SEQ>.txt`. Other files
//! (such as a variant's `config.toml`) are ignored.

use mottrack_core::error::ShowPath as _;
use mottrack_data::io::entry::Entry;
use mottrack_data::mot::catalog::Sequence;
use mottrack_data::mot::sequences::SequenceError;
use mottrack_data::mot::suggest::{did_you_mean, nearest};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What is missing or misplaced in the sequences' split folder or the results folder.
#[derive(Debug, Clone, thiserror::Error)]
pub enum LayoutError {
    /// The split folder, a sequence folder, its gt or its seqinfo.ini (the data layer's
    /// finder, [`mottrack_data::mot::sequences`]).
    #[error(transparent)]
    Sequences(#[from] SequenceError),
    /// `--results` does not exist.
    #[error("the --results folder {} does not exist", .0.shown())]
    NoResults(PathBuf),
    /// `--results` is a file.
    #[error("--results {} is a file: pass the folder that holds it (--results {})", .0.shown(), parent_shown(.0))]
    ResultsIsFile(PathBuf),
    /// A folder that cannot be listed.
    #[error("cannot list {}: {reason}", dir.shown())]
    Unlistable {
        /// The folder.
        dir: PathBuf,
        /// Why (shown in the message, so not a `source`: `{:#}` would print it twice).
        reason: Arc<std::io::Error>,
    },
    /// A tracker folder whose name holds a control character (names are printed in every
    /// output; the folder is named escaped, on one line).
    #[error("tracker folder {}: its name holds a control character (NUL, newline, escape, ...); rename the folder", mottrack_core::error::quote_str(&.0.to_string_lossy()))]
    ControlInName(PathBuf),
    /// No tracker has a result file of any evaluated sequence.
    #[error("no result files in {}: expected {example}.txt (or data/{example}.txt) there or in a tracker subfolder", dir.shown())]
    NoResultFiles {
        /// The results folder.
        dir: PathBuf,
        /// A sequence name to show.
        example: String,
    },
    /// Result files that are missing or are not files, one per (tracker, sequence) pair.
    #[error("{}", missing_lines(.0))]
    MissingFiles(Vec<MissingFile>),
    /// Trackers that lack sequences other trackers have (evaluating what the results hold).
    #[error("{}", uneven_lines(.0))]
    Uneven(Vec<Uneven>),
    /// Tracker names not found.
    #[error("tracker {} not found: no results for {} in {}{}; the trackers there are {}",
        unknown.iter().map(|s| shown(s)).collect::<Vec<_>>().join(", "),
        if unknown.len() == 1 { "it" } else { "them" },
        dir.shown(), did_you_mean(suggestions), found.join(", "))]
    UnknownTrackers {
        /// The names not found.
        unknown: Vec<String>,
        /// The results folder.
        dir: PathBuf,
        /// The nearest names to the first.
        suggestions: Vec<String>,
        /// The trackers there are.
        found: Vec<String>,
    },
}

fn parent_shown(path: &Path) -> String {
    path.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| ".".into(), |p| p.shown())
}

/// A result file that TrackEval's check would miss.
#[derive(Debug, Clone, PartialEq)]
pub struct MissingFile {
    /// The file.
    pub path: PathBuf,
    /// The tracker.
    pub tracker: String,
    /// The sequence.
    pub sequence: String,
    /// What is there: [`Entry::Missing`], or why it is not a file (a folder, FIFO,
    /// dangling link, ...).
    pub entry: Entry,
}

/// A tracker without some sequences that other trackers of the results folder have.
#[derive(Debug, Clone, PartialEq)]
pub struct Uneven {
    /// The tracker.
    pub tracker: String,
    /// The sequences it lacks.
    pub missing: Vec<String>,
    /// A tracker that has the first of them.
    pub other: String,
}

fn missing_line(file: &MissingFile) -> String {
    match file.entry.problem() {
        Some(problem) => format!("{}: {problem}", file.path.shown()),
        None => format!(
            "{}: Tracker file not found: {}/{}.txt (sequence {})",
            file.path.shown(),
            file.tracker,
            file.sequence,
            file.sequence
        ),
    }
}

fn missing_lines(files: &[MissingFile]) -> String {
    match files {
        [one] => missing_line(one),
        _ => format!(
            "{} tracker files are missing{}:\n  {}",
            files.len(),
            if files.iter().any(|f| f.entry != Entry::Missing) { " or not files" } else { "" },
            files.iter().map(missing_line).collect::<Vec<_>>().join("\n  ")
        ),
    }
}

fn uneven_lines(uneven: &[Uneven]) -> String {
    let lines: Vec<String> = uneven
        .iter()
        .map(|u| {
            format!(
                "tracker {} has no result for {} ({} has); pass --seq to evaluate the sequences they share",
                u.tracker,
                list_short(&u.missing),
                u.other
            )
        })
        .collect();
    lines.join("\nerror: ")
}

/// Names joined by commas, the first 5 and a count of the rest.
fn list_short(names: &[String]) -> String {
    if names.len() <= 5 {
        return names.join(", ");
    }
    format!("{} and {} more", names[..5].join(", "), names.len() - 5)
}

type Result<T> = std::result::Result<T, LayoutError>;

/// A tracker to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerInput {
    /// Tracker name (its folder's name).
    pub name: String,
    /// The folder holding its `<SEQ>.txt` files.
    pub data_dir: PathBuf,
}

impl TrackerInput {
    /// The result file of a sequence.
    pub fn file(&self, sequence: &str) -> PathBuf {
        self.data_dir.join(format!("{sequence}.txt"))
    }
}

fn is_dir(path: &Path) -> bool {
    std::fs::metadata(path).map(|m| m.is_dir()).unwrap_or(false)
}

fn folder_name(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    absolute
        .components()
        .rev()
        .find_map(|c| match c {
            std::path::Component::Normal(name) => Some(name.to_string_lossy().into_owned()),
            _ => None,
        })
        .unwrap_or_else(|| "tracker".to_string())
}

/// Sorted subfolders of `dir` (hidden ones skipped): the data layer's one listing.
fn subfolders(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    std::fs::read_dir(dir).map_err(|e| LayoutError::Unlistable { dir: dir.to_path_buf(), reason: Arc::new(e) })?;
    Ok(mottrack_data::mot::catalog::subfolders(dir))
}

/// Whether `dir` holds the result file of any of `sequences` (or anything of that name,
/// which [`check_tracker_files`] then reports as what it is).
fn has_results(dir: &Path, sequences: &[Sequence]) -> bool {
    is_dir(dir) && sequences.iter().any(|s| Entry::of(&dir.join(format!("{}.txt", s.name)), dir).exists())
}

/// The trackers of a results folder (see the module documentation), sorted by name: a
/// folder is a tracker when it (or its `sub_folder`, default `data/`, TrackEval's
/// `TRACKER_SUB_FOLDER`) holds `<SEQ>.txt` of an evaluated sequence.
pub fn find_trackers(results: &Path, sequences: &[Sequence], sub_folder: Option<&str>) -> Result<Vec<TrackerInput>> {
    if !is_dir(results) {
        if results.is_file() {
            return Err(LayoutError::ResultsIsFile(results.to_path_buf()));
        }
        return Err(LayoutError::NoResults(results.to_path_buf()));
    }
    let data_dir = |dir: &Path| {
        let data = dir.join(sub_folder.unwrap_or("data"));
        if has_results(&data, sequences) {
            Some(data)
        } else if sub_folder.is_none() && has_results(dir, sequences) {
            Some(dir.to_path_buf())
        } else {
            None
        }
    };
    if let Some(data_dir) = data_dir(results) {
        let name = folder_name(results);
        if mottrack_core::names::has_control(&name) {
            return Err(LayoutError::ControlInName(results.to_path_buf()));
        }
        return Ok(vec![TrackerInput { name, data_dir }]);
    }
    let mut trackers = Vec::new();
    for (name, path) in subfolders(results)? {
        if let Some(data_dir) = data_dir(&path) {
            if mottrack_core::names::has_control(&name) {
                return Err(LayoutError::ControlInName(path));
            }
            trackers.push(TrackerInput { name, data_dir });
        }
    }
    if trackers.is_empty() {
        let example = sequences.first().map(|s| s.name.clone()).unwrap_or_else(|| "SEQ".into());
        return Err(LayoutError::NoResultFiles { dir: results.to_path_buf(), example });
    }
    Ok(trackers)
}

/// Keeps the sequences that some tracker has a result file (or entry) for, in order; a
/// tracker that lacks a kept sequence is an error naming it, the sequences and a tracker
/// that has them.
pub(crate) fn held_sequences(trackers: &[TrackerInput], sequences: Vec<Sequence>) -> Result<Vec<Sequence>> {
    let has = |tracker: &TrackerInput, sequence: &Sequence| {
        Entry::of(&tracker.file(&sequence.name), &tracker.data_dir) != Entry::Missing
    };
    let held: Vec<Sequence> = sequences.into_iter().filter(|s| trackers.iter().any(|t| has(t, s))).collect();
    let mut uneven = Vec::new();
    for tracker in trackers {
        let missing: Vec<&Sequence> = held.iter().filter(|s| !has(tracker, s)).collect();
        if let Some(first) = missing.first() {
            let other = trackers.iter().find(|t| has(t, first)).map(|t| t.name.clone()).unwrap_or_default();
            uneven.push(Uneven {
                tracker: tracker.name.clone(),
                missing: missing.iter().map(|s| s.name.clone()).collect(),
                other,
            });
        }
    }
    if uneven.is_empty() { Ok(held) } else { Err(LayoutError::Uneven(uneven)) }
}

/// TrackEval's upfront check that every tracker has a file for every sequence: every missing
/// file is listed, one line each, and so is every entry of that name that is not a file of
/// the tracker's folder (a folder, FIFO, dangling link or link out of the folder: never read).
pub(crate) fn check_tracker_files(trackers: &[TrackerInput], sequences: &[Sequence]) -> Result<()> {
    let mut missing = Vec::new();
    for tracker in trackers {
        for sequence in sequences {
            let path = tracker.file(&sequence.name);
            let entry = Entry::of(&path, &tracker.data_dir);
            if entry != Entry::File {
                missing.push(MissingFile {
                    path,
                    tracker: tracker.name.clone(),
                    sequence: sequence.name.clone(),
                    entry,
                });
            }
        }
    }
    if missing.is_empty() { Ok(()) } else { Err(LayoutError::MissingFiles(missing)) }
}

/// A user-given name in a message: as it is when short and plain, else quoted and cut to
/// [`mottrack_core::error::QUOTE_CHARS`] characters.
fn shown(name: &str) -> String {
    let quoted = mottrack_core::error::quote_str(name);
    if quoted.len() == name.len() + 2 && !name.contains(char::is_whitespace) { name.to_string() } else { quoted }
}

/// Keeps the trackers named in `wanted` (all when empty); an unknown name is an error that
/// lists the trackers there are.
pub(crate) fn select_trackers(
    trackers: Vec<TrackerInput>,
    wanted: &[String],
    results: &Path,
) -> Result<Vec<TrackerInput>> {
    if wanted.is_empty() {
        return Ok(trackers);
    }
    let unknown: Vec<String> =
        wanted.iter().filter(|name| !trackers.iter().any(|t| &t.name == *name)).cloned().collect();
    if !unknown.is_empty() {
        let found: Vec<String> = trackers.iter().map(|t| t.name.clone()).collect();
        let suggestions = nearest(&unknown[0], found.iter().map(String::as_str));
        return Err(LayoutError::UnknownTrackers { unknown, dir: results.to_path_buf(), suggestions, found });
    }
    Ok(trackers.into_iter().filter(|t| wanted.contains(&t.name)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_tracker_name_is_quoted_short() {
        let long = "x".repeat(100_000);
        let error = select_trackers(Vec::new(), std::slice::from_ref(&long), Path::new("r")).unwrap_err();
        let text = error.to_string();
        assert!(text.len() < 300 && text.starts_with(&format!("tracker \"{}\"...", "x".repeat(80))), "{text}");
    }

    fn touch(path: &Path, text: &str) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    #[test]
    fn finds_trackers_in_all_layouts() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        touch(&root.join("single/S.txt"), "");
        touch(&root.join("te/data/S.txt"), "");
        touch(&root.join("multi/dice/S.txt"), "");
        touch(&root.join("multi/dice/config.toml"), "");
        touch(&root.join("multi/baseline/data/S.txt"), "");
        touch(&root.join("multi/notes/readme.md"), "");
        touch(&root.join("seq/S/seqinfo.ini"), "[Sequence]\nseqLength=1\n");
        touch(&root.join("seq/S/gt/gt.txt"), "");
        let sequences = mottrack_data::mot::sequences::with_gt(&root.join("seq"), &[], None).unwrap();
        let find_trackers = |dir: &Path| find_trackers(dir, &sequences, None);
        touch(&root.join("te/pedestrian_summary.txt"), "");
        let single = find_trackers(&root.join("single")).unwrap();
        assert_eq!((single[0].name.as_str(), single[0].data_dir.clone()), ("single", root.join("single")));
        let te = find_trackers(&root.join("te")).unwrap();
        assert_eq!(te[0].data_dir, root.join("te/data"));
        let multi = find_trackers(&root.join("multi")).unwrap();
        assert_eq!(multi.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(), vec!["baseline", "dice"]);
        assert_eq!(multi[0].file("S"), root.join("multi/baseline/data/S.txt"));
        assert!(find_trackers(&root.join("multi/notes")).is_err());
    }
}

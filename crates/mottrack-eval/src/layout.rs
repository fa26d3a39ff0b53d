//! Finding the inputs: the sequence folders of a split (`SEQ/seqinfo.ini`, `SEQ/gt/gt.txt`)
//! and the trackers of a results folder, with TrackEval's missing-file checks done before
//! any file is parsed.
//!
//! A results folder is one tracker when it holds `<SEQ>.txt` files itself (or TrackEval's
//! `data/<SEQ>.txt`); otherwise every subfolder that holds `.txt` files (directly or in
//! `data/`) is a tracker, e.g. `mottrack run`'s `results/<variant>/<SEQ>.txt`. Other files
//! (such as a variant's `config.toml`) are ignored.

use mottrack_data::io::entry::Entry;
use mottrack_data::mot::seqinfo::SeqInfo;
use mottrack_data::mot::suggest::{did_you_mean, nearest};

/// What is missing or misplaced in the sequences' split folder or the results folder.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// The split folder, a sequence folder, its gt or its seqinfo.ini.
    #[error("{0}")]
    Sequences(String),
    /// The results folder, a tracker folder or a result file.
    #[error("{0}")]
    Results(String),
}

type Result<T> = std::result::Result<T, LayoutError>;

/// Returns early with `LayoutError::$kind(format!(...))`.
macro_rules! fail {
    ($kind:ident, $($arg:tt)*) => {
        return Err(LayoutError::$kind(format!($($arg)*)))
    };
}
use std::path::{Path, PathBuf};

/// A sequence to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceInput {
    /// Folder name (the sequence name, as in TrackEval's seqmap).
    pub name: String,
    /// `SEQ/gt/gt.txt`.
    pub gt_path: PathBuf,
    /// `seqLength`.
    pub length: u32,
}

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
fn subfolders(dir: &Path, kind: fn(String) -> LayoutError) -> Result<Vec<(String, PathBuf)>> {
    std::fs::read_dir(dir).map_err(|e| kind(format!("cannot list {}: {e}", dir.display())))?;
    Ok(mottrack_data::mot::catalog::subfolders(dir))
}

/// Whether `dir` holds the result file of any of `sequences` (or anything of that name,
/// which [`check_tracker_files`] then reports as what it is).
fn has_results(dir: &Path, sequences: &[SequenceInput]) -> bool {
    is_dir(dir) && sequences.iter().any(|s| Entry::of(&dir.join(format!("{}.txt", s.name)), dir).exists())
}

/// The sequences of `mot_dir`: `requested` ones, or every folder with `gt/gt.txt`.
pub fn find_sequences(mot_dir: &Path, requested: &[String]) -> Result<Vec<SequenceInput>> {
    if !is_dir(mot_dir) {
        fail!(Sequences, "the sequence folder {} does not exist", mot_dir.display());
    }
    let names: Vec<String> = if requested.is_empty() {
        subfolders(mot_dir, LayoutError::Sequences)?
            .into_iter()
            .filter(|(_, path)| path.join("gt").join("gt.txt").is_file())
            .map(|(name, _)| name)
            .collect()
    } else {
        let mut names = Vec::with_capacity(requested.len());
        for name in requested {
            match mottrack_data::mot::catalog::sequence_name(name) {
                Ok(name) => names.push(name),
                Err(reason) => fail!(Sequences, "sequence {}: {reason}", mottrack_core::error::quote_str(name)),
            }
        }
        names.sort();
        names.dedup();
        names
    };
    if names.is_empty() {
        let below: Vec<String> = mottrack_data::mot::benchmark::Split::ALL
            .iter()
            .map(|s| mot_dir.join(s.folder()))
            .filter(|p| p.is_dir())
            .map(|p| p.display().to_string())
            .collect();
        let hint = if below.is_empty() { String::new() } else { format!("; did you mean {}?", below.join(" or ")) };
        fail!(
            Sequences,
            "No sequences are selected to be evaluated: no folder of {} has gt/gt.txt{hint}",
            mot_dir.display()
        );
    }
    let mut sequences = Vec::with_capacity(names.len());
    for name in names {
        let dir = mot_dir.join(&name);
        if !is_dir(&dir) {
            let existing = subfolders(mot_dir, LayoutError::Sequences)?;
            let suggestions = nearest(&name, existing.iter().map(|(n, _)| n.as_str()));
            fail!(
                Sequences,
                "sequence {name}: no folder {} (GT file not found for sequence: {name}){}",
                dir.display(),
                did_you_mean(&suggestions)
            );
        }
        let gt_path = dir.join("gt").join("gt.txt");
        if !gt_path.is_file() {
            fail!(Sequences, "{}: GT file not found for sequence: {name}", gt_path.display());
        }
        if !dir.join("seqinfo.ini").is_file() {
            fail!(Sequences, "{}: ini file does not exist: {name}/seqinfo.ini", dir.join("seqinfo.ini").display());
        }
        let info = SeqInfo::read(&dir).map_err(|e| LayoutError::Sequences(format!("sequence {name}: {e}")))?;
        sequences.push(SequenceInput { name, gt_path, length: info.length });
    }
    Ok(sequences)
}

/// The trackers of a results folder (see the module documentation), sorted by name: a
/// folder is a tracker when it (or its `data/`) holds `<SEQ>.txt` of an evaluated sequence.
pub fn find_trackers(results: &Path, sequences: &[SequenceInput]) -> Result<Vec<TrackerInput>> {
    if !is_dir(results) {
        fail!(Results, "the --results folder {} does not exist", results.display());
    }
    let data_dir = |dir: &Path| {
        let data = dir.join("data");
        if has_results(&data, sequences) {
            Some(data)
        } else if has_results(dir, sequences) {
            Some(dir.to_path_buf())
        } else {
            None
        }
    };
    if let Some(data_dir) = data_dir(results) {
        return Ok(vec![TrackerInput { name: folder_name(results), data_dir }]);
    }
    let mut trackers = Vec::new();
    for (name, path) in subfolders(results, LayoutError::Results)? {
        if let Some(data_dir) = data_dir(&path) {
            trackers.push(TrackerInput { name, data_dir });
        }
    }
    if trackers.is_empty() {
        let example = sequences.first().map(|s| s.name.as_str()).unwrap_or("SEQ");
        fail!(
            Results,
            "no result files in {}: expected {example}.txt (or data/{example}.txt) there or in a tracker subfolder",
            results.display()
        );
    }
    Ok(trackers)
}

/// TrackEval's upfront check that every tracker has a file for every sequence: every missing
/// file is listed, one line each, and so is every entry of that name that is not a file of
/// the tracker's folder (a folder, FIFO, dangling link or link out of the folder: never read).
pub(crate) fn check_tracker_files(trackers: &[TrackerInput], sequences: &[SequenceInput]) -> Result<()> {
    let mut missing = Vec::new();
    let mut not_files = false;
    for tracker in trackers {
        for sequence in sequences {
            let path = tracker.file(&sequence.name);
            let entry = Entry::of(&path, &tracker.data_dir);
            if let Some(problem) = entry.problem() {
                not_files = true;
                missing.push(format!("{}: {problem}", path.display()));
            } else if entry == Entry::Missing {
                missing.push(format!(
                    "{}: Tracker file not found: {}/{}.txt (sequence {})",
                    path.display(),
                    tracker.name,
                    sequence.name,
                    sequence.name
                ));
            }
        }
    }
    match missing.len() {
        0 => Ok(()),
        1 => fail!(Results, "{}", missing[0]),
        n => fail!(
            Results,
            "{n} tracker files are missing{}:\n  {}",
            if not_files { " or not files" } else { "" },
            missing.join("\n  ")
        ),
    }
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
    let unknown: Vec<&String> = wanted.iter().filter(|name| !trackers.iter().any(|t| &t.name == *name)).collect();
    if !unknown.is_empty() {
        let names: Vec<&str> = trackers.iter().map(|t| t.name.as_str()).collect();
        let suggestions = nearest(unknown[0], names.iter().copied());
        fail!(
            Results,
            "tracker {} not found: no results for {} in {}{}; the trackers there are {}",
            unknown.iter().map(|s| shown(s)).collect::<Vec<_>>().join(", "),
            if unknown.len() == 1 { "it" } else { "them" },
            results.display(),
            did_you_mean(&suggestions),
            names.join(", ")
        );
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
    fn finds_sequences_with_gt() {
        let dir = tempfile::tempdir().unwrap();
        touch(&dir.path().join("B/gt/gt.txt"), "");
        touch(&dir.path().join("B/seqinfo.ini"), "[Sequence]\nseqLength=5\n");
        touch(&dir.path().join("A/gt/gt.txt"), "");
        touch(&dir.path().join("A/seqinfo.ini"), "[Sequence]\nseqLength=3\n");
        std::fs::create_dir_all(dir.path().join("C")).unwrap();
        let found = find_sequences(dir.path(), &[]).unwrap();
        assert_eq!(found.iter().map(|s| (s.name.as_str(), s.length)).collect::<Vec<_>>(), vec![("A", 3), ("B", 5)]);
        let error = find_sequences(dir.path(), &["C".into()]).unwrap_err();
        assert!(error.to_string().contains("GT file not found for sequence: C"), "{error}");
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
        let sequences = [SequenceInput { name: "S".into(), gt_path: PathBuf::new(), length: 1 }];
        let find_trackers = |dir: &Path| find_trackers(dir, &sequences);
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

//! The sequences with ground truth in a split folder, found as TrackEval finds them (its
//! checks and messages, before any file is parsed): every folder with `gt/gt.txt`, the names
//! asked for, or the names of a seqmap file (TrackEval's format: a header line, then one
//! sequence name first on each line).

use crate::mot::benchmark::Split;
use crate::mot::catalog::{BadFolder, Sequence, sequence_name, subfolders};
use crate::mot::seqinfo::SeqInfo;
use crate::mot::suggest::{did_you_mean, nearest};
use mottrack_core::error::ShowPath as _;
use mottrack_core::error::{InputError, quote_str};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why the sequences to evaluate could not be found. Each names the path it stopped at.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SequenceError {
    /// The split folder does not exist.
    #[error("the sequence folder {} does not exist", .0.shown())]
    NoFolder(PathBuf),
    /// The split folder cannot be listed.
    #[error("cannot list {}: {reason}", dir.shown())]
    Unlistable {
        /// The folder.
        dir: PathBuf,
        /// Why (shown in the message, so not a `source`: `{:#}` would print it twice).
        reason: Arc<std::io::Error>,
    },
    /// A name that is not a plain folder name.
    #[error("sequence {}: {reason}", quote_str(name))]
    BadName {
        /// The name as given.
        name: String,
        /// Why it is refused.
        reason: crate::mot::catalog::NameError,
    },
    /// A sequence folder found by listing whose name cannot name a sequence.
    #[error(transparent)]
    Folder(BadFolder),
    /// No folder of the split folder has `gt/gt.txt`.
    #[error("No sequences are selected to be evaluated: no folder of {} has gt/gt.txt{}", dir.shown(), below_hint(below))]
    NoneWithGt {
        /// The split folder.
        dir: PathBuf,
        /// Split folders one level down, when the benchmark folder was given.
        below: Vec<PathBuf>,
    },
    /// A name with no folder.
    #[error("sequence {name}: no folder {} (GT file not found for sequence: {name}){}", dir.shown(), did_you_mean(suggestions))]
    NoSequenceFolder {
        /// The name.
        name: String,
        /// The folder looked for.
        dir: PathBuf,
        /// The nearest existing names.
        suggestions: Vec<String>,
    },
    /// A sequence folder without `gt/gt.txt`.
    #[error("{}: GT file not found for sequence: {name}", path.shown())]
    NoGt {
        /// The sequence.
        name: String,
        /// The missing file.
        path: PathBuf,
    },
    /// A sequence folder without `seqinfo.ini`.
    #[error("{}: ini file does not exist: {name}/seqinfo.ini", path.shown())]
    NoSeqInfo {
        /// The sequence.
        name: String,
        /// The missing file.
        path: PathBuf,
    },
    /// An invalid `seqinfo.ini`, or an unreadable or invalid seqmap or split list.
    #[error("{}{problem}", sequence.as_ref().map(|s| format!("sequence {s}: ")).unwrap_or_default())]
    Input {
        /// The sequence whose `seqinfo.ini` it is, if one.
        sequence: Option<String>,
        /// The problem, naming file and line (in the message, so not a `source`: `{:#}`
        /// would print it twice).
        problem: InputError,
    },
}

fn below_hint(below: &[PathBuf]) -> String {
    if below.is_empty() {
        return String::new();
    }
    let names: Vec<String> = below.iter().map(|p| p.shown()).collect();
    format!("; did you mean {}?", names.join(" or "))
}

/// The sequences with ground truth of the split folder `dir`: those named (sorted and
/// deduplicated, as TrackEval orders them) or, when `names` is empty, every folder with
/// `gt/gt.txt`. Their split is `split` when given (`val-half` cuts each to its second half),
/// else the folder's name when it is one (`.../MOT17/train`).
pub fn with_gt(dir: &Path, names: &[String], split: Option<Split>) -> Result<Vec<Sequence>, SequenceError> {
    if !std::fs::metadata(dir).is_ok_and(|m| m.is_dir()) {
        return Err(SequenceError::NoFolder(dir.to_path_buf()));
    }
    let listing = || {
        std::fs::read_dir(dir)
            .map(|_| subfolders(dir))
            .map_err(|e| SequenceError::Unlistable { dir: dir.to_path_buf(), reason: Arc::new(e) })
    };
    let names: Vec<String> = if names.is_empty() {
        let mut found = Vec::new();
        for (name, path) in listing()?.into_iter().filter(|(_, path)| path.join("gt").join("gt.txt").exists()) {
            if let Some(bad) = BadFolder::of(&name, &path) {
                return Err(SequenceError::Folder(bad));
            }
            found.push(name);
        }
        found
    } else {
        let mut checked = Vec::with_capacity(names.len());
        for name in names {
            let valid = sequence_name(name).map_err(|reason| SequenceError::BadName { name: name.clone(), reason })?;
            checked.push(valid);
        }
        checked.sort();
        checked.dedup();
        checked
    };
    if names.is_empty() {
        let below = Split::ALL.iter().map(|s| dir.join(s.folder())).filter(|p| p.is_dir()).collect();
        return Err(SequenceError::NoneWithGt { dir: dir.to_path_buf(), below });
    }
    let folder_split = dir.file_name().and_then(|n| n.to_str()).and_then(|n| n.parse::<Split>().ok());
    let split = split.or(folder_split);
    let benchmark_folder =
        folder_split.and(dir.parent()).and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned());
    let mut sequences = Vec::with_capacity(names.len());
    for name in names {
        let folder = dir.join(&name);
        if !std::fs::metadata(&folder).is_ok_and(|m| m.is_dir()) {
            let existing = listing()?;
            let suggestions = nearest(&name, existing.iter().map(|(n, _)| n.as_str()));
            return Err(SequenceError::NoSequenceFolder { name, dir: folder, suggestions });
        }
        let gt = folder.join("gt").join("gt.txt");
        // Present but no file (a FIFO, a folder): refused by its reader, not called missing.
        if !gt.exists() {
            return Err(SequenceError::NoGt { name, path: gt });
        }
        let ini = folder.join("seqinfo.ini");
        if !ini.exists() {
            return Err(SequenceError::NoSeqInfo { name, path: ini });
        }
        let info =
            SeqInfo::read(&folder).map_err(|problem| SequenceError::Input { sequence: Some(name.clone()), problem })?;
        sequences.push(Sequence { name, dir: folder, info, benchmark_folder: benchmark_folder.clone(), split });
    }
    Ok(sequences)
}

/// The sequence names of a seqmap file (TrackEval's `SEQMAP_FILE`): the first field of every
/// line after the header, lines with an empty first field skipped.
pub fn read_seqmap(path: &Path) -> Result<Vec<String>, SequenceError> {
    let input = |problem| SequenceError::Input { sequence: None, problem };
    let text = crate::mot::text::read_string(path, |e| format!("cannot read the seqmap: {e}")).map_err(input)?;
    let mut names = Vec::new();
    for (index, line) in text.lines().enumerate().skip(1) {
        let name = line.split(',').next().unwrap_or("").trim_end_matches('\r');
        if name.is_empty() {
            continue;
        }
        match sequence_name(name) {
            Ok(valid) => names.push(valid),
            Err(reason) => {
                return Err(input(InputError::line(
                    path,
                    index + 1,
                    format!("sequence {}: {reason}", quote_str(name)),
                )));
            }
        }
    }
    if names.is_empty() {
        return Err(input(InputError::file(path, "the seqmap names no sequence (line 1 is its header)")));
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let found = with_gt(dir.path(), &[], None).unwrap();
        assert_eq!(found.iter().map(|s| (s.name.as_str(), s.info.length)).collect::<Vec<_>>(), [("A", 3), ("B", 5)]);
        let error = with_gt(dir.path(), &["C".into()], None).unwrap_err();
        assert!(error.to_string().contains("GT file not found for sequence: C"), "{error}");
        let half = with_gt(dir.path(), &["B".into()], Some(Split::ValHalf)).unwrap();
        assert_eq!((half[0].frames().first, half[0].frames().last), (4, 5));
    }

    #[test]
    fn seqmaps_skip_their_header_and_empty_names() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("seqmap.txt");
        touch(&path, "name\nS-02\n\nS-01,extra\n");
        assert_eq!(read_seqmap(&path).unwrap(), ["S-02", "S-01"]);
        touch(&path, "name\n../x\n");
        let error = read_seqmap(&path).unwrap_err().to_string();
        assert!(error.contains("seqmap.txt:2") && error.contains("not a path"), "{error}");
    }
}

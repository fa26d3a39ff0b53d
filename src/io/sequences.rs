//! Finding sequence folders under a split folder (`MOT16/train`): every subfolder with a
//! `seqinfo.ini`, sorted by name, or the ones named with `--seq`.

use crate::io::seqinfo::SeqInfo;
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

/// A sequence folder and its `seqinfo.ini`.
#[derive(Debug, Clone)]
pub struct Sequence {
    /// The folder name (used for file names such as `<SEQ>.txt` and `<SEQ>.npy`).
    pub name: String,
    /// The sequence folder.
    pub dir: PathBuf,
    /// Its `seqinfo.ini`.
    pub info: SeqInfo,
}

/// The sequences under `split_dir`: those in `names` (in that order, each must exist), or
/// all subfolders with a `seqinfo.ini` in name order when `names` is empty.
pub fn discover(split_dir: &Path, names: &[String]) -> Result<Vec<Sequence>> {
    if !split_dir.is_dir() {
        bail!("sequence folder {} does not exist (expected a split folder such as MOT16/train)", split_dir.display());
    }
    let mut chosen = Vec::new();
    if names.is_empty() {
        let entries = std::fs::read_dir(split_dir).with_context(|| format!("cannot list {}", split_dir.display()))?;
        let mut dirs: Vec<(String, PathBuf)> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.join("seqinfo.ini").is_file())
            .filter_map(|p| Some((p.file_name()?.to_string_lossy().into_owned(), p)))
            .collect();
        dirs.sort();
        if dirs.is_empty() {
            bail!("no sequence folders (with a seqinfo.ini) found in {}", split_dir.display());
        }
        chosen = dirs;
    } else {
        for name in names {
            if chosen.iter().any(|(n, _)| n == name) {
                continue;
            }
            let dir = split_dir.join(name);
            if !dir.is_dir() {
                bail!("sequence {name} not found: {} does not exist", dir.display());
            }
            chosen.push((name.clone(), dir));
        }
    }
    chosen
        .into_iter()
        .map(|(name, dir)| {
            let info = SeqInfo::read(&dir)?;
            Ok(Sequence { name, dir, info })
        })
        .collect()
}

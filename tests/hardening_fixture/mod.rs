//! The data root and commands shared by the hardening tests of paths and outputs
//! (`hardening_paths`) and of results-folder locks (`hardening_locks`).
#![allow(dead_code)]

use crate::common::DataRoot;
use std::path::Path;

/// A data root with `data/B/train/S-01` (gt, det.txt) and, outside it, `e/V` (a sequence
/// folder a path-like `--seq` could reach).
pub fn fixture() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    data.sequence("B", "train", "S-02", true);
    let outside = data.path("e/V");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("seqinfo.ini"), "[Sequence]\nseqLength=30\n").unwrap();
    data
}

/// `mottrack run --mot-dir data/B/train --variant sort --no-eval --out out` plus `extra`.
pub fn run(data: &DataRoot, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "--mot-dir", "data/B/train", "--variant", "sort", "--no-eval", "--out", "out"];
    args.extend_from_slice(extra);
    data.mottrack(&args).output().unwrap()
}

/// [`run`] with `--out out_dir`.
pub fn run_out(data: &DataRoot, out_dir: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "--mot-dir", "data/B/train", "--no-eval", "--out", out_dir];
    args.extend_from_slice(extra);
    if !extra.contains(&"--variant") {
        args.extend(["--variant", "sort"]);
    }
    data.mottrack(&args).output().unwrap()
}

/// Every file under `dir`, relative, sorted.
pub fn files_under(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(&folder).into_iter().flatten().flatten() {
            let path = entry.path();
            if entry.file_type().unwrap().is_dir() {
                stack.push(path);
            } else {
                found.push(path.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    found.sort();
    found
}

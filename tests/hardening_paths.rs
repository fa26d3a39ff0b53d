//! Issue 13, paths and outputs: sequence names cannot escape the results folder, every
//! `--output` is written the same way, outputs never replace inputs, a results folder is
//! locked for a run, stale temporary files are cleaned, and odd entries of a results folder
//! (links out of it, folders or FIFOs named `SEQ.txt`) are refused by what they are.

mod common;
use common::{DataRoot, stderr_of, stdout_of};
use std::path::Path;

/// A data root with `data/B/train/S-01` (gt, det.txt) and, outside it, `e/V` (a sequence
/// folder a path-like `--seq` could reach).
fn fixture() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    data.sequence("B", "train", "S-02", true);
    let outside = data.path("e/V");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("seqinfo.ini"), "[Sequence]\nseqLength=30\n").unwrap();
    data
}

/// `mottrack run --mot-dir data/B/train --variant sort --no-eval --out out` plus `extra`.
fn run(data: &DataRoot, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "--mot-dir", "data/B/train", "--variant", "sort", "--no-eval", "--out", "out"];
    args.extend_from_slice(extra);
    data.mottrack(&args).output().unwrap()
}

/// Every file under `dir`, relative, sorted.
fn files_under(dir: &Path) -> Vec<String> {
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

#[test]
fn seq_must_be_a_plain_folder_name_under_the_split_folder() {
    let data = fixture();
    let before = files_under(data.dir.path());
    let absolute = data.path("e/V").display().to_string();
    for bad in [absolute.as_str(), "../../../e/V", "a/b", "", ".", "..", "S-01/..", "x\ny", ".hidden"] {
        for command in [&["run", "--mot-dir", "data/B/train", "--variant", "sort", "--out", "out", "--seq"][..], &[
            "eval",
            "--mot-dir",
            "data/B/train",
            "--results",
            "out",
            "--seq",
        ]] {
            let mut args = command.to_vec();
            args.push(bad);
            let output = data.mottrack(&args).output().unwrap();
            let stderr = stderr_of(&output);
            assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(stderr.contains("--seq") && stderr.contains("plain folder name"), "{args:?}: {stderr}");
        }
    }
    assert_eq!(files_under(data.dir.path()), before, "nothing was written");

    // `S-01` and `./S-01` are one sequence, run once.
    let output = run(&data, &["--seq", "S-01,./S-01", "--seq", "S-01/"]);
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("wrote 1 result file "), "{stderr}");
    assert_eq!(files_under(&data.path("out")), ["sort/S-01.txt", "sort/config.toml"]);
}

#[test]
fn the_library_refuses_path_like_names_too() {
    let data = fixture();
    let root = mottrack::mot::catalog::DataRoot::new(data.path("data"));
    let error = root.find("../../e/V").unwrap_err().to_string();
    assert!(error.contains("plain folder name"), "{error}");
    let (found, problems) = mottrack::mot::catalog::split_folder(&data.path("data/B/train"), &["../../../e/V".into()]);
    assert!(found.is_empty());
    assert!(problems[0].to_string().contains("plain folder name"), "{}", problems[0]);
    let _ = stdout_of;
}

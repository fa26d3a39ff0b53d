//! Results-folder locks: a run, tune or merge on a folder another command holds fails at
//! once naming the holder and before reading its inputs, concurrent runs on one folder never
//! mix configs, a finished command (or one that wrote nothing) leaves no lock file, and a
//! `config.toml` that is a FIFO is another run's, never waited on.

mod common;
mod hardening_fixture;

use common::{DataRoot, stderr_of, stdout_of};
use hardening_fixture::{files_under, fixture, run, run_out};
use std::path::Path;

/// Two configs named `sort` (the built-in one, and one with `max_age = 5`) in `a.toml`, `b.toml`.
fn two_configs_one_name(data: &DataRoot) -> [String; 2] {
    let output = data.mottrack(&["config", "show", "sort"]).output().unwrap();
    let a = stdout_of(&output);
    let b = a.replacen("iou_threshold = 0.3 ", "iou_threshold = 0.99", 1);
    assert_ne!(a, b);
    std::fs::write(data.path("a.toml"), &a).unwrap();
    std::fs::write(data.path("b.toml"), &b).unwrap();
    [a, b]
}

/// Holds the results-folder lock of `dir` (created if missing) as another command would,
/// until the returned file is dropped.
fn hold_lock(dir: &Path) -> std::fs::File {
    std::fs::create_dir_all(dir).unwrap();
    let lock =
        std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(dir.join(".mottrack.lock")).unwrap();
    lock.try_lock().unwrap();
    lock
}

#[test]
fn a_run_fails_at_once_on_a_results_folder_another_holds_naming_the_holder() {
    let data = fixture();
    let lock = hold_lock(&data.path("out"));
    std::fs::write(data.path("out/.mottrack.lock"), "pid 4242, mottrack run\n").unwrap();
    let output = run(&data, &[]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is in use by another mottrack command (pid 4242, mottrack run"), "{stderr}");
    assert!(!data.path("out/sort").exists(), "nothing written");
    drop(lock);
    assert!(run(&data, &[]).status.success());
}

#[test]
fn concurrent_runs_on_one_results_folder_never_mix_configs() {
    let data = fixture();
    let texts = two_configs_one_name(&data);
    // Each config alone, for reference.
    let mut expected = Vec::new();
    for (file, out) in [("a.toml", "ref-a"), ("b.toml", "ref-b")] {
        let args = ["run", "--mot-dir", "data/B/train", "--config", file, "--no-eval", "--quiet", "--out", out];
        assert!(data.mottrack(&args).output().unwrap().status.success());
        let read = |name: &str| std::fs::read(data.path(&format!("{out}/sort/{name}"))).unwrap();
        expected.push((read("S-01.txt"), read("S-02.txt")));
    }
    assert!(expected[0] != expected[1], "the two configs give different results");
    for round in 0..5 {
        let children: Vec<std::process::Child> = (0..6)
            .map(|i| {
                let file = if i % 2 == 0 { "a.toml" } else { "b.toml" };
                let args = [
                    "run",
                    "--mot-dir",
                    "data/B/train",
                    "--config",
                    file,
                    "--no-eval",
                    "--quiet",
                    "--force",
                    "--out",
                    "shared",
                ];
                let mut command = std::process::Command::new(assert_cmd::cargo::cargo_bin("mottrack"));
                command.current_dir(data.dir.path()).args(args).stderr(std::process::Stdio::piped());
                command.spawn().unwrap()
            })
            .collect();
        let mut succeeded = 0;
        for child in children {
            let output = child.wait_with_output().unwrap();
            let stderr = stderr_of(&output);
            if output.status.success() {
                succeeded += 1;
            } else {
                assert!(stderr.contains("is in use by another mottrack command (pid "), "round {round}: {stderr}");
            }
        }
        assert!(succeeded >= 1, "round {round}");
        let config = std::fs::read_to_string(data.path("shared/sort/config.toml")).unwrap();
        let which = texts.iter().position(|t| *t == config).expect("config.toml is one of the two configs");
        let read = |name: &str| std::fs::read(data.path(&format!("shared/sort/{name}"))).unwrap();
        let files = (read("S-01.txt"), read("S-02.txt"));
        assert!(files == expected[which], "round {round}: config.toml describes its files");
    }
}

#[test]
fn a_merge_fails_at_once_on_an_output_folder_another_holds_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let searched = dir.path().join("searched");
    let output = common::mottrack()
        .args(["--data", &format!("{root}/data"), "tune", "--space", "sort", "--trials", "2", "--quiet", "--out"])
        .arg(&searched)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    let merged = dir.path().join("merged");
    let lock = hold_lock(&merged);
    std::fs::write(merged.join(".mottrack.lock"), "pid 4244, mottrack tune merge\n").unwrap();
    let merge = || {
        common::mottrack()
            .args(["tune", "merge", "--out"])
            .arg(&merged)
            .arg(searched.join("journal.jsonl"))
            .output()
            .unwrap()
    };
    let output = merge();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is in use by another mottrack command (pid 4244, mottrack tune merge"), "{stderr}");
    assert_eq!(files_under(&merged), [".mottrack.lock"], "nothing written");
    drop(lock);
    let output = merge();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(merged.join("best.toml").is_file() && !merged.join(".mottrack.lock").exists());
}

#[test]
fn a_tune_fails_at_once_on_an_output_folder_another_holds() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune-out");
    let lock = hold_lock(&out);
    std::fs::write(out.join(".mottrack.lock"), "pid 4243, mottrack tune\n").unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let tune = |out: &Path| {
        common::mottrack()
            .args(["--data", &format!("{root}/data"), "tune", "--space", &format!("{root}/configs/tune/sort.toml")])
            .args(["--trials", "1", "--quiet", "--out"])
            .arg(out)
            .output()
            .unwrap()
    };
    let output = tune(&out);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is in use by another mottrack command (pid 4243, mottrack tune"), "{stderr}");
    assert!(!out.join("journal.jsonl").exists(), "nothing written");
    drop(lock);
    let output = tune(&out);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(out.join("journal.jsonl").exists());
}

#[test]
fn a_run_that_writes_nothing_leaves_no_lock_file_or_folder_and_says_so() {
    let data = fixture();
    // The only job fails: its result path is a folder.
    std::fs::create_dir_all(data.path("rb/sort/S-01.txt/x")).unwrap();
    let output = run_out(&data, "rb", &["--seq", "S-01"]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("wrote no result files"), "{stderr}");
    assert!(!stderr.contains("sort/\n") && !stderr.contains("config.toml per variant"), "{stderr}");
    assert!(!data.path("rb/.mottrack.lock").exists(), "{:?}", files_under(&data.path("rb")));
    assert!(!data.path("rb/sort/config.toml").exists());

    // A run refused after the lock was taken removes the folder it created.
    let output = run_out(&data, "fresh/deep", &["--variant", "dice", "--detections", "nowhere"]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(!data.path("fresh").exists(), "{:?}", files_under(&data.path("fresh")));
}

#[test]
fn a_held_lock_fails_before_the_inputs_are_read() {
    let data = fixture();
    let _lock = hold_lock(&data.path("out"));
    std::fs::write(data.path("data/B/train/S-01/det/det.txt"), "not,a,detection\n").unwrap();
    let output = run(&data, &[]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is in use by another mottrack command"), "{stderr}");
    assert!(!stderr.contains("det.txt"), "the inputs are not read: {stderr}");
}

/// A finished run or tune removes its lock file: two runs of the same input give folders
/// that `diff -r` finds equal (no stale pid, no lock file).
#[test]
fn a_finished_run_or_tune_leaves_no_lock_file() {
    let dir = tempfile::tempdir().unwrap();
    let root = common::root();
    for out in ["a", "b"] {
        let output = common::mottrack()
            .current_dir(root)
            .args(["run", "--variant", "sort", "--quiet", "--no-eval", "--out"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", stderr_of(&output));
        assert!(!dir.path().join(out).join(".mottrack.lock").exists(), "{:?}", files_under(&dir.path().join(out)));
    }
    assert_eq!(files_under(&dir.path().join("a")), files_under(&dir.path().join("b")));
    let tune_out = dir.path().join("tune");
    let merge_out = dir.path().join("merged");
    for args in [&["tune", "--space", "sort", "--trials", "2", "--quiet", "--out"][..], &["tune", "merge", "--out"]] {
        let mut command = common::mottrack();
        command.current_dir(root).args(args);
        if args[1] == "merge" {
            command.arg(&merge_out).arg(tune_out.join("journal.jsonl"));
        } else {
            command.arg(&tune_out);
        }
        let output = command.output().unwrap();
        assert!(output.status.success(), "{args:?}: {}", stderr_of(&output));
    }
    for out in [&tune_out, &merge_out] {
        assert!(out.join("best.toml").is_file() && !out.join(".mottrack.lock").exists(), "{:?}", files_under(out));
    }
}

#[test]
fn a_results_folder_whose_config_toml_is_a_fifo_is_another_runs_and_never_waited_on() {
    let data = fixture();
    assert!(run(&data, &[]).status.success());
    let config = data.path("out/sort/config.toml");
    std::fs::remove_file(&config).unwrap();
    assert!(std::process::Command::new("mkfifo").arg(&config).status().unwrap().success());
    let within = |extra: &[&str]| {
        let mut args = vec!["run", "--mot-dir", "data/B/train", "--variant", "sort", "--no-eval", "--out", "out"];
        args.extend_from_slice(extra);
        data.mottrack(&args).timeout(std::time::Duration::from_secs(60)).output().unwrap()
    };
    let refused = within(&[]);
    assert!(!refused.status.success() && stderr_of(&refused).contains("holds results of a different config"));
    let forced = within(&["--force"]);
    assert!(forced.status.success(), "{}", stderr_of(&forced));
    assert!(config.is_file(), "--force writes config.toml over the FIFO");
}

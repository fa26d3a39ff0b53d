//! `mottrack tune` finds its data as `run` does: `--benchmark/--split` of the data root,
//! det.txt for featureless base configs, built-in spaces by name, from any folder, and with
//! `--mot-dir` the rules `--benchmark` names; its table leaderboard fits 100 columns.

mod common;
use common::{DataRoot, stderr_of, stdout_of};

/// A data root with two MOT16 train sequences (det.txt and gt, no feature files), and an
/// empty working folder elsewhere.
fn plain_download() -> (DataRoot, tempfile::TempDir) {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true).sequence("MOT16", "train", "MOT16-04", true);
    (data, tempfile::tempdir().unwrap())
}

fn tune(data: &DataRoot, cwd: &std::path::Path, args: &[&str]) -> assert_cmd::Command {
    let mut command = common::mottrack();
    command.current_dir(cwd).env_remove("MOTTRACK_DATA").arg("tune").arg("--data").arg(data.path("data")).args(args);
    command
}

#[test]
fn a_built_in_space_tunes_a_featureless_tracker_on_det_txt_from_an_empty_folder() {
    let (data, empty) = plain_download();
    let output = common::succeeds(&mut tune(
        &data,
        empty.path(),
        &["--benchmark", "MOT16", "--space", "bytetrack", "--trials", "3"],
    ));
    let stdout = stdout_of(&output);
    assert!(stdout.contains("3 trials of the built-in space bytetrack"), "{stdout}");
    assert!(stdout.contains("MOT16-02, MOT16-04"), "{stdout}");
    for line in stdout.lines() {
        assert!(line.chars().count() <= 100, "a leaderboard line of {} columns: {line}", line.chars().count());
    }
    assert!(stdout.contains("p1=") && stdout.lines().any(|l| l.starts_with("rank  trial")), "{stdout}");
    assert!(empty.path().join("tune-out/best.toml").is_file());
}

#[test]
fn an_appearance_space_without_feature_files_names_them() {
    let (data, empty) = plain_download();
    let output = common::fails(&mut tune(
        &data,
        empty.path(),
        &["--benchmark", "MOT16", "--space", "baseline", "--trials", "2"],
    ));
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("MOT16-02: no feature file (") && stderr.contains("detections/MOT16_train/MOT16-02.npy"),
        "{stderr}"
    );
    assert!(stderr.contains("the base config needs appearance features"), "{stderr}");
}

#[test]
fn spaces_are_listed_and_an_unknown_one_lists_them() {
    let (data, empty) = plain_download();
    let listed = stdout_of(&common::succeeds(&mut tune(&data, empty.path(), &["--list-spaces"])));
    for name in mottrack_track::config::built_in_names() {
        assert!(listed.lines().any(|l| l.split_whitespace().next() == Some(name)), "{name} not in {listed}");
    }
    let stderr = stderr_of(&common::fails(&mut tune(&data, empty.path(), &["--space", "bytetrak"])));
    assert!(
        stderr.contains(
            "--space bytetrak: no such file and no built-in space of that name; the built-in spaces are baseline,"
        ),
        "{stderr}"
    );
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn thirty_bytetrack_trials_on_mot16_train_run_from_an_empty_folder() {
    let Some(shared) = common::shared() else { return };
    let empty = tempfile::tempdir().unwrap();
    let output = common::mottrack()
        .current_dir(empty.path())
        .env_remove("MOTTRACK_DATA")
        .args(["tune", "--benchmark", "MOT16", "--space", "bytetrack", "--trials", "30", "--data"])
        .arg(shared.join("data"))
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    let stdout = stdout_of(&output);
    assert!(stdout.starts_with("30 trials of the built-in space bytetrack"), "{stdout}");
    assert!(stdout.contains("MOT16-13"), "all 7 train sequences: {stdout}");
}

/// A folder named like a built-in space does not hide the space (only a file of that name
/// is a space file).
#[test]
fn a_folder_named_like_a_built_in_space_does_not_hide_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("sort")).unwrap();
    let output = common::mottrack()
        .current_dir(dir.path())
        .arg("tune")
        .arg("--data")
        .arg(common::root().join("data"))
        .args(["--space", "sort", "--trials", "1", "--out", "o", "-q"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
}

#[test]
fn with_mot_dir_benchmark_names_the_rules_trials_are_scored_by() {
    let dir = tempfile::tempdir().unwrap();
    let root = common::root();
    let (split, detections) = (root.join("data/synth/train"), root.join("data/synth/detections"));
    let tune = |benchmark: &[&str], out: &str| {
        let mut command = common::mottrack();
        command
            .current_dir(root)
            .args(["tune", "--space", "sort", "--trials", "1", "--quiet", "--mot-dir"])
            .arg(&split)
            .arg("--detections")
            .arg(&detections)
            .args(benchmark)
            .arg("--out")
            .arg(dir.path().join(out));
        command
    };
    common::succeeds(&mut tune(&["--benchmark", "MOT15"], "mot15"));
    common::succeeds(&mut tune(&[], "inferred"));
    let trials = |out: &str| std::fs::read_to_string(dir.path().join(out).join("trials.csv")).unwrap();
    assert_ne!(trials("mot15"), trials("inferred"), "MOT15 keeps the boxes on distractors");
    // The trial's HOTA is eval's under the same rules.
    let csv = trials("mot15");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let hota: f64 = row[header.iter().position(|h| *h == "HOTA").unwrap()].parse().unwrap();
    let results = dir.path().join("results");
    common::succeeds(
        common::mottrack()
            .current_dir(root)
            .args(["run", "--quiet", "--no-eval", "--config"])
            .arg(dir.path().join("mot15/best.toml"))
            .arg("--out")
            .arg(&results)
            .arg("--mot-dir")
            .arg(&split)
            .arg("--detections")
            .arg(&detections),
    );
    let eval = stdout_of(&common::succeeds(
        common::mottrack()
            .args(["eval", "--quiet", "--format", "json", "--benchmark", "MOT15", "--mot-dir"])
            .arg(&split)
            .arg("--results")
            .arg(&results),
    ));
    let json: serde_json::Value = serde_json::from_str(&eval).unwrap();
    let combined = &json["trackers"][0]["combined"]["HOTA"];
    assert_eq!(combined.as_f64(), Some(hota), "{eval}");
    let stderr = stderr_of(&common::fails(&mut tune(&["--benchmark", "DanceTrack"], "dance")));
    assert!(stderr.contains("--benchmark DanceTrack: with --mot-dir it names the rules, one of MOT15"), "{stderr}");
}

#[test]
fn a_featureless_space_reads_det_txt_where_detections_has_no_npy_as_run_does() {
    let (data, empty) = plain_download();
    let none = empty.path().join("no-npy");
    std::fs::create_dir_all(&none).unwrap();
    let args = ["--benchmark", "MOT16", "--space", "sort", "--trials", "2", "--detections", none.to_str().unwrap()];
    common::succeeds(&mut tune(&data, empty.path(), &args));
    assert!(empty.path().join("tune-out/best.toml").is_file());
}

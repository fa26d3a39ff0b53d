//! `mottrack postprocess`: the `[postprocess]` stage applied to written result files gives,
//! byte for byte, the folder `mottrack run` writes with the stage on (bundled data and a
//! MOT17 sequence); bad inputs name their file and line; refusals write nothing.

mod common;
use common::{bundled_run, fails_with, mottrack, root, stderr_of};
use std::path::{Path, PathBuf};

/// Every file of `dir` (name, bytes), sorted, hidden files (a lock) included.
fn folder(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap_or_default()))
        .collect();
    files.sort();
    files
}

/// `mottrack postprocess --results RESULTS --out OUT` plus `extra`, on the bundled data root.
fn postprocess(results: &Path, out: &Path, extra: &[&str]) -> assert_cmd::Command {
    let mut command = mottrack();
    command.arg("--data").arg(root().join("data")).arg("postprocess").arg("--results").arg(results);
    command.arg("--out").arg(out).args(extra);
    command
}

/// `run --variant V` written once, then `postprocess` with `sets` against `run --variant V`
/// with the same `sets`: the two folders must be identical.
fn check_like_run(dir: &Path, variant: &str, sets: &[&str]) {
    let plain = dir.join("plain");
    bundled_run(&plain, &["--variant", variant, "--quiet", "--no-eval"]).assert().success();
    let mut with: Vec<&str> = vec!["--variant", variant];
    for set in sets {
        with.extend(["--set", set]);
    }
    let ran = dir.join("ran");
    bundled_run(&ran, &[&with[..], &["--quiet", "--no-eval"]].concat()).assert().success();
    let post = dir.join("post");
    postprocess(&plain.join(variant), &post, &with).assert().success();
    let name = std::fs::read_dir(&ran).unwrap().next().unwrap().unwrap().file_name();
    let (expected, got) = (folder(&ran.join(&name)), folder(&post.join(&name)));
    assert_eq!(expected.len(), 4, "three sequences and config.toml");
    assert!(expected == got, "{variant} {sets:?}: postprocess differs from run");
    assert_eq!(folder(&post).len(), 1, "only the config's folder (no lock file left)");
}

#[test]
fn postprocess_equals_run_with_gsi_on_the_bundled_sequences() {
    let dir = tempfile::tempdir().unwrap();
    check_like_run(dir.path(), "strongsort", &["postprocess.smoothing=gsi"]);
}

#[test]
fn postprocess_equals_run_with_dti_and_with_dti_then_gsi() {
    let dir = tempfile::tempdir().unwrap();
    let dti = ["postprocess.interpolate_max_gap=18", "postprocess.interpolate_min_track_len=26"];
    check_like_run(&dir.path().join("dti"), "sort", &dti);
    let both = [dti[0], dti[1], "postprocess.smoothing=gsi", "postprocess.gsi_tau=5"];
    check_like_run(&dir.path().join("both"), "bytetrack", &both);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn postprocess_equals_run_with_gsi_on_mot17() {
    let Some(shared) = common::shared() else { return };
    let dir = tempfile::tempdir().unwrap();
    let (mot, dets) = (shared.join("data/MOT17/train"), shared.join("data/detections/MOT17_train"));
    let run = |out: &Path, extra: &[&str]| {
        common::run_command(&mot, &dets, out, &[&["--seq", "MOT17-05-FRCNN", "--quiet", "--no-eval"], extra].concat())
            .assert()
            .success();
    };
    let gsi = ["--variant", "strongsort", "--set", "postprocess.smoothing=gsi"];
    run(&dir.path().join("plain"), &["--variant", "strongsort"]);
    run(&dir.path().join("ran"), &gsi);
    // The frame count from the data root, as eval finds it.
    let mut command = mottrack();
    command.arg("--data").arg(shared.join("data")).arg("postprocess").arg("--results");
    command.arg(dir.path().join("plain/strongsort")).arg("--out").arg(dir.path().join("post")).args(gsi);
    command.assert().success();
    let name = "strongsort+smoothing=gsi";
    let expected = folder(&dir.path().join("ran").join(name));
    assert_eq!(expected.len(), 2);
    assert!(expected == folder(&dir.path().join("post").join(name)), "postprocess differs from run on MOT17-05-FRCNN");
}

/// A results folder with one `SYNTH-01.txt` of `text` (the bundled SYNTH-01 has 600 frames).
fn one_file(dir: &Path, text: &str) -> PathBuf {
    let results = dir.join("in");
    std::fs::create_dir_all(&results).unwrap();
    std::fs::write(results.join("SYNTH-01.txt"), text).unwrap();
    results
}

const GSI: [&str; 4] = ["--variant", "strongsort", "--set", "postprocess.smoothing=gsi"];

#[test]
fn bad_rows_are_refused_naming_file_and_line_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let good = "1,1,10,20,30,40,1,-1,-1,-1\n2,1,11,21,30,40,1,-1,-1,-1\n";
    let out = dir.path().join("out");
    for (text, needles) in [
        (format!("{good}3,1,12,x,30,40,1,-1,-1,-1\n"), vec!["SYNTH-01.txt:3"]),
        (format!("{good}3,-2,12,22,30,40,1,-1,-1,-1\n"), vec!["SYNTH-01.txt:3", "id -2 is negative"]),
        (format!("{good}100000,1,12,22,30,40,1,-1,-1,-1\n"), vec!["SYNTH-01.txt:3"]),
        (format!("{good}3,1,12\n"), vec!["SYNTH-01.txt:3"]),
        (format!("{good}2,1,12,22,30,40,1,-1,-1,-1\n"), vec!["SYNTH-01.txt:3", "frame 2: the same id more than once"]),
        // Out of frame order, two repeated pairs: the first repeat in file order is named.
        (
            ["3,1", "1,1", "1,2", "3,2", "3,1", "1,2"].map(|key| format!("{key},10,20,30,40,1,-1,-1,-1\n")).concat(),
            vec!["SYNTH-01.txt:5", "frame 3: the same id more than once", "(id 1)"],
        ),
    ] {
        let results = one_file(dir.path(), &text);
        let stderr = fails_with(&mut postprocess(&results, &out, &GSI), &needles);
        assert!(!out.exists(), "nothing written: {stderr}");
    }
    // Every bad file is listed, each with its line.
    let results = dir.path().join("two");
    std::fs::create_dir_all(&results).unwrap();
    std::fs::write(results.join("SYNTH-01.txt"), "1,1,1,1,1\n").unwrap();
    std::fs::write(results.join("SYNTH-02.txt"), format!("{good}\n")).unwrap();
    let stderr = stderr_of(&common::fails(&mut postprocess(&results, &out, &GSI)));
    assert!(stderr.contains("SYNTH-01.txt") && stderr.contains("SYNTH-02.txt"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn missing_inputs_and_unknown_sequences_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    fails_with(&mut postprocess(&dir.path().join("absent"), &out, &GSI), &["absent", "no such folder"]);
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    std::fs::write(empty.join("config.toml"), "name = \"x\"").unwrap();
    fails_with(&mut postprocess(&empty, &out, &GSI), &["no result files"]);
    let results = one_file(dir.path(), "1,1,10,20,30,40,1,-1,-1,-1\n");
    fails_with(&mut postprocess(&results, &out, &[&GSI[..], &["--seq", "SYNTH-02"]].concat()), &["SYNTH-02.txt"]);
    std::fs::write(results.join("NOSUCH-01.txt"), "1,1,10,20,30,40,1,-1,-1,-1\n").unwrap();
    let mot = root().join("data/synth/train");
    let stderr = stderr_of(&common::fails(&mut postprocess(
        &results,
        &out,
        &[&GSI[..], &["--mot-dir", mot.to_str().unwrap()]].concat(),
    )));
    assert!(stderr.contains("NOSUCH-01") && stderr.contains("seqinfo.ini"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn refusals_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let results = one_file(dir.path(), "1,1,10,20,30,40,1,-1,-1,-1\n3,1,12,22,30,40,1,-1,-1,-1\n");
    // No step on.
    fails_with(&mut postprocess(&results, &out, &["--variant", "strongsort"]), &["no [postprocess] step on"]);
    // Neither --variant nor --config: a usage error.
    postprocess(&results, &out, &[]).assert().failure().code(2);
    // A value out of range names the key.
    let bad = ["--variant", "strongsort", "--set", "postprocess.gsi_tau=0.5"];
    fails_with(&mut postprocess(&results, &out, &bad), &["postprocess.gsi_tau"]);
    assert!(!out.exists());
    // The output folder is the input folder.
    let renamed = dir.path().join("renamed.toml");
    let text = include_str!("../configs/strongsort.toml")
        .replace("name = \"strongsort\"", "name = \"in\"")
        .replace("smoothing = \"none\" ", "smoothing = \"gsi\" ");
    std::fs::write(&renamed, text).unwrap();
    let config = ["--config", renamed.to_str().unwrap()];
    let before = folder(&results);
    fails_with(&mut postprocess(&results, dir.path(), &config), &["the folder of the input", "SYNTH-01.txt"]);
    assert!(before == folder(&results), "the input is untouched");
    // A folder of another config needs --force; then it is replaced.
    postprocess(&results, &out, &GSI).assert().success();
    let name = "strongsort+smoothing=gsi";
    std::fs::rename(out.join(name), out.join("keep")).unwrap();
    std::fs::create_dir_all(out.join(name)).unwrap();
    std::fs::write(out.join(name).join("config.toml"), "name = \"other\"\n").unwrap();
    std::fs::copy(out.join("keep/SYNTH-01.txt"), out.join(name).join("SYNTH-01.txt")).unwrap();
    let before = folder(&out.join(name));
    fails_with(&mut postprocess(&results, &out, &GSI), &["different config", "--force"]);
    assert!(before == folder(&out.join(name)), "refused: untouched");
    postprocess(&results, &out, &[&GSI[..], &["--force"]].concat()).assert().success();
    assert!(folder(&out.join("keep")) == folder(&out.join(name)), "replaced by this config's results");
}

#[test]
fn a_locked_output_folder_is_refused_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let results = one_file(dir.path(), "1,1,10,20,30,40,1,-1,-1,-1\n");
    std::fs::create_dir_all(&out).unwrap();
    let lock =
        std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(out.join(".mottrack.lock")).unwrap();
    lock.try_lock().unwrap();
    std::fs::write(out.join(".mottrack.lock"), "pid 4242, mottrack run\n").unwrap();
    fails_with(&mut postprocess(&results, &out, &GSI), &["in use by another mottrack command (pid 4242, mottrack run"]);
    assert!(!out.join("strongsort+smoothing=gsi").exists(), "nothing written");
    drop(lock);
    postprocess(&results, &out, &GSI).assert().success();
}

//! BoT-SORT (`botsort`) and BoT-SORT with ReID (`botsort-reid`) against the outputs of the
//! original code (NirAharon/BoT-SORT @ 2519854, run by `scripts/reference/botsort/`) on the
//! same detections and camera-motion files, committed as `tests/golden/botsort/`: every
//! reference row has a row with the same frame and id whose box is within half a unit of the
//! reference's last printed digit (`%.2f`), and there are no other rows. Inputs: the three
//! MOT17 sequences with their published camera motion, the three bundled sequences and a
//! crowd of 50 (`synth --crowd 50 --frames 300 --seed 50`) with an identity camera motion.

mod common;
use common::{MOT17_FEATURE_SEQUENCES, run_command};
use std::path::Path;

const TOLERANCE: f64 = 0.005 + 1e-9;
const VARIANTS: [&str; 2] = ["botsort", "botsort-reid"];

/// "matched / reference rows, extra rows" of `variant` on `sequence` (results under `out`),
/// or the failure.
fn compare(out: &Path, variant: &str, sequence: &str) -> Result<String, String> {
    let golden = common::golden_gz(&format!("botsort/{variant}/{sequence}.txt.gz"));
    let reference = common::boxes_by_key(&String::from_utf8(golden).unwrap(), "reference");
    let ours_path = out.join(variant).join(format!("{sequence}.txt"));
    let ours = common::boxes_by_key(&std::fs::read_to_string(&ours_path).unwrap(), &ours_path.display().to_string());
    assert!(reference.len() > 1000, "{variant}/{sequence}: only {} reference rows", reference.len());
    common::reference_rows_matched(&format!("{variant} {sequence}"), &reference, &ours, TOLERANCE)
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn check(out: &Path, sequences: &[&str]) {
    let failures: Vec<String> = VARIANTS
        .iter()
        .flat_map(|v| sequences.iter().map(move |s| (v, s)))
        .filter_map(|(v, s)| compare(out, v, s).err())
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn botsort_reproduces_the_original_on_mot17_with_its_camera_motion() {
    let Some(shared) = common::shared_with(&["data/cmc/GMC-MOT17-05.txt"]) else { return };
    let out = tempfile::tempdir().unwrap();
    let cmc = shared.join("data/cmc");
    let cmc = cmc.to_str().unwrap();
    common::mot17_run(
        &shared,
        out.path(),
        &["--variant", "botsort,botsort-reid", "--quiet", "--no-eval", "--cmc", cmc],
    )
    .assert()
    .success();
    check(out.path(), &MOT17_FEATURE_SEQUENCES);
}

#[test]
fn botsort_reproduces_the_original_on_the_bundled_sequences_with_an_identity_camera() {
    // The bundled data/cmc/ holds the identity camera motion of the static synthetic camera.
    let out = tempfile::tempdir().unwrap();
    let cmc = out.path().join("cmc");
    for (name, frames) in [("SYNTH-01", 300), ("SYNTH-02", 300), ("SYNTH-03", 270)] {
        common::identity_cmc(&cmc, name, frames);
        let bundled = common::root().join(format!("data/cmc/GMC-{name}.txt"));
        assert_eq!(std::fs::read(bundled).unwrap(), std::fs::read(cmc.join(format!("GMC-{name}.txt"))).unwrap());
    }
    let results = out.path().join("results");
    common::bundled_run(&results, &["--variant", "botsort,botsort-reid", "--quiet", "--no-eval"]).assert().success();
    check(&results, &["SYNTH-01", "SYNTH-02", "SYNTH-03"]);
}

#[test]
fn botsort_reproduces_the_original_on_a_crowd_of_50() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    common::synth_crowd(&data, 50, 300);
    let cmc = dir.path().join("cmc");
    common::identity_cmc(&cmc, "CROWD-50", 300);
    let out = dir.path().join("out");
    run_command(
        &data.join("train"),
        &data.join("detections"),
        &out,
        &["--variant", "botsort,botsort-reid", "--quiet", "--no-eval", "--cmc", path(&cmc)],
    )
    .assert()
    .success();
    check(&out, &["CROWD-50"]);
}

#[test]
fn a_sequence_without_a_camera_motion_file_skips_the_trackers_that_need_one_with_one_line() {
    let out = tempfile::tempdir().unwrap();
    let cmc = out.path().join("cmc");
    common::identity_cmc(&cmc, "SYNTH-01", 300);
    let output = common::bundled_run(
        &out.path().join("results"),
        &["--variant", "botsort,baseline", "--no-eval", "--cmc", path(&cmc), "-v"],
    )
    .output()
    .unwrap();
    assert!(output.status.success());
    let stderr = common::stderr_of(&output);
    let summary: Vec<&str> = stderr.lines().filter(|l| l.starts_with("skipped")).collect();
    assert_eq!(
        summary,
        ["skipped botsort on 2 sequences: no camera-motion files (docs/trackers.md, \"Camera motion\"):"],
        "{stderr}"
    );
    let skips: Vec<&str> = stderr.lines().filter_map(|l| l.strip_prefix("  skipped").map(|_| l.trim_start())).collect();
    assert_eq!(skips.len(), 2, "{stderr}");
    for (line, name) in skips.iter().zip(["SYNTH-02", "SYNTH-03"]) {
        let expected = cmc.join(format!("GMC-{name}.txt"));
        assert!(
            line.starts_with(&format!("skipped botsort on {name}: it needs camera motion"))
                && line.contains(&format!("{} does not exist", expected.display())),
            "{line}"
        );
    }
    assert!(out.path().join("results/botsort/SYNTH-01.txt").is_file());
    assert!(!out.path().join("results/botsort/SYNTH-02.txt").exists());
    assert!(out.path().join("results/baseline/SYNTH-02.txt").is_file());
}

#[test]
fn a_bad_or_short_camera_motion_file_is_an_error_naming_its_file_and_line() {
    let out = tempfile::tempdir().unwrap();
    let cmc = out.path().join("cmc");
    common::identity_cmc(&cmc, "SYNTH-01", 300);
    let file = cmc.join("GMC-SYNTH-01.txt");
    let text = std::fs::read_to_string(&file).unwrap().replacen("4\t1.000000", "4\tx", 1);
    std::fs::write(&file, &text).unwrap();
    let command = &mut common::bundled_run(
        &out.path().join("r1"),
        &["--variant", "botsort", "--seq", "SYNTH-01", "--no-eval", "--cmc", path(&cmc)],
    );
    let stderr = common::fails_with(command, &["GMC-SYNTH-01.txt:5:", "H00"]);
    assert!(!stderr.contains("panicked"), "{stderr}");
    common::identity_cmc(&cmc, "SYNTH-01", 299);
    let command = &mut common::bundled_run(
        &out.path().join("r2"),
        &["--variant", "botsort", "--seq", "SYNTH-01", "--no-eval", "--cmc", path(&cmc)],
    );
    common::fails_with(command, &["GMC-SYNTH-01.txt", "has 299 lines", "300 frames"]);
}

#[test]
fn camera_motion_compensation_is_a_config_option_of_every_kalman_tracker() {
    // With an identity camera the output is that of the tracker without compensation.
    let out = tempfile::tempdir().unwrap();
    let cmc = out.path().join("cmc");
    common::identity_cmc(&cmc, "SYNTH-01", 300);
    let variants = ["baseline", "dice-memory", "strongsort", "sort", "bytetrack", "ocsort"];
    let plain = out.path().join("plain");
    common::bundled_run(&plain, &["--variant", &variants.join(","), "--seq", "SYNTH-01", "--quiet", "--no-eval"])
        .assert()
        .success();
    // The variants with motion.cmc = "file", on SYNTH-01 with the camera files of `cmc`.
    let with_camera = |results: &Path, variants: &str| {
        common::bundled_run(
            results,
            &["--variant", variants, "--seq", "SYNTH-01", "--set", "motion.cmc=file", "--quiet", "--no-eval"],
        )
        .args(["--cmc", path(&cmc)])
        .assert()
        .success();
    };
    let warped = out.path().join("warped");
    with_camera(&warped, &variants.join(","));
    for variant in variants {
        let a = std::fs::read_to_string(plain.join(variant).join("SYNTH-01.txt")).unwrap();
        let b = std::fs::read_to_string(warped.join(format!("{variant}+cmc=file")).join("SYNTH-01.txt")).unwrap();
        assert!(a.lines().count() > 500, "{variant}");
        assert_eq!(a, b, "{variant}: an identity camera changes nothing");
    }
    // A moving camera changes the result.
    let text: String =
        (0..300).map(|k| format!("{k}\t1.000000\t0.000000\t3.000000\t0.000000\t1.000000\t0.000000\t\n")).collect();
    std::fs::write(cmc.join("GMC-SYNTH-01.txt"), text).unwrap();
    let moved = out.path().join("moved");
    with_camera(&moved, "baseline");
    let a = std::fs::read_to_string(plain.join("baseline/SYNTH-01.txt")).unwrap();
    let b = std::fs::read_to_string(moved.join("baseline+cmc=file/SYNTH-01.txt")).unwrap();
    assert_ne!(a, b, "a 3-pixel pan per frame moves the predictions");
}

//! Deep OC-SORT (`deepocsort`) against the outputs of the original code
//! (GerardMaggiolino/Deep-OC-SORT @ 6bb51d0, main.py's MOT17 defaults with `--grid_off`, run by
//! `scripts/reference/deepocsort/`) on the same detections, Deep SORT features and
//! camera-motion files, committed as `tests/golden/deepocsort/`: every reference row has a
//! row with the same frame and id whose box is within half a unit of the reference's last
//! printed digit (`round(x, 1)`), and there are no other rows. Inputs: the three MOT17
//! sequences with their published camera motion, the three bundled sequences and a crowd of
//! 50 (`synth --crowd 50 --frames 300 --seed 50`) with an identity camera motion.

mod common;
use common::{MOT17_FEATURE_SEQUENCES, run_command};
use std::path::Path;

const TOLERANCE: f64 = 0.05 + 1e-9;

/// "matched / reference rows, extra rows" of `deepocsort` on `sequence` (results under
/// `out`), or the failure.
fn compare(out: &Path, sequence: &str) -> Result<String, String> {
    let golden = common::golden_gz(&format!("deepocsort/{sequence}.txt.gz"));
    let reference = common::boxes_by_key(&String::from_utf8(golden).unwrap(), "reference");
    let ours_path = out.join("deepocsort").join(format!("{sequence}.txt"));
    let ours = common::boxes_by_key(&std::fs::read_to_string(&ours_path).unwrap(), &ours_path.display().to_string());
    assert!(reference.len() > 500, "{sequence}: only {} reference rows", reference.len());
    common::reference_rows_matched(&format!("deepocsort {sequence}"), &reference, &ours, TOLERANCE)
}

fn check(out: &Path, sequences: &[&str]) {
    let failures: Vec<String> = sequences.iter().filter_map(|s| compare(out, s).err()).collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn deepocsort_reproduces_the_original_on_mot17_with_its_camera_motion() {
    let Some(shared) = common::shared_with(&["data/cmc/GMC-MOT17-05.txt", "data/cmc/GMC-MOT17-09.txt"]) else {
        return;
    };
    let out = tempfile::tempdir().unwrap();
    let cmc = shared.join("data/cmc");
    common::mot17_run(
        &shared,
        out.path(),
        &["--variant", "deepocsort", "--quiet", "--no-eval", "--cmc", cmc.to_str().unwrap()],
    )
    .assert()
    .success();
    check(out.path(), &MOT17_FEATURE_SEQUENCES);
}

#[test]
fn deepocsort_reproduces_the_original_on_the_bundled_sequences_with_an_identity_camera() {
    // The bundled data/cmc/ holds the identity camera motion the references were made with.
    let out = tempfile::tempdir().unwrap();
    let results = out.path().join("results");
    common::bundled_run(&results, &["--variant", "deepocsort", "--quiet", "--no-eval"]).assert().success();
    check(&results, &["SYNTH-01", "SYNTH-02", "SYNTH-03"]);
}

#[test]
fn deepocsort_reproduces_the_original_on_a_crowd_of_50() {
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
        &["--variant", "deepocsort", "--quiet", "--no-eval", "--cmc", cmc.to_str().unwrap()],
    )
    .assert()
    .success();
    check(&out, &["CROWD-50"]);
}

//! The baseline reproduces the reference Deep SORT output, and every variant is
//! deterministic across thread counts.

mod common;
use common::{MOT17_FEATURE_SEQUENCES, lines, mot17_run, run_command, shared};

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn baseline_is_byte_identical_to_reference_deep_sort_on_synthetic_sequences() {
    let Some(shared) = shared() else { return };
    let reference = shared.join("reference/deepsort-synthetic");
    let out = tempfile::tempdir().unwrap();
    run_command(
        &reference.join("train"),
        &reference.join("detections"),
        out.path(),
        &["--variant", "baseline", "--quiet"],
    )
    .assert()
    .success();
    for sequence in ["SYN-01", "SYN-02", "SYN-03"] {
        let ours = std::fs::read(out.path().join("baseline").join(format!("{sequence}.txt"))).unwrap();
        let expected = std::fs::read(reference.join("expected").join(format!("{sequence}.txt"))).unwrap();
        assert!(ours == expected, "{sequence} differs from the reference Deep SORT output");
    }
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn baseline_agrees_with_reference_deep_sort_on_mot17_09_frcnn() {
    let Some(shared) = shared() else { return };
    let out = tempfile::tempdir().unwrap();
    run_command(
        &shared.join("data/MOT17/train"),
        &shared.join("data/detections/MOT17_train"),
        out.path(),
        &["--variant", "baseline", "--quiet", "--seq", "MOT17-09-FRCNN"],
    )
    .assert()
    .success();
    let ours = lines(&out.path().join("baseline/MOT17-09-FRCNN.txt"));
    let expected = lines(&shared.join("reference/deepsort-mot17/MOT17-09-FRCNN.txt"));
    let identical = ours.iter().zip(&expected).filter(|(a, b)| a == b).count();
    let total = ours.len().max(expected.len());
    let fraction = identical as f64 / total as f64;
    eprintln!("MOT17-09-FRCNN: {identical} of {total} rows identical ({:.4} %)", 100.0 * fraction);
    assert!(fraction >= 0.999, "only {identical} of {total} rows identical");
    // Today the file is byte-identical; the README says so, and this keeps it true.
    assert_eq!(ours, expected, "MOT17-09-FRCNN is no longer byte-identical to the reference");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn every_variant_gives_identical_files_with_one_and_two_threads() {
    let Some(shared) = shared() else { return };
    let runs: Vec<tempfile::TempDir> = ["1", "2"]
        .iter()
        .map(|threads| {
            let out = tempfile::tempdir().unwrap();
            mot17_run(&shared, out.path(), &["--quiet", "--threads", threads]).assert().success();
            out
        })
        .collect();
    for variant in ["baseline", "dice", "dice-memory"] {
        for sequence in MOT17_FEATURE_SEQUENCES.into_iter().chain(["config"]) {
            let file = if sequence == "config" { "config.toml".to_string() } else { format!("{sequence}.txt") };
            let one = std::fs::read(runs[0].path().join(variant).join(&file)).unwrap();
            let two = std::fs::read(runs[1].path().join(variant).join(&file)).unwrap();
            assert!(!one.is_empty(), "{variant}/{file} is empty");
            assert!(one == two, "{variant}/{file} differs between 1 and 2 threads");
        }
    }
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn results_folders_hold_the_exact_config_that_produced_them() {
    let Some(shared) = shared() else { return };
    let reference = shared.join("reference/deepsort-synthetic");
    let out = tempfile::tempdir().unwrap();
    run_command(&reference.join("train"), &reference.join("detections"), out.path(), &["--quiet", "--seq", "SYN-01"])
        .assert()
        .success();
    for variant in ["baseline", "dice", "dice-memory"] {
        let copy = std::fs::read_to_string(out.path().join(variant).join("config.toml")).unwrap();
        let original =
            std::fs::read_to_string(format!("{}/configs/{variant}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(copy, original);
    }
}

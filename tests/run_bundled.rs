//! The README's first command: `mottrack run` on the bundled benchmark runs every built-in
//! tracker and prints their comparison (needs nothing outside the repository).

mod common;
use common::mottrack;

#[test]
fn run_on_the_bundled_benchmark_prints_the_comparison_of_every_tracker() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = tempfile::tempdir().unwrap();
    let output = common::succeeds(
        mottrack().current_dir(root).args(["run", "--quiet", "--format", "json", "--out"]).arg(out.path()),
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON on stdout");
    let trackers = json["trackers"].as_array().expect("a tracker list");
    let names: Vec<&str> = trackers.iter().map(|t| t["name"].as_str().unwrap_or("")).collect();
    assert_eq!(
        names,
        [
            "baseline",
            "botsort",
            "botsort-reid",
            "bytetrack",
            "deepocsort",
            "dice",
            "dice-memory",
            "ocsort",
            "sort",
            "strongsort"
        ]
    );
    for tracker in trackers {
        let sequences: Vec<&str> =
            tracker["sequences"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap_or("")).collect();
        assert_eq!(sequences, ["SYNTH-01", "SYNTH-02", "SYNTH-03"]);
        let combined = &tracker["combined"];
        assert!(combined["GT_Dets"].as_u64().unwrap() > 0);
        let tp = combined["CLR_TP"].as_u64().unwrap();
        let fn_ = combined["CLR_FN"].as_u64().unwrap();
        assert_eq!(tp + fn_, combined["GT_Dets"].as_u64().unwrap());
        let mota = combined["MOTA"].as_f64().unwrap();
        assert!(mota > 0.0 && mota < 1.0);
    }
    // The table format (the default) has a COMBINED row per variant.
    let output = common::succeeds(mottrack().current_dir(root).args(["run", "--quiet", "--out"]).arg(out.path()));
    let table = String::from_utf8_lossy(&output.stdout);
    assert!(table.contains("COMBINED") && table.contains("dice-memory"), "{table}");
}

#[test]
fn run_skips_evaluation_with_no_eval() {
    let out = tempfile::tempdir().unwrap();
    let output = common::succeeds(
        mottrack()
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["run", "--quiet", "--no-eval", "--variant", "baseline", "--out"])
            .arg(out.path()),
    );
    assert!(output.stdout.is_empty());
    assert!(out.path().join("baseline/SYNTH-01.txt").is_file());
}

#[test]
fn every_variant_gives_identical_files_on_the_bundled_benchmark_at_any_thread_count() {
    let runs: Vec<tempfile::TempDir> = ["1", "2"]
        .iter()
        .map(|threads| {
            let out = tempfile::tempdir().unwrap();
            mottrack()
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .args(["run", "--quiet", "--no-eval", "--threads", threads, "--out"])
                .arg(out.path())
                .assert()
                .success();
            out
        })
        .collect();
    for variant in ["baseline", "dice", "dice-memory"] {
        for sequence in ["SYNTH-01", "SYNTH-02", "SYNTH-03"] {
            let file = format!("{variant}/{sequence}.txt");
            let one = std::fs::read(runs[0].path().join(&file)).unwrap();
            let two = std::fs::read(runs[1].path().join(&file)).unwrap();
            assert!(!one.is_empty() && one == two, "{file} differs between 1 and 2 threads");
        }
    }
}

#[test]
fn eval_tracker_picks_some_trackers_of_a_results_folder() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = tempfile::tempdir().unwrap();
    mottrack().current_dir(root).args(["run", "--quiet", "--no-eval", "--out"]).arg(out.path()).assert().success();
    let output = common::succeeds(
        mottrack()
            .current_dir(root)
            .args(["eval", "--quiet", "--format", "json", "--tracker", "dice-memory", "--results"])
            .arg(out.path()),
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON on stdout");
    let names: Vec<&str> = json["trackers"].as_array().unwrap().iter().map(|t| t["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["dice-memory"]);
    let output = common::fails(
        mottrack().current_dir(root).args(["eval", "--quiet", "--tracker", "nope", "--results"]).arg(out.path()),
    );
    assert!(String::from_utf8_lossy(&output.stderr).contains("tracker nope not found"));
}

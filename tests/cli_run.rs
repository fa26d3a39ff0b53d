//! `mottrack run` on a data root laid out as the MOTChallenge downloads unpack: the
//! headline command `mottrack run --seq MOT16-02`, sequence lookup by name, the skip line for
//! variants without features, checks before any work, and every message of the run.

mod common;
use common::{DataRoot, stderr_of, stdout_of};

/// MOT16 train MOT16-02 (with gt), test MOT16-01 (no gt), no feature files.
fn mot16() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true).sequence("MOT16", "test", "MOT16-01", false);
    data
}

#[test]
fn without_features_the_appearance_variants_are_skipped_with_one_line_and_the_peers_run_from_det_txt() {
    let data = mot16();
    let output = data.succeeds(&["run", "--seq", "MOT16-02"]);
    let stderr = stderr_of(&output);
    // (BoT-SORT needs no features but camera motion, which the fixture has not: its own line.)
    let skips: Vec<&str> = stderr.lines().filter(|l| l.starts_with("skipped ") && !l.contains("botsort")).collect();
    assert_eq!(skips.len(), 1, "one skip line:\n{stderr}");
    assert_eq!(stderr.lines().filter(|l| l.starts_with("skipped botsort, botsort-reid")).count(), 1, "{stderr}");
    assert!(
        skips[0].starts_with("skipped baseline, dice, dice-memory, strongsort on MOT16-02: they need appearance features, and data/detections/MOT16_train/MOT16-02.npy does not exist"),
        "{}",
        skips[0]
    );
    assert!(skips[0].contains("data/detections/MOT16_POI_train/MOT16-02.npy"), "{}", skips[0]);
    assert!(
        skips[0].contains("docs/data.md, \"Getting MOT16/MOT17 and the Deep SORT detection files\""),
        "{}",
        skips[0]
    );
    assert!(!stderr.contains("FAILED") && !stderr.contains("error:"), "a skip is not a failure:\n{stderr}");
    assert!(stderr.contains("MOT16-02: 90 detections in 30 frames, det/det.txt (no appearance features)"), "{stderr}");
    assert!(
        stderr.contains("wrote 3 result files and a config.toml per variant under results: sort/, bytetrack/, ocsort/"),
        "{stderr}"
    );
    let stdout = stdout_of(&output);
    for variant in ["sort", "bytetrack", "ocsort"] {
        assert!(stdout.lines().any(|l| l.contains(variant)), "{variant} missing:\n{stdout}");
        let rows = std::fs::read_to_string(data.path(&format!("results/{variant}/MOT16-02.txt"))).unwrap();
        assert!(rows.lines().count() > 0, "{variant} wrote no rows");
    }
    for variant in ["baseline", "dice", "dice-memory", "strongsort"] {
        assert!(!data.path(&format!("results/{variant}")).exists(), "{variant} was skipped: no folder");
    }
}

#[test]
fn when_only_appearance_variants_are_chosen_and_there_are_no_features_the_run_exits_1() {
    let data = mot16();
    let output = data.fails(&["run", "--seq", "MOT16-02", "--variant", "baseline,dice"]);
    let stderr = stderr_of(&output);
    assert_eq!(stderr.lines().filter(|l| l.starts_with("skipped baseline, dice on MOT16-02")).count(), 1, "{stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(
        errors[0].starts_with("error: nothing to run: every chosen variant needs appearance features or camera motion"),
        "{stderr}"
    );
    assert!(!data.path("results").exists(), "a run that did nothing leaves no folder");
}

#[test]
fn peers_read_the_npy_boxes_when_there_is_one() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    let output = data.succeeds(&["run", "--seq", "MOT16-02", "--variant", "sort", "--no-eval"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("MOT16-02: 90 detections in 30 frames, MOT16_POI layout"), "{stderr}");
    assert!(!stderr.contains("det/det.txt"), "{stderr}");
}

#[test]
fn a_peer_whose_own_gate_drops_every_row_is_a_warning() {
    let data = mot16();
    let output = data.succeeds(&[
        "run",
        "--seq",
        "MOT16-02",
        "--variant",
        "ocsort",
        "--set",
        "detections.score_above=0.95",
        "-q",
    ]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "warning: ocsort+score_above=0.95 keeps no detection (detections.min_confidence = -inf, detections.min_height = -inf, detections.score_above = 0.95; the highest confidence in its inputs is 0.9)"
        ),
        "{stderr}"
    );
}

#[test]
fn with_the_feature_file_every_variant_runs_and_the_table_is_printed() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    let output = data.succeeds(&["run", "--seq", "MOT16-02"]);
    let stdout = stdout_of(&output);
    assert!(stdout.starts_with("Benchmark: MOT16 rules (inferred from the sequence names)"), "{stdout}");
    for variant in ["baseline", "dice", "dice-memory", "strongsort", "sort", "bytetrack", "ocsort"] {
        assert!(stdout.lines().any(|l| l.contains(variant)), "{variant} missing:\n{stdout}");
        assert!(data.path(&format!("results/{variant}/MOT16-02.txt")).is_file());
        assert!(data.path(&format!("results/{variant}/config.toml")).is_file());
    }
    assert!(stdout.contains("COMBINED"), "{stdout}");
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "wrote 7 result files and a config.toml per variant under results: baseline/, dice/, dice-memory/, strongsort/, sort/, bytetrack/, ocsort/"
        ),
        "{stderr}"
    );
}

#[test]
fn deep_sort_poi_folder_names_are_accepted() {
    let data = mot16();
    data.features("MOT16_POI_train", "MOT16-02");
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "baseline", "-q"]).assert().success();
    assert!(data.path("results/baseline/MOT16-02.txt").is_file());
}

#[test]
fn a_test_sequence_runs_and_run_says_why_it_did_not_evaluate() {
    let data = mot16();
    data.features("MOT16_test", "MOT16-01");
    let output = data.succeeds(&["run", "--seq", "MOT16-01", "--variant", "baseline"]);
    assert!(stdout_of(&output).is_empty());
    let stderr = stderr_of(&output);
    assert!(
        stderr
            .contains("not evaluated: MOT16-01 has no gt/gt.txt (test sequences are scored by the MOTChallenge server"),
        "{stderr}"
    );
    assert!(data.path("results/baseline/MOT16-01.txt").is_file());
    let output = data.succeeds(&["run", "--seq", "MOT16-01", "--variant", "baseline", "--no-eval"]);
    assert!(stderr_of(&output).contains("not evaluated (--no-eval)"));
}

#[test]
fn a_video_name_means_its_three_detector_versions() {
    let data = DataRoot::new();
    for detector in ["DPM", "FRCNN", "SDP"] {
        data.sequence("MOT17", "train", &format!("MOT17-09-{detector}"), true);
        data.features("MOT17_train", &format!("MOT17-09-{detector}"));
    }
    let output = data.succeeds(&["run", "--seq", "MOT17-09", "--variant", "baseline", "--no-eval"]);
    for detector in ["DPM", "FRCNN", "SDP"] {
        assert!(data.path(&format!("results/baseline/MOT17-09-{detector}.txt")).is_file(), "{}", stderr_of(&output));
    }
}

#[test]
fn a_whole_split_runs_and_benchmark_names_ignore_case() {
    let data = mot16();
    data.sequence("MOT16", "train", "MOT16-04", true);
    data.features("MOT16_train", "MOT16-02");
    data.features("MOT16_train", "MOT16-04");
    let output = data.succeeds(&["run", "--benchmark", "mot16", "--split", "TRAIN", "--variant", "baseline,dice"]);
    let stdout = stdout_of(&output);
    assert!(stdout.contains("MOT16-02") && stdout.contains("MOT16-04") && !stdout.contains("dice-memory"), "{stdout}");
}

#[test]
fn some_sequences_without_features_are_skipped_and_the_others_run() {
    let data = mot16();
    data.sequence("MOT16", "train", "MOT16-04", true);
    data.features("MOT16_train", "MOT16-04");
    let output = data.succeeds(&["run", "--seq", "MOT16-02,MOT16-04", "--variant", "all", "-q"]);
    let stderr = stderr_of(&output);
    assert_eq!(
        stderr.lines().filter(|l| l.starts_with("skipped baseline, dice, dice-memory, strongsort on MOT16-02")).count(),
        1,
        "{stderr}"
    );
    assert!(data.path("results/dice/MOT16-04.txt").is_file());
    assert!(!data.path("results/dice/MOT16-02.txt").exists());
}

#[test]
fn an_unknown_sequence_suggests_the_nearest_names() {
    let data = mot16();
    let output = data.fails(&["run", "--seq", "MOT16-2"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("sequence MOT16-2 not found in data (did you mean MOT16-02?)"), "{stderr}");
    let output = data.fails(&["run", "--seq", "MOT16-05"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("MOT16-05 is a MOT16 train sequence: unpack the MOT16 download there"), "{stderr}");
    let output = data.fails(&["run", "--benchmark", "MOT20"]);
    assert!(
        stderr_of(&output)
            .contains("no benchmark MOT20 in the data root data: expected data/MOT20/train; it holds MOT16")
    );
}

#[test]
fn a_split_folders_parent_points_one_level_down() {
    let data = mot16();
    let output = data.fails(&["run", "--mot-dir", "data/MOT16"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("data/MOT16 holds no sequence folders (with a seqinfo.ini); did you mean data/MOT16/train or data/MOT16/test?"), "{stderr}");
    let output = data.fails(&["eval", "--mot-dir", "data/MOT16"]);
    assert!(stderr_of(&output).contains("did you mean data/MOT16/train or data/MOT16/test?"));
}

#[test]
fn every_missing_input_is_listed_in_one_message_before_any_work() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    std::fs::remove_file(data.path("data/MOT16/train/MOT16-02/seqinfo.ini")).unwrap();
    data.sequence("MOT16", "train", "MOT16-04", true);
    let output = data.fails(&[
        "run",
        "--mot-dir",
        "data/MOT16/train",
        "--detections",
        "data/detections/MOT16_train",
        "--seq",
        "MOT16-02,MOT16-04,MOT16-99",
    ]);
    let stderr = stderr_of(&output);
    assert!(
        stderr
            .starts_with("error: 3 missing or invalid inputs, nothing was run (pass --skip-missing to run the rest):"),
        "{stderr}"
    );
    assert!(stderr.contains("sequence MOT16-99 not found in data/MOT16/train"), "{stderr}");
    assert!(stderr.contains("data/MOT16/train/MOT16-02/seqinfo.ini: missing"), "{stderr}");
    assert!(stderr.contains("data/detections/MOT16_train/MOT16-04.npy: detection file not found"), "{stderr}");
    assert!(!data.path("results").exists(), "no folder, no config.toml");
}

#[test]
fn a_wrong_feature_dimension_names_the_one_found() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    let output = data.fails(&["run", "--seq", "MOT16-02", "--feature-dim", "64"]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "found 138 with --feature-dim 64: the features are 128-dimensional in the 10-column MOT16_POI layout"
        ),
        "{stderr}"
    );
    assert!(stderr.contains("pass --feature-dim 128"), "{stderr}");
    assert!(!data.path("results").exists());
}

#[test]
fn two_configs_sharing_a_name_are_refused_naming_it() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/dice.toml")).unwrap();
    std::fs::write(data.path("mine.toml"), text).unwrap();
    let output = data.fails(&["run", "--seq", "MOT16-02", "--variant", "dice", "--config", "mine.toml"]);
    assert!(stderr_of(&output).contains("two configs share the name \"dice\""), "{}", stderr_of(&output));
}

#[test]
fn set_runs_a_changed_copy_under_a_new_name_recorded_in_its_config() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "dice-memory", "--set", "stages.memory.max_age=90", "-q"])
        .assert()
        .success();
    let config = std::fs::read_to_string(data.path("results/dice-memory+max_age=90/config.toml")).unwrap();
    assert!(config.contains("name = \"dice-memory+max_age=90\""), "{config}");
    let table: toml::Table = toml::from_str(&config).unwrap();
    let stages = table["stages"].as_array().unwrap();
    let memory = stages.iter().find(|s| s["kind"].as_str() == Some("memory")).unwrap();
    assert_eq!(memory["max_age"].as_integer(), Some(90), "{config}");
    assert_eq!(table["lifecycle"]["max_age"].as_integer(), Some(30), "only the memory's max_age changed");
    assert!(data.path("results/dice-memory+max_age=90/MOT16-02.txt").is_file());
    let output = data.fails(&["run", "--seq", "MOT16-02", "--variant", "dice-memory", "--set", "memory.max_age=90"]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("--set memory.max_age=90: dice-memory has no such key: unknown key memory.max_age: no \"memory\" at the top (keys there: ")
            && stderr.contains("stages"),
        "{stderr}"
    );
    let output = data.fails(&["run", "--variant", "baseline", "--set", "lifecycle.max_age=old"]);
    assert!(
        stderr_of(&output).contains("lifecycle.max_age of baseline holds an integer, not a string"),
        "{}",
        stderr_of(&output)
    );
}

#[test]
fn set_errors_name_the_variant_and_the_rule_broken_with_the_key_as_written() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    // Every built-in variant: only dice-memory has the key, and it refuses the value.
    let output = data.fails(&["run", "--seq", "MOT16-02", "--set", "stages.memory.max_age=-5"]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "--set stages.memory.max_age=-5: dice-memory: stages.memory.max_age = -5 must be from 0 to 10000 frames"
        ),
        "{stderr}"
    );
    assert!(!stderr.contains("baseline"), "{stderr}");
    let output = data.fails(&["run", "--seq", "MOT16-02", "--variant", "sort", "--set", "stages.0.iou_threshold=1.5"]);
    assert!(
        stderr_of(&output)
            .contains("--set stages.0.iou_threshold=1.5: sort: stages.0.iou_threshold = 1.5 is outside 0..=1 (IoU)"),
        "{}",
        stderr_of(&output)
    );
    // A rule on how parts fit together: no type note, no line of the serialised config.
    let output = data.fails(&["run", "--seq", "MOT16-02", "--variant", "sort", "--set", "output.box=last-observation"]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("--set output.box=last-observation: output.box of sort: output.box = \"last-observation\" needs motion.kind = \"ocsort\""),
        "{stderr}"
    );
    assert!(!stderr.contains(":1:") && !stderr.contains("cannot be that"), "{stderr}");
}

#[test]
fn a_config_that_keeps_no_detection_is_a_warning() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    let output = data.succeeds(&[
        "run",
        "--seq",
        "MOT16-02",
        "--variant",
        "baseline",
        "--set",
        "detections.min_confidence=3",
        "-q",
    ]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("warning: baseline+min_confidence=3 keeps no detection (detections.min_confidence = 3, detections.min_height = 0; the highest confidence in its inputs is 0.9)"),
        "{stderr}"
    );
}

#[test]
fn force_replaces_results_of_another_config() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "baseline", "-q"]).assert().success();
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/baseline.toml")).unwrap();
    std::fs::write(data.path("changed.toml"), text.replace("max_age = 30", "max_age = 5")).unwrap();
    let output = data.fails(&["run", "--seq", "MOT16-02", "--config", "changed.toml", "-q"]);
    assert!(
        stderr_of(&output)
            .contains("results/baseline holds results of a different config (its config.toml differs): pass --force")
    );
    data.mottrack(&["run", "--seq", "MOT16-02", "--config", "changed.toml", "-q", "--force"]).assert().success();
    let config = std::fs::read_to_string(data.path("results/baseline/config.toml")).unwrap();
    assert!(config.contains("max_age = 5"));
}

#[test]
fn a_config_toml_that_holds_the_config_already_is_kept_not_rewritten() {
    use std::os::unix::fs::MetadataExt;
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "baseline", "-q"]).assert().success();
    let path = data.path("results/baseline/config.toml");
    let (text, inode) = (std::fs::read(&path).unwrap(), std::fs::metadata(&path).unwrap().ino());
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "baseline", "-q"]).assert().success();
    assert_eq!(std::fs::metadata(&path).unwrap().ino(), inode, "the same file, not a new one");
    assert_eq!(std::fs::read(&path).unwrap(), text);
    // Another config's text replaces it (with --force), and a removed one is written again.
    let changed = String::from_utf8(text.clone()).unwrap().replace("max_age = 30", "max_age = 5");
    std::fs::write(data.path("changed.toml"), &changed).unwrap();
    data.mottrack(&["run", "--seq", "MOT16-02", "--config", "changed.toml", "-q", "--force"]).assert().success();
    assert!(std::fs::read_to_string(&path).unwrap().contains("max_age = 5"));
    std::fs::remove_file(&path).unwrap();
    data.mottrack(&["run", "--seq", "MOT16-02", "--config", "changed.toml", "-q"]).assert().success();
    assert!(std::fs::read_to_string(&path).unwrap().contains("max_age = 5"));
}

#[test]
fn without_any_choice_and_no_bundled_benchmark_run_says_what_to_pass() {
    let data = mot16();
    let output = data.fails(&["run"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("no sequences chosen and the bundled benchmark is not there"), "{stderr}");
    assert!(
        stderr.contains("pass --seq NAME, --benchmark NAME or --mot-dir DIR (data root: data, holding MOT16)"),
        "{stderr}"
    );
}

#[test]
fn the_data_root_comes_from_data_or_mottrack_data() {
    let data = mot16();
    data.features("MOT16_train", "MOT16-02");
    std::fs::rename(data.path("data"), data.path("elsewhere")).unwrap();
    data.mottrack(&["run", "--data", "elsewhere", "--seq", "MOT16-02", "--variant", "baseline", "-q"])
        .assert()
        .success();
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "dice", "-q"])
        .env("MOTTRACK_DATA", "elsewhere")
        .assert()
        .success();
    assert!(data.path("results/dice/MOT16-02.txt").is_file());
}

#[test]
fn an_unknown_variant_lists_the_built_in_ones() {
    let data = mot16();
    let output = data.fails(&["run", "--variant", "basline"]);
    assert!(stderr_of(&output).contains("unknown variant \"basline\" (did you mean baseline?); built-in variants are baseline, dice, dice-memory, strongsort, sort, bytetrack, ocsort, botsort, botsort-reid, deepocsort (or all)"));
}

/// Config values that name frame counts are bounded, and the cascade's cost does not grow with
/// its depth: a depth of 10 000 runs as fast as 30 and gives the same file.
#[test]
fn frame_count_parameters_are_bounded_and_cost_nothing_when_large() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        common::mottrack()
            .current_dir(root)
            .args(["run", "--quiet", "--no-eval", "--seq", "SYNTH-01", "--out"])
            .arg(out.path())
            .args(extra)
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap()
    };
    let deep = run(&["--variant", "baseline", "--set", "stages.cascade.cascade_depth=10000"]);
    assert!(deep.status.success(), "{}", String::from_utf8_lossy(&deep.stderr));
    let plain = run(&["--variant", "baseline", "--force"]);
    assert!(plain.status.success(), "{}", String::from_utf8_lossy(&plain.stderr));
    let a = std::fs::read(out.path().join("baseline+cascade_depth=10000/SYNTH-01.txt")).unwrap();
    let b = std::fs::read(out.path().join("baseline/SYNTH-01.txt")).unwrap();
    assert_eq!(a, b, "levels past the oldest track match nothing");
    for (variant, set) in
        [("baseline", "stages.cascade.cascade_depth=4294967295"), ("ocsort", "motion.delta_t=100000000000")]
    {
        let output = run(&["--variant", variant, "--set", set]);
        assert_eq!(output.status.code(), Some(1), "{set}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("must be from 1 to 10000 frames"), "{set}: {stderr}");
    }
}

#[test]
fn a_run_with_several_evaluations_writes_one_report_page_each() {
    // Appearance variants run on MOT16-04 only, the peers on both: two evaluations.
    let data = mot16();
    data.sequence("MOT16", "train", "MOT16-04", true);
    data.features("MOT16_train", "MOT16-04");
    let output = data.succeeds(&["run", "--seq", "MOT16-02,MOT16-04", "--variant", "baseline,sort", "--report", "rep"]);
    let stderr = stderr_of(&output);
    let first = data.path("rep/MOT16-train/index.html");
    let second = data.path("rep/MOT16-train-2/index.html");
    assert!(first.is_file() && second.is_file(), "{stderr}");
    assert!(!data.path("rep/index.html").exists(), "no page at the top when there are several");
    assert_eq!(stderr.lines().filter(|l| l.starts_with("report: ")).count(), 2, "{stderr}");
    let pages = [std::fs::read_to_string(first).unwrap(), std::fs::read_to_string(second).unwrap()];
    assert!(pages.iter().any(|p| p.contains("baseline")) && pages.iter().any(|p| p.contains("sort")));
    assert_ne!(pages[0], pages[1]);

    // One evaluation: the page is DIR/index.html, as documented.
    data.mottrack(&["run", "--seq", "MOT16-04", "--variant", "baseline,sort", "--report", "one", "--out", "r2"])
        .assert()
        .success();
    assert!(data.path("one/index.html").is_file());
}

#[test]
fn with_mot_dir_benchmark_names_the_rules_of_the_runs_evaluation() {
    let dir = tempfile::tempdir().unwrap();
    let root = common::root();
    let run = |extra: &[&str], out: &str| {
        let mut command = common::mottrack();
        command
            .current_dir(root)
            .args(["run", "--quiet", "--variant", "sort", "--format", "json", "--mot-dir", "data/synth/train"])
            .args(["--detections", "data/synth/detections"])
            .args(extra)
            .arg("--out")
            .arg(dir.path().join(out));
        command
    };
    let json = |output: &std::process::Output| -> serde_json::Value { serde_json::from_slice(&output.stdout).unwrap() };
    let mot15 = json(&common::succeeds(&mut run(&["--benchmark", "MOT15"], "a")));
    let inferred = json(&common::succeeds(&mut run(&[], "b")));
    assert_eq!(mot15["benchmark"], "MOT15", "{mot15}");
    assert_ne!(mot15["trackers"], inferred["trackers"], "MOT15 keeps the boxes on distractors");
    let stderr = stderr_of(&common::fails(&mut run(&["--benchmark", "DanceTrack"], "c")));
    assert!(stderr.contains("--benchmark DanceTrack: with --mot-dir it names the rules, one of MOT15"), "{stderr}");
}

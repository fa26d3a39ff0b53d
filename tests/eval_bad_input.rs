//! `mottrack eval` on broken inputs: each of TrackEval's checks gives one clear error line
//! naming the sequence, the file and the line, exit status 1, and no output file.

mod common;
use assert_cmd::Command;
use predicates::prelude::*;
use std::path::PathBuf;

const GOOD_GT: &str = "1,1,10,10,20,40,1,1,1\n2,1,11,10,20,40,1,1,1\n1,2,100,10,20,40,1,1,1\n";
const GOOD_TRACKER: &str = "1,7,10,10,20,40,0.9,-1,-1,-1\n2,7,11,10,20,40,0.9,-1,-1,-1\n";

/// A temporary benchmark: `mot/SEQ-A/{seqinfo.ini,gt/gt.txt}` and `results/SEQ-A.txt`.
struct Scene {
    dir: tempfile::TempDir,
}

impl Scene {
    fn new(gt: &str, tracker: &str) -> Self {
        let scene = Self { dir: tempfile::tempdir().unwrap() };
        scene.write("mot/SEQ-A/seqinfo.ini", "[Sequence]\nname=SEQ-A\nseqLength=3\n");
        scene.write("mot/SEQ-A/gt/gt.txt", gt);
        scene.write("results/SEQ-A.txt", tracker);
        scene
    }

    fn path(&self, relative: &str) -> PathBuf {
        self.dir.path().join(relative)
    }

    fn write(&self, relative: &str, text: &str) {
        let path = self.path(relative);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    /// `mottrack eval` with an output file and a TrackEval folder.
    fn eval_command(&self, extra: &[&str]) -> Command {
        let mut command = common::mottrack();
        command
            .arg("eval")
            .arg("--mot-dir")
            .arg(self.path("mot"))
            .arg("--results")
            .arg(self.path("results"))
            .arg("--output")
            .arg(self.path("out/report.json"))
            .arg("--trackeval-dir")
            .arg(self.path("out/trackeval"))
            .args(["--format", "json", "--quiet"])
            .args(extra);
        command
    }

    /// Runs `mottrack eval` with an output file and a TrackEval folder.
    fn eval(&self, extra: &[&str]) -> assert_cmd::assert::Assert {
        self.eval_command(extra).assert()
    }

    /// The run failed with one error line containing every piece of `expected`, and wrote
    /// nothing.
    fn fails_with(&self, extra: &[&str], expected: &[&str]) {
        let stderr = common::fails_with(&mut self.eval_command(extra), expected);
        assert_eq!(stderr.lines().count(), 1, "one error line and nothing else, got: {stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(!self.path("out").exists(), "nothing is written on failure");
    }
}

#[test]
fn eval_accepts_the_good_scene() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    scene.eval(&[]).success();
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(scene.path("out/report.json")).unwrap()).unwrap();
    assert_eq!(report["benchmark"], "MOT17");
    assert_eq!(report["trackers"][0]["combined"]["CLR_TP"], 2);
    assert!(scene.path("out/trackeval/results/pedestrian_summary.txt").is_file());
    assert!(scene.path("out/trackeval/results/pedestrian_detailed.csv").is_file());
}

#[test]
fn eval_rejects_duplicate_ids_in_one_frame() {
    let scene = Scene::new(
        GOOD_GT,
        "1,7,10,10,20,40,0.9,-1,-1,-1\n2,7,11,10,20,40,0.9,-1,-1,-1\n2,7,50,10,20,40,0.9,-1,-1,-1\n",
    );
    scene.fails_with(
        &[],
        &[
            "results/SEQ-A.txt:3:",
            "sequence SEQ-A, frame 2",
            "tracker predicts the same id more than once in a single timestep (ids: 7)",
        ],
    );
}

#[test]
fn eval_rejects_duplicate_gt_ids_in_one_frame() {
    let scene = Scene::new("1,1,10,10,20,40,1,1,1\n1,1,30,10,20,40,0,7,1\n", GOOD_TRACKER);
    scene.fails_with(
        &[],
        &[
            "gt/gt.txt:2:",
            "sequence SEQ-A, frame 1",
            "ground-truth has the same id more than once in a single timestep (ids: 1)",
        ],
    );
}

#[test]
fn eval_rejects_tracker_frames_outside_the_sequence() {
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40,0.9,-1,-1,-1\n0,7,11,10,20,40,0.9,-1,-1,-1\n");
    scene.fails_with(
        &[],
        &[
            "results/SEQ-A.txt:2:",
            "sequence SEQ-A",
            "frame 0 is outside 1..=3",
            "Tracking data contains invalid timesteps",
        ],
    );
}

#[test]
fn eval_rejects_gt_frames_beyond_seq_length() {
    let scene = Scene::new("1,1,10,10,20,40,1,1,1\n4,1,10,10,20,40,1,1,1\n", GOOD_TRACKER);
    scene
        .fails_with(&[], &["gt/gt.txt:2:", "frame 4 is outside 1..=3", "Ground-truth data contains invalid timesteps"]);
}

#[test]
fn eval_rejects_a_non_pedestrian_tracker_class() {
    // A tracker writing world x into column 8 (4.48) fails TrackEval's class check.
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40,0.9,-1,-1,-1\n2,7,11,10,20,40,0.9,4.48,1.2,0\n");
    scene.fails_with(
        &[],
        &["results/SEQ-A.txt:2:", "sequence SEQ-A, frame 2", "only valid for the pedestrian class, found class 4"],
    );
}

#[test]
fn eval_rejects_invalid_gt_classes() {
    let scene = Scene::new("1,1,10,10,20,40,1,1,1\n2,1,11,10,20,40,1,14,1\n", GOOD_TRACKER);
    scene.fails_with(&[], &["gt/gt.txt:2:", "sequence SEQ-A, frame 2", "invalid ground-truth class 14"]);
}

#[test]
fn eval_accepts_any_gt_class_under_mot15_rules() {
    let scene = Scene::new("1,1,10,10,20,40,1,-1,-1,-1\n2,1,11,10,20,40,1,-1,-1,-1\n", GOOD_TRACKER);
    scene.eval(&["--benchmark", "MOT15"]).success();
}

#[test]
fn eval_rejects_a_missing_gt_file() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    std::fs::create_dir_all(scene.path("mot/SEQ-B")).unwrap();
    scene.write("mot/SEQ-B/seqinfo.ini", "[Sequence]\nseqLength=3\n");
    scene.fails_with(
        &["--seq", "SEQ-A", "--seq", "SEQ-B"],
        &["SEQ-B/gt/gt.txt", "GT file not found for sequence: SEQ-B"],
    );
}

#[test]
fn eval_rejects_a_missing_seqinfo() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    std::fs::remove_file(scene.path("mot/SEQ-A/seqinfo.ini")).unwrap();
    scene.fails_with(&[], &["SEQ-A/seqinfo.ini", "ini file does not exist: SEQ-A/seqinfo.ini"]);
}

#[test]
fn eval_rejects_a_missing_tracker_file() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    scene.write("mot/SEQ-B/seqinfo.ini", "[Sequence]\nseqLength=3\n");
    scene.write("mot/SEQ-B/gt/gt.txt", GOOD_GT);
    // A named sequence without a result file is an error (without names, what the results
    // hold is evaluated).
    scene.fails_with(
        &["--seq", "SEQ-A,SEQ-B"],
        &["results/SEQ-B.txt", "Tracker file not found: results/SEQ-B.txt", "sequence SEQ-B"],
    );
}

#[test]
fn eval_rejects_gt_rows_with_too_few_columns() {
    let scene = Scene::new("1,1,10,10,20,40,1\n", GOOD_TRACKER);
    scene.fails_with(&[], &["gt/gt.txt:1:", "sequence SEQ-A", "at least 8 columns", "found 7"]);
}

#[test]
fn eval_rejects_tracker_rows_with_too_few_columns() {
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40\n");
    scene.fails_with(&[], &["results/SEQ-A.txt:1:", "at least 7 columns", "found 6"]);
}

#[test]
fn eval_rejects_unparsable_numbers() {
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40,0.9,-1,-1,-1\n2,7,1O,10,20,40,0.9,-1,-1,-1\n");
    scene.fails_with(&[], &["results/SEQ-A.txt:2:", "sequence SEQ-A", "column 3 is not a number: \"1O\""]);
}

#[test]
fn eval_rejects_an_empty_line() {
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40,0.9,-1,-1,-1\n\n2,7,11,10,20,40,0.9,-1,-1,-1\n");
    scene.fails_with(&[], &["results/SEQ-A.txt:2:", "empty line"]);
}

#[test]
fn eval_rejects_a_frame_with_rows_of_different_widths() {
    let scene = Scene::new(GOOD_GT, "1,7,10,10,20,40,0.9,-1,-1,-1\n1,8,50,10,20,40,0.9\n");
    scene.fails_with(&[], &["results/SEQ-A.txt:2:", "frame 1 mixes rows of 10 columns (line 1) and 7 columns"]);
}

#[test]
fn eval_rejects_a_split_without_sequences() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    std::fs::remove_dir_all(scene.path("mot/SEQ-A")).unwrap();
    std::fs::create_dir_all(scene.path("mot/empty")).unwrap();
    scene.fails_with(&[], &["No sequences are selected to be evaluated"]);
}

#[test]
fn eval_rejects_a_results_folder_without_result_files() {
    let scene = Scene::new(GOOD_GT, GOOD_TRACKER);
    std::fs::remove_file(scene.path("results/SEQ-A.txt")).unwrap();
    scene.write("results/notes/readme.md", "");
    scene.fails_with(&[], &["no result files in", "SEQ-A.txt"]);
}

#[test]
fn eval_reports_every_failing_sequence() {
    let scene = Scene::new(GOOD_GT, "0,7,10,10,20,40,0.9,-1,-1,-1\n");
    scene.write("mot/SEQ-B/seqinfo.ini", "[Sequence]\nseqLength=3\n");
    scene.write("mot/SEQ-B/gt/gt.txt", GOOD_GT);
    scene.write("results/SEQ-B.txt", "1,7,10,10,20,40,0.9,-1,-1,-1\n1,7,10,10,20,40,0.9,-1,-1,-1\n");
    let stderr = common::stderr_of(&common::fails(&mut scene.eval_command(&[])));
    assert_eq!(stderr.lines().count(), 2, "{stderr}");
    assert!(stderr.lines().next().unwrap().contains("SEQ-A.txt:1:"), "sequence order: {stderr}");
    assert!(stderr.contains("SEQ-B.txt:2:"), "{stderr}");
    assert!(!scene.path("out").exists());
}

#[test]
fn eval_help_documents_every_flag() {
    common::mottrack().args(["eval", "--help"]).assert().success().stdout(
        predicate::str::contains("--mot-dir")
            .and(predicate::str::contains("--results"))
            .and(predicate::str::contains("--benchmark"))
            .and(predicate::str::contains("--seq"))
            .and(predicate::str::contains("--metrics"))
            .and(predicate::str::contains("--format"))
            .and(predicate::str::contains("--output"))
            .and(predicate::str::contains("--trackeval-dir"))
            .and(predicate::str::contains("--threads"))
            .and(predicate::str::contains("--quiet")),
    );
}

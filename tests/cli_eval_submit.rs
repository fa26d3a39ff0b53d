//! `mottrack eval` and `mottrack submit` messages: every missing tracker file at once, the
//! trackers that exist for an unknown `--tracker`, the data root's split folders, a parent
//! folder holding one tracker, and the MOT15 / MOT20 submission layouts.

mod common;
use common::{DataRoot, stderr_of, stdout_of};

const ROW: &str = "1,1,100,200,40,100,1,-1,-1,-1\n";

/// MOT16 train MOT16-02 and MOT16-04 with gt, and `results/{a,b}/` result folders.
fn evaluated() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true).sequence("MOT16", "train", "MOT16-04", true);
    for tracker in ["alpha", "beta"] {
        let dir = data.path(&format!("results/{tracker}"));
        std::fs::create_dir_all(&dir).unwrap();
        for sequence in ["MOT16-02", "MOT16-04"] {
            std::fs::write(dir.join(format!("{sequence}.txt")), ROW).unwrap();
        }
    }
    data
}

#[test]
fn eval_finds_the_split_in_the_data_root_by_benchmark_or_sequence_name() {
    let data = evaluated();
    let output = data.succeeds(&["eval", "--benchmark", "mot16", "--results", "results"]);
    let stdout = stdout_of(&output);
    assert!(
        stdout.starts_with("Benchmark: MOT16 rules (--benchmark)") || stdout.starts_with("Benchmark: MOT16"),
        "{stdout}"
    );
    assert!(stdout.contains("alpha") && stdout.contains("beta") && stdout.contains("MOT16-04"), "{stdout}");
    let output = data.succeeds(&["eval", "--seq", "MOT16-02", "--tracker", "beta", "--results", "results"]);
    let stdout = stdout_of(&output);
    assert!(stdout.contains("MOT16-02") && !stdout.contains("MOT16-04") && !stdout.contains("alpha"), "{stdout}");
}

#[test]
fn eval_lists_every_missing_tracker_file_at_once() {
    let data = evaluated();
    std::fs::remove_file(data.path("results/alpha/MOT16-04.txt")).unwrap();
    std::fs::remove_file(data.path("results/beta/MOT16-02.txt")).unwrap();
    let output = data.fails(&["eval", "--seq", "MOT16-02,MOT16-04", "--results", "results"]);
    let stderr = stderr_of(&output);
    assert!(stderr.starts_with("error: 2 tracker files are missing:"), "{stderr}");
    assert!(stderr.contains("results/alpha/MOT16-04.txt: Tracker file not found: alpha/MOT16-04.txt"), "{stderr}");
    assert!(stderr.contains("results/beta/MOT16-02.txt: Tracker file not found: beta/MOT16-02.txt"), "{stderr}");
}

#[test]
fn without_seq_a_tracker_missing_a_sequence_another_has_is_named() {
    let data = evaluated();
    std::fs::remove_file(data.path("results/alpha/MOT16-04.txt")).unwrap();
    let output = data.fails(&["eval", "--benchmark", "MOT16", "--results", "results"]);
    let stderr = stderr_of(&output);
    assert_eq!(
        stderr.trim_end(),
        "error: tracker alpha has no result for MOT16-04 (beta has); pass --seq to evaluate the sequences they share"
    );
    // What both hold is evaluated, and the report says how much of the split that is.
    std::fs::remove_file(data.path("results/beta/MOT16-04.txt")).unwrap();
    let output = data.succeeds(&["eval", "--benchmark", "MOT16", "--results", "results"]);
    let stdout = stdout_of(&output);
    assert!(stdout.lines().next().unwrap().ends_with("; COMBINED covers 1 of 7 MOT16 train sequences"), "{stdout}");
    let output = data.succeeds(&["eval", "--benchmark", "MOT16", "--results", "results", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!((json["coverage"]["evaluated"].as_u64(), json["coverage"]["total"].as_u64()), (Some(1), Some(7)));
    assert_eq!(json["coverage"]["text"], "1 of 7 MOT16 train sequences");
    let output = data.succeeds(&["eval", "--benchmark", "MOT16", "--results", "results", "--format", "csv"]);
    assert!(stdout_of(&output).starts_with("# COMBINED covers 1 of 7 MOT16 train sequences\nbenchmark,"));
    let output = data.succeeds(&["eval", "--benchmark", "MOT16", "--results", "results", "--format", "markdown"]);
    assert!(stdout_of(&output).contains("COMBINED covers 1 of 7 MOT16 train sequences"));
}

#[test]
fn results_given_as_a_file_names_its_folder() {
    let data = evaluated();
    let output = data.fails(&["eval", "--benchmark", "MOT16", "--results", "results/alpha/MOT16-02.txt"]);
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "--results results/alpha/MOT16-02.txt is a file: pass the folder that holds it (--results results/alpha)"
        ),
        "{stderr}"
    );
}

#[test]
fn an_unknown_tracker_lists_the_trackers_there_are() {
    let data = evaluated();
    let output = data.fails(&["eval", "--benchmark", "MOT16", "--results", "results", "--tracker", "alpah"]);
    let stderr = stderr_of(&output);
    assert!(stderr.contains("tracker alpah not found: no results for it in results (did you mean alpha?); the trackers there are alpha, beta"), "{stderr}");
}

#[test]
fn an_unknown_sequence_in_eval_suggests_the_nearest() {
    let data = evaluated();
    let output = data.fails(&["eval", "--mot-dir", "data/MOT16/train", "--seq", "MOT16-4", "--results", "results"]);
    assert!(stderr_of(&output).contains("(did you mean MOT16-04?)"), "{}", stderr_of(&output));
}

#[test]
fn eval_writes_the_report_to_output_and_says_so() {
    let data = evaluated();
    let output = data.succeeds(&[
        "eval",
        "--benchmark",
        "MOT16",
        "--results",
        "results",
        "--format",
        "csv",
        "--output",
        "eval.csv",
    ]);
    assert!(stdout_of(&output).is_empty());
    assert!(std::fs::read_to_string(data.path("eval.csv")).unwrap().contains("alpha"));
    assert!(stderr_of(&output).contains("wrote eval.csv"), "{}", stderr_of(&output));
}

fn submission(data: &DataRoot, tracker: &str, sequences: &[String]) {
    let dir = data.path(&format!("results-test/{tracker}"));
    std::fs::create_dir_all(&dir).unwrap();
    for sequence in sequences {
        std::fs::write(dir.join(format!("{sequence}.txt")), ROW).unwrap();
    }
    std::fs::write(dir.join("config.toml"), "name = \"x\"\n").unwrap();
}

#[test]
fn submit_accepts_a_parent_folder_holding_one_tracker_and_says_which_it_packed() {
    let data = DataRoot::new();
    let names = mottrack_data::mot::benchmark::Benchmark::Mot16.test_sequences();
    submission(&data, "dice-memory", &names);
    let output = data.succeeds(&["submit", "--results", "results-test", "--benchmark", "mot16", "--output", "s.zip"]);
    assert!(
        stderr_of(&output).contains("packing dice-memory (the one tracker in results-test)"),
        "{}",
        stderr_of(&output)
    );
    assert!(stdout_of(&output).contains("packed 7 MOT16 sequences"));
    submission(&data, "baseline", &names);
    let output = data.fails(&["submit", "--results", "results-test", "--benchmark", "MOT16", "--output", "s.zip"]);
    assert!(stderr_of(&output).contains("results-test holds the results of 2 trackers (baseline, dice-memory); a submission is one tracker: pass --results results-test/baseline"), "{}", stderr_of(&output));
}

#[test]
fn submit_packs_the_mot20_and_mot15_test_layouts() {
    let data = DataRoot::new();
    submission(&data, "t20", &["MOT20-04", "MOT20-06", "MOT20-07", "MOT20-08"].map(String::from));
    let output =
        data.succeeds(&["submit", "--results", "results-test/t20", "--benchmark", "MOT20", "--output", "mot20.zip"]);
    assert!(stdout_of(&output).contains("packed 4 MOT20 sequences"), "{}", stdout_of(&output));
    let mot15 = mottrack_data::mot::benchmark::Benchmark::Mot15.test_sequences();
    assert_eq!(mot15.len(), 11);
    submission(&data, "t15", &mot15);
    let output =
        data.succeeds(&["submit", "--results", "results-test/t15", "--benchmark", "mot15", "--output", "mot15.zip"]);
    assert!(stdout_of(&output).contains("packed 11 MOT15 sequences") && stdout_of(&output).contains("Venice-1.txt"));
    std::fs::remove_file(data.path("results-test/t20/MOT20-06.txt")).unwrap();
    let output =
        data.fails(&["submit", "--results", "results-test/t20", "--benchmark", "MOT20", "--output", "mot20.zip"]);
    assert!(stderr_of(&output).contains("missing 1 result file: MOT20-06"));
}

#[test]
fn submit_checks_frames_against_the_data_roots_test_split() {
    let data = DataRoot::new();
    data.sequence("MOT16", "test", "MOT16-01", false);
    let names = mottrack_data::mot::benchmark::Benchmark::Mot16.test_sequences();
    submission(&data, "t", &names);
    std::fs::write(data.path("results-test/t/MOT16-01.txt"), "31,1,1,1,10,10,1,-1,-1,-1\n").unwrap();
    let output = data.fails(&[
        "submit",
        "--results",
        "results-test/t",
        "--benchmark",
        "MOT16",
        "--output",
        "s.zip",
        "--allow-missing",
    ]);
    assert!(
        stderr_of(&output).contains("MOT16-01.txt:1: sequence MOT16-01: frame 31 is outside 1..=30 (seqLength)"),
        "{}",
        stderr_of(&output)
    );
    assert!(!data.path("s.zip").exists());
}

#[test]
fn submit_takes_output_not_out() {
    let data = DataRoot::new();
    let output = data
        .mottrack(&["submit", "--results", "r", "--benchmark", "MOT16", "--out", "s.zip"])
        .assert()
        .failure()
        .code(2)
        .get_output()
        .clone();
    assert!(stderr_of(&output).contains("--out"), "{}", stderr_of(&output));
}

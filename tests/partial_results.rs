//! After a run over part of a benchmark split, `eval`, `compare`, `plot` and `report` work
//! without `--seq`: they evaluate what the results folder holds, and every output says how
//! much of the split that is ("3 of 21 MOT17 train sequences").

mod common;
use common::{DataRoot, stderr_of, stdout_of};

const COVERAGE: &str = "3 of 21 MOT17 train sequences";

/// A data root with 3 of MOT17's 21 train sequences (det.txt, no feature files), and a
/// `--skip-missing` run of every built-in tracker on them into `results/`.
fn partial_run() -> DataRoot {
    let data = DataRoot::new();
    for name in ["MOT17-02-FRCNN", "MOT17-04-FRCNN", "MOT17-09-SDP"] {
        data.sequence("MOT17", "train", name, true);
    }
    let output =
        data.succeeds(&["run", "--benchmark", "MOT17", "--split", "train", "--skip-missing", "--out", "results"]);
    let stdout = stdout_of(&output);
    assert!(
        stdout.starts_with(&format!(
            "Benchmark: MOT17 rules (inferred from the sequence names); COMBINED covers {COVERAGE}"
        )),
        "{stdout}"
    );
    data
}

#[test]
fn eval_compare_plot_and_report_evaluate_what_the_results_hold() {
    let data = partial_run();
    let eval = stdout_of(&data.succeeds(&["eval", "--results", "results"]));
    assert!(eval.lines().next().unwrap().ends_with(&format!("COMBINED covers {COVERAGE}")), "{eval}");
    let json: serde_json::Value =
        serde_json::from_slice(&data.succeeds(&["eval", "--results", "results", "--format", "json"]).stdout).unwrap();
    assert_eq!(json["coverage"]["text"], COVERAGE);
    assert_eq!(json["trackers"][0]["sequences"].as_array().unwrap().len(), 3);
    let csv = stdout_of(&data.succeeds(&["eval", "--results", "results", "--format", "csv"]));
    assert!(csv.starts_with(&format!("# COMBINED covers {COVERAGE}\n")), "{csv}");
    let markdown = stdout_of(&data.succeeds(&["eval", "--results", "results", "--format", "markdown"]));
    assert!(markdown.contains(COVERAGE), "{markdown}");
    let compare = stdout_of(&data.succeeds(&["compare", "--results", "results", "--baseline", "sort", "bytetrack"]));
    assert!(compare.contains(COVERAGE), "{compare}");
    data.succeeds(&["plot", "--results", "results", "--kind", "bars", "--output", "bars.svg"]);
    let svg = std::fs::read_to_string(data.path("bars.svg")).unwrap();
    assert!(svg.contains(&format!("{COVERAGE} combined")), "the bars' title names the coverage");
    data.succeeds(&["report", "--results", "results", "--out", "report"]);
    let html = std::fs::read_to_string(data.path("report/index.html")).unwrap();
    assert!(html.contains(COVERAGE), "the report names the coverage");
}

#[test]
fn plot_bars_and_alpha_of_one_sequence_read_only_that_sequence() {
    let data = partial_run();
    // Another tracker's folder with one sequence only: plotting another sequence ignores it
    // only if it is not read; it is read, so name the trackers that hold the sequence.
    for kind in ["bars", "alpha"] {
        let output = data.succeeds(&[
            "plot",
            "--results",
            "results",
            "--kind",
            kind,
            "--seq",
            "MOT17-09-SDP",
            "--output",
            "one.svg",
        ]);
        assert!(stderr_of(&output).is_empty() || !stderr_of(&output).contains("error"));
        let svg = std::fs::read_to_string(data.path("one.svg")).unwrap();
        assert!(svg.contains("MOT17-09-SDP") && !svg.contains(COVERAGE), "{kind}");
    }
}

#[test]
fn a_tracker_that_lacks_a_sequence_others_have_is_named() {
    let data = partial_run();
    std::fs::remove_file(data.path("results/sort/MOT17-04-FRCNN.txt")).unwrap();
    for command in ["eval", "report"] {
        let mut args = vec![command, "--results", "results"];
        if command == "report" {
            args.extend(["--out", "report"]);
        }
        let stderr = stderr_of(&data.fails(&args));
        assert!(
            stderr.contains("error: tracker sort has no result for MOT17-04-FRCNN (bytetrack has); pass --seq to evaluate the sequences they share"),
            "{command}: {stderr}"
        );
    }
}

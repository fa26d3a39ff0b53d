//! `mottrack compare`, `mottrack plot`, `mottrack run --delta/--report`: the switch diff is
//! consistent with the events of both trackers, Δ is tracker minus baseline, the plots are
//! SVG drawn for every kind, and the timeline of a long real sequence has a row per gt id.

mod common;
use common::{bundled_results, bundled_run, on_results, results_command};
use serde_json::Value;
use std::path::Path;

/// Checks the switch diff of `compare --format json` against `explain` of both trackers.
fn check_switch_diff(mot_dir: &Path, results: &Path, extra: &[&str]) -> (u64, u64) {
    let mut args = vec!["compare", "--format", "json", "--baseline", "baseline"];
    args.extend_from_slice(extra);
    let compare: Value = serde_json::from_str(&on_results(&args, mot_dir, results)).unwrap();
    let mut explain_args = vec!["explain", "--format", "json", "--kind", "idsw"];
    explain_args.extend(extra.iter().filter(|a| a.starts_with("--seq")));
    let explain: Value = serde_json::from_str(&on_results(&explain_args, mot_dir, results)).unwrap();
    let idsw_of = |tracker: &str, sequence: &str| -> u64 {
        let t = explain["trackers"].as_array().unwrap().iter().find(|t| t["name"] == tracker).unwrap();
        let s = t["sequences"].as_array().unwrap().iter().find(|s| s["name"] == sequence).unwrap();
        s["totals"]["IDSW"].as_u64().unwrap()
    };
    let window = compare["window"].as_u64().unwrap();
    let (mut fixed_total, mut introduced_total) = (0, 0);
    let trackers = compare["trackers"].as_array().unwrap();
    assert!(trackers.len() >= 2);
    let baseline = trackers.iter().find(|t| t["name"] == "baseline").unwrap();
    for t in trackers.iter().filter(|t| t["name"] != "baseline") {
        let name = t["name"].as_str().unwrap();
        // Δ is tracker minus baseline, field by field.
        for (s, b) in t["sequences"].as_array().unwrap().iter().zip(baseline["sequences"].as_array().unwrap()) {
            let delta = s["delta"]["IDSW"].as_i64().unwrap();
            assert_eq!(delta, s["metrics"]["IDSW"].as_i64().unwrap() - b["metrics"]["IDSW"].as_i64().unwrap());
            let hota = s["delta"]["HOTA"].as_f64().unwrap();
            let expected = s["metrics"]["HOTA"].as_f64().unwrap() - b["metrics"]["HOTA"].as_f64().unwrap();
            // serde_json's parsing may be off by an ulp; the difference itself is exact.
            assert!((hota - expected).abs() < 1e-12, "{hota} vs {expected}");
        }
        for s in t["id_switches"]["sequences"].as_array().unwrap() {
            let sequence = s["name"].as_str().unwrap();
            let base = s["baseline"].as_u64().unwrap();
            let other = s["tracker"].as_u64().unwrap();
            assert_eq!(base, idsw_of("baseline", sequence), "{sequence}");
            assert_eq!(other, idsw_of(name, sequence), "{name} {sequence}");
            let fixed = s["fixed"].as_array().unwrap();
            let introduced = s["introduced"].as_array().unwrap();
            let persisting = s["persisting"].as_u64().unwrap();
            assert_eq!(fixed.len() as u64 + persisting, base, "{name} {sequence}: fixed + persisting = baseline's");
            assert_eq!(introduced.len() as u64 + persisting, other, "{name} {sequence}: introduced + persisting");
            // A fixed switch has no switch of the same gt id within the window in the other
            // tracker's list of introduced ones (those are unpaired too).
            for f in fixed {
                for i in introduced {
                    if f["gt_id"] == i["gt_id"] {
                        let d = f["frame"].as_i64().unwrap() - i["frame"].as_i64().unwrap();
                        assert!(d.unsigned_abs() > window, "{f} and {i} should have been paired");
                    }
                }
            }
            if name == "dice-memory" {
                fixed_total += fixed.len() as u64;
                introduced_total += introduced.len() as u64;
            }
        }
    }
    (fixed_total, introduced_total)
}

#[test]
fn compare_switch_diff_is_consistent_with_explain_on_the_bundled_benchmark() {
    let dir = tempfile::tempdir().unwrap();
    let (mot_dir, results) = bundled_results(dir.path());
    let (fixed, _) = check_switch_diff(&mot_dir, &results, &[]);
    // The occlusion benchmark is built so that the memory bridges occlusions.
    assert!(fixed > 0);
    let table = on_results(&["compare", "--baseline", "baseline", "dice-memory"], &mot_dir, &results);
    assert!(table.contains("Identity switches against baseline"), "{table}");
    assert!(table.contains("Δ"));
    assert!(!table.contains("\ndice "), "only the named trackers are compared");
    let markdown = on_results(&["compare", "--baseline", "baseline", "--format", "markdown"], &mot_dir, &results);
    assert!(
        markdown.contains(
            "| Metric | baseline | botsort | Δ | botsort-reid | Δ | bytetrack | Δ | deepocsort | Δ | dice | Δ | dice-memory | Δ |"
        ),
        "{markdown}"
    );
    let csv = on_results(&["compare", "--baseline", "baseline", "--format", "csv"], &mot_dir, &results);
    assert!(csv.starts_with("tracker,sequence,field,value,baseline,delta\n"));
    assert!(csv.lines().any(|l| l.starts_with("dice-memory,COMBINED,IDSW,")));
}

#[test]
fn compare_rejects_an_unknown_baseline_with_one_error_line() {
    let dir = tempfile::tempdir().unwrap();
    let (mot_dir, results) = bundled_results(dir.path());
    let output = common::fails(&mut results_command(&["compare", "--baseline", "nope"], &mot_dir, &results));
    let stderr = common::stderr_of(&output);
    assert!(stderr.starts_with("error: baseline nope is not among the trackers"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

#[test]
fn plot_draws_every_kind_as_svg() {
    let dir = tempfile::tempdir().unwrap();
    let (mot_dir, results) = bundled_results(dir.path());
    for (kind, extra) in [
        ("bars", vec![]),
        ("bars", vec!["--seq", "SYNTH-02"]),
        ("alpha", vec!["--seq", "SYNTH-01"]),
        ("timeline", vec!["--seq", "SYNTH-01", "--tracker", "dice-memory"]),
    ] {
        let out = dir.path().join(format!("{kind}.svg"));
        let args = [&["plot", "--kind", kind][..], &extra].concat();
        results_command(&args, &mot_dir, &results).arg("--output").arg(&out).assert().success();
        let svg = std::fs::read_to_string(&out).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{kind}");
        for name in ["baseline", "dice", "dice-memory"].iter().filter(|_| kind != "timeline") {
            assert!(
                svg.contains(&format!(">\n{name}\n</text>")) || svg.contains(&format!(">{name}</text>")),
                "{kind}: legend {name}"
            );
        }
    }
    // A timeline needs one tracker.
    let args = ["plot", "--kind", "timeline", "--seq", "SYNTH-01", "--output", "-"];
    let output = common::fails(&mut results_command(&args, &mot_dir, &results));
    assert!(common::stderr_of(&output).contains("pick one with --tracker"));
}

#[test]
fn run_prints_deltas_and_writes_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    let output = bundled_run(&dir.path().join("results"), &["--quiet", "--delta", "baseline"])
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = String::from_utf8(output.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with("; Δ = difference from baseline"), "{text}");
    let header: Vec<&str> = lines[1].split_whitespace().collect();
    assert_eq!(header[..5], ["Sequence", "Tracker", "HOTA", "Δ", "DetA"], "{text}");
    // The baseline's own Δ cells are empty; the others' are signed.
    let dice_memory = lines.iter().find(|l| l.contains("dice-memory")).unwrap();
    assert!(dice_memory.split_whitespace().any(|c| c.starts_with('+') || c.starts_with('-')), "{dice_memory}");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("data-tracker=\"dice-memory\" data-sequence=\"SYNTH-03\""));
    let bad =
        bundled_run(&dir.path().join("r2"), &["--quiet", "--delta", "baseline", "--format", "json"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn the_timeline_of_a_long_real_sequence_has_a_row_per_gt_id() {
    let Some(shared) = common::shared() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mot_dir = shared.join("data/MOT17/train");
    let results = dir.path().join("results");
    common::mot17_run(
        &shared,
        &results,
        &["--quiet", "--no-eval", "--variant", "baseline", "--variant", "dice-memory"],
    )
    .assert()
    .success();
    let seq = format!("--seq={}", common::MOT17_FEATURE_SEQUENCES.join(","));
    check_switch_diff(&mot_dir, &results, &[&seq]);
    let out = dir.path().join("timeline.svg");
    let args = ["plot", "--kind", "timeline", "--seq", "MOT17-05-FRCNN", "--tracker", "dice-memory"];
    results_command(&args, &mot_dir, &results).arg("--output").arg(&out).assert().success();
    let svg = std::fs::read_to_string(&out).unwrap();
    let eval: Value = serde_json::from_str(&on_results(
        &[
            "eval",
            "--quiet",
            "--format",
            "json",
            "--metrics",
            "clear",
            "--tracker",
            "dice-memory",
            "--seq",
            "MOT17-05-FRCNN",
        ],
        &mot_dir,
        &results,
    ))
    .unwrap();
    let gt_ids = eval["trackers"][0]["sequences"][0]["metrics"]["GT_IDs"].as_u64().unwrap();
    assert_eq!(gt_ids, 133);
    // 7 px a row at least: 133 rows are 931 px, readable.
    let height: u32 = svg.split("height=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    assert!(height >= 110 + 7 * gt_ids as u32, "height {height}");
}

//! `mottrack eval` against TrackEval's own outputs in `../shared/reference/trackeval`:
//! the summary and detailed files must be byte-identical, the JSON counts equal to the
//! detailed CSV, and the per-frame shortcuts equal to always running the full solver.

mod common;
use assert_cmd::Command;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse;
use mottrack_eval::{GroundTruth, MetricSet, Workspace, evaluate_sequence, prepare};
use std::path::{Path, PathBuf};

/// `../shared` with TrackEval's reference outputs (see [`common::shared_with`]).
fn shared() -> Option<PathBuf> {
    common::shared_with(&["reference/trackeval"])
}

/// A TrackEval reference: gt split folder, results folder, tracker name, folder of
/// TrackEval's output files.
struct Reference {
    mot_dir: PathBuf,
    results: PathBuf,
    tracker: &'static str,
    expected: PathBuf,
}

fn references(shared: &Path) -> Vec<Reference> {
    let small = shared.join("reference/trackeval/mot_small");
    let mut list = Vec::new();
    for split in ["MOT15-train", "MOT17-train"] {
        list.push(Reference {
            mot_dir: small.join("gt/mot_challenge").join(split),
            results: small.join("trackers/mot_challenge").join(split),
            tracker: "mmtest",
            expected: small.join("trackers/mot_challenge").join(split).join("mmtest"),
        });
    }
    let real = shared.join("reference/trackeval/mot17-train-tracker");
    list.push(Reference {
        mot_dir: shared.join("data/MOT17/train"),
        results: real.clone(),
        tracker: "mot17-train-tracker",
        expected: real,
    });
    list
}

fn run_eval(reference: &Reference, out: &Path, threads: &str) -> serde_json::Value {
    let output = Command::cargo_bin("mottrack")
        .unwrap()
        .args(["eval", "--quiet", "--format", "json", "--threads", threads])
        .arg("--mot-dir")
        .arg(&reference.mot_dir)
        .arg("--results")
        .arg(&reference.results)
        .arg("--trackeval-dir")
        .arg(out)
        .output()
        .unwrap();
    assert!(output.status.success(), "mottrack eval failed: {}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).expect("the JSON report parses")
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn eval_reproduces_trackeval_files_byte_for_byte() {
    let Some(shared) = shared() else { return };
    for reference in references(&shared) {
        for threads in ["1", "2"] {
            let dir = tempfile::tempdir().unwrap();
            run_eval(&reference, dir.path(), threads);
            for file in ["pedestrian_summary.txt", "pedestrian_detailed.csv"] {
                let ours = std::fs::read(dir.path().join(reference.tracker).join(file)).unwrap();
                let theirs = std::fs::read(reference.expected.join(file)).unwrap();
                assert!(
                    ours == theirs,
                    "{file} of {} differs from TrackEval's (threads {threads})",
                    reference.expected.display()
                );
            }
        }
    }
}

/// JSON fields that are counts, and how they appear in the detailed CSV.
const INTEGER_FIELDS: [&str; 16] = [
    "CLR_TP",
    "CLR_FN",
    "CLR_FP",
    "IDSW",
    "MT",
    "PT",
    "ML",
    "Frag",
    "CLR_Frames",
    "IDTP",
    "IDFN",
    "IDFP",
    "Dets",
    "GT_Dets",
    "IDs",
    "GT_IDs",
];

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn eval_json_counts_equal_trackevals_detailed_csv() {
    let Some(shared) = shared() else { return };
    for reference in references(&shared) {
        let dir = tempfile::tempdir().unwrap();
        let json = run_eval(&reference, dir.path(), "0");
        let text = std::fs::read_to_string(reference.expected.join("pedestrian_detailed.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let tracker = &json["trackers"][0];
        assert_eq!(tracker["name"], reference.tracker);
        let mut checked = 0;
        for line in lines {
            let cells: Vec<&str> = line.split(',').collect();
            let metrics = if cells[0] == "COMBINED" {
                &tracker["combined"]
            } else {
                let sequences = tracker["sequences"].as_array().unwrap();
                &sequences.iter().find(|s| s["name"] == cells[0]).expect("every CSV sequence is in the JSON")["metrics"]
            };
            for field in INTEGER_FIELDS {
                let column = header.iter().position(|h| *h == field).unwrap();
                let expected: f64 = cells[column].parse().unwrap();
                let ours = metrics[field].as_u64().unwrap_or_else(|| panic!("{field} is not a JSON integer"));
                assert_eq!(ours as f64, expected, "{field} of {}", cells[0]);
                checked += 1;
            }
            for (name, array) in [("HOTA_TP", "HOTA_TP___"), ("HOTA_FN", "HOTA_FN___"), ("HOTA_FP", "HOTA_FP___")] {
                let values = metrics[name].as_array().unwrap();
                for (a, value) in values.iter().enumerate() {
                    let column = header.iter().position(|h| *h == format!("{array}{}", 5 * (a + 1))).unwrap();
                    assert_eq!(value.as_u64().unwrap() as f64, cells[column].parse::<f64>().unwrap());
                }
            }
            // Raw fractions, not percentages.
            let mota: f64 = cells[header.iter().position(|h| *h == "MOTA").unwrap()].parse().unwrap();
            assert_eq!(metrics["MOTA"].as_f64().unwrap(), mota);
        }
        assert!(checked > 0);
    }
}

/// Every shortcut of the per-frame matching (components, stars, unique optima, the
/// distractor search) gives exactly what the full solver gives, on real data.
#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn eval_shortcuts_equal_the_full_solver_on_real_sequences() {
    let Some(shared) = shared() else { return };
    let cases = [
        (
            shared.join("data/MOT16/train"),
            shared.join("data/tracker-results/deepsort-fork-MOT16-train"),
            Benchmark::Mot16,
            vec!["MOT16-02", "MOT16-05", "MOT16-09", "MOT16-11"],
        ),
        (
            shared.join("data/MOT16/train"),
            shared.join("data/tracker-results/devkit-sample-MOT16-train"),
            Benchmark::Mot16,
            vec!["MOT16-05", "MOT16-10", "MOT16-13"],
        ),
        (
            shared.join("data/MOT17/train"),
            shared.join("reference/trackeval/mot17-train-tracker/data"),
            Benchmark::Mot17,
            vec!["MOT17-02-DPM", "MOT17-09-FRCNN"],
        ),
    ];
    for (mot_dir, results, benchmark, sequences) in cases {
        for name in sequences {
            let length = mottrack_data::mot::seqinfo::SeqInfo::read(&mot_dir.join(name)).unwrap().length;
            let gt = GroundTruth::read(&mot_dir.join(name).join("gt/gt.txt"), name, length, benchmark).unwrap();
            let path = results.join(format!("{name}.txt"));
            let table = parse::read(&path, parse::FileKind::Tracker, name, length).unwrap();
            let fast_work = &mut Workspace::new();
            let slow_work = &mut Workspace::without_shortcuts();
            let fast = prepare(&gt, &table, &path, fast_work).unwrap();
            let slow = prepare(&gt, &table, &path, slow_work).unwrap();
            assert_eq!(fast, slow, "preprocessing of {name}");
            let fast = evaluate_sequence(&fast, MetricSet::ALL, fast_work).unwrap();
            let slow = evaluate_sequence(&slow, MetricSet::ALL, slow_work).unwrap();
            assert_eq!(fast, slow, "metrics of {name} ({})", results.display());
        }
    }
}

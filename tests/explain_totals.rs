//! `mottrack explain` against `mottrack eval` on every reference result set in ../shared:
//! the events, counted one by one from the JSON listing, add up per sequence to CLEAR's
//! IDSW, Frag, CLR_FP and CLR_FN; the per-frame summary adds up to the same; and the
//! identity-switch details are consistent with the timeline rules.

mod common;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `(name, gt split folder, results folder)` of every reference result set.
fn reference_sets(shared: &Path) -> Vec<(&'static str, PathBuf, PathBuf)> {
    let small = shared.join("reference/trackeval/mot_small");
    vec![
        (
            "deepsort-fork-MOT16-train",
            shared.join("data/MOT16/train"),
            shared.join("data/tracker-results/deepsort-fork-MOT16-train"),
        ),
        (
            "devkit-sample-MOT16-train",
            shared.join("data/MOT16/train"),
            shared.join("data/tracker-results/devkit-sample-MOT16-train"),
        ),
        (
            "mot_small MOT15-train",
            small.join("gt/mot_challenge/MOT15-train"),
            small.join("trackers/mot_challenge/MOT15-train"),
        ),
        (
            "mot_small MOT17-train",
            small.join("gt/mot_challenge/MOT17-train"),
            small.join("trackers/mot_challenge/MOT17-train"),
        ),
        (
            "mot17-train-tracker",
            shared.join("data/MOT17/train"),
            shared.join("reference/trackeval/mot17-train-tracker"),
        ),
    ]
}

fn json_of(args: &[&str], mot_dir: &Path, results: &Path) -> Value {
    serde_json::from_str(&common::on_results(args, mot_dir, results)).expect("the JSON parses")
}

const FIELDS: [(&str, &str); 4] = [("idsw", "IDSW"), ("frag", "Frag"), ("fp", "CLR_FP"), ("fn", "CLR_FN")];

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn events_add_up_to_clear_counts_on_every_reference_set() {
    let Some(shared) = common::shared() else { return };
    let mut sequences_checked = 0;
    for (name, mot_dir, results) in reference_sets(&shared) {
        let eval = json_of(&["eval", "--quiet", "--format", "json", "--metrics", "clear"], &mot_dir, &results);
        let explain = json_of(&["explain", "--format", "json"], &mot_dir, &results);
        let summary = json_of(&["explain", "--format", "json", "--summary"], &mot_dir, &results);
        let eval_trackers = eval["trackers"].as_array().unwrap();
        let explain_trackers = explain["trackers"].as_array().unwrap();
        assert_eq!(eval_trackers.len(), explain_trackers.len(), "{name}: trackers");
        for (k, (e, x)) in eval_trackers.iter().zip(explain_trackers).enumerate() {
            assert_eq!(e["name"], x["name"]);
            let eval_sequences = e["sequences"].as_array().unwrap();
            let explain_sequences = x["sequences"].as_array().unwrap();
            assert_eq!(eval_sequences.len(), explain_sequences.len(), "{name}: sequences");
            assert!(!eval_sequences.is_empty());
            for (s, (es, xs)) in eval_sequences.iter().zip(explain_sequences).enumerate() {
                let sequence = es["name"].as_str().unwrap();
                assert_eq!(xs["name"], sequence);
                let mut counted: BTreeMap<&str, u64> = BTreeMap::new();
                for event in xs["events"].as_array().unwrap() {
                    *counted.entry(event["kind"].as_str().unwrap()).or_default() += 1;
                }
                let per_frame = summary["trackers"][k]["sequences"][s]["per_frame"].as_array().unwrap();
                assert_eq!(
                    per_frame.len() as u64,
                    xs["frames"].as_u64().unwrap(),
                    "{name} {sequence}: one summary row a frame"
                );
                for (kind, field) in FIELDS {
                    let clear = es["metrics"][field].as_u64().unwrap();
                    let events = counted.get(kind).copied().unwrap_or(0);
                    assert_eq!(events, clear, "{name} {sequence}: {kind} events vs CLEAR's {field}");
                    let frames: u64 = per_frame.iter().map(|f| f[field].as_u64().unwrap()).sum();
                    assert_eq!(frames, clear, "{name} {sequence}: per-frame {field}");
                    assert_eq!(xs["totals"][field].as_u64().unwrap(), clear);
                }
                sequences_checked += 1;
            }
        }
    }
    // 7 + 7 MOT16 sequences, 2 + 3 of the small sets, the MOT17 tracker's 21.
    assert_eq!(sequences_checked, 40, "every sequence of every reference set is checked");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn switch_details_are_consistent_on_real_data() {
    let Some(shared) = common::shared() else { return };
    let (_, mot_dir, results) = reference_sets(&shared).remove(0);
    let explain =
        json_of(&["explain", "--format", "json", "--kind", "idsw,frag", "--seq", "MOT16-09"], &mot_dir, &results);
    let events = explain["trackers"][0]["sequences"][0]["events"].as_array().unwrap();
    let switches: Vec<&Value> = events.iter().filter(|e| e["kind"] == "idsw").collect();
    assert!(!switches.is_empty());
    assert!(events.iter().all(|e| e["kind"] == "idsw" || e["kind"] == "frag"), "--kind filters the listing");
    for s in &switches {
        assert_ne!(s["previous_id"], s["tracker_id"], "{s}");
        let since = s["since_last_match"].as_u64().unwrap();
        assert!(since >= 1);
        // Matched in the previous frame means it cannot have been unmatched in between.
        if since == 1 {
            assert_eq!(s["unmatched_between"], false, "{s}");
        }
        assert_eq!(s["box"].as_array().unwrap().len(), 4);
    }
    for f in events.iter().filter(|e| e["kind"] == "frag") {
        assert_eq!(f["gap"].as_u64().unwrap() + 1, f["since_last_match"].as_u64().unwrap(), "{f}");
    }
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn the_table_closes_each_sequence_with_the_clear_check() {
    let Some(shared) = common::shared() else { return };
    let (_, mot_dir, results) = reference_sets(&shared).remove(1);
    let text = common::on_results(&["explain", "--kind", "idsw", "--seq", "MOT16-05"], &mot_dir, &results);
    let totals: Vec<&str> = text.lines().filter(|l| l.starts_with("totals: ")).collect();
    assert_eq!(totals.len(), 1, "{text}");
    assert!(totals[0].contains("equal to CLEAR's counts"), "{}", totals[0]);
    let rows = text.lines().filter(|l| l.contains(" idsw ")).count();
    let idsw: usize = totals[0].split_whitespace().nth(2).unwrap().parse().unwrap();
    assert_eq!(rows, idsw);
}

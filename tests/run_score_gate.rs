//! The score-gate warning of `mottrack run`: when a tracker's confidence gate keeps less than
//! half of a sequence's detections, or a built-in config (as shipped, not a file taking its
//! name) meets scores outside [0, 1], one
//! line names the sequence, the fraction kept and the config key; `--format json` carries it.

mod common;
use common::{DataRoot, stderr_of};

/// A sequence whose det.txt scores run from -0.5 to 2.0 (a DPM-like detector).
fn dpm_like() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true);
    let path = data.path("data/MOT16/train/MOT16-02/det/det.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    let rescored: String = text
        .lines()
        .enumerate()
        .map(|(k, line)| {
            let fields: Vec<&str> = line.split(',').collect();
            let score = -0.5 + 2.5 * (k % 6) as f64 / 5.0;
            format!("{},{score},{}\n", fields[..6].join(","), fields[7..].join(","))
        })
        .collect();
    std::fs::write(&path, rescored).unwrap();
    data
}

#[test]
fn a_gate_that_misfits_the_scores_is_named_with_the_fraction_it_keeps() {
    let data = dpm_like();
    let output = data.succeeds(&["run", "--variant", "bytetrack,ocsort,sort", "--seq", "MOT16-02", "--out", "res"]);
    let stderr = stderr_of(&output);
    let total = std::fs::read_to_string(data.path("data/MOT16/train/MOT16-02/det/det.txt")).unwrap().lines().count();
    // Scores -0.5, 0, 0.5, 1, 1.5, 2 in turn: a gate of > 0.6 keeps 3 in 6.
    let kept = (0..total).filter(|k| -0.5 + 2.5 * (k % 6) as f64 / 5.0 > 0.6).count();
    let percent = format!("{:.1} %", 100.0 * kept as f64 / total as f64);
    for (tracker, key) in [("bytetrack", "stages.0.track_thresh"), ("ocsort", "detections.score_above")] {
        let line = format!(
            "warning: {tracker} on MOT16-02: {key} = 0.6 keeps {kept} of {total} detections ({percent}); its scores run from -0.5 to 2, outside [0, 1]; change {key} for these detections (--set {key}=VALUE; docs/data.md, \"Detection scores\")"
        );
        assert!(stderr.lines().any(|l| l == line), "{line}\nnot in:\n{stderr}");
    }
    // SORT has no confidence gate: nothing to say.
    assert!(!stderr.contains("warning: sort on"), "{stderr}");
    let output =
        data.succeeds(&["run", "--variant", "ocsort", "--seq", "MOT16-02", "--out", "res", "--format", "json", "-q"]);
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let warnings = json["warnings"].as_array().expect("a warnings list");
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].as_str().unwrap().starts_with("ocsort on MOT16-02: detections.score_above = 0.6 keeps"));
    assert!(stderr_of(&output).contains("warning: ocsort on MOT16-02"), "-q keeps warnings");
}

#[test]
fn scores_the_gate_fits_give_no_warning_and_no_json_field() {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true);
    let output =
        data.succeeds(&["run", "--variant", "bytetrack", "--seq", "MOT16-02", "--out", "res", "--format", "json"]);
    assert!(!stderr_of(&output).contains("warning"), "{}", stderr_of(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(json.get("warnings").is_none());
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn mot16_02s_public_dpm_detections_warn_for_bytetrack_and_ocsort() {
    let Some(shared) = common::shared() else { return };
    let det = std::fs::read_to_string(shared.join("data/MOT16/train/MOT16-02/det/det.txt")).unwrap();
    let scores: Vec<f64> = det.lines().map(|l| l.split(',').nth(6).unwrap().parse().unwrap()).collect();
    let kept = scores.iter().filter(|&&s| s > 0.6).count();
    let dir = tempfile::tempdir().unwrap();
    let output = common::mottrack()
        .args(["run", "--variant", "bytetrack,ocsort", "--seq", "MOT16-02", "--no-eval", "--data"])
        .arg(shared.join("data"))
        .arg("--out")
        .arg(dir.path().join("res"))
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    let stderr = stderr_of(&output);
    let fraction =
        format!("keeps {kept} of {} detections ({:.1} %)", scores.len(), 100.0 * kept as f64 / scores.len() as f64);
    assert!(
        stderr.contains(&format!("warning: bytetrack on MOT16-02: stages.0.track_thresh = 0.6 {fraction}")),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!("warning: ocsort on MOT16-02: detections.score_above = 0.6 {fraction}")),
        "{stderr}"
    );
}

#[test]
fn a_config_file_that_takes_a_built_in_name_is_judged_as_a_user_config() {
    let data = dpm_like();
    // The built-in ocsort with a gate that keeps every score: a user's own config, though
    // named "ocsort", whose gate is made for these scores.
    let text = std::fs::read_to_string(common::root().join("configs/ocsort.toml")).unwrap();
    let own = text.replace("score_above = 0.6", "score_above = -1.0");
    assert_ne!(own, text);
    std::fs::write(data.path("ocsort.toml"), own).unwrap();
    let output = data.succeeds(&["run", "--config", "ocsort.toml", "--seq", "MOT16-02", "--out", "own", "--no-eval"]);
    assert!(!stderr_of(&output).contains("warning"), "{}", stderr_of(&output));
}

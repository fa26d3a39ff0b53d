//! Each dataset layout `mottrack eval` reads (DanceTrack, SportsMOT with `splits_txt/`, MOT20
//! with class-6 distractors in TrackEval's own folder layout and a tracker sub-folder, MOT17
//! val-half with a seqmap) gives the numbers of PyPI trackeval 1.3.0's `MotChallenge2DBox`
//! run with the matching config, on small synthetic sequences: the same sequences and every
//! field equal. The oracle runs in the venv of `scripts/trackeval_venv.sh` (or
//! `MOTTRACK_TRACKEVAL_PYTHON`).

mod common;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The venv's python with trackeval (`MOTTRACK_TRACKEVAL_PYTHON`, or the venv
/// `scripts/trackeval_venv.sh` makes, once per test binary), or `None` (a skip; a failure
/// under `MOTTRACK_REQUIRE_SHARED=1`).
fn python() -> Option<PathBuf> {
    static VENV: std::sync::OnceLock<Result<PathBuf, String>> = std::sync::OnceLock::new();
    let made = VENV.get_or_init(|| {
        if let Some(path) = std::env::var_os("MOTTRACK_TRACKEVAL_PYTHON") {
            return Ok(PathBuf::from(path));
        }
        let output = std::process::Command::new("bash")
            .arg(common::root().join("scripts/trackeval_venv.sh"))
            .output()
            .map_err(|e| e.to_string())?;
        if !output.status.success() {
            return Err(String::from_utf8_lossy(&output.stderr).into_owned());
        }
        Ok(PathBuf::from(String::from_utf8_lossy(&output.stdout).trim()))
    });
    match made {
        Ok(path) if common::root().join(path).is_file() => Some(common::root().join(path)),
        Ok(path) => {
            common::missing(&path.display().to_string(), "scripts/trackeval_venv.sh makes trackeval's venv");
            None
        }
        Err(why) => {
            common::missing("trackeval's venv", &format!("scripts/trackeval_venv.sh failed: {why}"));
            None
        }
    }
}

/// A small deterministic generator (64-bit LCG).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// One synthetic sequence: gt text (with distractor classes from `classes`, zero-marked
/// rows), and the text of two trackers (a good one and a noisy one with id switches and
/// false positives).
fn sequence(seed: u64, length: u32, classes: &[i32]) -> (String, [String; 2]) {
    let mut random = Random(seed);
    let mut gt = String::new();
    let mut trackers = [String::new(), String::new()];
    let objects = 9;
    let mut rows: Vec<(u32, u32, [f64; 4])> = Vec::new();
    for id in 1..=objects {
        let start = 1 + (random.next() * length as f64 * 0.5) as u32;
        let end = (start + 5 + (random.next() * length as f64) as u32).min(length);
        let class = if id <= classes.len() as u32 { classes[id as usize - 1] } else { 1 };
        let (mut x, y) = (50.0 + 400.0 * random.next(), 80.0 + 200.0 * random.next());
        let speed = 6.0 * random.next() - 3.0;
        for frame in start..=end {
            x += speed;
            let considered = if random.next() < 0.05 { 0 } else { 1 };
            let visibility = random.next();
            let tlwh = [x, y, 40.0, 90.0];
            gt.push_str(&format!(
                "{frame},{id},{:.2},{:.2},{:.2},{:.2},{considered},{class},{visibility:.3}\n",
                tlwh[0], tlwh[1], tlwh[2], tlwh[3]
            ));
            rows.push((frame, id, tlwh));
        }
    }
    rows.sort_by_key(|r| (r.0, r.1));
    let mut false_positives = 0;
    for (k, tracker) in trackers.iter_mut().enumerate() {
        let (keep, jitter) = if k == 0 { (0.95, 2.0) } else { (0.8, 9.0) };
        for &(frame, id, [x, y, w, h]) in &rows {
            if random.next() > keep {
                continue;
            }
            // The noisy tracker swaps identities halfway.
            let id = if k == 1 && frame > length / 2 { 100 + if id % 2 == 1 { id + 1 } else { id - 1 } } else { id };
            let (dx, dy) = (jitter * (random.next() - 0.5), jitter * (random.next() - 0.5));
            tracker.push_str(&format!(
                "{frame},{id},{:.2},{:.2},{w:.2},{h:.2},{:.3},-1,-1,-1\n",
                x + dx,
                y + dy,
                random.next()
            ));
            if k == 1 && random.next() < 0.1 {
                false_positives += 1;
                let id = 1000 + false_positives;
                tracker
                    .push_str(&format!("{frame},{id},{:.2},300.00,30.00,60.00,0.5,-1,-1,-1\n", 600.0 * random.next()));
            }
        }
    }
    (gt, trackers)
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// Writes sequence `name` (seqinfo, gt) under `split_dir` and its two trackers' files as
/// `results/<tracker>/<sub>/<name>.txt`; returns the gt and tracker texts.
fn lay_out(
    split_dir: &Path,
    results: &Path,
    sub: &str,
    name: &str,
    seed: u64,
    length: u32,
    classes: &[i32],
) -> (String, [String; 2]) {
    let (gt, trackers) = sequence(seed, length, classes);
    write(
        &split_dir.join(name).join("seqinfo.ini"),
        &format!("[Sequence]\nname={name}\nseqLength={length}\nframeRate=30\nimWidth=1920\nimHeight=1080\n"),
    );
    write(&split_dir.join(name).join("gt/gt.txt"), &gt);
    for (tracker, text) in ["good", "noisy"].iter().zip(&trackers) {
        write(&results.join(tracker).join(sub).join(format!("{name}.txt")), text);
    }
    (gt, trackers)
}

/// trackeval's fields for `config` (MotChallenge2DBox keys).
fn trackeval(python: &Path, dir: &Path, config: Value) -> Value {
    let config_path = dir.join("trackeval-config.json");
    let out = dir.join("trackeval-out.json");
    std::fs::write(&config_path, config.to_string()).unwrap();
    let output = std::process::Command::new(python)
        .arg(common::root().join("scripts/trackeval_layout.py"))
        .arg(&config_path)
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "trackeval failed: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&std::fs::read(out).unwrap()).unwrap()
}

/// `mottrack eval --format json` with `args`.
fn mottrack(args: &[&str]) -> Value {
    let output = common::mottrack().args(["eval", "--quiet", "--format", "json"]).args(args).output().unwrap();
    assert!(output.status.success(), "mottrack eval {args:?} failed: {}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).unwrap()
}

/// Every sequence and field of mottrack's report equals trackeval's (ints exactly, floats
/// to 1e-12), and both evaluated the same sequences; returns the number of values compared.
fn assert_same(ours: &Value, theirs: &Value, case: &str) -> usize {
    let mut compared = 0;
    let trackers = ours["trackers"].as_array().unwrap();
    let names: Vec<&str> = trackers.iter().map(|t| t["name"].as_str().unwrap()).collect();
    let mut their_names: Vec<&str> = theirs.as_object().unwrap().keys().map(String::as_str).collect();
    their_names.sort();
    assert_eq!(names, their_names, "{case}: trackers");
    for tracker in trackers {
        let name = tracker["name"].as_str().unwrap();
        let theirs = &theirs[name];
        let mut sequences: Vec<(&str, &Value)> = tracker["sequences"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["name"].as_str().unwrap(), &s["metrics"]))
            .collect();
        sequences.push(("COMBINED_SEQ", &tracker["combined"]));
        let mut their_sequences: Vec<&str> = theirs.as_object().unwrap().keys().map(String::as_str).collect();
        their_sequences.sort();
        let mut our_sequences: Vec<&str> = sequences.iter().map(|(n, _)| *n).collect();
        our_sequences.sort();
        assert_eq!(our_sequences, their_sequences, "{case}: {name}'s sequences");
        for (sequence, metrics) in sequences {
            for (field, value) in metrics.as_object().unwrap() {
                let expected = &theirs[sequence][field];
                assert!(!expected.is_null(), "{case}: trackeval has no {field}");
                let same = match (value.as_f64(), expected.as_f64()) {
                    (Some(a), Some(b)) => a == b || (a - b).abs() <= 1e-12 || (a.is_nan() && b.is_nan()),
                    _ => value == expected,
                };
                assert!(same, "{case}: {name} {sequence} {field}: mottrack {value}, trackeval {expected}");
                compared += 1;
            }
        }
    }
    compared
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn dancetrack_and_sportsmot_splits_equal_trackeval() {
    let Some(python) = python() else { return };
    let temp = tempfile::tempdir().unwrap();
    let root = temp.path();
    let data = root.join("data");
    // DanceTrack: train/val/test folders; val evaluated as its devkit does (MOT17 rules,
    // SKIP_SPLIT_FOL, no tracker sub-folder, its val seqmap).
    let val = data.join("DanceTrack/val");
    lay_out(&data.join("DanceTrack/train"), &root.join("unused"), "", "dancetrack0001", 1, 30, &[]);
    for (k, name) in ["dancetrack0004", "dancetrack0005"].iter().enumerate() {
        lay_out(&val, &root.join("dance-res"), "", name, 10 + k as u64, 40, &[7]);
    }
    write(&data.join("DanceTrack/val_seqmap.txt"), "name\ndancetrack0004\ndancetrack0005\n");
    let ours = mottrack(&[
        "--data",
        text(&data),
        "--benchmark",
        "DanceTrack",
        "--split",
        "val",
        "--results",
        text(&root.join("dance-res")),
    ]);
    let theirs = trackeval(
        &python,
        root,
        serde_json::json!({
            "GT_FOLDER": val, "TRACKERS_FOLDER": root.join("dance-res"), "SEQMAP_FILE": data.join("DanceTrack/val_seqmap.txt"),
            "SKIP_SPLIT_FOL": true, "TRACKER_SUB_FOLDER": "", "SPLIT_TO_EVAL": "val", "OUTPUT_FOLDER": root.join("te-out"),
        }),
    );
    assert!(assert_same(&ours, &theirs, "DanceTrack val") > 100);

    // SportsMOT: splits_txt/val.txt lists the val sequences (one folder of val is not listed).
    let val = data.join("SportsMOT/val");
    for (k, name) in ["v_-9kabh1K8UA_c001", "v_2Dw9QNH5KtU_c003", "v_ITo3sCnpw_k_c007"].iter().enumerate() {
        lay_out(&val, &root.join("sports-res"), "", name, 20 + k as u64, 35, &[]);
    }
    write(&data.join("SportsMOT/splits_txt/val.txt"), "v_-9kabh1K8UA_c001\nv_ITo3sCnpw_k_c007\n");
    write(&data.join("SportsMOT/seqmap-val.txt"), "name\nv_-9kabh1K8UA_c001\nv_ITo3sCnpw_k_c007\n");
    std::fs::remove_file(root.join("sports-res/good/v_2Dw9QNH5KtU_c003.txt")).unwrap();
    std::fs::remove_file(root.join("sports-res/noisy/v_2Dw9QNH5KtU_c003.txt")).unwrap();
    let ours = mottrack(&[
        "--data",
        text(&data),
        "--benchmark",
        "SportsMOT",
        "--split",
        "val",
        "--results",
        text(&root.join("sports-res")),
    ]);
    let theirs = trackeval(
        &python,
        root,
        serde_json::json!({
            "GT_FOLDER": val, "TRACKERS_FOLDER": root.join("sports-res"), "SEQMAP_FILE": data.join("SportsMOT/seqmap-val.txt"),
            "SKIP_SPLIT_FOL": true, "TRACKER_SUB_FOLDER": "", "SPLIT_TO_EVAL": "val", "OUTPUT_FOLDER": root.join("te-out"),
        }),
    );
    assert!(assert_same(&ours, &theirs, "SportsMOT val") > 100);
}

#[test]
fn mot20_in_trackevals_folder_layout_equals_trackeval_with_its_distractors() {
    let Some(python) = python() else { return };
    let temp = tempfile::tempdir().unwrap();
    let root = temp.path();
    // TrackEval's own layout: gt/MOT20-train/<SEQ>, trackers/MOT20-train/<tracker>/<sub>/<SEQ>.txt
    // (SKIP_SPLIT_FOL False), with a tracker sub-folder that is not `data`.
    let (gt, trackers) = (root.join("gt"), root.join("trackers"));
    for (k, name) in ["MOT20-01", "MOT20-02"].iter().enumerate() {
        // Class 6 (non_mot_vehicle) is a distractor in MOT20 only; 7, 8, 12 and 2 always.
        lay_out(
            &gt.join("MOT20-train"),
            &trackers.join("MOT20-train"),
            "tracked",
            name,
            30 + k as u64,
            45,
            &[6, 6, 7, 8, 12, 2, 3],
        );
    }
    write(&gt.join("seqmaps/MOT20-train.txt"), "name\nMOT20-01\nMOT20-02\n");
    let mot_dir = gt.join("MOT20-train");
    let results = trackers.join("MOT20-train");
    let ours = mottrack(&["--mot-dir", text(&mot_dir), "--results", text(&results), "--sub-folder", "tracked"]);
    assert_eq!(ours["benchmark"], "MOT20");
    let theirs = trackeval(
        &python,
        root,
        serde_json::json!({
            "GT_FOLDER": gt, "TRACKERS_FOLDER": trackers, "BENCHMARK": "MOT20", "SPLIT_TO_EVAL": "train",
            "TRACKER_SUB_FOLDER": "tracked", "OUTPUT_FOLDER": root.join("te-out"),
        }),
    );
    assert!(assert_same(&ours, &theirs, "MOT20 train") > 100);
    // The class-6 rule matters on this data: MOT17 rules score it differently.
    let mot17 = mottrack(&[
        "--mot-dir",
        text(&mot_dir),
        "--results",
        text(&results),
        "--sub-folder",
        "tracked",
        "--benchmark",
        "MOT17",
    ]);
    let fp = |v: &Value| v["trackers"][0]["combined"]["CLR_FP"].clone();
    assert_ne!(fp(&ours), fp(&mot17), "class-6 distractors change nothing: the test cannot tell MOT20 rules");
}

#[test]
fn mot17_val_half_with_a_seqmap_equals_trackeval_on_the_cut_files() {
    let Some(python) = python() else { return };
    let temp = tempfile::tempdir().unwrap();
    let root = temp.path();
    let data = root.join("data");
    let train = data.join("MOT17/train");
    let cut_results = root.join("cut-res");
    let names = ["MOT17-02-FRCNN", "MOT17-04-FRCNN"];
    let mut seq_info = serde_json::Map::new();
    for (k, name) in names.iter().enumerate() {
        let length = 41 + k as u32;
        let (gt, trackers) = lay_out(&train, &root.join("res"), "", name, 40 + k as u64, length, &[7, 8]);
        // ByteTrack's cut: 0-based frames from length / 2 + 1, renumbered from 1
        // (gt/gt_val_half.txt), a sequence of the half's length (TrackEval's SEQ_INFO).
        let first = length / 2 + 2;
        seq_info.insert(name.to_string(), Value::from(length - first + 1));
        let cut = |text: &str| -> String {
            text.lines()
                .filter_map(|line| {
                    let (frame, rest) = line.split_once(',').unwrap();
                    let frame: u32 = frame.parse().unwrap();
                    (frame >= first).then(|| format!("{},{rest}\n", frame - first + 1))
                })
                .collect()
        };
        write(&train.join(name).join("gt/gt_val_half.txt"), &cut(&gt));
        for (tracker, text) in ["good", "noisy"].iter().zip(&trackers) {
            write(&cut_results.join(tracker).join(format!("{name}.txt")), &cut(text));
        }
    }
    let seqmap = root.join("val-half-seqmap.txt");
    write(&seqmap, "name\nMOT17-04-FRCNN\nMOT17-02-FRCNN\n");
    let res = root.join("res");
    let args = ["--data", text(&data), "--benchmark", "MOT17", "--split", "val-half", "--results", text(&res)];
    let ours = mottrack(&[&args[..], &["--seqmap", text(&seqmap)]].concat());
    let theirs = trackeval(
        &python,
        root,
        serde_json::json!({
            "GT_FOLDER": train, "TRACKERS_FOLDER": cut_results, "SEQ_INFO": seq_info, "SKIP_SPLIT_FOL": true,
            "TRACKER_SUB_FOLDER": "", "GT_LOC_FORMAT": "{gt_folder}/{seq}/gt/gt_val_half.txt", "OUTPUT_FOLDER": root.join("te-out"),
        }),
    );
    assert!(assert_same(&ours, &theirs, "MOT17 val-half") > 100);
    // Without the cut the numbers differ: the half is what was evaluated.
    let whole = mottrack(&["--data", text(&data), "--benchmark", "MOT17", "--results", text(&res)]);
    assert_ne!(whole["trackers"][0]["combined"]["GT_Dets"], ours["trackers"][0]["combined"]["GT_Dets"]);
}

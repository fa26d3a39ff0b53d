//! StrongSORT (`configs/strongsort.toml`) against the reference outputs of dyhBUPT/StrongSORT
//! @ fe70b42 (`MOT17 val --NSA --EMA --MC --woC`, ../shared/reference/peers/strongsort), and on
//! a generated crowd of 200 people (no failure, deterministic).

mod common;
use common::{MOT17_FEATURE_SEQUENCES as SEQUENCES, mot17_run, run_command, shared, write_npy};
use std::collections::BTreeMap;
use std::path::Path;

/// `(frame, id) -> (x, y, w, h)` of a result file; panics on a repeated (frame, id).
fn rows(path: &Path) -> BTreeMap<(u32, u64), [f64; 4]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rows = BTreeMap::new();
    for line in text.lines() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 10, "{}: {line}", path.display());
        let key = (fields[0].parse().unwrap(), fields[1].parse().unwrap());
        let values: Vec<f64> = fields[2..6].iter().map(|v| v.parse().unwrap()).collect();
        assert!(rows.insert(key, [values[0], values[1], values[2], values[3]]).is_none(), "{line} twice");
    }
    rows
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn strongsort_reproduces_the_reference_on_three_mot17_sequences() {
    let Some(shared) = shared() else { return };
    let out = tempfile::tempdir().unwrap();
    mot17_run(&shared, out.path(), &["--variant", "strongsort", "--quiet", "--no-eval", "--threads", "1"])
        .assert()
        .success();
    for sequence in SEQUENCES {
        let reference_path = shared.join(format!("reference/peers/strongsort/{sequence}.txt"));
        let ours_path = out.path().join(format!("strongsort/{sequence}.txt"));
        let (reference, ours) = (rows(&reference_path), rows(&ours_path));
        assert!(reference.len() > 2000, "{sequence}: the reference has only {} rows", reference.len());
        // Every reference row has a row with the same frame and id whose box is within half a
        // unit of the last printed digit, and there is no other row.
        for (key, expected) in &reference {
            let found = ours.get(key).unwrap_or_else(|| panic!("{sequence}: no row for (frame, id) {key:?}"));
            for (a, b) in expected.iter().zip(found) {
                assert!((a - b).abs() <= 0.005 + 1e-9, "{sequence} {key:?}: {expected:?} vs {found:?}");
            }
        }
        let extra: Vec<_> = ours.keys().filter(|k| !reference.contains_key(k)).take(5).collect();
        assert!(extra.is_empty(), "{sequence}: rows the reference does not have: {extra:?}");
        // Today the files are even byte-identical (same row order and digits); keep it so.
        let same = std::fs::read(&reference_path).unwrap() == std::fs::read(&ours_path).unwrap();
        assert!(same, "{sequence}: no longer byte-identical to the reference");
    }
}

/// SplitMix64 in [0, 1).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// A 1920x1080 sequence of `frames` frames with `people` pedestrians crossing in all
/// directions (7 + 128 columns), each missed now and then, with per-person features plus
/// noise and confidences in 0.4..1.0 (some exactly 1.0, where the NSA noise vanishes).
fn write_crowd(dir: &Path, people: usize, frames: u32) {
    let seq = dir.join("train/CROWD-01");
    std::fs::create_dir_all(&seq).unwrap();
    std::fs::write(
        seq.join("seqinfo.ini"),
        format!("[Sequence]\nname=CROWD-01\nframeRate=30\nseqLength={frames}\nimWidth=1920\nimHeight=1080\n"),
    )
    .unwrap();
    let mut state = 2024;
    let walkers: Vec<([f64; 4], [f64; 2], Vec<f64>)> = (0..people)
        .map(|_| {
            let h = 60.0 + 140.0 * uniform(&mut state);
            let start = [1900.0 * uniform(&mut state), 1000.0 * uniform(&mut state), 0.4 * h, h];
            let velocity = [6.0 * uniform(&mut state) - 3.0, 2.0 * uniform(&mut state) - 1.0];
            let feature: Vec<f64> = (0..128).map(|_| uniform(&mut state) - 0.5).collect();
            (start, velocity, feature)
        })
        .collect();
    let mut values = Vec::new();
    let mut count = 0;
    for frame in 1..=frames {
        for (start, velocity, feature) in &walkers {
            if uniform(&mut state) < 0.1 {
                continue;
            }
            let t = f64::from(frame);
            let jitter = |s: &mut u64| 2.0 * uniform(s) - 1.0;
            let x = start[0] + velocity[0] * t + jitter(&mut state);
            let y = start[1] + velocity[1] * t + jitter(&mut state);
            let confidence = if uniform(&mut state) < 0.3 { 1.0 } else { 0.4 + 0.6 * uniform(&mut state) };
            values.extend([f64::from(frame), -1.0, x, y, start[2], start[3], confidence]);
            values.extend(feature.iter().map(|&v| f64::from((v + 0.2 * (uniform(&mut state) - 0.5)) as f32)));
            count += 1;
        }
    }
    write_npy(&dir.join("dets/CROWD-01.npy"), "<f8", false, &[count, 7 + 128], &values);
}

#[test]
fn strongsort_on_a_crowd_of_200_people_finishes_and_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    write_crowd(dir.path(), 200, 120);
    let outputs: Vec<Vec<u8>> = ["1", "2"]
        .iter()
        .map(|threads| {
            let out = dir.path().join(format!("out-{threads}"));
            let args =
                ["--variant", "strongsort", "--variant", "baseline", "--quiet", "--no-eval", "--threads", threads];
            run_command(&dir.path().join("train"), &dir.path().join("dets"), &out, &args).assert().success();
            std::fs::read(out.join("strongsort/CROWD-01.txt")).unwrap()
        })
        .collect();
    assert!(outputs[0] == outputs[1], "the crowd output differs between runs");
    let rows = rows(&dir.path().join("out-1/strongsort/CROWD-01.txt"));
    let ids: std::collections::BTreeSet<u64> = rows.keys().map(|&(_, id)| id).collect();
    // Most of the 200 walkers are tracked (the frame border and confidence filter lose some).
    assert!(rows.len() > 10_000, "only {} rows", rows.len());
    assert!(ids.len() >= 150, "only {} ids", ids.len());
}

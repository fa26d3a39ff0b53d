//! The peer trackers SORT, ByteTrack and OC-SORT against their reference outputs
//! (`../shared/reference/peers`, made by the authors' code on the same detections), through
//! `mottrack run`: every reference row has a row with the same frame and id whose box is
//! within half a unit of the reference's last printed digit, and there are no other rows.

mod common;
use common::MOT17_FEATURE_SEQUENCES as SEQUENCES;
use std::collections::HashMap;
use std::path::Path;

/// SORT prints `%.2f` like mottrack: the boxes agree to the last digit.
const SORT_TOLERANCE: f64 = 0.005 + 1e-9;
/// ByteTrack and OC-SORT print numpy's one-decimal rounding; ours is the same value to two
/// decimals, so the printed values differ by at most 0.05.
const ONE_DECIMAL_TOLERANCE: f64 = 0.05 + 1e-9;

/// `(frame, id) -> box` of a result file; the id may print as a float (`12.0`, OC-SORT).
fn rows(path: &Path) -> (usize, HashMap<(u32, u64), [f64; 4]>) {
    let lines = common::lines(path);
    let mut map = HashMap::new();
    for line in &lines {
        let f: Vec<&str> = line.split(',').collect();
        let id: f64 = f[1].parse().unwrap();
        assert_eq!(id.fract(), 0.0, "{line}");
        let b = [2, 3, 4, 5].map(|i| f[i].parse::<f64>().unwrap());
        assert!(map.insert((f[0].parse().unwrap(), id as u64), b).is_none(), "duplicate row {line}");
    }
    (lines.len(), map)
}

/// Runs mottrack with `args` on the three sequences into `out`.
fn run(shared: &Path, out: &Path, args: &[&str]) {
    common::mot17_run(shared, out, args).args(["--quiet", "--no-eval"]).assert().success();
}

/// Per sequence: "matched / reference rows, extra rows", and the first mismatch.
fn compare(shared: &Path, out: &Path, variant: &str, reference: &str, tolerance: f64) -> Vec<String> {
    let mut failures = Vec::new();
    for seq in SEQUENCES {
        let (_, ours) = rows(&out.join(variant).join(format!("{seq}.txt")));
        let (count, refs) = rows(&shared.join("reference/peers").join(reference).join(format!("{seq}.txt")));
        assert!(count > 2000, "{reference}/{seq}: only {count} reference rows");
        if let Err(failure) = common::reference_rows_matched(&format!("{variant} {seq}"), &refs, &ours, tolerance) {
            failures.push(failure);
        }
    }
    failures
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn sort_bytetrack_and_ocsort_reproduce_their_references() {
    let Some(shared) = common::shared() else { return };
    let out = tempfile::tempdir().unwrap();
    run(&shared, out.path(), &["--variant", "sort", "--variant", "bytetrack", "--variant", "ocsort"]);
    let mut failures = compare(&shared, out.path(), "sort", "sort", SORT_TOLERANCE);
    failures.extend(compare(&shared, out.path(), "bytetrack", "bytetrack", ONE_DECIMAL_TOLERANCE));
    failures.extend(compare(&shared, out.path(), "ocsort", "ocsort", ONE_DECIMAL_TOLERANCE));
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn bytetrack_match_thresh_0_8_is_a_config_change() {
    let Some(shared) = common::shared() else { return };
    let out = tempfile::tempdir().unwrap();
    let text = include_str!("../configs/bytetrack.toml")
        .replace("name = \"bytetrack\"", "name = \"bytetrack_match0.8\"")
        .replace("match_thresh = 0.9 ", "match_thresh = 0.8 ");
    assert!(text.contains("match_thresh = 0.8 ") && text.contains("bytetrack_match0.8"));
    let config = out.path().join("match08.toml");
    std::fs::write(&config, text).unwrap();
    run(&shared, out.path(), &["--config", config.to_str().unwrap()]);
    let failures =
        compare(&shared, out.path(), "bytetrack_match0.8", "variants/bytetrack_match0.8", ONE_DECIMAL_TOLERANCE);
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A 300-frame crowd of 200 people walking across a 1920 x 1080 image (some entering from
/// off-image left and top), with misses, jitter, low-score detections and duplicates;
/// boxes and scores only (7 columns, `--feature-dim 0`).
fn crowd(dir: &Path) {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let people: Vec<[f64; 5]> = (0..200)
        .map(|_| {
            let w = 20.0 + 80.0 * uniform();
            [
                -150.0 + 2100.0 * uniform(),
                -100.0 + 1100.0 * uniform(),
                w,
                (uniform() - 0.5) * 8.0,
                (uniform() - 0.5) * 4.0,
            ]
        })
        .collect();
    let mut values = Vec::new();
    let mut rows = 0;
    for frame in 1..=300 {
        for p in &people {
            if uniform() < 0.15 {
                continue;
            }
            let t = f64::from(frame);
            let jitter = |u: f64| (u - 0.5) * 4.0;
            let (x, y) = (p[0] + p[3] * t + jitter(uniform()), p[1] + p[4] * t + jitter(uniform()));
            let (w, h) = (p[2] + jitter(uniform()), p[2] * 2.4 + jitter(uniform()));
            let score = (0.25 + uniform()).min(1.0);
            values.extend([f64::from(frame), -1.0, x, y, w, h, score]);
            rows += 1;
            if uniform() < 0.05 {
                values.extend([f64::from(frame), -1.0, x + 3.0, y - 2.0, w, h, 0.65]);
                rows += 1;
            }
        }
    }
    common::write_npy(&dir.join("dets/CROWD-01.npy"), "<f8", false, &[rows, 7], &values);
    std::fs::create_dir_all(dir.join("mot/CROWD-01")).unwrap();
    std::fs::write(
        dir.join("mot/CROWD-01/seqinfo.ini"),
        "[Sequence]\nname=CROWD-01\nframeRate=30\nseqLength=300\nimWidth=1920\nimHeight=1080\n",
    )
    .unwrap();
}

#[test]
fn a_crowd_of_200_runs_deterministically_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    crowd(dir.path());
    let mut outputs: Vec<Vec<String>> = Vec::new();
    for (run, threads) in [(0, "1"), (1, "1"), (2, "2")] {
        let out = dir.path().join(format!("out{run}"));
        let args = [
            "--variant",
            "sort",
            "--variant",
            "bytetrack",
            "--variant",
            "ocsort",
            "--feature-dim",
            "0",
            "--threads",
            threads,
            "--quiet",
            "--no-eval",
        ];
        common::run_command(&dir.path().join("mot"), &dir.path().join("dets"), &out, &args).assert().success();
        outputs.push(
            ["sort", "bytetrack", "ocsort"]
                .iter()
                .map(|v| std::fs::read_to_string(out.join(v).join("CROWD-01.txt")).unwrap())
                .collect(),
        );
    }
    for (k, variant) in ["sort", "bytetrack", "ocsort"].iter().enumerate() {
        let text = &outputs[0][k];
        assert!(text.lines().count() > 10_000, "{variant}: {} rows", text.lines().count());
        let ids: std::collections::BTreeSet<&str> = text.lines().map(|l| l.split(',').nth(1).unwrap()).collect();
        assert!(ids.len() > 150, "{variant}: {} ids", ids.len());
        assert_eq!(text, &outputs[1][k], "{variant}: same output twice");
        assert_eq!(text, &outputs[2][k], "{variant}: same output with 2 threads");
    }
}

#[test]
fn deep_sort_variants_refuse_feature_dim_0() {
    let dir = tempfile::tempdir().unwrap();
    crowd(dir.path());
    let out = dir.path().join("out");
    let args = ["--variant", "baseline", "--feature-dim", "0", "--quiet", "--no-eval"];
    common::run_command(&dir.path().join("mot"), &dir.path().join("dets"), &out, &args)
        .assert()
        .failure()
        .stderr(predicates::str::contains("error: variant \"baseline\" uses appearance features"));
}

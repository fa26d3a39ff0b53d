//! `[postprocess] smoothing = "gsi"` against StrongSORT's own GSI.py (dyhBUPT/StrongSORT @
//! fe70b42, `GSInterpolation(interval=20, tau=10)`, run by `scripts/reference/gsi/` on the
//! `strongsort` result files) committed as `tests/golden/gsi/`. Every reference row must have a
//! row with the same frame and id and no other rows may exist; every value must be within one
//! unit of the reference's last printed digit, and at least 95 % of the rows within half a unit
//! (the reference's own values carry rounding noise near 1e-3 pixels for long tracks: a value
//! close to a rounding boundary may print one unit apart). With tau 5 (better conditioned) after
//! dti interpolation, every row is within half a unit.

mod common;
use common::{MOT17_FEATURE_SEQUENCES, run_command};
use std::path::Path;

const HALF: f64 = 0.005 + 1e-9;
const ONE: f64 = 0.01 + 1e-9;

/// (rows within half a unit, rows within one unit, reference rows, extra rows).
fn compare(ours: &Path, name: &str) -> (usize, usize, usize, usize) {
    let reference = common::boxes_by_key(
        &String::from_utf8(common::golden_gz(&format!("gsi/{name}.txt.gz"))).unwrap(),
        "reference",
    );
    let ours = common::boxes_by_key(&std::fs::read_to_string(ours).unwrap(), &ours.display().to_string());
    let within = |tolerance: f64| {
        reference
            .iter()
            .filter(|(k, b)| ours.get(k).is_some_and(|o| o.iter().zip(*b).all(|(x, y)| (x - y).abs() <= tolerance)))
            .count()
    };
    let (half, one) = (within(HALF), within(ONE));
    let extra = ours.keys().filter(|k| !reference.contains_key(k)).count();
    eprintln!("gsi {name}: {half} / {} rows within half a unit, {one} within one unit, {extra} extra", reference.len());
    (half, one, reference.len(), extra)
}

fn check(out: &Path, names: &[&str]) {
    let mut failures = Vec::new();
    for name in names {
        let (half, one, total, extra) = compare(&out.join(format!("{name}.txt")), name);
        if one != total || extra != 0 || (half as f64) < 0.95 * total as f64 {
            failures.push(format!("{name}: {half}/{total} within half a unit, {one} within one, {extra} extra"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

const GSI: [&str; 4] = ["--variant", "strongsort", "--set", "postprocess.smoothing=gsi"];

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn gsi_reproduces_strongsorts_gsi_on_mot17() {
    let Some(shared) = common::shared() else { return };
    let out = tempfile::tempdir().unwrap();
    common::mot17_run(&shared, out.path(), &[&GSI[..], &["--quiet", "--no-eval"]].concat()).assert().success();
    check(&out.path().join("strongsort+smoothing=gsi"), &MOT17_FEATURE_SEQUENCES);
}

#[test]
fn gsi_reproduces_strongsorts_gsi_on_the_bundled_sequences_and_a_crowd() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bundled");
    common::bundled_run(&out, &[&GSI[..], &["--quiet", "--no-eval"]].concat()).assert().success();
    check(&out.join("strongsort+smoothing=gsi"), &["SYNTH-01", "SYNTH-02", "SYNTH-03"]);
    let data = dir.path().join("data");
    common::synth_crowd(&data, 50, 300);
    let crowd = dir.path().join("crowd");
    run_command(&data.join("train"), &data.join("detections"), &crowd, &[&GSI[..], &["--quiet", "--no-eval"]].concat())
        .assert()
        .success();
    check(&crowd.join("strongsort+smoothing=gsi"), &["CROWD-50"]);
}

#[test]
fn gsi_composes_with_linear_interpolation_and_its_parameters_are_config_keys() {
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../configs/strongsort.toml")
        .replace("name = \"strongsort\"", "name = \"gsi5\"")
        .replace("interpolate_max_gap = 0 ", "interpolate_max_gap = 18 ")
        .replace("interpolate_min_track_len = 0 ", "interpolate_min_track_len = 26 ")
        .replace("smoothing = \"none\" ", "smoothing = \"gsi\" ")
        .replace("gsi_interval = 20 ", "gsi_interval = 5 ")
        .replace("gsi_tau = 10.0 ", "gsi_tau = 5.0 ");
    for key in ["max_gap = 18", "len = 26", "\"gsi\"", "interval = 5", "tau = 5.0"] {
        assert!(text.contains(key), "{key}");
    }
    let config = dir.path().join("gsi5.toml");
    std::fs::write(&config, text).unwrap();
    let out = dir.path().join("out");
    common::bundled_run(&out, &["--config", config.to_str().unwrap(), "--seq", "SYNTH-01", "--quiet", "--no-eval"])
        .assert()
        .success();
    let (half, one, total, extra) = compare(&out.join("gsi5/SYNTH-01.txt"), "SYNTH-01-dti18-gsi5-tau5");
    assert_eq!((half, one, extra), (total, total, 0), "every row within half a unit");
    // A tau outside its range is refused with the key named.
    let set = ["--variant", "strongsort", "--set", "postprocess.gsi_tau=0.5", "--no-eval"];
    common::fails_with(&mut common::bundled_run(&dir.path().join("bad"), &set), &["postprocess.gsi_tau"]);
}

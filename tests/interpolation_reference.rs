//! Linear interpolation equals ByteTrack's `dti` on all 12 reference files in
//! `../shared/reference/interpolation` (3 sequences x {baseline, dice-memory} x
//! {n_min=25, n_min=5}, n_dti=20): per frame, the same rows, every number equal (the
//! reference computes in float64 in the same order, so equality is exact, well inside the
//! required 1e-9), and the same after a round trip through our writer.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::rows::ResultRow;
use mottrack_track::postprocess::{Interpolation, format_output_rows, interpolate};

/// (frame, id, x, y, w, h) of each line of a MOTChallenge-style text.
fn parse(text: &str, what: &str) -> Vec<(u32, u64, [f64; 4])> {
    text.lines()
        .enumerate()
        .map(|(n, line)| {
            let f: Vec<&str> = line.split(',').collect();
            assert!(f.len() >= 6, "{what}:{}: {line}", n + 1);
            let num = |k: usize| f[k].parse::<f64>().unwrap_or_else(|_| panic!("{what}:{}: {line}", n + 1));
            (num(0) as u32, num(1) as u64, [num(2), num(3), num(4), num(5)])
        })
        .collect()
}

fn by_frame(rows: Vec<(u32, u64, [f64; 4])>) -> BTreeMap<u32, Vec<(u64, [f64; 4])>> {
    let mut map: BTreeMap<u32, Vec<(u64, [f64; 4])>> = BTreeMap::new();
    for (frame, id, b) in rows {
        map.entry(frame).or_default().push((id, b));
    }
    for rows in map.values_mut() {
        rows.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.partial_cmp(&b.1).unwrap()));
    }
    map
}

fn compare(ours: Vec<(u32, u64, [f64; 4])>, reference: Vec<(u32, u64, [f64; 4])>, what: &str) -> usize {
    assert_eq!(ours.len(), reference.len(), "{what}: row count");
    let (ours, reference) = (by_frame(ours), by_frame(reference));
    assert_eq!(ours.keys().collect::<Vec<_>>(), reference.keys().collect::<Vec<_>>(), "{what}: frames");
    let mut numbers = 0;
    for (frame, rows) in &reference {
        let mine = &ours[frame];
        assert_eq!(mine.len(), rows.len(), "{what}: frame {frame}");
        for ((id_a, a), (id_b, b)) in mine.iter().zip(rows) {
            assert_eq!(id_a, id_b, "{what}: frame {frame}");
            for k in 0..4 {
                assert!((a[k] - b[k]).abs() <= 1e-9, "{what}: frame {frame} id {id_a}: {a:?} vs {b:?}");
                assert_eq!(a[k].to_bits(), b[k].to_bits(), "{what}: frame {frame} id {id_a}: {a:?} vs {b:?}");
                numbers += 1;
            }
        }
    }
    numbers
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn equals_bytetrack_dti_on_all_reference_files() {
    let Some(shared) = common::shared() else { return };
    let root = shared.join("reference/interpolation");
    let mut files = 0;
    let mut added = 0;
    for (dir, params) in [
        ("bytetrack-dti-nmin25-ndti20", Interpolation::DTI_DEFAULTS),
        ("bytetrack-dti-nmin5-ndti20", Interpolation::DTI_MAIN),
    ] {
        for variant in ["baseline", "dice-memory"] {
            for seq in ["MOT17-05-FRCNN", "MOT17-09-FRCNN", "MOT17-09-SDP"] {
                let input_path = root.join("input").join(variant).join(format!("{seq}.txt"));
                let reference_path = root.join(dir).join(variant).join(format!("{seq}.txt"));
                let input = parse(&read(&input_path), &input_path.display().to_string());
                let reference = parse(&read(&reference_path), &reference_path.display().to_string());
                let rows: Vec<ResultRow> = input
                    .iter()
                    .map(|&(frame, id, b)| ResultRow { frame, id, tlwh: Tlwh::new(b[0], b[1], b[2], b[3]) })
                    .collect();
                let out = interpolate(&rows, params);
                assert!(out.windows(2).all(|w| (w[0].row.frame, w[0].row.id) <= (w[1].row.frame, w[1].row.id)));
                let what = format!("{dir}/{variant}/{seq}");
                let ours: Vec<(u32, u64, [f64; 4])> = out
                    .iter()
                    .map(|r| (r.row.frame, r.row.id, [r.row.tlwh.x, r.row.tlwh.y, r.row.tlwh.w, r.row.tlwh.h]))
                    .collect();
                compare(ours, reference.clone(), &what);
                // The written text parses back to the same numbers.
                let written = parse(&format_output_rows(&out), &what);
                compare(written, reference.clone(), &format!("{what} (written)"));
                added += reference.len() - input.len();
                files += 1;
            }
        }
    }
    assert_eq!(files, 12);
    assert!(added > 1000, "{added}");
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The `[postprocess]` stage end to end: `mottrack run --set postprocess.*` writes exactly
/// dti's rows (the interpolated ones with every digit), and `mottrack eval` scores them as the
/// reference README says (MOTA 54.85 -> 57.47, HOTA 46.91 -> 48.88 for the baseline).
#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn the_postprocess_stage_of_run_writes_dti_rows() {
    let Some(shared) = common::shared() else { return };
    let root = shared.join("reference/interpolation");
    let out = tempfile::tempdir().unwrap();
    for (dir, gap, len) in [("bytetrack-dti-nmin25-ndti20", "18", "26"), ("bytetrack-dti-nmin5-ndti20", "18", "6")] {
        let results = out.path().join(dir);
        common::mottrack()
            .args(["run", "--quiet", "--no-eval", "--data"])
            .arg(shared.join("data"))
            .args(["--seq", "MOT17-05-FRCNN,MOT17-09-FRCNN,MOT17-09-SDP", "--variant", "baseline,dice-memory"])
            .args(["--set", &format!("postprocess.interpolate_max_gap={gap}")])
            .args(["--set", &format!("postprocess.interpolate_min_track_len={len}")])
            .arg("--out")
            .arg(&results)
            .assert()
            .success();
        for variant in ["baseline", "dice-memory"] {
            let folder = format!("{variant}+interpolate_max_gap={gap}+interpolate_min_track_len={len}");
            for seq in ["MOT17-05-FRCNN", "MOT17-09-FRCNN", "MOT17-09-SDP"] {
                let ours_path = results.join(&folder).join(format!("{seq}.txt"));
                let reference_path = root.join(dir).join(variant).join(format!("{seq}.txt"));
                let ours = parse(&read(&ours_path), &ours_path.display().to_string());
                let reference = parse(&read(&reference_path), &reference_path.display().to_string());
                compare(ours, reference, &format!("run {dir}/{variant}/{seq}"));
            }
        }
        if dir.contains("nmin25") {
            let output = common::mottrack()
                .args(["eval", "--quiet", "--format", "json", "--mot-dir"])
                .arg(shared.join("data/MOT17/train"))
                .arg("--results")
                .arg(&results)
                .args(["--seq", "MOT17-05-FRCNN,MOT17-09-FRCNN,MOT17-09-SDP"])
                .assert()
                .success()
                .get_output()
                .stdout
                .clone();
            let json: serde_json::Value = serde_json::from_slice(&output).unwrap();
            let baseline = json["trackers"]
                .as_array()
                .unwrap()
                .iter()
                .find(|t| t["name"].as_str().unwrap().starts_with("baseline+"))
                .expect("the interpolated baseline");
            let percent = |key: &str| (baseline["combined"][key].as_f64().unwrap() * 10000.0).round() / 100.0;
            assert_eq!((percent("MOTA"), percent("HOTA"), percent("IDF1")), (57.47, 48.88, 59.65));
        }
    }
}

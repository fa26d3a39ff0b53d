//! End-to-end tests of `mottrack synth` and of the committed benchmark in `data/synth`.

use assert_cmd::Command;
use mottrack_data::mot::seqinfo::SeqInfo;
use predicates::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const SEQUENCES: [&str; 3] = ["SYNTH-01", "SYNTH-02", "SYNTH-03"];
/// The largest size the committed benchmark may have.
const MAX_COMMITTED_BYTES: u64 = 4_000_000;

fn synth(out: &Path, seed: Option<&str>) {
    let mut command = Command::cargo_bin("mottrack").expect("the mottrack binary is built");
    command.args(["synth", "--out"]).arg(out);
    if let Some(seed) = seed {
        command.args(["--seed", seed]);
    }
    command.assert().success().stdout(predicate::str::contains("wrote 13 files"));
}

/// Every file under `root`, by relative path.
fn files_under(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, files: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, files);
            } else {
                files.insert(path.strip_prefix(root).unwrap().to_path_buf(), std::fs::read(&path).unwrap());
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(root, root, &mut files);
    files
}

#[test]
fn synth_with_the_same_seed_twice_writes_identical_bytes() {
    let temp = tempfile::tempdir().unwrap();
    synth(&temp.path().join("a"), Some("7"));
    synth(&temp.path().join("b"), Some("7"));
    let a = files_under(&temp.path().join("a"));
    let b = files_under(&temp.path().join("b"));
    assert_eq!(a.len(), 13);
    assert!(a == b, "same seed, same bytes");
}

#[test]
fn synth_with_a_different_seed_writes_different_detections_but_the_same_geometry() {
    let temp = tempfile::tempdir().unwrap();
    synth(&temp.path().join("a"), Some("1"));
    synth(&temp.path().join("b"), Some("2"));
    let a = files_under(&temp.path().join("a"));
    let b = files_under(&temp.path().join("b"));
    for sequence in SEQUENCES {
        let det = PathBuf::from(format!("train/{sequence}/det/det.txt"));
        assert_ne!(a[&det], b[&det], "{sequence}: the seed changes the detections");
        let npy = PathBuf::from(format!("detections/{sequence}.npy"));
        assert_ne!(a[&npy], b[&npy]);
        let gt = PathBuf::from(format!("train/{sequence}/gt/gt.txt"));
        assert_eq!(a[&gt], b[&gt], "{sequence}: the scripted scene does not depend on the seed");
    }
}

#[test]
fn committed_data_synth_equals_a_fresh_generation() {
    let committed = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/synth"));
    let temp = tempfile::tempdir().unwrap();
    synth(temp.path(), None);
    let fresh = files_under(temp.path());
    let stored = files_under(committed);
    assert_eq!(
        stored.keys().collect::<Vec<_>>(),
        fresh.keys().collect::<Vec<_>>(),
        "data/synth holds exactly the generated files"
    );
    for (path, bytes) in &fresh {
        assert!(stored[path] == *bytes, "data/synth/{} differs from `mottrack synth`: regenerate it", path.display());
    }
    let total: u64 = stored.values().map(|b| b.len() as u64).sum();
    assert!(total <= MAX_COMMITTED_BYTES, "data/synth is {total} bytes");
}

#[test]
fn synth_files_parse_as_motchallenge_and_deep_sort_inputs() {
    let temp = tempfile::tempdir().unwrap();
    synth(temp.path(), None);
    for sequence in SEQUENCES {
        let dir = temp.path().join("train").join(sequence);
        let info = SeqInfo::read(&dir).unwrap();
        assert_eq!(info.name, sequence);
        assert!(info.length >= 250 && info.frame_rate > 0.0 && info.image_width > 0);

        let gt = std::fs::read_to_string(dir.join("gt/gt.txt")).unwrap();
        let mut classes = std::collections::BTreeSet::new();
        for line in gt.lines() {
            let fields: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
            assert_eq!(fields.len(), 9, "{line}");
            assert!(fields[0] >= 1.0 && fields[0] <= f64::from(info.length));
            assert!(fields[6] == 0.0 || fields[6] == 1.0);
            assert!((0.0..=1.0).contains(&fields[8]));
            classes.insert(fields[7] as i64);
        }
        assert!(classes.contains(&1) && classes.contains(&7), "{sequence}: {classes:?}");

        let det = std::fs::read_to_string(dir.join("det/det.txt")).unwrap();
        let det_rows: Vec<Vec<f64>> =
            det.lines().map(|line| line.split(',').map(|f| f.parse().unwrap()).collect()).collect();
        let bytes = std::fs::read(temp.path().join("detections").join(format!("{sequence}.npy"))).unwrap();
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[det_rows.len() as u64, 138]);
        assert_eq!(npy.dtype(), npyz::DType::Plain("<f4".parse().unwrap()));
        assert_eq!(npy.order(), npyz::Order::C);
        let values: Vec<f32> = npy.into_vec().unwrap();
        for (index, row) in det_rows.iter().enumerate() {
            let matrix_row = &values[index * 138..(index + 1) * 138];
            assert_eq!(row.len(), 10);
            for column in 0..10 {
                assert_eq!(matrix_row[column], row[column] as f32, "{sequence} row {index} column {column}");
            }
            assert!(row[6] >= 0.0 && row[6] <= 1.0);
            let norm: f32 = matrix_row[10..].iter().map(|v| v * v).sum::<f32>().sqrt();
            assert!((norm - 1.0).abs() < 1e-4, "features are unit vectors");
        }
    }
}

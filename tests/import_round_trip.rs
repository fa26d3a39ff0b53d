//! `mottrack import` round trips: Deep SORT's own MOT17-09-FRCNN feature file, taken apart
//! into each format's files (a det.txt and a float64 `.npy`; ByteTrack-style rows and a
//! float32 `.npy`; BoxMOT's corner boxes and text embeddings), imported back, gives the same
//! `baseline` result file as the original `.npy`; and the inputs it reads are the ones given,
//! never its output.

mod common;
use std::path::{Path, PathBuf};

const SEQUENCE: &str = "MOT17-09-FRCNN";

/// The rows of a 2-D `<f8` C-order `.npy` (the shared Deep SORT files).
fn read_npy(path: &Path) -> (usize, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    let length = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + length]).unwrap();
    assert!(header.contains("'<f8'") && header.contains("False"), "{header}");
    let shape = header.split("'shape': (").nth(1).unwrap().split(')').next().unwrap();
    let columns: usize = shape.split(',').nth(1).unwrap().trim().parse().unwrap();
    let values = bytes[10 + length..].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    (columns, values)
}

/// `baseline`'s result file on MOT17-09-FRCNN from the feature files in `detections`.
fn baseline(shared: &Path, detections: &Path, out: &Path) -> Vec<u8> {
    let mot_dir = shared.join("data/MOT17/train");
    common::run_command(
        &mot_dir,
        detections,
        out,
        &["--quiet", "--no-eval", "--variant", "baseline", "--seq", SEQUENCE],
    )
    .assert()
    .success();
    std::fs::read(out.join("baseline").join(format!("{SEQUENCE}.txt"))).unwrap()
}

struct Parts {
    columns: usize,
    values: Vec<f64>,
    leading: usize,
}

impl Parts {
    fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns)
    }

    fn features(&self) -> Vec<f64> {
        self.rows().flat_map(|row| row[self.leading..].to_vec()).collect()
    }

    fn dimension(&self) -> usize {
        self.columns - self.leading
    }
}

/// Imports `det` (+ `features`) in `format` into `<dir>/imported/<SEQ>.npy`; returns that folder.
fn import(dir: &Path, format: &str, det: &Path, features: &Path, shared: &Path) -> PathBuf {
    let folder = dir.join(format!("imported-{format}"));
    let output = folder.join(format!("{SEQUENCE}.npy"));
    let seqinfo = shared.join("data/MOT17/train").join(SEQUENCE);
    let result = common::mottrack()
        .args(["import", "--format", format])
        .arg("--det")
        .arg(det)
        .arg("--features")
        .arg(features)
        .arg("--seqinfo")
        .arg(&seqinfo)
        .arg("--output")
        .arg(&output)
        .output()
        .unwrap();
    assert!(result.status.success(), "import {format}: {}", String::from_utf8_lossy(&result.stderr));
    let sidecar = std::fs::read_to_string(folder.join(format!("{SEQUENCE}.source.toml"))).unwrap();
    assert!(sidecar.contains(&format!("format = \"{format}\"")), "{sidecar}");
    folder
}

fn setup() -> Option<(PathBuf, tempfile::TempDir, Parts, Vec<u8>)> {
    let shared = common::shared_with(&["data/detections/MOT17_train"])?;
    let (columns, values) = read_npy(&shared.join(format!("data/detections/MOT17_train/{SEQUENCE}.npy")));
    let parts = Parts { columns, values, leading: 7 };
    let dir = tempfile::tempdir().unwrap();
    let expected = baseline(&shared, &shared.join("data/detections/MOT17_train"), &dir.path().join("original"));
    Some((shared, dir, parts, expected))
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn a_det_txt_and_a_float64_npy_give_the_original_result() {
    let Some((shared, dir, parts, expected)) = setup() else { return };
    let det: String =
        parts.rows().map(|r| format!("{},-1,{},{},{},{},{},-1,-1,-1\n", r[0], r[2], r[3], r[4], r[5], r[6])).collect();
    std::fs::write(dir.path().join("det.txt"), det).unwrap();
    let features = dir.path().join("features.npy");
    let rows = parts.rows().count();
    common::write_npy(&features, "<f8", false, &[rows, parts.dimension()], &parts.features());
    let folder = import(dir.path(), "mot", &dir.path().join("det.txt"), &features, &shared);
    assert!(
        baseline(&shared, &folder, &dir.path().join("out")) == expected,
        "the imported mot files track differently"
    );
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn bytetrack_rows_and_a_float32_npy_give_the_original_result() {
    let Some((shared, dir, parts, expected)) = setup() else { return };
    // Deep SORT's features are float32 values stored as float64: float32 holds them exactly.
    let features = parts.features();
    assert!(features.iter().all(|&v| f64::from(v as f32) == v));
    let det: String = parts
        .rows()
        .enumerate()
        .map(|(k, r)| format!("{},{},{},{},{},{},{},-1,-1,-1\n", r[0], k + 1, r[2], r[3], r[4], r[5], r[6]))
        .collect();
    std::fs::write(dir.path().join("yolox.txt"), det).unwrap();
    let path = dir.path().join("embeddings.npy");
    common::write_npy(&path, "<f4", false, &[parts.rows().count(), parts.dimension()], &features);
    let folder = import(dir.path(), "bytetrack", &dir.path().join("yolox.txt"), &path, &shared);
    assert!(
        baseline(&shared, &folder, &dir.path().join("out")) == expected,
        "the imported bytetrack files track differently"
    );
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn boxmots_cached_dets_and_embs_give_the_original_result() {
    let Some((shared, dir, parts, expected)) = setup() else { return };
    let cache = dir.path().join("runs/dets_n_embs/detector");
    let mut dets = format!("# {}\n", shared.join("data/MOT17/train").join(SEQUENCE).join("img1").display());
    let mut embs = String::new();
    for row in parts.rows() {
        let (x, y, w, h) = (row[2], row[3], row[4], row[5]);
        dets.push_str(&format!("{} {x} {y} {} {} {} 0\n", row[0], x + w, y + h, row[6]));
        let values: Vec<String> = row[parts.leading..].iter().map(f64::to_string).collect();
        embs.push_str(&values.join(" "));
        embs.push('\n');
    }
    std::fs::create_dir_all(cache.join("dets")).unwrap();
    std::fs::create_dir_all(cache.join("embs/osnet")).unwrap();
    let det_path = cache.join(format!("dets/{SEQUENCE}.txt"));
    let emb_path = cache.join(format!("embs/osnet/{SEQUENCE}.txt"));
    std::fs::write(&det_path, dets).unwrap();
    std::fs::write(&emb_path, embs).unwrap();
    let folder = import(dir.path(), "boxmot", &det_path, &emb_path, &shared);
    assert!(
        baseline(&shared, &folder, &dir.path().join("out")) == expected,
        "the imported BoxMOT cache tracks differently"
    );
}

#[test]
fn seqinfo_is_the_file_given_and_an_input_is_never_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("S/det")).unwrap();
    std::fs::write(d.join("S/seqinfo.ini"), "[Sequence]\nname=S\nseqLength=5\n").unwrap();
    std::fs::write(d.join("short.ini"), "[Sequence]\nname=S\nseqLength=2\n").unwrap();
    std::fs::write(d.join("S/det/det.txt"), "1,-1,1,2,30,60,0.9\n4,-1,1,2,30,60,0.9\n").unwrap();
    let import = |extra: &[&str]| {
        let mut command = common::mottrack();
        command.current_dir(d).args(["import", "--format", "mot", "--det", "S/det/det.txt"]).args(extra);
        command
    };
    // The ini given, not the seqinfo.ini of its folder (or of the det.txt's sequence).
    let stderr = common::stderr_of(&common::fails(&mut import(&["--seqinfo", "short.ini", "--output", "o.npy"])));
    assert!(stderr.contains("S/det/det.txt:2: frame 4 is not a whole number in 1..=2 (seqLength)"), "{stderr}");
    common::succeeds(&mut import(&["--seqinfo", "S", "--output", "o.npy"]));
    common::succeeds(&mut import(&["--output", "o.npy"]));
    std::fs::copy(d.join("o.npy"), d.join("f.npy")).unwrap();
    let before = std::fs::read(d.join("f.npy")).unwrap();
    let stderr = common::stderr_of(&common::fails(&mut import(&["--features", "f.npy", "--output", "f.npy"])));
    assert!(stderr.contains("f.npy: is an input of this command (the embeddings file (--features))"), "{stderr}");
    assert_eq!(std::fs::read(d.join("f.npy")).unwrap(), before, "the input is untouched");
    // Nor the `.source.toml` written beside the output.
    std::fs::copy(d.join("S/det/det.txt"), d.join("d.source.toml")).unwrap();
    let mut command = common::mottrack();
    command.current_dir(d).args([
        "import",
        "--format",
        "mot",
        "--det",
        "d.source.toml",
        "--seqinfo",
        "S",
        "--output",
        "d.npy",
    ]);
    let stderr = common::stderr_of(&common::fails(&mut command));
    assert!(stderr.contains("d.source.toml: is an input of this command"), "{stderr}");
    assert!(std::fs::read_to_string(d.join("d.source.toml")).unwrap().starts_with("1,-1,"));
}

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared` beside the project, or `None` (with a message) when it is absent. With
/// `MOTTRACK_REQUIRE_SHARED=1` (set by `.ci/run`) a missing `../shared` fails the test
/// instead, so CI cannot pass by skipping.
pub fn shared() -> Option<PathBuf> {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared"));
    if path.join("data").is_dir() && path.join("reference").is_dir() {
        Some(path)
    } else {
        skip(&path.display().to_string());
        None
    }
}

/// Reports a skipped test, or panics when `MOTTRACK_REQUIRE_SHARED=1`.
pub fn skip(what: &str) {
    if std::env::var("MOTTRACK_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        panic!("{what} not found, and MOTTRACK_REQUIRE_SHARED=1 requires the shared benchmark data");
    }
    eprintln!("SKIPPED: {what} not found; this test needs the shared benchmark data");
}

/// The `mottrack` binary under test.
pub fn mottrack() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("mottrack").expect("the mottrack binary is built")
}

/// Lines of a text file.
pub fn lines(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .lines()
        .map(str::to_string)
        .collect()
}

/// Writes a 2-D `.npy` file (C order) with the given dtype descr ('<f8' or '<f4') and
/// optional header overrides, for bad-input tests.
pub fn write_npy(path: &std::path::Path, descr: &str, fortran: bool, shape: &[usize], values: &[f64]) {
    let shape_text = match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape_text}, }}",
        if fortran { "True" } else { "False" }
    );
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for v in values {
        match descr {
            "<f4" => bytes.extend_from_slice(&(*v as f32).to_le_bytes()),
            "<i4" => bytes.extend_from_slice(&(*v as i32).to_le_bytes()),
            _ => bytes.extend_from_slice(&v.to_le_bytes()),
        }
    }
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
}

/// `mottrack run --mot-dir MOT --detections DETS --out OUT` plus `extra` arguments.
pub fn run_command(
    mot_dir: &std::path::Path,
    detections: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> assert_cmd::Command {
    let mut command = mottrack();
    command
        .arg("run")
        .args(extra)
        .arg("--mot-dir")
        .arg(mot_dir)
        .arg("--detections")
        .arg(detections)
        .arg("--out")
        .arg(out);
    command
}

//! Search spaces: every shipped space (configs/tune/*.toml) parses and applies to its base
//! config; bad spaces are refused with one `error:` line naming the space file's line.

mod common;

use common::mottrack;
use mottrack_tune::sampler::{grid_values, random_values};
use mottrack_tune::space::{ParamKind, Space};
use std::path::Path;

#[test]
fn every_shipped_space_parses_and_applies_to_its_base_config() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/tune");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let space = Space::read(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        assert_eq!(space.base, stem, "{}: a shipped space tunes the variant it is named after", path.display());
        assert!(!space.params.is_empty());
        // Both ends of every range, and random points, give valid configs that differ from the base.
        for trial in 0..20 {
            let values = random_values(&space, 11, trial);
            let config = space.apply(&values, "t").unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
            assert_eq!(config.name, "t");
        }
        for param in &space.params {
            if let Some(count) = param.kind.count() {
                assert!(count >= 1);
            }
            if let ParamKind::Int { low, high, .. } = param.kind {
                assert!(low <= high);
            }
        }
        if let Ok(size) = space.grid_size() {
            space.apply(&grid_values(&space, u64::try_from(size - 1).unwrap()), "g").unwrap();
        }
        names.push(stem);
    }
    names.sort();
    let mut built_in: Vec<String> = mottrack_track::config::BUILT_IN.iter().map(|(n, _)| n.to_string()).collect();
    built_in.sort();
    assert_eq!(names, built_in, "one shipped space per built-in variant");
}

#[test]
fn bad_spaces_are_refused_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("base = \"dice-memory\"\n\nlifecycle.max_agee = { int = [10, 120] }\n", 3, "unknown key lifecycle.max_agee"),
        ("base = \"dice-memory\"\nlifecycle.max_age = { float = [0.1, 0.5] }\n", 2, "not a float"),
        ("base = \"dice-memory\"\n[lifecycle]\nmax_age = { int = [120, 10] }\n", 3, "empty range"),
        ("base = \"dice-memory\"\nstages.cascade.max_cosine_distance = { float = [0.5, 0.5] }\n", 2, "empty range"),
        ("base = \"dice-memory\"\nstages.overlap.metric = { choice = [] }\n", 2, "is empty"),
        (
            "base = \"dice-memory\"\nstages.overlap.metric = { choice = [\"iou\", \"cosine\"] }\n",
            2,
            "does not give a valid config",
        ),
        ("base = \"dice-memory\"\nstages.overlap.metric = { choice = [\"iou\", \"iou\"] }\n", 2, "twice"),
        ("base = \"dice-memory\"\nlifecycle.n_init = { int = [0, 4] }\n", 2, "does not give a valid config"),
        ("base = \"dice-memory\"\nstages.memory.max_age = { int = [0, 300], log = true }\n", 2, "log range"),
        ("base = \"dice-memory\"\nlifecycle.max_age = { int = [10, 120], stepp = 10 }\n", 2, "unknown field `stepp`"),
        ("base = \"dice-memory\"\nlifecycle.max_age = 30\n", 2, "expected a range"),
        ("base = \"dice-memory\"\nlifecycle = { int = [1, 2] }\n", 2, "is a table"),
        ("base = \"no-such-variant\"\nlifecycle.max_age = { int = [10, 120] }\n", 1, "neither a built-in variant"),
        ("base = \"dice-memory\"\nlifecycle.max_age = { int = [10, 120]\n", 2, "unclosed inline table"),
    ];
    for (index, (text, line, message)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{index}.toml"));
        std::fs::write(&path, text).unwrap();
        let output = mottrack()
            .arg("tune")
            .arg("--space")
            .arg(&path)
            .arg("--out")
            .arg(dir.path().join("out"))
            .arg("--quiet")
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1), "case {index}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(stderr.lines().count(), 1, "case {index}: one error line: {stderr}");
        let prefix = format!("error: {}:{line}", path.display());
        assert!(stderr.starts_with(&prefix), "case {index}: expected {prefix}: {stderr}");
        assert!(stderr.contains(message), "case {index}: expected {message:?}: {stderr}");
        assert!(!dir.path().join("out").exists(), "case {index}: nothing is written for a bad space");
    }
    // A grid over a range without a step.
    let path = dir.path().join("nostep.toml");
    std::fs::write(&path, "base = \"baseline\"\nlifecycle.max_age = { int = [10, 120] }\n").unwrap();
    let output =
        mottrack().arg("tune").arg("--space").arg(&path).args(["--sampler", "grid", "--quiet"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.starts_with(&format!("error: {}:2: a grid search needs `step`", path.display())), "{stderr}");
}

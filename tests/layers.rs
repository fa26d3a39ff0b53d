//! The workspace's layering, checked on every test run: no import cycle between the modules
//! of a crate (`scripts/layers/cycles.py`, itself checked on fixtures with cycles), no
//! library crate depending on clap, anyhow or indicatif,
//! and no source or integration-test file over 600 lines (unit-test files named `tests.rs` aside).

mod common;
use std::path::Path;
use std::process::Command;

fn cycles(root: &Path) -> std::process::Output {
    Command::new("python3")
        .arg(common::root().join("scripts/layers/cycles.py"))
        .arg(root)
        .output()
        .expect("python3 runs")
}

#[test]
fn no_crate_has_an_import_cycle() {
    let output = cycles(common::root());
    assert!(output.status.success(), "{}{}", common::stdout_of(&output), common::stderr_of(&output));
}

#[test]
fn the_cycle_check_sees_grouped_imports_re_exports_and_parents() {
    let cases: [(&str, &[(&str, &str)]); 4] = [
        (
            "grouped use",
            &[
                ("lib.rs", "mod a;\nmod b;\n"),
                ("a.rs", "use crate::{b};\npub fn f() { b::g(); }\n"),
                ("b.rs", "pub fn g() { crate::a::f(); }\n"),
            ],
        ),
        (
            "root re-export",
            &[
                ("lib.rs", "mod a;\nmod b;\npub use b::B;\n"),
                ("a.rs", "use crate::B;\npub fn f() {}\n"),
                ("b.rs", "pub struct B;\npub fn g() { crate::a::f(); }\n"),
            ],
        ),
        (
            "super::super",
            &[
                ("lib.rs", "mod a;\nmod x;\n"),
                ("a.rs", "pub fn f() { crate::x::y::g(); }\n"),
                ("x/mod.rs", "mod y;\n"),
                ("x/y.rs", "pub fn g() { super::super::a::f(); }\n"),
            ],
        ),
        (
            "code after a test module",
            &[
                ("lib.rs", "mod a;\nmod b;\n"),
                ("a.rs", "#[cfg(test)]\nmod tests {\n    fn t() {}\n}\npub fn f() { crate::b::g(); }\n"),
                ("b.rs", "pub fn g() { crate::a::f(); }\n"),
            ],
        ),
    ];
    for (name, files) in cases {
        let dir = tempfile::tempdir().unwrap();
        for (path, text) in files {
            let file = dir.path().join("crates/x/src").join(path);
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(file, text).unwrap();
        }
        std::fs::create_dir_all(dir.path().join("src")).unwrap();
        let output = cycles(dir.path());
        assert_eq!(output.status.code(), Some(1), "{name}: {}", common::stdout_of(&output));
        assert!(common::stdout_of(&output).contains("FAIL: cycle in crates/x/src"), "{name}");
    }
}

#[test]
fn library_crates_use_neither_clap_anyhow_nor_indicatif() {
    for entry in std::fs::read_dir(common::root().join("crates")).unwrap() {
        let manifest = entry.unwrap().path().join("Cargo.toml");
        let Ok(text) = std::fs::read_to_string(&manifest) else { continue };
        let table: toml::Table = toml::from_str(&text).unwrap();
        let Some(dependencies) = table.get("dependencies").and_then(toml::Value::as_table) else { continue };
        for name in dependencies.keys() {
            assert!(
                !matches!(name.as_str(), "clap" | "anyhow" | "indicatif"),
                "{}: depends on {name}",
                manifest.display()
            );
        }
    }
}

#[test]
fn no_source_file_is_over_600_lines() {
    let mut dirs = vec![common::root().join("src"), common::root().join("tests")];
    dirs.extend(std::fs::read_dir(common::root().join("crates")).unwrap().map(|e| e.unwrap().path().join("src")));
    let mut long = Vec::new();
    while let Some(dir) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") && path.file_name().is_some_and(|n| n != "tests.rs") {
                let lines = std::fs::read_to_string(&path).unwrap().lines().count();
                if lines > 600 {
                    long.push(format!("{} ({lines} lines)", path.display()));
                }
            }
        }
    }
    assert!(long.is_empty(), "over 600 lines: {long:?}");
}

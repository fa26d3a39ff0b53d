//! The Python package (crates/mottrack-py) under `cargo test`: runs scripts/test_python.sh
//! (a venv under target/py-venv, `pip install ./crates/mottrack-py`, pytest on
//! crates/mottrack-py/tests) and fails, printing its output, when it fails. The pytest
//! cases compare the package against this build's `mottrack` binary; those that need
//! ../shared skip without it, unless MOTTRACK_REQUIRE_SHARED=1.

use std::path::Path;
use std::process::Command;

fn require_all() -> bool {
    std::env::var("MOTTRACK_REQUIRE_SHARED").is_ok_and(|v| v == "1")
}

#[test]
fn python_package_tests_pass() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_string());
    if Command::new(&python).arg("--version").output().is_err() {
        assert!(!require_all(), "{python} not found, and MOTTRACK_REQUIRE_SHARED=1 requires the Python tests");
        eprintln!("SKIPPED: {python} not found; the Python package tests need Python >= 3.9");
        return;
    }
    let mut command = Command::new("bash");
    command.arg(root.join("scripts/test_python.sh")).current_dir(root);
    // The script's cargo (maturin's) must not see this cargo's per-run variables; the
    // binary under test is this build's, so the script builds none (cargo holds the build
    // directory's lock while tests run).
    for (key, _) in std::env::vars_os() {
        let key = key.to_string_lossy().into_owned();
        if (key.starts_with("CARGO") && key != "CARGO_HOME") || key.starts_with("__CARGO") {
            command.env_remove(&key);
        }
    }
    command.env("MOTTRACK_BIN", env!("CARGO_BIN_EXE_mottrack"));
    let output = command.output().expect("bash runs scripts/test_python.sh");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "scripts/test_python.sh failed ({}):\n--- stdout\n{stdout}\n--- stderr\n{stderr}",
        output.status
    );
    // pytest's summary line, e.g. "24 passed in 9.1s".
    eprintln!("{}", stdout.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or(""));
}

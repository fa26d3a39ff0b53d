//! Sets `cfg(no_shared)` when the shared benchmark data (`../shared` beside the project) is
//! absent, so the tests that need it are marked ignored in cargo's own summary
//! (`#[cfg_attr(no_shared, ignore)]`). With `MOTTRACK_REQUIRE_SHARED=1` (CI) the cfg is never
//! set: those tests then run and fail when the data is missing. The check runs when this file
//! or that variable changes; after adding `../shared` later, `touch build.rs`. On Linux with
//! glibc it also links the binary without PIE (unless static, or `MOTTRACK_PIE=1`).

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(no_shared)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=MOTTRACK_REQUIRE_SHARED");
    // Linux with glibc, dynamically linked: the binary is a fixed-address executable, so the
    // loader applies no relocations at start (docs/performance.md, "The fixed cost of a run").
    // A static build (crt-static) keeps static-pie; MOTTRACK_PIE=1 keeps PIE (and ASLR).
    println!("cargo::rerun-if-env-changed=MOTTRACK_PIE");
    let env = |key: &str| std::env::var(key).unwrap_or_default();
    let fixed_address = env("CARGO_CFG_TARGET_OS") == "linux"
        && env("CARGO_CFG_TARGET_ENV") == "gnu"
        && !env("CARGO_CFG_TARGET_FEATURE").split(',').any(|f| f == "crt-static")
        && env("MOTTRACK_PIE") != "1";
    if fixed_address {
        println!("cargo::rustc-link-arg-bins=-no-pie");
    }
    let required = std::env::var("MOTTRACK_REQUIRE_SHARED").is_ok_and(|v| v == "1");
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".to_string());
    let shared = Path::new(&manifest).join("../shared");
    let present = shared.join("data").is_dir() && shared.join("reference").is_dir();
    if !required && !present {
        println!("cargo::rustc-cfg=no_shared");
    }
}

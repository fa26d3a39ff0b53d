//! Pins the output of every built-in Deep SORT-family variant (`baseline`, `dice`,
//! `dice-memory`) before the tracker is reshaped into stages: the bundled benchmark's files
//! are committed under `tests/golden/synth/`, the real MOT17 sequences (whose data may not be
//! copied into the project) by their row count and a 64-bit FNV-1a digest of the whole file.
//! The goldens were made by commit 2866ecb's code; a refactor must keep every one of them.
//! And the README's comparison tables are asserted against what `mottrack run` prints.

mod common;
use common::{bundled_run, mot17_run, mottrack, root, shared};

const VARIANTS: [&str; 3] = ["baseline", "dice", "dice-memory"];

/// FNV-1a, 64 bit: a digest that needs no extra crate; any changed byte changes it.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    hash
}

#[test]
fn every_variant_reproduces_its_committed_golden_on_the_bundled_benchmark() {
    let out = tempfile::tempdir().unwrap();
    bundled_run(out.path(), &["--quiet", "--no-eval"]).assert().success();
    for variant in VARIANTS {
        for sequence in ["SYNTH-01", "SYNTH-02", "SYNTH-03"] {
            let file = format!("{variant}/{sequence}.txt");
            let ours = std::fs::read(out.path().join(&file)).unwrap();
            let golden = std::fs::read(root().join("tests/golden/synth").join(&file)).unwrap();
            assert!(!golden.is_empty());
            assert!(ours == golden, "{file} differs from tests/golden/synth/{file}");
        }
    }
}

/// (variant, sequence, rows, FNV-1a digest of the result file) made by commit 2866ecb.
const MOT17_GOLDENS: &[(&str, &str, usize, u64)] = include!("golden/mot17_digests.in");

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn every_variant_reproduces_its_pinned_digest_on_real_mot17_sequences() {
    let Some(shared) = shared() else { return };
    let out = tempfile::tempdir().unwrap();
    mot17_run(&shared, out.path(), &["--quiet", "--no-eval"]).assert().success();
    assert_eq!(MOT17_GOLDENS.len(), 9);
    for &(variant, sequence, rows, digest) in MOT17_GOLDENS {
        let bytes = std::fs::read(out.path().join(variant).join(format!("{sequence}.txt"))).unwrap();
        let ours_rows = bytes.iter().filter(|&&b| b == b'\n').count();
        assert_eq!(ours_rows, rows, "{variant}/{sequence}: row count");
        assert_eq!(fnv1a(&bytes), digest, "{variant}/{sequence}: the file differs from the pinned golden");
    }
}

/// The fenced block of the README that starts with a line beginning with `first`.
fn readme_block(first: &str) -> String {
    let readme = std::fs::read_to_string(root().join("docs/trackers.md")).unwrap();
    let start =
        readme.find(&format!("\n{first}")).unwrap_or_else(|| panic!("docs/trackers.md has no line {first:?}")) + 1;
    let end = start + readme[start..].find("\n```").expect("the block ends") + 1;
    readme[start..end].to_string()
}

#[test]
fn the_readme_table_of_the_bundled_benchmark_is_what_run_prints() {
    let out = tempfile::tempdir().unwrap();
    let output = common::succeeds(mottrack().current_dir(root()).args(["run", "--quiet", "--out"]).arg(out.path()));
    let printed = String::from_utf8(output.stdout).unwrap();
    let expected = readme_block("Benchmark: MOT17 rules (the sequence names match no benchmark");
    assert_eq!(printed, expected, "the README's first table no longer matches `mottrack run`");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn the_readme_table_of_the_mot17_train_sequences_is_what_run_prints() {
    let Some(shared) = shared() else { return };
    let out = tempfile::tempdir().unwrap();
    let output = common::succeeds(&mut mot17_run(&shared, out.path(), &["--quiet"]));
    let printed = String::from_utf8(output.stdout).unwrap();
    let expected = readme_block("Benchmark: MOT17 rules (inferred from the sequence names)");
    assert_eq!(printed, expected, "the README's MOT17 table no longer matches `mottrack run`");
}

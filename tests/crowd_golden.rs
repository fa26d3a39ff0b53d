//! The baseline is byte-identical to the reference Deep SORT program (nwojke/deep_sort
//! f08cf1d, evaluate_motchallenge defaults, stable argsort in its NMS) on crowds of 50, 100
//! and 200 people per frame (300 frames each). The inputs are not committed: the test
//! regenerates them with `mottrack synth --crowd K --frames 300 --seed K` and checks their
//! digests first (so a changed generator is told apart from a changed tracker); the
//! reference outputs are `tests/golden/crowd/CROWD-K.txt.gz`.

mod common;
use common::run_command;

/// Frames of every golden crowd.
const FRAMES: u32 = 300;

/// FNV-1a (64 bits) of `bytes`: a dependency-free digest of the regenerated inputs.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// The first line where `ours` and `expected` differ, with its frame, for the failure message.
fn first_difference(ours: &str, expected: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (ours.lines().collect(), expected.lines().collect());
    let index = a.iter().zip(&b).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
    let frame = |line: Option<&&str>| line.and_then(|l| l.split(',').next()).unwrap_or("-").to_string();
    format!(
        "first difference at line {} (frame {}): ours {:?}, reference {:?} ({} vs {} lines)",
        index + 1,
        frame(b.get(index).or(a.get(index))),
        a.get(index),
        b.get(index),
        a.len(),
        b.len()
    )
}

/// Regenerates `CROWD-K` (seed K), checks the input digests, runs the baseline on it and
/// compares with the reference output byte for byte.
fn check_crowd(people: usize, digests: [(&str, u64); 4]) {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    common::synth_crowd(&data, people as u32, FRAMES);
    let name = format!("CROWD-{people}");
    let mut actual = Vec::new();
    for (relative, _) in digests {
        let path = data.join(relative.replace("{name}", &name));
        actual.push((relative, fnv1a(&std::fs::read(&path).unwrap())));
    }
    assert_eq!(actual, digests, "the regenerated {name} inputs changed: the goldens were made from other inputs");
    let out = dir.path().join("out");
    run_command(
        &data.join("train"),
        &data.join("detections"),
        &out,
        &["--variant", "baseline", "--quiet", "--no-eval"],
    )
    .assert()
    .success();
    let ours = std::fs::read(out.join("baseline").join(format!("{name}.txt"))).unwrap();
    let expected = common::golden_gz(&format!("crowd/CROWD-{people}.txt.gz"));
    assert!(
        ours == expected,
        "{name}: the baseline differs from the reference Deep SORT output; {}",
        first_difference(&String::from_utf8_lossy(&ours), &String::from_utf8_lossy(&expected))
    );
}

#[test]
fn baseline_is_byte_identical_to_reference_deep_sort_on_a_crowd_of_50() {
    check_crowd(50, DIGESTS_50);
}

#[test]
fn baseline_is_byte_identical_to_reference_deep_sort_on_a_crowd_of_100() {
    check_crowd(100, DIGESTS_100);
}

#[test]
fn baseline_is_byte_identical_to_reference_deep_sort_on_a_crowd_of_200() {
    check_crowd(200, DIGESTS_200);
}

#[test]
fn the_difference_report_names_the_first_differing_frame() {
    let message = first_difference("1,1,a\n2,1,b\n3,1,c\n", "1,1,a\n2,1,x\n3,1,c\n");
    assert!(message.starts_with("first difference at line 2 (frame 2)"), "{message}");
    assert!(first_difference("1,1,a\n", "1,1,a\n4,2,b\n").contains("line 2 (frame 4)"));
}

const DIGESTS_50: [(&str, u64); 4] = [
    ("detections/{name}.npy", 0x28ac89981d398a47),
    ("train/{name}/det/det.txt", 0x19f6da8d5651f7e7),
    ("train/{name}/gt/gt.txt", 0x827ec1ffe5681565),
    ("train/{name}/seqinfo.ini", 0xd2e119a4f2bab8ba),
];
const DIGESTS_100: [(&str, u64); 4] = [
    ("detections/{name}.npy", 0xaffa660988faca61),
    ("train/{name}/det/det.txt", 0x573842091d45f2b8),
    ("train/{name}/gt/gt.txt", 0x7742fc56ebed13d1),
    ("train/{name}/seqinfo.ini", 0x3c8dc5ace5d79d14),
];
const DIGESTS_200: [(&str, u64); 4] = [
    ("detections/{name}.npy", 0xd4494fdd7f54665d),
    ("train/{name}/det/det.txt", 0xa3ff49579d75ee38),
    ("train/{name}/gt/gt.txt", 0x5033616b14e313c6),
    ("train/{name}/seqinfo.ini", 0xae680b99b7881a2f),
];

//! `mottrack run` on inputs whose size or values would make time or memory explode: every
//! case ends with one clear line, or runs like the ordinary case (huge boxes, ids, frames and
//! an `.npy` frame of 40 000 rows). Their times are measured by `scripts/bench_limits.sh`, not asserted here.

mod common;
use common::{mottrack, run_command, stderr_of, write_npy};
use std::path::{Path, PathBuf};

const D: usize = 4;

/// A temp benchmark with `train/<SEQ>/seqinfo.ini` per sequence and `dets/<SEQ>.npy`.
struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Self {
        Self { dir: tempfile::tempdir().unwrap() }
    }

    fn path(&self, relative: &str) -> PathBuf {
        self.dir.path().join(relative)
    }

    fn sequence(&self, name: &str, frames: u32) {
        let seq = self.path(&format!("train/{name}"));
        std::fs::create_dir_all(&seq).unwrap();
        std::fs::write(
            seq.join("seqinfo.ini"),
            format!("[Sequence]\nname={name}\nframeRate=30\nseqLength={frames}\nimWidth=1920\nimHeight=1080\n"),
        )
        .unwrap();
    }

    fn detections(&self, name: &str, rows: &[Vec<f64>]) {
        let values: Vec<f64> = rows.concat();
        write_npy(&self.path(&format!("dets/{name}.npy")), "<f8", false, &[rows.len(), 10 + D], &values);
    }

    fn run(&self, extra: &[&str]) -> assert_cmd::Command {
        let mut command = run_command(&self.path("train"), &self.path("dets"), &self.path("out"), extra);
        command.args(["--variant", "baseline", "--quiet", "--no-eval", "--feature-dim", "4"]);
        command
    }
}

fn row(frame: f64, x: f64, y: f64) -> Vec<f64> {
    let mut r = vec![frame, -1.0, x, y, 20.0, 40.0, 0.9, -1.0, -1.0, -1.0];
    r.extend([1.0, 0.5, 0.25, 0.125]);
    r
}

/// 40 000 detections in each of two frames: the second frame's overlap stage would need a
/// 40 000 x 40 000 dense matrix (12.8 GB).
fn big_crowd() -> Vec<Vec<f64>> {
    (1..=2)
        .flat_map(|frame| {
            (0..40_000).map(move |i| row(f64::from(frame), f64::from(i % 200) * 25.0, f64::from(i / 200) * 45.0))
        })
        .collect()
}

/// A `.npy` whose version-2 header announces `length` bytes of `header`.
fn write_raw_npy(path: &Path, header: &[u8]) {
    let mut bytes = b"\x93NUMPY\x02\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u32).to_le_bytes());
    bytes.extend_from_slice(header);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn a_16_mb_npy_header_is_refused_before_it_is_read() {
    let fixture = Fixture::new();
    fixture.sequence("SEQ-01", 10);
    // 16 MB of unbalanced brackets: quadratic for a backtracking parser.
    let mut header = b"{'descr': '<f8', 'fortran_order': False, 'shape': ".to_vec();
    header.resize(16 << 20, b'(');
    write_raw_npy(&fixture.path("dets/SEQ-01.npy"), &header);
    let output = fixture.run(&["--seq", "SEQ-01"]).assert().failure().get_output().clone();
    let stderr = stderr_of(&output);
    assert!(stderr.contains("SEQ-01.npy: not a valid .npy file: the header is 16777216 bytes long"), "{stderr}");
    assert!(stderr.contains("10000"), "{stderr}");
    assert!(stderr.lines().count() <= 3 && stderr.len() < 600, "one short message: {stderr}");
}

#[test]
fn a_malformed_header_under_the_limit_fails_in_linear_time_with_one_line() {
    let fixture = Fixture::new();
    fixture.sequence("SEQ-01", 10);
    for header in [
        [&b"{'descr': '<f8', 'fortran_order': False, 'shape': "[..], &[b'('; 9900][..]].concat(),
        [&b"{'descr': ["[..], &[b'['; 9900][..]].concat(),
        [&b"{'descr': '"[..], &[b'x'; 9900][..]].concat(),
        b"{'descr': '<f8', 'fortran_order': False, 'shape': (3, 14), 'extra': 1}".to_vec(),
        b"{'descr': '<f8', 'fortran_order': False}".to_vec(),
    ] {
        write_raw_npy(&fixture.path("dets/SEQ-01.npy"), &header);
        let output = common::fails(&mut fixture.run(&["--seq", "SEQ-01"]));
        let stderr = stderr_of(&output);
        assert!(stderr.contains("SEQ-01.npy: not a valid .npy file: "), "{stderr}");
        assert!(stderr.len() < 600 && !stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn a_frame_of_one_and_a_half_is_not_an_integer() {
    let fixture = Fixture::new();
    fixture.sequence("SEQ-01", 10);
    fixture.detections("SEQ-01", &[row(1.0, 10.0, 10.0), row(1.5, 10.0, 10.0)]);
    let output = common::fails(&mut fixture.run(&["--seq", "SEQ-01"]));
    let stderr = stderr_of(&output);
    assert!(stderr.contains("SEQ-01.npy: row 2: frame 1.5 (column 1) is not an integer"), "{stderr}");
}

#[test]
fn max_age_and_cascade_depth_of_ten_thousand_run_on_the_bundled_benchmark() {
    // The bundled benchmark (data/synth), baseline, one thread: max_age and cascade_depth at
    // the top of their range (10 000). That this costs about what the defaults (30) cost is
    // measured by scripts/bench_limits.sh.
    let out = tempfile::tempdir().unwrap();
    mottrack()
        .current_dir(common::root())
        .args(["run", "--variant", "baseline", "--threads", "1", "--quiet", "--no-eval", "--out"])
        .arg(out.path())
        .args(["--set", "lifecycle.max_age=10000", "--set", "stages.0.cascade_depth=10000"])
        .assert()
        .success();
    // `--set` runs a changed copy of baseline under a new name.
    for sequence in ["SYNTH-01", "SYNTH-02", "SYNTH-03"] {
        let file = out.path().join(format!("baseline+max_age=10000+cascade_depth=10000/{sequence}.txt"));
        assert!(std::fs::metadata(&file).unwrap().len() > 0, "{} is written", file.display());
    }
}

#[test]
fn forty_thousand_detections_in_one_frame_fail_that_sequence_alone() {
    let fixture = Fixture::new();
    // BIG: 40 000 detections in each of two frames; the second frame's overlap stage would
    // need a 40 000 x 40 000 dense matrix (12.8 GB).
    fixture.sequence("BIG-01", 2);
    fixture.detections("BIG-01", &big_crowd());
    fixture.sequence("SMALL-01", 3);
    fixture.detections("SMALL-01", &[row(1.0, 10.0, 10.0), row(2.0, 11.0, 10.0), row(3.0, 12.0, 10.0)]);
    // Every tracker (the default): each one's BIG-01 job fails alone, SMALL-01 is written.
    let output = run_command(&fixture.path("train"), &fixture.path("dets"), &fixture.path("out"), &[])
        .args(["--seq", "BIG-01,SMALL-01", "--quiet", "--no-eval", "--feature-dim", "4"])
        .assert()
        .failure()
        .get_output()
        .clone();
    let stderr = stderr_of(&output);
    assert!(!stderr.contains("panicked") && !stderr.contains("memory allocation"), "{stderr}");
    for variant in ["baseline", "dice", "dice-memory", "strongsort", "sort", "bytetrack", "ocsort"] {
        let job = format!("{variant} / BIG-01");
        let line = stderr.lines().find(|l| l.contains(&job)).unwrap_or_else(|| panic!("{stderr}"));
        assert!(line.contains("40000 x 40000 cost matrix"), "{line}");
        assert!(line.contains("exceeds the limit of 67108864 entries"), "{line}");
        assert!(
            fixture.path(&format!("out/{variant}/SMALL-01.txt")).is_file(),
            "{variant}: the other sequence finishes"
        );
        assert!(!fixture.path(&format!("out/{variant}/BIG-01.txt")).exists());
    }
}

/// A run all of whose jobs fail writes nothing: no result, no temporary file, and neither the
/// variant folders its jobs had started writing into nor the results folder it created are
/// left behind; a variant folder that was there stays.
#[test]
fn a_run_whose_every_job_fails_leaves_no_folder_behind() {
    let fixture = Fixture::new();
    fixture.sequence("BIG-01", 2);
    fixture.detections("BIG-01", &big_crowd());
    let run = |out: &str| {
        run_command(&fixture.path("train"), &fixture.path("dets"), &fixture.path(out), &[])
            .args(["--seq", "BIG-01", "--variant", "sort,bytetrack", "--quiet", "--no-eval", "--feature-dim", "4"])
            .assert()
            .failure()
            .get_output()
            .clone()
    };
    let output = run("fresh");
    assert!(stderr_of(&output).contains("exceeds the limit"), "{}", stderr_of(&output));
    assert!(!fixture.path("fresh").exists(), "{}", stderr_of(&output));
    std::fs::create_dir_all(fixture.path("kept/sort")).unwrap();
    std::fs::write(fixture.path("kept/notes.md"), "mine").unwrap();
    run("kept");
    let mut left: Vec<String> = std::fs::read_dir(fixture.path("kept"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["notes.md", "sort"], "the folder that was there stays, bytetrack/ goes");
    assert_eq!(std::fs::read_dir(fixture.path("kept/sort")).unwrap().count(), 0, "no temporary file");
}

//! `mottrack run` on inputs whose size or values would make time or memory explode: every
//! case ends quickly with one clear line, or runs as fast as the ordinary case (issue 13,
//! items 7, 8, 9 and 12's npy frame).

mod common;
use common::{mottrack, run_command, write_npy};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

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

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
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
    let start = Instant::now();
    let output = fixture.run(&["--seq", "SEQ-01"]).assert().failure().get_output().clone();
    assert!(start.elapsed() < Duration::from_secs(1), "took {:?}", start.elapsed());
    let stderr = stderr(&output);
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
        let start = Instant::now();
        let output = fixture.run(&["--seq", "SEQ-01"]).assert().failure().code(1).get_output().clone();
        assert!(start.elapsed() < Duration::from_secs(1), "took {:?}", start.elapsed());
        let stderr = stderr(&output);
        assert!(stderr.contains("SEQ-01.npy: not a valid .npy file: "), "{stderr}");
        assert!(stderr.len() < 600 && !stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn a_frame_of_one_and_a_half_is_not_an_integer() {
    let fixture = Fixture::new();
    fixture.sequence("SEQ-01", 10);
    fixture.detections("SEQ-01", &[row(1.0, 10.0, 10.0), row(1.5, 10.0, 10.0)]);
    let output = fixture.run(&["--seq", "SEQ-01"]).assert().failure().code(1).get_output().clone();
    let stderr = stderr(&output);
    assert!(stderr.contains("SEQ-01.npy: row 2: frame 1.5 (column 1) is not an integer"), "{stderr}");
}

/// Wall time of one successful run of `command`.
fn time(mut command: assert_cmd::Command) -> Duration {
    let start = Instant::now();
    command.assert().success();
    start.elapsed()
}

#[test]
fn the_cascade_costs_the_same_with_max_age_ten_thousand() {
    // The bundled benchmark (data/synth), baseline, one thread: max_age and cascade_depth at
    // the top of their range (10 000) against the defaults (30).
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let out = tempfile::tempdir().unwrap();
    let run = |extra: &'static [&'static str], folder: &'static str| {
        let data = data.clone();
        let out = out.path().join(folder);
        move || {
            let mut command = mottrack();
            command.current_dir(data.parent().unwrap()).args(["run", "--variant", "baseline", "--threads", "1"]);
            command.args(["--quiet", "--no-eval", "--force", "--out"]).arg(&out).args(extra);
            command
        }
    };
    const LONG: &[&str] = &["--set", "lifecycle.max_age=10000", "--set", "stages.0.cascade_depth=10000"];
    // Interleaved, and the fastest of each: the other tests and builds load the machine.
    let (mut default, mut deep) = (Duration::MAX, Duration::MAX);
    let (default_run, deep_run) = (run(&[], "default"), run(LONG, "deep"));
    for _ in 0..7 {
        default = default.min(time(default_run()));
        deep = deep.min(time(deep_run()));
    }
    assert!(deep < default * 2 + Duration::from_millis(30), "max_age 10000: {deep:?}, default: {default:?}");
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
    let start = Instant::now();
    let output = run_command(&fixture.path("train"), &fixture.path("dets"), &fixture.path("out"), &[])
        .args(["--seq", "BIG-01,SMALL-01", "--quiet", "--no-eval", "--feature-dim", "4"])
        .assert()
        .failure()
        .get_output()
        .clone();
    let elapsed = start.elapsed();
    let stderr = stderr(&output);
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
    assert!(elapsed < Duration::from_secs(90), "took {elapsed:?}");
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
    assert!(stderr(&output).contains("exceeds the limit"), "{}", stderr(&output));
    assert!(!fixture.path("fresh").exists(), "{}", stderr(&output));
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

//! `mottrack run` on bad input: one clear line naming the file (and row or line), a
//! non-zero exit, and no result file.

mod common;
use common::{mottrack, run_command, write_npy};
use std::path::{Path, PathBuf};

const D: usize = 4;

/// A temp benchmark: `train/SEQ-01/seqinfo.ini` (10 frames) and `dets/SEQ-01.npy`.
struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        let seq = dir.path().join("train/SEQ-01");
        std::fs::create_dir_all(&seq).unwrap();
        std::fs::write(
            seq.join("seqinfo.ini"),
            "[Sequence]\nname=SEQ-01\nframeRate=30\nseqLength=10\nimWidth=640\nimHeight=480\n",
        )
        .unwrap();
        let fixture = Self { dir };
        fixture.write_detections(&[row(1.0), row(2.0), row(3.0)]);
        fixture
    }

    fn path(&self, relative: &str) -> PathBuf {
        self.dir.path().join(relative)
    }

    fn write_detections(&self, rows: &[Vec<f64>]) {
        let values: Vec<f64> = rows.concat();
        let columns = rows.first().map_or(10 + D, Vec::len);
        write_npy(&self.path("dets/SEQ-01.npy"), "<f8", false, &[rows.len(), columns], &values);
    }

    /// `mottrack run` on this fixture with `extra` arguments.
    fn command(&self, extra: &[&str]) -> assert_cmd::Command {
        run_command(&self.path("train"), &self.path("dets"), &self.path("out"), extra)
    }

    /// `mottrack run` of baseline on this fixture.
    fn baseline(&self) -> assert_cmd::Command {
        self.command(&["--variant", "baseline", "--feature-dim", "4", "--quiet"])
    }

    fn run(&self) -> assert_cmd::assert::Assert {
        self.baseline().assert()
    }

    /// Runs, expects failure with one error line containing every `needle`, and no result.
    fn fails_with(&self, needles: &[&str]) {
        common::fails_with(&mut self.baseline(), needles);
        assert!(!self.path("out/baseline/SEQ-01.txt").exists(), "a result file was left behind");
    }
}

fn row(frame: f64) -> Vec<f64> {
    vec![frame, -1.0, 10.0, 20.0, 30.0, 60.0, 0.9, -1.0, -1.0, -1.0, 1.0, 0.0, 0.0, 0.0]
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

#[test]
fn run_succeeds_on_the_valid_fixture() {
    let fixture = Fixture::new();
    fixture.run().success();
    assert!(fixture.path("out/baseline/SEQ-01.txt").exists());
}

#[test]
fn run_rejects_a_malformed_seqinfo_line() {
    let fixture = Fixture::new();
    std::fs::write(fixture.path("train/SEQ-01/seqinfo.ini"), "[Sequence]\nname=SEQ-01\nseqLength=ten\n").unwrap();
    let output = common::fails(&mut fixture.baseline());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("seqinfo.ini:3: seqLength must be a non-negative integer"), "{stderr}");
}

#[test]
fn run_rejects_a_seqinfo_line_without_a_value() {
    let fixture = Fixture::new();
    std::fs::write(fixture.path("train/SEQ-01/seqinfo.ini"), "[Sequence]\nseqLength=10\nname\n").unwrap();
    let output = common::fails(&mut fixture.baseline());
    assert!(String::from_utf8_lossy(&output.stderr).contains("seqinfo.ini:3: expected key=value"));
}

#[test]
fn run_rejects_a_wrong_column_count() {
    let fixture = Fixture::new();
    let mut short = row(1.0);
    short.pop();
    short.pop();
    fixture.write_detections(&[short]);
    fixture.fails_with(&["SEQ-01.npy", "expected 14 (10 + 4) or 11 (7 + 4) columns, found 12", "--feature-dim"]);
}

#[test]
fn run_rejects_a_one_dimensional_npy() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f8", false, &[14], &row(1.0));
    fixture.fails_with(&["SEQ-01.npy", "expected a 2-D matrix, found shape [14]"]);
}

#[test]
fn run_rejects_an_integer_npy() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<i4", false, &[1, 14], &row(1.0));
    fixture.fails_with(&["SEQ-01.npy", "expected dtype <f8 or <f4, found <i4"]);
}

#[test]
fn run_rejects_a_fortran_order_npy() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f8", true, &[1, 14], &row(1.0));
    fixture.fails_with(&["SEQ-01.npy", "Fortran-order"]);
}

#[test]
fn run_accepts_float32_detections() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f4", false, &[2, 14], &[row(1.0), row(2.0)].concat());
    fixture.run().success();
}

#[test]
fn run_rejects_nan_and_names_the_row() {
    let fixture = Fixture::new();
    let mut bad = row(2.0);
    bad[5] = f64::NAN;
    fixture.write_detections(&[row(1.0), bad]);
    fixture.fails_with(&["SEQ-01.npy: row 2: non-finite value NaN in column 6"]);
}

#[test]
fn run_rejects_infinite_features() {
    let fixture = Fixture::new();
    let mut bad = row(2.0);
    bad[12] = f64::INFINITY;
    fixture.write_detections(&[bad]);
    fixture.fails_with(&["SEQ-01.npy: row 1: non-finite value inf in column 13"]);
}

#[test]
fn run_rejects_a_frame_out_of_range() {
    let fixture = Fixture::new();
    fixture.write_detections(&[row(1.0), row(11.0)]);
    fixture.fails_with(&["SEQ-01.npy: row 2: frame 11 is outside the sequence's frames 1..=10"]);
    fixture.write_detections(&[row(0.0)]);
    fixture.fails_with(&["SEQ-01.npy: row 1: frame 0 is outside"]);
}

#[test]
fn run_rejects_an_empty_detection_file() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f8", false, &[0, 14], &[]);
    fixture.fails_with(&["SEQ-01.npy", "holds no detections"]);
    std::fs::write(fixture.path("dets/SEQ-01.npy"), b"").unwrap();
    fixture.fails_with(&["SEQ-01.npy", "not a valid .npy file"]);
}

#[test]
fn run_says_where_it_looked_for_a_missing_npy() {
    let fixture = Fixture::new();
    std::fs::remove_file(fixture.path("dets/SEQ-01.npy")).unwrap();
    fixture.fails_with(&[&display(&fixture.path("dets/SEQ-01.npy")), "detection file not found"]);
}

#[test]
fn run_says_where_it_looked_for_a_missing_seqinfo() {
    let fixture = Fixture::new();
    std::fs::remove_file(fixture.path("train/SEQ-01/seqinfo.ini")).unwrap();
    let output = common::fails(&mut fixture.command(&["--variant", "baseline", "--quiet", "--seq", "SEQ-01"]));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&display(&fixture.path("train/SEQ-01/seqinfo.ini"))), "{stderr}");
    assert!(!fixture.path("out/baseline/SEQ-01.txt").exists());
}

#[test]
fn run_rejects_a_missing_sequence_by_name() {
    let fixture = Fixture::new();
    let output = fixture.run().get_output().clone();
    assert!(output.status.success());
    let output = common::fails(
        mottrack().args(["run", "--quiet", "--seq", "NOPE-01"]).arg("--mot-dir").arg(fixture.path("train")),
    );
    assert!(String::from_utf8_lossy(&output.stderr).contains("sequence NOPE-01 not found"));
}

#[test]
fn a_missing_input_stops_the_run_before_any_work_unless_skip_missing() {
    let fixture = Fixture::new();
    let seq = fixture.path("train/SEQ-02");
    std::fs::create_dir_all(&seq).unwrap();
    std::fs::write(seq.join("seqinfo.ini"), "[Sequence]\nname=SEQ-02\nseqLength=10\n").unwrap();
    // SEQ-02 has no detection file (and --detections was given: that is an error, not a skip).
    let output = common::fails(&mut fixture.baseline());
    assert!(!fixture.path("out").exists(), "nothing is written, not even a folder");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("SEQ-02.npy: detection file not found") && stderr.contains("--skip-missing"), "{stderr}");
    let output = common::succeeds(&mut fixture.command(&[
        "--variant",
        "baseline",
        "--feature-dim",
        "4",
        "--quiet",
        "--skip-missing",
    ]));
    assert!(fixture.path("out/baseline/SEQ-01.txt").exists(), "the good sequence is written");
    assert!(!fixture.path("out/baseline/SEQ-02.txt").exists());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("note: not run (--skip-missing):") && stderr.contains("SEQ-02.npy"), "{stderr}");
}

#[test]
fn run_rejects_an_invalid_config() {
    let fixture = Fixture::new();
    std::fs::write(fixture.path("bad.toml"), "name = \"x\"\n").unwrap();
    let output = common::fails(
        mottrack()
            .args(["run", "--quiet", "--config"])
            .arg(fixture.path("bad.toml"))
            .arg("--mot-dir")
            .arg(fixture.path("train")),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("bad.toml") && stderr.contains("missing field"), "{stderr}");
}

#[test]
fn run_rejects_a_truncated_npy() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f8", false, &[2, 14], &row(1.0));
    fixture.fails_with(&[
        "SEQ-01.npy",
        "truncated data: the header announces 2 rows of 14 values, the data ends in row 2",
    ]);
}

#[test]
fn run_rejects_degenerate_and_absurd_boxes() {
    let fixture = Fixture::new();
    let mut tiny = row(1.0);
    tiny[4] = 1e-170;
    tiny[5] = 1e-170;
    fixture.write_detections(&[tiny]);
    fixture.fails_with(&["SEQ-01.npy: row 1: box width and height must be positive"]);
    let mut huge = row(1.0);
    huge[2] = 1e155;
    fixture.write_detections(&[row(1.0), huge]);
    fixture.fails_with(&["SEQ-01.npy: row 2: box x = 1e155 lies beyond 1e7 pixels"]);
}

#[test]
fn run_rejects_an_absurd_sequence_length() {
    let fixture = Fixture::new();
    std::fs::write(fixture.path("train/SEQ-01/seqinfo.ini"), "[Sequence]\nname=SEQ-01\nseqLength=4000000000\n")
        .unwrap();
    let output = common::fails(&mut fixture.baseline());
    assert!(String::from_utf8_lossy(&output.stderr).contains("seqLength 4000000000 is larger than 1000000 frames"));
}

#[test]
fn run_rejects_a_header_announcing_more_rows_than_the_file_holds() {
    let fixture = Fixture::new();
    write_npy(&fixture.path("dets/SEQ-01.npy"), "<f8", false, &[1 << 40, 14], &row(1.0));
    fixture.fails_with(&["SEQ-01.npy", "truncated data: the header announces 1099511627776 rows of 14 values"]);
}

#[test]
fn run_refuses_to_mix_results_of_two_configs_in_one_folder() {
    let fixture = Fixture::new();
    fixture.run().success();
    let config = std::fs::read_to_string(format!("{}/configs/baseline.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let changed = config.replace("max_age = 30", "max_age = 5");
    assert_ne!(changed, config);
    std::fs::write(fixture.path("changed.toml"), changed).unwrap();
    let before = std::fs::read(fixture.path("out/baseline/config.toml")).unwrap();
    let config_path = fixture.path("changed.toml");
    let output = common::fails(&mut fixture.command(&[
        "--feature-dim",
        "4",
        "--quiet",
        "--config",
        config_path.to_str().unwrap(),
    ]));
    assert!(String::from_utf8_lossy(&output.stderr).contains("holds results of a different config"));
    assert_eq!(std::fs::read(fixture.path("out/baseline/config.toml")).unwrap(), before, "the old config is kept");
    // The same config again is fine.
    fixture.run().success();
}

/// [`common::run_after_the_check`] of a baseline run on the fixture: the job's outcome.
fn run_after_the_check(fixture: &Fixture, change: impl FnOnce(&Path)) -> Result<PathBuf, String> {
    common::run_after_the_check(fixture.dir.path(), &["baseline"], D, change).remove(0)
}

#[test]
fn a_detection_file_rewritten_between_the_check_and_the_job_is_refused() {
    // Rewritten with the same frames but another box, and a later modification time: only
    // the size and time the check saw (its stamp) can tell, and they no longer match.
    let fixture = Fixture::new();
    let outcome = run_after_the_check(&fixture, |path| {
        let modified = std::fs::metadata(path).unwrap().modified().unwrap();
        let mut moved = row(2.0);
        moved[2] = 11.0;
        fixture.write_detections(&[row(1.0), moved, row(3.0)]);
        let later = modified + std::time::Duration::from_secs(2);
        std::fs::File::options().write(true).open(path).unwrap().set_modified(later).unwrap();
        assert_eq!(std::fs::metadata(path).unwrap().modified().unwrap(), later);
    });
    let error = outcome.unwrap_err();
    assert!(error.contains("changed after it was checked; run again"), "{error}");
    assert!(error.contains(&display(&fixture.path("dets/SEQ-01.npy"))), "{error}");
    assert!(!fixture.path("out/baseline/SEQ-01.txt").exists(), "a result file was left behind");

    // Rewritten with another frame order, same size, and the old modification time put
    // back, so the stamp matches: each row's frame is checked against the check's, and the
    // job still refuses instead of tracking the wrong frames.
    let fixture = Fixture::new();
    let outcome = run_after_the_check(&fixture, |path| {
        let before = std::fs::metadata(path).unwrap();
        fixture.write_detections(&[row(2.0), row(1.0), row(3.0)]);
        std::fs::File::options().write(true).open(path).unwrap().set_modified(before.modified().unwrap()).unwrap();
        let after = std::fs::metadata(path).unwrap();
        assert_eq!((after.len(), after.modified().unwrap()), (before.len(), before.modified().unwrap()));
    });
    let error = outcome.unwrap_err();
    assert!(error.contains("changed after it was checked; run again"), "{error}");
    assert!(!fixture.path("out/baseline/SEQ-01.txt").exists(), "a result file was left behind");

    // Untouched, the same plan runs.
    let fixture = Fixture::new();
    assert!(run_after_the_check(&fixture, |_| {}).unwrap().is_file());
}

//! A run whose detection files are read through memory maps, as the `mottrack` binary reads
//! them: a file changed between the check and the job is refused by name before any page
//! of its map is touched. In its own test binary, because maps are enabled process-wide
//! (the binary's own bus-error handler is tested in src/main.rs).

mod common;
use common::write_npy;
use std::path::{Path, PathBuf};

const D: usize = 4;

fn row(frame: f64) -> Vec<f64> {
    vec![frame, -1.0, 10.0, 20.0, 30.0, 60.0, 0.9, -1.0, -1.0, -1.0, 1.0, 0.0, 0.0, 0.0]
}

/// `train/SEQ-01` (10 frames) and `dets/SEQ-01.npy`: planned with maps enabled (the file
/// must then be mapped), `change`d, then run by baseline and dice; the jobs' outcome (the
/// same for both).
fn run_after_the_check(dir: &Path, change: impl FnOnce(&Path)) -> Result<PathBuf, String> {
    // SAFETY: no test here touches a page of a truncated map (the jobs refuse a changed
    // file before reading it), so no bus error needs handling.
    unsafe { mottrack_data::io::map::enable() };
    let seq = dir.join("train/SEQ-01");
    std::fs::create_dir_all(&seq).unwrap();
    std::fs::write(
        seq.join("seqinfo.ini"),
        "[Sequence]\nname=SEQ-01\nframeRate=30\nseqLength=10\nimWidth=640\nimHeight=480\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("dets")).unwrap();
    let values: Vec<f64> = (1..=10).flat_map(|f| row(f64::from(f))).collect();
    write_npy(&dir.join("dets/SEQ-01.npy"), "<f8", false, &[10, 10 + D], &values);
    let mut outcomes = common::run_after_the_check(dir, &["baseline", "dice"], D, |path| {
        #[cfg(target_os = "linux")]
        {
            let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
            let shown = std::fs::canonicalize(path).unwrap();
            assert!(maps.contains(&*shown.to_string_lossy()), "the checked file is not mapped:\n{maps}");
        }
        change(path);
    });
    let (second, first) = (outcomes.pop().unwrap(), outcomes.pop().unwrap());
    assert_eq!(first.is_ok(), second.is_ok(), "{first:?} {second:?}");
    first
}

#[test]
fn a_mapped_detection_file_truncated_after_the_check_is_refused_by_name() {
    let temp = tempfile::tempdir().unwrap();
    let error = run_after_the_check(temp.path(), |path| {
        std::fs::File::options().write(true).open(path).unwrap().set_len(200).unwrap();
    })
    .unwrap_err();
    let path = temp.path().join("dets/SEQ-01.npy");
    assert!(error.contains("changed after it was checked; run again"), "{error}");
    assert!(error.contains(&path.display().to_string()), "{error}");
    assert!(!temp.path().join("out/baseline/SEQ-01.txt").exists(), "a result file was left behind");
}

#[test]
fn a_mapped_detection_file_rewritten_with_its_old_stamp_is_refused() {
    // Same size and modification time, other frames: the rows read from the map no longer
    // decode to the frames the check found.
    let temp = tempfile::tempdir().unwrap();
    let error = run_after_the_check(temp.path(), |path| {
        let before = std::fs::metadata(path).unwrap();
        let values: Vec<f64> = (1..=10).rev().flat_map(|f| row(f64::from(f))).collect();
        write_npy(path, "<f8", false, &[10, 10 + D], &values);
        std::fs::File::options().write(true).open(path).unwrap().set_modified(before.modified().unwrap()).unwrap();
    })
    .unwrap_err();
    assert!(error.contains("changed after it was checked; run again"), "{error}");
}

#[test]
fn an_unchanged_mapped_detection_file_runs() {
    let temp = tempfile::tempdir().unwrap();
    let result = run_after_the_check(temp.path(), |_| {}).unwrap();
    let rows = std::fs::read_to_string(&result).unwrap().lines().count();
    assert!(rows >= 5, "{rows} rows in {}", result.display());
}

//! A run's peak memory follows the people in a frame, not the number of frames.
//! In its own test binary, so that no other test's buffers are in this process when the
//! child forks (a child's peak memory includes its parent's resident memory at the fork).

mod common;
use common::{mottrack, stderr_of};

/// The detections are read one frame at a time and each frame's rows written as
/// soon as they are tracked, so a run's peak memory follows the people in a frame, not the
/// frames: 1500 frames of a 40-person crowd peak within a few MiB of 150 frames of it (when the
/// detections were held whole, the long run peaked 33 MB higher).
#[test]
fn a_runs_memory_follows_the_people_in_a_frame_not_the_frames() {
    let temp = tempfile::tempdir().unwrap();
    let mut peaks = Vec::new();
    for frames in [150, 1500] {
        let data = temp.path().join(format!("f{frames}"));
        let synth = mottrack()
            .args(["synth", "--crowd", "40", "--frames", &frames.to_string(), "--seed", "1", "--out"])
            .arg(&data)
            .output()
            .unwrap();
        assert!(synth.status.success(), "{}", stderr_of(&synth));
        let (train, dets, out) = (data.join("train"), data.join("detections"), data.join("out"));
        let args: Vec<&std::ffi::OsStr> = ["run", "--variant", "baseline", "--threads", "1", "--quiet", "--no-eval"]
            .iter()
            .map(std::ffi::OsStr::new)
            .chain(["--mot-dir".as_ref(), train.as_os_str(), "--detections".as_ref(), dets.as_os_str()])
            .chain(["--out".as_ref(), out.as_os_str()])
            .collect();
        let (code, stderr, peak) = common::peak_memory_kib(&args);
        assert_eq!(code, Some(0), "{stderr}");
        let rows = std::fs::read_to_string(out.join("baseline/CROWD-40.txt")).unwrap().lines().count();
        assert!(rows > 30 * frames, "{rows} rows for {frames} frames");
        peaks.push(peak);
    }
    let (short, long) = (peaks[0], peaks[1]);
    assert!(long < short + (6 << 10), "peak {long} KiB for 1500 frames against {short} KiB for 150");
}

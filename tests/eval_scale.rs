//! The evaluator at MOT20 scale and beyond: memory grows with the
//! overlapping box pairs and the co-occurring id pairs, not with boxes x boxes or ids x ids.
//! Each case runs the `mottrack eval` binary in a child shell under a virtual-memory cap
//! (`ulimit -v`); the dense matrices of the old code (7.2 GB for one 30 000 x 30 000 frame,
//! 3.2 GB for 20 000 x 20 000 ids) cannot fit under it. Times are not asserted here:
//! `scripts/bench_limits.sh` measures the largest frames.

use std::path::Path;
use std::process::{Command, Output};

/// Address-space cap for one evaluation (KiB for `ulimit -v`): 1 GiB.
const MEMORY_CAP_KIB: u64 = 1 << 20;

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// One sequence `name` of `frames` frames under `root/mot`, its tracker file under
/// `root/results`.
fn sequence(root: &Path, name: &str, frames: usize, gt: &str, tracker: &str) {
    write(&root.join(format!("mot/{name}/seqinfo.ini")), &format!("[Sequence]\nname={name}\nseqLength={frames}\n"));
    write(&root.join(format!("mot/{name}/gt/gt.txt")), gt);
    write(&root.join(format!("results/{name}.txt")), tracker);
}

/// `mottrack eval` on `root` under the memory cap.
fn eval_capped(root: &Path) -> Output {
    let command = format!(
        "ulimit -v {MEMORY_CAP_KIB} && exec '{}' eval --mot-dir '{}' --results '{}' --benchmark MOT17 --threads 2 --quiet --trackeval-dir '{}'",
        env!("CARGO_BIN_EXE_mottrack"),
        root.join("mot").display(),
        root.join("results").display(),
        root.join("te").display(),
    );
    Command::new("sh").arg("-c").arg(&command).output().unwrap()
}

/// TrackEval's summary fields (`pedestrian_summary.txt`: a header line and a value line).
fn summary(root: &Path) -> std::collections::HashMap<String, f64> {
    let text = std::fs::read_to_string(root.join("te/results/pedestrian_summary.txt")).unwrap();
    let mut lines = text.lines();
    let names = lines.next().unwrap().split(' ');
    let values = lines.next().unwrap().split(' ').map(|v| v.parse::<f64>().unwrap());
    names.map(str::to_string).zip(values).collect()
}

/// A `cols x rows` grid of 20 x 20 gt boxes 30 px apart, one frame; each tracker box is its
/// gt box moved by (1, 1) (IoU 361/439), and every 7th is 31 px wide, reaching into its
/// right neighbour's gt box (IoU 361/659 with its own, 38/982 with the neighbour): small
/// components of competing pairs for the matcher, no large one.
fn grid_frame(frame: usize, first_id: usize, cols: usize, rows: usize) -> (String, String, Vec<f64>) {
    let (mut gt, mut tracker, mut ious) = (String::new(), String::new(), Vec::new());
    for r in 0..rows {
        for c in 0..cols {
            let k = r * cols + c;
            let id = first_id + k;
            let (x, y) = (30 * c, 30 * r);
            gt.push_str(&format!("{frame},{id},{x},{y},20,20,1,1,1\n"));
            let wide = k.is_multiple_of(7) && c + 1 < cols;
            let w = if wide { 31 } else { 20 };
            tracker.push_str(&format!("{frame},{id},{},{},{w},20,1,-1,-1,-1\n", x + 1, y + 1));
            ious.push(if wide { 361.0 / 659.0 } else { 361.0 / 439.0 });
        }
    }
    (gt, tracker, ious)
}

/// HOTA (in %) when every gt box is matched to its own tracker box with the given IoUs and
/// every id occurs once per pair: AssA = 1 wherever a pair passes, DetA = TP / (2N - TP).
fn expected_hota(ious: &[f64]) -> f64 {
    let n = ious.len() as f64;
    let mut total = 0.0;
    for a in 0..19 {
        let alpha = 0.05 * (a + 1) as f64;
        let tp = ious.iter().filter(|&&iou| iou >= alpha - 1e-9).count() as f64;
        if tp > 0.0 {
            total += (tp / (2.0 * n - tp)).sqrt();
        }
    }
    100.0 * total / 19.0
}

fn check_perfect(root: &Path, ious: &[f64], output: &Output) {
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let s = summary(root);
    let n = ious.len() as f64;
    assert_eq!((s["CLR_TP"], s["CLR_FN"], s["CLR_FP"], s["IDSW"]), (n, 0.0, 0.0, 0.0));
    assert_eq!((s["MOTA"], s["IDF1"], s["IDTP"]), (100.0, 100.0, n));
    assert!((s["HOTA"] - expected_hota(ious)).abs() < 6e-4, "HOTA {} vs {}", s["HOTA"], expected_hota(ious));
}

#[test]
fn one_frame_of_30000_gt_and_30000_tracker_boxes_fits_in_1_gib() {
    let dir = tempfile::tempdir().unwrap();
    let (gt, tracker, ious) = grid_frame(1, 1, 200, 150);
    sequence(dir.path(), "ONE", 1, &gt, &tracker);
    let output = eval_capped(dir.path());
    check_perfect(dir.path(), &ious, &output);
}

#[test]
fn twenty_thousand_gt_and_tracker_ids_fit_in_1_gib() {
    // 20 frames of 1000 boxes, every box a new id: 20 000 x 20 000 id pairs, 20 000 occur.
    let dir = tempfile::tempdir().unwrap();
    let (mut gt, mut tracker, mut ious) = (String::new(), String::new(), Vec::new());
    for frame in 1..=20 {
        let (g, t, i) = grid_frame(frame, 1 + (frame - 1) * 1000, 40, 25);
        gt.push_str(&g);
        tracker.push_str(&t);
        ious.extend(i);
    }
    sequence(dir.path(), "IDS", 20, &gt, &tracker);
    let output = eval_capped(dir.path());
    check_perfect(dir.path(), &ious, &output);
}

/// Runs the scene with a `BIG` sequence (`gt`, `tracker`) and a small one, and
/// returns stderr, checking exit status 1, no panic, SMALL evaluated and reported, and no
/// COMBINED row or TrackEval files for the tracker that has a failed sequence.
fn eval_failing(gt: &str, tracker: &str) -> (String, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let frames = gt.lines().filter_map(|l| l.split(',').next()?.parse::<usize>().ok()).max().unwrap_or(1);
    sequence(dir.path(), "BIG", frames, gt, tracker);
    let (small_gt, small_tracker, _) = grid_frame(1, 1, 10, 10);
    sequence(dir.path(), "SMALL", 1, &small_gt, &small_tracker);
    let output = eval_capped(dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    let stdout = String::from_utf8_lossy(&output.stdout).to_string();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    // The 100 boxes of SMALL, each matched to its own tracker box: MOTA 100.00.
    let small: Vec<&str> = stdout.lines().filter(|l| l.starts_with("SMALL ")).collect();
    assert_eq!(small.len(), 1, "{stdout}");
    assert!(small[0].contains(" 100.00 "), "{stdout}");
    assert!(!stdout.lines().any(|l| l.starts_with("BIG") || l.starts_with("COMBINED")), "{stdout}");
    assert!(stdout.ends_with("note: COMBINED left out for results (not evaluated: BIG)\n"), "{stdout}");
    assert!(!dir.path().join("te").exists(), "no TrackEval files for an incomplete tracker");
    (stderr, dir.path().join("results/BIG.txt"))
}

#[test]
fn a_frame_with_too_many_overlapping_pairs_fails_alone_with_its_size_and_the_limit() {
    // 4100 identical gt boxes and 4100 identical tracker boxes in one frame: every one of
    // the 4100^2 pairs overlaps, more than the limit of 2^21 stored pairs per frame.
    let n = 4100;
    let gt: String = (1..=n).map(|id| format!("1,{id},10,10,20,40,1,1,1\n")).collect();
    let tracker: String = (1..=n).map(|id| format!("1,{id},10,10,20,40,1,-1,-1,-1\n")).collect();
    let (stderr, big) = eval_failing(&gt, &tracker);
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {}: sequence BIG: too large to evaluate: frame 1: more than 2097152 overlapping box pairs (4100 gt x 4100 tracker boxes)",
            big.display()
        )
    );
}

#[test]
fn a_frame_too_large_for_the_solver_fails_alone_with_its_size_and_the_limit() {
    // 4100 gt and 4100 tracker boxes (4100^2 cells, more than 2^24): 3800 of each on a
    // grid, each gt box with its own tracker box, and 300 identical ones, a 300 x 300
    // component of ties that only the full solver could settle.
    let (mut gt, mut tracker, _) = grid_frame(1, 1, 100, 38);
    for id in 3801..=4100 {
        gt.push_str(&format!("1,{id},5000,5000,20,40,1,1,1\n"));
        tracker.push_str(&format!("1,{id},5000,5000,20,40,1,-1,-1,-1\n"));
    }
    let (stderr, big) = eval_failing(&gt, &tracker);
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {}: sequence BIG: too large to evaluate: a 4100 x 4100 assignment that cannot be split into independent parts is larger than the limit of 16777216 cells",
            big.display()
        )
    );
}

/// 16 frames of `gt_ids` gt boxes (every gt id in every frame, on a grid 30 px apart) and
/// as many tracker boxes, `8 x gt_ids` tracker ids: tracker id `8g + k` covers gt `g` in
/// frame `2k + 1` and gt `g + 1` (mod `gt_ids`) in frame `2k + 2`. Every co-occurrence
/// count is 1 and the id pairs form one cycle: a single `gt_ids x 8 gt_ids` Identity
/// component. The best matching gives each gt id one tracker id: IDTP = `gt_ids`.
fn identity_chain(root: &Path, name: &str, gt_ids: usize) {
    let cols = 50;
    let at = |g: usize| (30 * (g % cols), 30 * (g / cols));
    let (mut gt, mut tracker) = (String::new(), String::new());
    for frame in 1..=16 {
        let k = (frame - 1) / 2;
        for g in 0..gt_ids {
            let (x, y) = at(g);
            gt.push_str(&format!("{frame},{},{x},{y},20,20,1,1,1\n", g + 1));
            // The tracker id on gt g in this frame.
            let owner = if frame % 2 == 1 { g } else { (g + gt_ids - 1) % gt_ids };
            tracker.push_str(&format!("{frame},{},{x},{y},20,20,1,-1,-1,-1\n", 8 * owner + k + 1));
        }
    }
    sequence(root, name, 16, &gt, &tracker);
}

#[test]
fn one_identity_component_of_1500_gt_and_12000_tracker_ids_is_solved() {
    let dir = tempfile::tempdir().unwrap();
    identity_chain(dir.path(), "CHAIN", 1500);
    let output = eval_capped(dir.path());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let s = summary(dir.path());
    assert_eq!((s["IDTP"], s["IDFN"], s["IDFP"]), (1500.0, 22500.0, 22500.0));
    // A new tracker id on every gt box in every frame after the first: 15 x 1500 switches.
    assert_eq!((s["IDF1"], s["CLR_TP"], s["IDSW"], s["MOTA"]), (6.25, 24000.0, 22500.0, 6.25));
}

#[test]
fn an_identity_component_too_large_names_the_metric_and_the_way_out() {
    // 3000 x 24000 = 72 000 000 cells, more than 2^26.
    let dir = tempfile::tempdir().unwrap();
    identity_chain(dir.path(), "CHAIN", 3000);
    let output = eval_capped(dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {}: sequence CHAIN: too large to evaluate: Identity needs a 3000 x 24000 assignment of co-occurring ids that cannot be split into independent parts, more than the limit of 67108864 cells (512 MiB); leave Identity out with --metrics clear,hota",
            dir.path().join("results/CHAIN.txt").display()
        )
    );
}

#[test]
fn a_failed_pair_leaves_the_other_trackers_complete() {
    // Trackers `bad` (an Identity component too large on BIG) and `good` (BIG and SMALL
    // both fine).
    let dir = tempfile::tempdir().unwrap();
    identity_chain(dir.path(), "BIG", 3000);
    let (small_gt, small_tracker, _) = grid_frame(1, 1, 10, 10);
    sequence(dir.path(), "SMALL", 1, &small_gt, &small_tracker);
    let results = dir.path().join("results");
    for tracker in ["bad", "good"] {
        std::fs::create_dir_all(results.join(tracker)).unwrap();
        std::fs::copy(results.join("SMALL.txt"), results.join(format!("{tracker}/SMALL.txt"))).unwrap();
    }
    std::fs::rename(results.join("BIG.txt"), results.join("bad/BIG.txt")).unwrap();
    std::fs::write(results.join("good/BIG.txt"), "1,1,10,10,20,40,1,-1,-1,-1\n").unwrap();
    std::fs::remove_file(results.join("SMALL.txt")).unwrap();
    // TrackEval's files of an earlier evaluation of `bad` must not pass for this one's.
    std::fs::create_dir_all(dir.path().join("te/bad")).unwrap();
    std::fs::write(dir.path().join("te/bad/pedestrian_summary.txt"), "HOTA\n99\n").unwrap();
    let output = eval_capped(dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    let stdout = String::from_utf8_lossy(&output.stdout).to_string();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(&format!("error: {}: sequence BIG:", results.join("bad/BIG.txt").display())),
        "{stderr}"
    );
    let rows: Vec<Vec<&str>> = stdout.lines().map(|l| l.split_whitespace().collect()).collect();
    let labelled =
        |first: &str, tracker: &str| rows.iter().filter(|r| r.len() > 2 && r[0] == first && r[1] == tracker).count();
    // BIG: good only; SMALL: both; COMBINED: good only.
    assert_eq!((labelled("BIG", "good"), labelled("BIG", "bad")), (1, 0), "{stdout}");
    assert_eq!(labelled("SMALL", "bad"), 1, "{stdout}");
    assert!(rows.iter().any(|r| r.len() > 1 && r[0] == "good" && r[1] == "100.00"), "{stdout}");
    assert_eq!(labelled("COMBINED", "good"), 1, "{stdout}");
    assert!(stdout.contains("COMBINED left out for bad"), "{stdout}");
    assert!(dir.path().join("te/good/pedestrian_summary.txt").exists());
    assert!(!dir.path().join("te/bad/pedestrian_summary.txt").exists(), "the stale file is removed");
    assert!(!dir.path().join("te/bad/pedestrian_detailed.csv").exists());
}

#[test]
fn a_sequence_over_its_pair_budget_fails_alone_under_1_gib() {
    // 8 frames of 1400 identical gt boxes and 1400 identical tracker boxes, the same ids in
    // every frame: 1 960 000 overlapping box pairs per frame (under the frame limit) and
    // 1 960 000 id pairs, 4 units each: the budget of 2^24 units runs out in frame 5, at
    // the first whole gt row past 2^24 - 7 840 000 = 8 937 216 box pairs: 6384 x 1400.
    let n = 1400;
    let rows = |gt: bool| -> String {
        (1..=8)
            .flat_map(|f| (1..=n).map(move |id| (f, id)))
            .map(|(f, id)| {
                if gt { format!("{f},{id},10,10,20,40,1,1,1\n") } else { format!("{f},{id},10,10,20,40,1,-1,-1,-1\n") }
            })
            .collect()
    };
    let (stderr, big) = eval_failing(&rows(true), &rows(false));
    assert_eq!(
        stderr.trim_end(),
        format!(
            "error: {}: sequence BIG: too large to evaluate: more than 16777216 units of overlapping box pairs and id pairs in the sequence (frame 5: 8937600 box pairs + 4 x 1960000 id pairs)",
            big.display()
        )
    );
}

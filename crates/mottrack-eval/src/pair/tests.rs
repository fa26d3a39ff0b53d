use super::*;
use mottrack_data::mot::benchmark::Benchmark;

#[test]
fn per_frame_buffers_are_released_after_a_long_sequence_and_kept_after_a_short_one() {
    let dir = tempfile::tempdir().unwrap();
    let (gt_path, tracker_path) = (dir.path().join("gt.txt"), dir.path().join("t.txt"));
    std::fs::write(&gt_path, "1,1,10,10,20,40,1,1,1\n").unwrap();
    std::fs::write(&tracker_path, "1,1,10,10,20,40,1,-1,-1,-1\n").unwrap();
    let mut work = Workspace::new();
    for (frames, released) in [(10u32, false), (MAX_RECYCLED_FRAMES as u32 + 1, true)] {
        let gt = GroundTruth::read(&gt_path, "S", frames, Benchmark::Mot17).unwrap();
        let metrics = evaluate_file(
            &gt,
            &tracker_path,
            mottrack_data::mot::benchmark::FrameWindow::all(frames),
            &MetricSet::ALL,
            &mut work,
        )
        .unwrap();
        assert_eq!(metrics.clear.unwrap().true_positives, 1);
        assert_eq!(work.spare_sequence.num_timesteps() == 0, released, "{frames} frames");
        assert_eq!(work.spare_table.num_frames() == 0, released, "{frames} frames");
    }
}

/// TrackEval's `tests/test_metrics.py::_from_dense`: presence masks and a dense
/// `[t][gt][tracker]` similarity.
fn from_dense(gt_present: &[Vec<u8>], tracker_present: &[Vec<u8>], similarity: &[Vec<Vec<f64>>]) -> Sequence {
    let frames: Vec<(Vec<u32>, Vec<u32>, Vec<f64>)> = (0..gt_present.len())
        .map(|t| {
            let gt: Vec<u32> = (0..gt_present[t].len()).filter(|&g| gt_present[t][g] == 1).map(|g| g as u32).collect();
            let tracker: Vec<u32> =
                (0..tracker_present[t].len()).filter(|&k| tracker_present[t][k] == 1).map(|k| k as u32).collect();
            let sim =
                gt.iter().flat_map(|&g| tracker.iter().map(move |&k| similarity[t][g as usize][k as usize])).collect();
            (gt, tracker, sim)
        })
        .collect();
    Sequence::from_frames("dense", &frames)
}

/// `[t][gt][tracker]` from per-pair series over 5 frames.
fn dense(gt: usize, tracker: usize, series: &[((usize, usize), [f64; 5])]) -> Vec<Vec<Vec<f64>>> {
    let mut s = vec![vec![vec![0.0; tracker]; gt]; 5];
    for &((g, k), values) in series {
        for t in 0..5 {
            s[t][g][k] = values[t];
        }
    }
    s
}

/// Per-id presence series `[id][t]` to `[t][id]`.
fn presence(series: &[[u8; 5]]) -> Vec<Vec<u8>> {
    (0..5).map(|t| series.iter().map(|s| s[t]).collect()).collect()
}

fn check(sequence: &Sequence, clear: [u64; 4], identity: [u64; 3], mota: f64, idf1: f64) {
    let m = evaluate_sequence(sequence, MetricSet::ALL, &mut Workspace::new()).unwrap();
    let c = m.clear.unwrap();
    assert_eq!([c.true_positives, c.false_negatives, c.false_positives, c.id_switches], clear);
    let i = m.identity.unwrap();
    assert_eq!([i.true_positives, i.false_negatives, i.false_positives], identity);
    assert!((c.finalize().mota - mota).abs() < 1e-12);
    assert!((i.finalize().idf1 - idf1).abs() < 1e-12);
}

#[test]
fn trackeval_dense_case_no_confusion() {
    let sim = dense(2, 2, &[((0, 1), [0., 0., 0., 1., 1.]), ((1, 0), [1., 1., 0., 0., 0.])]);
    let s = from_dense(
        &presence(&[[1, 1, 1, 1, 1], [1, 1, 1, 0, 0]]),
        &presence(&[[1, 1, 1, 1, 0], [1, 1, 1, 1, 1]]),
        &sim,
    );
    check(&s, [4, 4, 5, 0], [4, 4, 5], 1.0 - 9.0 / 8.0, 2.0 * 4.0 / 17.0);
}

#[test]
fn trackeval_dense_case_with_confusion() {
    let sim = dense(
        2,
        2,
        &[
            ((0, 1), [0., 0., 0., 1., 1.]),
            ((1, 0), [1., 1., 0., 0., 0.]),
            ((0, 0), [0., 0., 1., 0., 0.]),
            ((1, 1), [0., 1., 0., 0., 0.]),
        ],
    );
    let s = from_dense(
        &presence(&[[1, 1, 1, 1, 1], [1, 1, 1, 0, 0]]),
        &presence(&[[1, 1, 1, 1, 0], [1, 1, 1, 1, 1]]),
        &sim,
    );
    check(&s, [5, 3, 4, 1], [4, 4, 5], 1.0 - 8.0 / 8.0, 2.0 * 4.0 / 17.0);
}

#[test]
fn trackeval_dense_case_split_tracks() {
    let sim = dense(
        2,
        5,
        &[
            ((0, 0), [1., 1., 0., 0., 0.]),
            ((0, 3), [0., 0., 0., 1., 1.]),
            ((1, 1), [0., 0., 1., 1., 0.]),
            ((1, 2), [0., 0., 0., 0., 1.]),
            ((1, 4), [1., 1., 0., 0., 0.]),
        ],
    );
    let gt = presence(&[[1, 1, 0, 1, 1], [1, 1, 1, 1, 1]]);
    let tracker = presence(&[[1, 1, 0, 0, 0], [0, 0, 1, 1, 1], [0, 0, 0, 0, 1], [0, 0, 1, 1, 1], [1, 1, 0, 0, 0]]);
    check(&from_dense(&gt, &tracker, &sim), [9, 0, 2, 3], [4, 5, 7], 1.0 - 5.0 / 9.0, 2.0 * 4.0 / 20.0);
}

#[test]
fn combining_sums_counts_in_order() {
    let a = Sequence::from_frames("a", &[(vec![0], vec![0], vec![0.9])]);
    let b = Sequence::from_frames("b", &[(vec![0], vec![], vec![]), (vec![0], vec![0], vec![0.3])]);
    let work = &mut Workspace::new();
    let ma = evaluate_sequence(&a, MetricSet::ALL, work).unwrap();
    let mb = evaluate_sequence(&b, MetricSet::ALL, work).unwrap();
    let combined = Metrics::combine([&ma, &mb]);
    let c = combined.clear.unwrap();
    assert_eq!((c.true_positives, c.false_negatives, c.false_positives), (1, 2, 1));
    assert_eq!(combined.count.gt_dets, 3);
    let h = combined.hota.unwrap();
    assert_eq!(h.true_positives[0], 2.0);
}

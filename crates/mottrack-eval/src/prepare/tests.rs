use super::*;
use crate::iou::{SHORT_ROW, box_iou};
use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse::{self, FileKind};

/// [`prepare_into`] into a new sequence, with a new matcher.
fn prepare(gt: &GroundTruth, tracker: &FrameTable, path: &Path, work: &mut Scratch) -> Result<Sequence, EvalError> {
    let mut sequence = Sequence::default();
    prepare_into(gt, tracker, path, work, &mut Matcher::default(), &mut sequence)?;
    Ok(sequence)
}

fn gt(text: &str, length: u32, benchmark: Benchmark) -> GroundTruth {
    let table = parse::parse(Path::new("gt.txt"), text.as_bytes(), FileKind::GroundTruth, "S", length).unwrap();
    GroundTruth::new(Path::new("gt.txt"), "S", table, benchmark)
}

fn tracker(text: &str, length: u32) -> FrameTable {
    parse::parse(Path::new("t.txt"), text.as_bytes(), FileKind::Tracker, "S", length).unwrap()
}

proptest::proptest! {
    /// The sparse IoU matrix (with the sweep's skips) equals every pair's `box_iou`. With
    /// a small `spread` the boxes pile up, and rows outgrow SHORT_ROW.
    #[test]
    fn the_sparse_iou_matrix_holds_every_non_zero_pair(
        spread in proptest::prop_oneof![proptest::strategy::Just(1.0f64), proptest::strategy::Just(0.04)],
        gt_boxes in proptest::collection::vec((-50.0f64..500.0, 0.0f64..300.0, -5.0f64..120.0, 1.0f64..200.0), 1..40),
        tracker_boxes in proptest::collection::vec((-50.0f64..500.0, 0.0f64..300.0, -5.0f64..120.0, 1.0f64..200.0), 1..40),
    ) {
        let pile = |boxes: Vec<(f64, f64, f64, f64)>| -> Vec<(f64, f64, f64, f64)> {
            boxes.into_iter().map(|(x, y, w, h)| (x * spread, y * spread, w, h)).collect()
        };
        let (gt_boxes, tracker_boxes) = (pile(gt_boxes), pile(tracker_boxes));
        let text = |boxes: &[(f64, f64, f64, f64)], gt: bool| -> String {
            boxes.iter().enumerate().map(|(i, (x, y, w, h))| {
                if gt { format!("1,{},{x},{y},{w},{h},1,1,1\n", i + 1) } else { format!("1,{},{x},{y},{w},{h},1,-1,-1,-1\n", i + 1) }
            }).collect()
        };
        let truth = gt(&text(&gt_boxes, true), 1, Benchmark::Mot15);
        let table = tracker(&text(&tracker_boxes, false), 1);
        let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Scratch::default()).unwrap();
        let frame = sequence.frame(0);
        let dense = frame.dense_similarity();
        let m = tracker_boxes.len();
        let cells: Vec<(usize, f64, u32)> = frame.cells().map(|(i, j, v, slot)| (i * m + j, v, slot)).collect();
        let entries: Vec<(usize, f64, u32)> =
            frame.entries().zip(frame.pair_slots).map(|((p, v), &slot)| (p, v, slot)).collect();
        proptest::prop_assert_eq!(cells, entries);
        for (i, g) in gt_boxes.iter().enumerate() {
            for (j, k) in tracker_boxes.iter().enumerate() {
                let a = Corners::from(&Tlwh::new(g.0, g.1, g.2, g.3));
                let b = Corners::from(&Tlwh::new(k.0, k.1, k.2, k.3));
                proptest::prop_assert_eq!(dense[i * m + j].to_bits(), box_iou(&a, &b).to_bits());
                proptest::prop_assert_eq!(frame.similarity(i, j).to_bits(), box_iou(&a, &b).to_bits());
            }
        }
    }
}

#[test]
fn a_flat_box_starting_far_left_still_meets_the_gt_box() {
    // A case proptest once saved for the sparse-IoU property test (kept as a plain test
    // since that test's inputs changed): a flat tracker box that starts far left of the gt
    // box it overlaps, so the sweep has to reach back to it.
    let (g, t) =
        ((113.28785932771996, 0.0, 48.88716990550877, 55.520666697568394), (0.0, 0.0, 116.31205881593256, 1.0));
    let truth = gt(&format!("1,1,{},{},{},{},1,1,1\n", g.0, g.1, g.2, g.3), 1, Benchmark::Mot15);
    let table = tracker(&format!("1,1,{},{},{},{},1,-1,-1,-1\n", t.0, t.1, t.2, t.3), 1);
    let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Scratch::default()).unwrap();
    let expected =
        box_iou(&Corners::from(&Tlwh::new(g.0, g.1, g.2, g.3)), &Corners::from(&Tlwh::new(t.0, t.1, t.2, t.3)));
    assert!(expected > 0.0);
    assert_eq!(sequence.frame(0).similarity(0, 0).to_bits(), expected.to_bits());
}

#[test]
fn long_rows_of_piled_boxes_are_sorted_by_index() {
    // 40 gt and 40 tracker boxes that all overlap, the tracker ones numbered against
    // their left edges: every row is longer than SHORT_ROW and its entries arrive in
    // reverse index order.
    let n = 40;
    let gt_text: String = (0..n).map(|i| format!("1,{},{},10,50,120,1,1,1\n", i + 1, 100 + i)).collect();
    let tracker_text: String = (0..n).map(|i| format!("1,{},{},12,50,120,1,-1,-1,-1\n", i + 1, 140 - i)).collect();
    let truth = gt(&gt_text, 1, Benchmark::Mot15);
    let table = tracker(&tracker_text, 1);
    let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Scratch::default()).unwrap();
    let frame = sequence.frame(0);
    let cells: Vec<(usize, usize)> = frame.cells().map(|(i, j, _, _)| (i, j)).collect();
    let every: Vec<(usize, usize)> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect();
    assert!(n > SHORT_ROW);
    assert_eq!(cells, every);
    for (i, j, value, _) in frame.cells() {
        let a = Corners::from(&Tlwh::new((100 + i) as f64, 10.0, 50.0, 120.0));
        let b = Corners::from(&Tlwh::new((140 - j) as f64, 12.0, 50.0, 120.0));
        assert_eq!(value.to_bits(), box_iou(&a, &b).to_bits(), "({i}, {j})");
    }
}

#[test]
fn a_sequence_over_its_pair_budget_fails_with_its_size_and_the_limit() {
    // 3 frames of 20 identical gt and 20 identical tracker boxes: 400 pairs each.
    let rows = |gt: bool| -> String {
        (1..=3)
            .flat_map(|f| (1..=20).map(move |i| (f, i)))
            .map(
                |(f, i)| {
                    if gt { format!("{f},{i},0,0,10,10,1,1,1\n") } else { format!("{f},{i},0,0,10,10,1,-1,-1,-1\n") }
                },
            )
            .collect()
    };
    let truth = gt(&rows(true), 3, Benchmark::Mot17);
    let table = tracker(&rows(false), 3);
    // Ids 1..=20 in every frame: 400 id pairs, 4 units each, from frame 1 on.
    let mut work = Scratch { sequence_pairs: Some(2700), ..Scratch::default() };
    let error = prepare(&truth, &table, Path::new("t.txt"), &mut work).unwrap_err();
    assert_eq!(
        error.to_string(),
        "t.txt: sequence S: too large to evaluate: more than 2700 units of overlapping box pairs and id pairs in the sequence (frame 3: 1120 box pairs + 4 x 400 id pairs)"
    );
    work.sequence_pairs = Some(2800);
    assert_eq!(prepare(&truth, &table, Path::new("t.txt"), &mut work).unwrap().frame(2).entries().count(), 400);
}

#[test]
fn distractor_matches_are_removed_and_only_pedestrians_scored() {
    // frame 1: pedestrian (id 5) and a static person (id 9, class 7); the tracker boxes
    // on each. Frame 2: a zero-marked pedestrian and a car, tracker boxes on both.
    let gt_text = "1,5,0,0,10,10,1,1,1\n1,9,100,0,10,10,1,7,1\n2,5,0,0,10,10,0,1,1\n2,6,100,0,10,10,1,3,1\n";
    let trk_text =
        "1,1,0,0,10,10,1,-1,-1,-1\n1,2,100,0,10,10,1,-1,-1,-1\n2,1,0,0,10,10,1,-1,-1,-1\n2,3,100,0,10,10,1,-1,-1,-1\n";
    let gt = gt(gt_text, 2, Benchmark::Mot17);
    let sequence = prepare(&gt, &tracker(trk_text, 2), Path::new("t.txt"), &mut Scratch::default()).unwrap();
    assert_eq!((sequence.num_gt_dets(), sequence.num_gt_ids), (1, 1));
    // the box on the static person is removed; the one on the car stays (an FP).
    assert_eq!((sequence.num_tracker_dets(), sequence.num_tracker_ids), (3, 2));
    assert_eq!(sequence.frame(0).tracker_ids, &[0]);
    assert_eq!(sequence.frame(1).tracker_ids, &[0, 1]);
    assert_eq!(sequence.frame(1).gt_ids, &[] as &[u32]);
    assert_eq!(sequence.frame(0).dense_similarity(), [1.0]);
}

#[test]
fn mot15_keeps_every_considered_row() {
    let gt = gt("1,5,0,0,10,10,1,-1,-1,-1\n1,9,100,0,10,10,1,7,1,1\n", 1, Benchmark::Mot15);
    let sequence =
        prepare(&gt, &tracker("1,4,100,0,10,10,1,-1,-1,-1\n", 1), Path::new("t.txt"), &mut Scratch::default()).unwrap();
    assert_eq!((sequence.num_gt_dets(), sequence.num_tracker_dets()), (2, 1));
    assert_eq!(sequence.frame(0).dense_similarity(), [0.0, 1.0]);
}

#[test]
fn ids_are_relabelled_in_sorted_order() {
    let gt = gt("1,30,0,0,10,10,1,1,1\n1,4,50,0,10,10,1,1,1\n2,7,0,0,10,10,1,1,1\n", 2, Benchmark::Mot17);
    let sequence = prepare(
        &gt,
        &tracker("2,1000000000000,0,0,1,1,1\n1,3,0,0,1,1,1\n", 2),
        Path::new("t.txt"),
        &mut Scratch::default(),
    )
    .unwrap();
    assert_eq!(sequence.frame(0).gt_ids, &[2, 0]);
    assert_eq!(sequence.frame(1).gt_ids, &[1]);
    assert_eq!(sequence.frame(0).tracker_ids, &[0]);
    assert_eq!(sequence.frame(1).tracker_ids, &[1]);
}

#[test]
fn checks_report_trackeval_errors_with_file_and_line() {
    let work = &mut Scratch::default();
    let g = gt("1,1,0,0,10,10,1,1,1\n2,1,0,0,10,10,1,1,1\n2,1,5,0,10,10,1,1,1\n", 3, Benchmark::Mot17);
    let dup_tracker = tracker("1,4,0,0,1,1,1\n1,4,0,0,1,1,1\n", 3);
    let error = prepare(&g, &dup_tracker, Path::new("t.txt"), work).unwrap_err();
    assert_eq!(
        error.to_string(),
        "t.txt:2: sequence S, frame 1: tracker predicts the same id more than once in a single timestep (ids: 4)"
    );
    let error = prepare(&g, &tracker("", 3), Path::new("t.txt"), work).unwrap_err();
    assert_eq!(
        error.to_string(),
        "gt.txt:3: sequence S, frame 2: ground-truth has the same id more than once in a single timestep (ids: 1)"
    );

    let g = gt("1,1,0,0,10,10,1,1,1\n2,1,0,0,10,10,1,14,1\n", 2, Benchmark::Mot17);
    let error = prepare(&g, &tracker("2,4,0,0,1,1,1,4.48,0,0\n", 2), Path::new("t.txt"), work).unwrap_err();
    assert!(
        error.to_string().starts_with(
            "t.txt:1: sequence S, frame 2: evaluation is only valid for the pedestrian class, found class 4"
        ),
        "{error}"
    );
    let error = prepare(&g, &tracker("2,4,0,0,1,1,1,-1,-1,-1\n", 2), Path::new("t.txt"), work).unwrap_err();
    assert!(error.to_string().starts_with("gt.txt:2: sequence S, frame 2: invalid ground-truth class 14"), "{error}");
    // no tracker box in that frame: TrackEval does not look at the gt classes.
    assert!(prepare(&g, &tracker("1,4,0,0,1,1,1,-1,-1,-1\n", 2), Path::new("t.txt"), work).is_ok());
}

//! Invariants of the evaluator on random scenes, through the whole library path (text,
//! parsing, preprocessing, metrics): a perfect tracker scores 1, relabelling tracker ids
//! changes nothing, TP + FN = GT_Dets, and combining sequences does not depend on order.

use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse;
use mottrack_eval::{GroundTruth, MetricSet, Metrics, Workspace, evaluate_sequence, hota, prepare};
use proptest::prelude::*;
use std::path::Path;

/// A box row: frame, id, x, y, w, h.
type Box = (u32, i64, i32, i32, i32, i32);

const FRAMES: u32 = 8;

fn gt_text(rows: &[Box]) -> String {
    rows.iter().map(|&(f, id, x, y, w, h)| format!("{f},{id},{x},{y},{w},{h},1,1,1\n")).collect()
}

fn tracker_text(rows: &[Box]) -> String {
    rows.iter().map(|&(f, id, x, y, w, h)| format!("{f},{id},{x},{y},{w},{h},0.9,-1,-1,-1\n")).collect()
}

fn evaluate(gt: &[Box], tracker: &[Box]) -> Metrics {
    let gt_table =
        parse::parse(Path::new("gt.txt"), gt_text(gt).as_bytes(), parse::FileKind::GroundTruth, "S", FRAMES).unwrap();
    let gt = GroundTruth::new(Path::new("gt.txt"), "S", gt_table, Benchmark::Mot17);
    let table =
        parse::parse(Path::new("t.txt"), tracker_text(tracker).as_bytes(), parse::FileKind::Tracker, "S", FRAMES)
            .unwrap();
    let work = &mut Workspace::new();
    let sequence = prepare(&gt, &table, Path::new("t.txt"), work).unwrap();
    evaluate_sequence(&sequence, MetricSet::ALL, work).unwrap()
}

/// gt tracks on separate lanes (ids 1..=n, present in random frames) with jitter.
fn scene() -> impl Strategy<Value = Vec<Box>> {
    proptest::collection::vec(
        (proptest::collection::vec(any::<bool>(), FRAMES as usize), 0i32..40, 0i32..40, 20i32..60, 40i32..120),
        1..6,
    )
    .prop_map(|tracks| {
        let mut rows = Vec::new();
        for (index, (present, x, y, w, h)) in tracks.into_iter().enumerate() {
            for (t, here) in present.into_iter().enumerate() {
                if here {
                    let t = t as i32;
                    rows.push((t as u32 + 1, index as i64 + 1, 200 * index as i32 + x + 3 * t, y + t, w, h));
                }
            }
        }
        rows
    })
}

/// A noisy tracker: gt boxes shifted (sometimes a lot), ids from a small pool (switches),
/// some boxes dropped, some false positives.
fn noisy(gt: Vec<Box>) -> impl Strategy<Value = Vec<Box>> {
    (
        proptest::collection::vec((0i32..30, 0i32..30, 0i64..4, 0u8..10), gt.len()),
        proptest::collection::vec((1u32..=FRAMES, 0i32..900, 0i32..100), 0..6),
    )
        .prop_map(move |(noise, false_positives)| {
            let mut rows = Vec::new();
            for (&(f, id, x, y, w, h), &(dx, dy, switch, drop)) in gt.iter().zip(&noise) {
                if drop > 0 {
                    rows.push((f, id * 10 + switch, x + dx - 15, y + dy - 15, w, h));
                }
            }
            for (k, &(f, x, y)) in false_positives.iter().enumerate() {
                rows.push((f, 1000 + k as i64, x, y, 30, 80));
            }
            // One id per frame at most: keep the first row of an (frame, id) pair.
            let mut seen = std::collections::HashSet::new();
            rows.retain(|&(f, id, ..)| seen.insert((f, id)));
            rows
        })
}

fn scene_and_tracker() -> impl Strategy<Value = (Vec<Box>, Vec<Box>)> {
    scene().prop_flat_map(|gt| {
        let tracker = noisy(gt.clone());
        (Just(gt.clone()), tracker)
    })
}

fn counts(m: &Metrics) -> (u64, u64, u64, u64, u64, u64, u64, [f64; 19], [f64; 19]) {
    let c = m.clear.unwrap();
    let i = m.identity.unwrap();
    let h = m.hota.unwrap();
    (
        c.true_positives,
        c.false_negatives,
        c.false_positives,
        c.id_switches,
        c.fragmentations,
        i.true_positives,
        i.false_positives,
        h.true_positives,
        h.false_negatives,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn a_perfect_tracker_scores_one(gt in scene()) {
        // With no gt box at all TrackEval's early return leaves MOTA at 0: not this property.
        prop_assume!(!gt.is_empty());
        let tracker: Vec<Box> = gt.iter().map(|&(f, id, x, y, w, h)| (f, 100 + 7 * id, x, y, w, h)).collect();
        let m = evaluate(&gt, &tracker);
        let clear = m.clear.unwrap().finalize();
        prop_assert_eq!(clear.mota, 1.0);
        prop_assert_eq!(m.identity.unwrap().finalize().idf1, 1.0);
        prop_assert_eq!(hota::mean(&m.hota.unwrap().finalize().hota), 1.0);
    }

    #[test]
    fn relabelling_tracker_ids_changes_nothing((gt, tracker) in scene_and_tracker(), shift in 1i64..1000) {
        let base = evaluate(&gt, &tracker);
        // Order-preserving relabelling: every value is bit-identical.
        let monotone: Vec<Box> = tracker.iter().map(|&(f, id, x, y, w, h)| (f, 3 * id + shift, x, y, w, h)).collect();
        prop_assert_eq!(&evaluate(&gt, &monotone), &base);
        // Reversed order: the counts are identical (float sums may differ in the last bit).
        let reversed: Vec<Box> = tracker.iter().map(|&(f, id, x, y, w, h)| (f, 1_000_000 - id, x, y, w, h)).collect();
        let other = evaluate(&gt, &reversed);
        prop_assert_eq!(counts(&other), counts(&base));
        let (a, b) = (hota::mean(&other.hota.unwrap().finalize().hota), hota::mean(&base.hota.unwrap().finalize().hota));
        prop_assert!((a - b).abs() < 1e-12);
    }

    #[test]
    fn true_positives_and_false_negatives_add_up_to_the_gt_boxes((gt, tracker) in scene_and_tracker()) {
        let m = evaluate(&gt, &tracker);
        let gt_dets = m.count.gt_dets;
        prop_assert_eq!(gt_dets, gt.len() as u64);
        let c = m.clear.unwrap();
        prop_assert_eq!(c.true_positives + c.false_negatives, gt_dets);
        prop_assert_eq!(c.true_positives + c.false_positives, m.count.tracker_dets);
        let i = m.identity.unwrap();
        prop_assert_eq!(i.true_positives + i.false_negatives, gt_dets);
        let h = m.hota.unwrap();
        for a in 0..19 {
            prop_assert_eq!(h.true_positives[a] + h.false_negatives[a], gt_dets as f64);
        }
    }

    #[test]
    fn combining_does_not_depend_on_the_order(
        scenes in proptest::collection::vec(scene_and_tracker(), 1..5),
        rotate in 0usize..5,
    ) {
        let per_sequence: Vec<Metrics> = scenes.iter().map(|(gt, tracker)| evaluate(gt, tracker)).collect();
        let mut rotated: Vec<&Metrics> = per_sequence.iter().collect();
        let k = rotate % rotated.len();
        rotated.rotate_left(k);
        rotated.reverse();
        let a = Metrics::combine(per_sequence.iter());
        let b = Metrics::combine(rotated.iter().copied());
        prop_assert_eq!(counts(&a), counts(&b));
        prop_assert_eq!(a.count, b.count);
        let (ha, hb) = (a.hota.unwrap().finalize(), b.hota.unwrap().finalize());
        prop_assert!((hota::mean(&ha.hota) - hota::mean(&hb.hota)).abs() < 1e-12);
        prop_assert!((a.clear.unwrap().motp_sum - b.clear.unwrap().motp_sum).abs() < 1e-9);
    }
}

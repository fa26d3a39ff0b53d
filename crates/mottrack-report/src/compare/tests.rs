use super::*;
use mottrack_core::geometry::Tlwh;
use mottrack_eval::clear::ClearCounts;
use mottrack_eval::events::EventKind;

fn switch(frame: u32, gt: i64) -> Event {
    Event {
        kind: EventKind::IdSwitch,
        frame,
        gt_id: Some(gt),
        tracker_id: Some(2),
        previous_id: Some(1),
        since_last_match: Some(1),
        unmatched_between: Some(false),
        gap: None,
        tlwh: Tlwh { x: 0.0, y: 0.0, w: 1.0, h: 1.0 },
    }
}

fn events(switches: Vec<Event>) -> SequenceEvents {
    SequenceEvents {
        sequence: "S".into(),
        frames: 100,
        events: switches,
        timeline: Vec::new(),
        clear: ClearCounts::default(),
    }
}

#[test]
fn switches_pair_by_gt_id_within_the_window_closest_first() {
    let base = events(vec![switch(10, 1), switch(20, 1), switch(50, 2), switch(80, 3)]);
    let other = events(vec![switch(14, 1), switch(12, 1), switch(61, 2), switch(85, 4)]);
    let d = switch_diff(&base, &other, 10);
    // 10<->12 (closest), 20<->14 (6 apart); 50 vs 61 is 11 > 10: fixed; gt 3 fixed; gt 4 new.
    let pairs: Vec<(u32, u32)> = d.persisting.iter().map(|(a, b)| (a.frame, b.frame)).collect();
    assert_eq!(pairs, vec![(10, 12), (20, 14)]);
    assert_eq!(d.fixed.iter().map(|e| e.frame).collect::<Vec<_>>(), vec![50, 80]);
    assert_eq!(d.introduced.iter().map(|e| e.frame).collect::<Vec<_>>(), vec![61, 85]);
    assert_eq!((d.baseline, d.other), (4, 4));
    let wide = switch_diff(&base, &other, 11);
    assert_eq!(wide.fixed.len(), 1);
}

/// The indexed pairing equals the all-pairs rule it replaces, on random switch sets
/// with repeated frames and gt ids.
#[test]
fn indexed_pairing_equals_all_pairs() {
    fn all_pairs(a: &[Event], b: &[Event], window: u32) -> Vec<(u32, u32, usize, usize)> {
        let mut candidates = Vec::new();
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                let distance = x.frame.abs_diff(y.frame);
                if x.gt_id == y.gt_id && distance <= window {
                    candidates.push((distance, x.frame, i, j));
                }
            }
        }
        candidates.sort_unstable();
        candidates
    }
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut next = |n: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state % n
    };
    for round in 0..200 {
        let window = next(8) as u32;
        let mut draw =
            |count: u64| -> Vec<Event> { (0..count).map(|_| switch(next(60) as u32 + 1, next(4) as i64)).collect() };
        let (a, b) = (draw(round % 40), draw((round * 7) % 40));
        let d = switch_diff(&events(a.clone()), &events(b.clone()), window);
        // Replay the greedy matching on the all-pairs candidates.
        let (mut used_a, mut used_b) = (vec![false; a.len()], vec![false; b.len()]);
        let mut persisting = Vec::new();
        for (_, _, i, j) in all_pairs(&a, &b, window) {
            if !used_a[i] && !used_b[j] {
                (used_a[i], used_b[j]) = (true, true);
                persisting.push((a[i].clone(), b[j].clone()));
            }
        }
        persisting.sort_by_key(|(x, _)| x.frame);
        assert_eq!(d.persisting, persisting, "round {round}");
        assert_eq!(d.fixed.len(), used_a.iter().filter(|u| !**u).count());
        assert_eq!(d.introduced.len(), used_b.iter().filter(|u| !**u).count());
    }
}

#[test]
fn deltas_are_shown_in_points_and_counts() {
    assert_eq!(show_delta("MOTA", FieldValue::Float(0.5), FieldValue::Float(0.4)), "+10.00");
    assert_eq!(show_delta("IDSW", FieldValue::Integer(3), FieldValue::Integer(5)), "-2");
    assert_eq!(show_delta("IDSW", FieldValue::Integer(3), FieldValue::Integer(3)), "0");
    assert_eq!(delta_sign("IDSW", FieldValue::Integer(3), FieldValue::Integer(5)), 1);
    assert_eq!(delta_sign("HOTA", FieldValue::Float(0.3), FieldValue::Float(0.5)), -1);
    assert_eq!(delta_sign("Dets", FieldValue::Integer(3), FieldValue::Integer(5)), 0);
}

//! ByteTrack's track lists at the end of a step (`BYTETracker.update`'s last part): the
//! tracker's track list is kept as the reference's `[tracked..., lost...]`, which decides
//! the row order of later cost matrices and of the output.
//!
//! - tracked = the previous tracked list still tracked, then this step's births, then the
//!   lost tracks re-found (`joint_stracks(joint_stracks(tracked, activated), refind)`);
//! - lost = the previous lost list not re-found, then the tracks lost in this step, without
//!   the tracks already listed as removed (`sub_stracks(..., removed_stracks)` is taken
//!   before this step's removals are listed, so a lost track removed now lingers one step);
//! - lost tracks not updated for more than `max_time_lost` steps are removed;
//! - of a tracked and a lost track with `1 - IoU < duplicate_distance` (+1 pixel IoU), the
//!   one tracked for fewer steps goes (the tracked one on a tie).

use crate::corners::iou_plus_one;
use crate::track::{ByteStatus, Track};

/// Applies the end-of-step rules to `tracks` (the previous lists in order, births appended).
pub fn end_step(tracks: &mut Vec<Track>, step: u64, max_time_lost: u64, duplicate_distance: f64) {
    let mut removed_now = Vec::new();
    for (k, track) in tracks.iter_mut().enumerate() {
        if track.byte.in_lost_list && step - track.byte.last_step > max_time_lost {
            track.byte.status = ByteStatus::Removed;
            removed_now.push(k);
        }
    }
    let born = |t: &Track| t.byte.start_step == step && !t.byte.in_lost_list;
    let tracked_now = |t: &Track| t.byte.status == ByteStatus::Tracked;
    let indices = 0..tracks.len();
    let mut tracked: Vec<usize> = Vec::with_capacity(tracks.len());
    tracked.extend(
        indices.clone().filter(|&k| !tracks[k].byte.in_lost_list && !born(&tracks[k]) && tracked_now(&tracks[k])),
    );
    tracked.extend(indices.clone().filter(|&k| born(&tracks[k])));
    tracked.extend(indices.clone().filter(|&k| tracks[k].byte.in_lost_list && tracked_now(&tracks[k])));
    let mut lost: Vec<usize> = Vec::new();
    let listed = |t: &Track| t.byte.listed_removed;
    lost.extend(
        indices.clone().filter(|&k| tracks[k].byte.in_lost_list && !tracked_now(&tracks[k]) && !listed(&tracks[k])),
    );
    lost.extend(indices.filter(|&k| {
        let t = &tracks[k];
        !t.byte.in_lost_list && !born(t) && t.byte.status == ByteStatus::Lost && !listed(t)
    }));
    for k in removed_now {
        tracks[k].byte.listed_removed = true;
    }

    // remove_duplicate_stracks.
    let mut drop_tracked = vec![false; tracked.len()];
    let mut drop_lost = vec![false; lost.len()];
    if !lost.is_empty() {
        let lost_boxes: Vec<_> = lost.iter().map(|&k| tracks[k].motion.corners()).collect();
        for (p, &a) in tracked.iter().enumerate() {
            let ta = &tracks[a];
            let box_a = ta.motion.corners();
            for (q, &b) in lost.iter().enumerate() {
                if 1.0 - iou_plus_one(&box_a, &lost_boxes[q]) < duplicate_distance {
                    let tb = &tracks[b];
                    let time_p = ta.byte.last_step as i64 - ta.byte.start_step as i64;
                    let time_q = tb.byte.last_step as i64 - tb.byte.start_step as i64;
                    if time_p > time_q {
                        drop_lost[q] = true;
                    } else {
                        drop_tracked[p] = true;
                    }
                }
            }
        }
    }

    let kept = |list: &[usize], drop: &[bool], in_lost: bool| {
        list.iter().zip(drop).filter(|&(_, &dropped)| !dropped).map(|(&k, _)| (k, in_lost)).collect::<Vec<_>>()
    };
    let mut order = kept(&tracked, &drop_tracked, false);
    order.extend(kept(&lost, &drop_lost, true));
    if order.iter().enumerate().all(|(position, &(k, _))| position == k) {
        // The usual step: the lists keep their order; only the tail may go.
        tracks.truncate(order.len());
        for (track, &(_, in_lost)) in tracks.iter_mut().zip(&order) {
            track.byte.in_lost_list = in_lost;
        }
        return;
    }
    reorder(tracks, order.iter().map(|&(k, _)| k));
    for (track, &(_, in_lost)) in tracks.iter_mut().zip(&order) {
        track.byte.in_lost_list = in_lost;
    }
}

/// Puts `items[order[0]], items[order[1]], ...` (distinct indices) first, in that order, and
/// drops the rest: each item is swapped to its place, so only the misplaced ones move.
fn reorder<T>(items: &mut Vec<T>, order: impl ExactSizeIterator<Item = usize>) {
    let (n, m) = (items.len(), order.len());
    // position[k]: where item k is now; holder[p]: which item is at p.
    let mut position: Vec<usize> = (0..n).collect();
    let mut holder: Vec<usize> = (0..n).collect();
    for (p, k) in order.enumerate() {
        let q = position[k];
        // end_step's lists are disjoint; a repeated index would misplace the items.
        assert!(q >= p, "index {k} given twice");
        if q != p {
            items.swap(p, q);
            let displaced = holder[p];
            (holder[q], position[displaced]) = (displaced, q);
            (holder[p], position[k]) = (k, p);
        }
    }
    items.truncate(m);
}

#[cfg(test)]
mod tests {
    use super::reorder;

    #[test]
    fn reorder_takes_the_given_items_in_order_and_drops_the_rest() {
        // Every order of 0..4 items out of 5 (and a longer shuffle).
        let mut orders: Vec<Vec<usize>> = vec![vec![]];
        for _ in 0..4 {
            let longer: Vec<Vec<usize>> = orders
                .iter()
                .flat_map(|o| (0..5).filter(|k| !o.contains(k)).map(move |k| [o.clone(), vec![k]].concat()))
                .collect();
            orders.extend(longer);
        }
        orders.push(vec![7, 3, 9, 0, 8, 1, 6, 2, 5, 4]);
        for order in orders {
            let n = if order.len() == 10 { 10 } else { 5 };
            let mut items: Vec<String> = (0..n).map(|k| format!("track {k}")).collect();
            reorder(&mut items, order.iter().copied());
            let want: Vec<String> = order.iter().map(|k| format!("track {k}")).collect();
            assert_eq!(items, want, "{order:?}");
        }
    }
}

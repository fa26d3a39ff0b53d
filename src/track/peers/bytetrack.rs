//! ByteTrack (ifzhang/ByteTrack, yolox/tracker/byte_tracker.py `BYTETracker.update`):
//! Deep SORT's xyah Kalman filter, three association stages of
//! [`crate::track::stages::byte`] (high-score detections against tracked and lost tracks,
//! low-score detections against the remaining tracked ones, leftovers against unconfirmed
//! tracks), births above `track_thresh + 0.1`, a lost state kept `max_time_lost` frames,
//! and the removal of tracked/lost duplicates. The list semantics of the reference
//! (`joint_stracks`, `sub_stracks`, the `removed_stracks` list consulted before this
//! frame's removals are added) are kept, since they decide which tracks can be re-found.

use crate::geometry::{Tlwh, Xyah};
use crate::track::motion::deepsort::KalmanState;
use crate::track::motion::xysr::Corners;
use crate::track::peers::config::ByteTrackConfig;
use crate::track::stages::box_costs::iou_plus_one;
use crate::track::stages::byte::{distances, linear_assignment};
use anyhow::Result;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Tracked,
    Lost,
    Removed,
}

#[derive(Debug, Clone)]
struct STrack {
    id: u64,
    kalman: KalmanState,
    state: State,
    is_activated: bool,
    frame_id: u64,
    start_frame: u64,
    /// Its id is in the tracker's `removed_stracks` list (forever).
    listed_removed: bool,
}

/// A high- or low-score detection: `tlwh = [x1, y1, x2 - x1, y2 - y1]` and its score.
#[derive(Debug, Clone, Copy)]
struct Det {
    tlwh: [f64; 4],
    score: f64,
}

impl Det {
    fn tlbr(&self) -> Corners {
        let t = self.tlwh;
        [t[0], t[1], t[2] + t[0], t[3] + t[1]]
    }

    fn xyah(&self) -> Xyah {
        let t = self.tlwh;
        Xyah { cx: t[0] + t[2] / 2.0, cy: t[1] + t[3] / 2.0, a: t[2] / t[3], h: t[3] }
    }
}

impl STrack {
    /// `tlwh` of the mean: `w = a h`, `x = cx - w/2`.
    fn tlwh(&self) -> [f64; 4] {
        let m = &self.kalman.mean;
        let w = m[2] * m[3];
        let h = m[3];
        [m[0] - w / 2.0, m[1] - h / 2.0, w, h]
    }

    fn tlbr(&self) -> Corners {
        let t = self.tlwh();
        [t[0], t[1], t[2] + t[0], t[3] + t[1]]
    }

    fn update(&mut self, det: &Det, frame_id: u64) {
        self.frame_id = frame_id;
        self.kalman.update(&det.xyah());
        self.state = State::Tracked;
        self.is_activated = true;
    }
}

/// One output row: id and `tlwh`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ByteRow {
    /// Track id (from 1).
    pub id: u64,
    /// The written box.
    pub tlwh: Tlwh,
}

/// The tracker state of one sequence.
#[derive(Debug, Clone)]
pub struct ByteTracker {
    config: ByteTrackConfig,
    tracks: Vec<STrack>,
    tracked: Vec<usize>,
    lost: Vec<usize>,
    frame_id: u64,
    ids_created: u64,
}

/// `joint_stracks(a, b)`: `a`, then the tracks of `b` whose id is not yet in.
fn joint(tracks: &[STrack], a: &[usize], b: &[usize]) -> Vec<usize> {
    let mut out = a.to_vec();
    for &k in b {
        if !out.iter().any(|&j| tracks[j].id == tracks[k].id) {
            out.push(k);
        }
    }
    out
}

impl ByteTracker {
    /// A tracker with no tracks; ids start at 1.
    pub fn new(config: ByteTrackConfig) -> Self {
        Self { config, tracks: Vec::new(), tracked: Vec::new(), lost: Vec::new(), frame_id: 0, ids_created: 0 }
    }

    /// Ids handed out so far.
    pub fn ids_created(&self) -> u64 {
        self.ids_created
    }

    /// One `update` call with the frame's `[x1, y1, x2, y2, score]` detections; returns
    /// the activated tracked tracks that pass the output box filter, in list order.
    pub fn step(&mut self, detections: &[[f64; 5]]) -> Result<Vec<ByteRow>> {
        let c = self.config.clone();
        self.frame_id += 1;
        let frame_id = self.frame_id;
        let det_thresh = c.track_thresh + c.birth_margin;
        let max_time_lost = (c.frame_rate / 30.0 * c.track_buffer) as u64;
        let to_det = |d: &[f64; 5]| Det { tlwh: [d[0], d[1], d[2] - d[0], d[3] - d[1]], score: d[4] };
        let high: Vec<Det> = detections.iter().filter(|d| d[4] > c.track_thresh).map(to_det).collect();
        let low: Vec<Det> =
            detections.iter().filter(|d| d[4] > c.low_thresh && d[4] < c.track_thresh).map(to_det).collect();

        let (unconfirmed, tracked_active): (Vec<usize>, Vec<usize>) =
            self.tracked.iter().partition(|&&k| !self.tracks[k].is_activated);
        let pool = joint(&self.tracks, &tracked_active, &self.lost);
        for &k in &pool {
            let track = &mut self.tracks[k];
            if track.state != State::Tracked {
                track.kalman.mean[7] = 0.0;
            }
            track.kalman.predict();
        }
        let mut activated: Vec<usize> = Vec::new();
        let mut refind: Vec<usize> = Vec::new();
        let mut lost_now: Vec<usize> = Vec::new();
        let mut removed_now: Vec<usize> = Vec::new();

        // First association: high-score detections, fused score.
        let pool_boxes: Vec<Corners> = pool.iter().map(|&k| self.tracks[k].tlbr()).collect();
        let high_boxes: Vec<Corners> = high.iter().map(Det::tlbr).collect();
        let high_scores: Vec<f64> = high.iter().map(|d| d.score).collect();
        let fuse = c.fuse_score.then_some(high_scores.as_slice());
        let cost = distances(&pool_boxes, &high_boxes, fuse);
        let first = linear_assignment(pool.len(), high.len(), &cost, c.match_thresh)?;
        for &(t, d) in &first.matches {
            let k = pool[t];
            if self.tracks[k].state == State::Tracked {
                self.tracks[k].update(&high[d], frame_id);
                activated.push(k);
            } else {
                self.tracks[k].update(&high[d], frame_id);
                refind.push(k);
            }
        }

        // Second association: low-score detections against still tracked tracks, plain IoU.
        let remaining: Vec<usize> = first
            .unmatched_tracks
            .iter()
            .map(|&t| pool[t])
            .filter(|&k| self.tracks[k].state == State::Tracked)
            .collect();
        let remaining_boxes: Vec<Corners> = remaining.iter().map(|&k| self.tracks[k].tlbr()).collect();
        let low_boxes: Vec<Corners> = low.iter().map(Det::tlbr).collect();
        let cost = distances(&remaining_boxes, &low_boxes, None);
        let second = linear_assignment(remaining.len(), low.len(), &cost, c.second_match_thresh)?;
        for &(t, d) in &second.matches {
            let k = remaining[t];
            let was_tracked = self.tracks[k].state == State::Tracked;
            self.tracks[k].update(&low[d], frame_id);
            if was_tracked { activated.push(k) } else { refind.push(k) }
        }
        for &t in &second.unmatched_tracks {
            let k = remaining[t];
            if self.tracks[k].state != State::Lost {
                self.tracks[k].state = State::Lost;
                lost_now.push(k);
            }
        }

        // Unconfirmed tracks against the high-score detections left over.
        let left: Vec<Det> = first.unmatched_detections.iter().map(|&d| high[d]).collect();
        let unconfirmed_boxes: Vec<Corners> = unconfirmed.iter().map(|&k| self.tracks[k].tlbr()).collect();
        let left_boxes: Vec<Corners> = left.iter().map(Det::tlbr).collect();
        let left_scores: Vec<f64> = left.iter().map(|d| d.score).collect();
        let fuse = c.fuse_score.then_some(left_scores.as_slice());
        let cost = distances(&unconfirmed_boxes, &left_boxes, fuse);
        let third = linear_assignment(unconfirmed.len(), left.len(), &cost, c.unconfirmed_match_thresh)?;
        for &(t, d) in &third.matches {
            let k = unconfirmed[t];
            self.tracks[k].update(&left[d], frame_id);
            activated.push(k);
        }
        for &t in &third.unmatched_tracks {
            let k = unconfirmed[t];
            self.tracks[k].state = State::Removed;
            removed_now.push(k);
        }

        // Births.
        for &d in &third.unmatched_detections {
            let det = &left[d];
            if det.score < det_thresh {
                continue;
            }
            self.ids_created += 1;
            self.tracks.push(STrack {
                id: self.ids_created,
                kalman: KalmanState::initiate(&det.xyah()),
                state: State::Tracked,
                is_activated: frame_id == 1,
                frame_id,
                start_frame: frame_id,
                listed_removed: false,
            });
            activated.push(self.tracks.len() - 1);
        }

        // Lost tracks too old are removed (they stay in the lost list until next frame).
        for &k in &self.lost {
            if frame_id - self.tracks[k].frame_id > max_time_lost {
                self.tracks[k].state = State::Removed;
                removed_now.push(k);
            }
        }

        let still: Vec<usize> =
            self.tracked.iter().copied().filter(|&k| self.tracks[k].state == State::Tracked).collect();
        let tracked = joint(&self.tracks, &still, &activated);
        let tracked = joint(&self.tracks, &tracked, &refind);
        let mut lost =
            sub(&self.tracks, &self.lost, |k| tracked.iter().any(|&j| self.tracks[j].id == self.tracks[k].id));
        lost.extend(lost_now);
        let lost = sub(&self.tracks, &lost, |k| self.tracks[k].listed_removed);
        for &k in &removed_now {
            self.tracks[k].listed_removed = true;
        }
        let (tracked, lost) = self.remove_duplicates(&tracked, &lost);
        self.tracked = tracked;
        self.lost = lost;

        let mut out = Vec::new();
        for &k in &self.tracked {
            let track = &self.tracks[k];
            if !track.is_activated {
                continue;
            }
            let [x, y, w, h] = track.tlwh();
            let vertical = w / h > c.max_aspect_ratio;
            if w * h > c.min_box_area && !vertical {
                out.push(ByteRow { id: track.id, tlwh: Tlwh::new(x, y, w, h) });
            }
        }
        Ok(out)
    }

    /// `remove_duplicate_stracks`: of a tracked and a lost track with IoU distance below
    /// the threshold, the one tracked for fewer frames goes (the tracked one on a tie).
    fn remove_duplicates(&self, tracked: &[usize], lost: &[usize]) -> (Vec<usize>, Vec<usize>) {
        let mut drop_a = vec![false; tracked.len()];
        let mut drop_b = vec![false; lost.len()];
        for (p, &a) in tracked.iter().enumerate() {
            let ta = &self.tracks[a];
            let box_a = ta.tlbr();
            for (q, &b) in lost.iter().enumerate() {
                let tb = &self.tracks[b];
                let distance = 1.0 - iou_plus_one(&box_a, &tb.tlbr());
                if distance < self.config.duplicate_distance {
                    let time_p = ta.frame_id as i64 - ta.start_frame as i64;
                    let time_q = tb.frame_id as i64 - tb.start_frame as i64;
                    if time_p > time_q {
                        drop_b[q] = true;
                    } else {
                        drop_a[p] = true;
                    }
                }
            }
        }
        let keep =
            |list: &[usize], drop: &[bool]| list.iter().zip(drop).filter(|(_, d)| !**d).map(|(&k, _)| k).collect();
        (keep(tracked, &drop_a), keep(lost, &drop_b))
    }
}

/// `sub_stracks(a, b)`: `a` without duplicates of an id and without the tracks `gone`.
fn sub(tracks: &[STrack], a: &[usize], gone: impl Fn(usize) -> bool) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::with_capacity(a.len());
    for &k in a {
        if !out.iter().any(|&j| tracks[j].id == tracks[k].id) {
            out.push(k);
        }
    }
    out.retain(|&k| !gone(k));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::peers::run::{PeerTracker, PeerVariant};
    use crate::track::variant::PEER_BUILT_IN;

    fn tracker() -> ByteTracker {
        let text = PEER_BUILT_IN.iter().find(|(n, _)| *n == "bytetrack").unwrap().1;
        let variant: PeerVariant = toml::from_str(text).unwrap();
        match variant.peer.tracker {
            PeerTracker::ByteTrack(c) => ByteTracker::new(c),
            PeerTracker::SortFamily(_) => panic!(),
        }
    }

    fn person(x: f64, score: f64) -> [f64; 5] {
        [x, 100.0, x + 40.0, 200.0, score]
    }

    fn ids(rows: &[ByteRow]) -> Vec<u64> {
        rows.iter().map(|r| r.id).collect()
    }

    #[test]
    fn first_frame_tracks_are_active_later_births_need_a_second_hit() {
        let mut byte = tracker();
        // 0.7 is a birth (>=); 0.65 is high but below the birth threshold.
        assert_eq!(ids(&byte.step(&[person(0.0, 0.7), person(300.0, 0.65)]).unwrap()), vec![1]);
        let rows = byte.step(&[person(1.0, 0.9), person(600.0, 0.9)]).unwrap();
        assert_eq!(ids(&rows), vec![1], "track 2 is unconfirmed");
        let rows = byte.step(&[person(2.0, 0.9), person(601.0, 0.9)]).unwrap();
        assert_eq!(ids(&rows), vec![1, 2]);
    }

    #[test]
    fn scores_of_exactly_0_6_and_0_1_are_dropped() {
        let mut byte = tracker();
        byte.step(&[person(0.0, 0.9)]).unwrap();
        // A low-score detection keeps the track (second stage)...
        assert_eq!(ids(&byte.step(&[person(1.0, 0.3)]).unwrap()), vec![1]);
        // ... a score of exactly 0.6 is neither high nor low: the track is lost.
        assert!(byte.step(&[person(2.0, 0.6)]).unwrap().is_empty());
        assert_eq!(byte.lost.len(), 1);
        // Re-found by a high-score detection with its old id.
        assert_eq!(ids(&byte.step(&[person(3.0, 0.9)]).unwrap()), vec![1]);
        assert!(byte.lost.is_empty());
    }

    #[test]
    fn a_lost_track_is_removed_after_max_time_lost_frames() {
        let mut byte = tracker();
        byte.step(&[person(0.0, 0.9)]).unwrap();
        for _ in 0..31 {
            byte.step(&[person(900.0, 0.2)]).unwrap();
        }
        // Lost in frame 2, last seen in frame 1: removed when frame - 1 > 30, at frame 32,
        // but still in the lost list until the next frame (removed_stracks is consulted
        // before this frame's removals are added).
        assert_eq!(byte.lost.len(), 1);
        assert_eq!(byte.tracks[byte.lost[0]].state, State::Removed);
        byte.step(&[person(900.0, 0.2)]).unwrap();
        assert!(byte.lost.is_empty());
    }
}

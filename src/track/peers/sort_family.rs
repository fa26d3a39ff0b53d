//! SORT (abewley/sort) and OC-SORT (noahcao/OC_SORT) as one tracker: OC-SORT is SORT with
//! parts switched on by its config: a detection score gate, observation-centric re-update
//! (ORU) in the motion model, velocity-direction consistency (VDC) in the first
//! association, the observation-centric recovery stage (OCR) and the last observation as
//! the output box. Everything else (prediction, the IoU association, track birth, the
//! `hit_streak >= min_hits or frame_count <= min_hits` output rule, `time_since_update >
//! max_age` deletion, rows in reversed tracker order) is shared.

use crate::track::motion::ocsort::ObservationCentricFilter;
use crate::track::motion::xysr::{Corners, measurement};
use crate::track::peers::config::{OutputBox, SortFamilyConfig};
use crate::track::stages::box_costs::{iou, speed_direction, velocity_direction_cost};
use crate::track::stages::{ocr, sort_iou};
use anyhow::Result;

/// A detection `[x1, y1, x2, y2, score]`.
pub type ScoredBox = [f64; 5];

/// OC-SORT's "no observation" placeholder.
const PLACEHOLDER: ScoredBox = [-1.0; 5];

/// numpy's `sum()` of a 5-vector (a plain left-to-right loop below 8 elements).
fn sum5(b: &ScoredBox) -> f64 {
    let mut s = 0.0;
    for v in b {
        s += v;
    }
    s
}

fn corners(b: &ScoredBox) -> Corners {
    [b[0], b[1], b[2], b[3]]
}

#[derive(Debug, Clone)]
struct Track {
    id: u64,
    filter: ObservationCentricFilter,
    time_since_update: u32,
    hit_streak: u32,
    age: u64,
    last_observation: ScoredBox,
    /// (age, observation), ascending by age.
    observations: Vec<(u64, ScoredBox)>,
    velocity: Option<[f64; 2]>,
}

/// One output row: id and the box `[x1, y1, x2, y2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SortRow {
    /// Track id (from 1).
    pub id: u64,
    /// The written box.
    pub corners: Corners,
}

/// The tracker state of one sequence.
#[derive(Debug, Clone)]
pub struct SortFamily {
    config: SortFamilyConfig,
    tracks: Vec<Track>,
    frame_count: u64,
    ids_created: u64,
}

impl SortFamily {
    /// A tracker with no tracks; ids start at 1.
    pub fn new(config: SortFamilyConfig) -> Self {
        Self { config, tracks: Vec::new(), frame_count: 0, ids_created: 0 }
    }

    /// Ids handed out so far.
    pub fn ids_created(&self) -> u64 {
        self.ids_created
    }

    /// One `update(dets)` call with the frame's detections; returns the rows to write.
    pub fn step(&mut self, detections: &[ScoredBox]) -> Result<Vec<SortRow>> {
        let c = self.config.clone();
        self.frame_count += 1;
        let dets: Vec<ScoredBox> = match c.min_score {
            Some(threshold) => detections.iter().copied().filter(|d| d[4] > threshold).collect(),
            None => detections.to_vec(),
        };
        let mut predicted: Vec<Corners> = Vec::with_capacity(self.tracks.len());
        for track in &mut self.tracks {
            track.filter.kf.guard_area_velocity();
            track.filter.predict();
            track.age += 1;
            if track.time_since_update > 0 {
                track.hit_streak = 0;
            }
            track.time_since_update += 1;
            predicted.push(track.filter.kf.corners());
        }
        // Tracks whose prediction is not a number are dropped.
        let mut k = 0;
        self.tracks.retain(|_| {
            k += 1;
            !predicted[k - 1].iter().any(|v| v.is_nan())
        });
        predicted.retain(|p| !p.iter().any(|v| v.is_nan()));

        let (rows, cols) = (dets.len(), self.tracks.len());
        let mut overlaps = Vec::with_capacity(rows * cols);
        for det in &dets {
            let det = corners(det);
            for trk in &predicted {
                overlaps.push(iou(&det, trk));
            }
        }
        let mut extra = Vec::new();
        if let Some(vdc) = &c.velocity_direction {
            let previous: Vec<ScoredBox> = self.tracks.iter().map(|t| t.previous_observation(vdc.delta_t)).collect();
            extra.reserve(rows * cols);
            for det in &dets {
                for (t, track) in self.tracks.iter().enumerate() {
                    let velocity = track.velocity.unwrap_or([0.0, 0.0]);
                    // valid_mask[previous_obs[:, 4] < 0] = 0 (a NaN score stays valid).
                    let valid = previous[t][4] >= 0.0 || previous[t][4].is_nan();
                    extra.push(velocity_direction_cost(
                        velocity,
                        &corners(&previous[t]),
                        valid,
                        &corners(det),
                        det[4],
                        vdc.inertia,
                    ));
                }
            }
        }
        let last_boxes: Vec<Corners> = self.tracks.iter().map(|t| corners(&t.last_observation)).collect();
        let first = sort_iou::associate(rows, cols, &overlaps, &extra, c.iou_threshold)?;
        let delta_t = c.velocity_direction.as_ref().map(|v| v.delta_t);
        for &(d, t) in &first.matches {
            self.tracks[t].update(&dets[d], c.ratio_epsilon, delta_t);
        }
        let mut unmatched_dets = first.unmatched_detections;
        let mut unmatched_trks = first.unmatched_tracks;
        if c.observation_recovery {
            let det_corners: Vec<Corners> = dets.iter().map(corners).collect();
            for (d, t) in
                ocr::recover(&det_corners, &last_boxes, &mut unmatched_dets, &mut unmatched_trks, c.iou_threshold)?
            {
                self.tracks[t].update(&dets[d], c.ratio_epsilon, delta_t);
            }
        }
        if c.observation_centric_update {
            for &t in &unmatched_trks {
                self.tracks[t].filter.update(None);
            }
        }
        for &d in &unmatched_dets {
            self.ids_created += 1;
            let z = measurement(&corners(&dets[d]), c.ratio_epsilon);
            self.tracks.push(Track {
                id: self.ids_created,
                filter: ObservationCentricFilter::new(&z),
                time_since_update: 0,
                hit_streak: 0,
                age: 0,
                last_observation: PLACEHOLDER,
                observations: Vec::new(),
                velocity: None,
            });
        }
        let mut out = Vec::new();
        let min_hits = u64::from(c.min_hits);
        for track in self.tracks.iter().rev() {
            let corners = match c.output_box {
                OutputBox::Filter => track.filter.kf.corners(),
                OutputBox::LastObservation => {
                    if sum5(&track.last_observation) < 0.0 {
                        track.filter.kf.corners()
                    } else {
                        corners(&track.last_observation)
                    }
                }
            };
            if track.time_since_update < 1 && (u64::from(track.hit_streak) >= min_hits || self.frame_count <= min_hits)
            {
                out.push(SortRow { id: track.id, corners });
            }
        }
        let max_age = c.max_age;
        self.tracks.retain(|t| t.time_since_update <= max_age);
        Ok(out)
    }
}

impl Track {
    /// `k_previous_obs(observations, age, delta_t)`: the observation `delta_t` ages back,
    /// else the nearest younger one within `delta_t`, else the newest, else the placeholder.
    fn previous_observation(&self, delta_t: u64) -> ScoredBox {
        if self.observations.is_empty() {
            return PLACEHOLDER;
        }
        for i in 0..delta_t {
            let dt = delta_t - i;
            if let Some(found) = self.observation_at(self.age.wrapping_sub(dt)) {
                return found;
            }
        }
        self.observations[self.observations.len() - 1].1
    }

    fn observation_at(&self, age: u64) -> Option<ScoredBox> {
        self.observations.binary_search_by_key(&age, |&(a, _)| a).ok().map(|i| self.observations[i].1)
    }

    /// A matched update; `delta_t` is set when OC-SORT's velocity and observations are kept.
    fn update(&mut self, det: &ScoredBox, ratio_epsilon: f64, delta_t: Option<u64>) {
        if let Some(delta_t) = delta_t {
            if sum5(&self.last_observation) >= 0.0 {
                let mut previous = None;
                for i in 0..delta_t {
                    let dt = delta_t - i;
                    if let Some(found) = self.observation_at(self.age.wrapping_sub(dt)) {
                        previous = Some(found);
                        break;
                    }
                }
                let previous = previous.unwrap_or(self.last_observation);
                self.velocity = Some(speed_direction(&corners(&previous), &corners(det)));
            }
            match self.observations.last_mut() {
                Some(last) if last.0 == self.age => last.1 = *det,
                _ => self.observations.push((self.age, *det)),
            }
        }
        self.last_observation = *det;
        self.time_since_update = 0;
        self.hit_streak += 1;
        self.filter.update(Some(&measurement(&corners(det), ratio_epsilon)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::peers::run::{PeerTracker, PeerVariant};
    use crate::track::variant::PEER_BUILT_IN;

    fn config(name: &str) -> SortFamilyConfig {
        let text = PEER_BUILT_IN.iter().find(|(n, _)| *n == name).unwrap().1;
        let variant: PeerVariant = toml::from_str(text).unwrap();
        match variant.peer.tracker {
            PeerTracker::SortFamily(c) => c,
            PeerTracker::ByteTrack(_) => panic!(),
        }
    }

    fn person(x: f64, score: f64) -> ScoredBox {
        [x, 100.0, x + 40.0, 200.0, score]
    }

    fn ids(rows: &[SortRow]) -> Vec<u64> {
        rows.iter().map(|r| r.id).collect()
    }

    #[test]
    fn sort_writes_everything_in_the_first_min_hits_frames_then_needs_a_streak() {
        let mut sort = SortFamily::new(config("sort"));
        // Frames 1-3: written at once, newest track first.
        assert_eq!(ids(&sort.step(&[person(0.0, 0.9), person(300.0, 0.9)]).unwrap()), vec![2, 1]);
        assert_eq!(ids(&sort.step(&[person(1.0, 0.9), person(301.0, 0.9)]).unwrap()), vec![2, 1]);
        assert_eq!(
            ids(&sort.step(&[person(2.0, 0.9), person(302.0, 0.9), person(900.0, 0.9)]).unwrap()),
            vec![3, 2, 1]
        );
        // Frame 4: track 3 has one hit, so it is not written; a missed track is not written.
        let rows = sort.step(&[person(3.0, 0.9), person(901.0, 0.9)]).unwrap();
        assert_eq!(ids(&rows), vec![1]);
        // max_age 1: track 2 (missed in frame 4) survives one more frame, then is deleted.
        sort.step(&[person(4.0, 0.9), person(902.0, 0.9)]).unwrap();
        let rows = sort.step(&[person(5.0, 0.9), person(903.0, 0.9), person(305.0, 0.9)]).unwrap();
        assert_eq!(ids(&rows), vec![3, 1], "track 3 has its third hit; the returning person gets a new id");
        assert_eq!(sort.ids_created(), 4);
    }

    #[test]
    fn ocsort_gates_scores_strictly_and_writes_the_last_observation() {
        let mut oc = SortFamily::new(config("ocsort"));
        let rows = oc.step(&[person(0.0, 0.6), person(300.0, 0.61)]).unwrap();
        assert_eq!(ids(&rows), vec![1], "a score of exactly 0.6 is dropped");
        // A new track has only the placeholder observation: its Kalman box is written
        // (r = w / (h + 1e-6), so not exactly the detection).
        let b = rows[0].corners;
        assert!((b[0] - 300.0).abs() < 1e-3 && b[0] != 300.0, "{b:?}");
        let rows = oc.step(&[person(302.5, 0.9)]).unwrap();
        assert_eq!(rows[0].corners, [302.5, 100.0, 342.5, 200.0], "the matched detection itself");
    }

    #[test]
    fn a_negative_observation_sum_counts_as_no_observation() {
        let mut oc = SortFamily::new(config("ocsort"));
        let left = |x: f64| [x, -300.0, x + 40.0, -200.0, 0.9];
        oc.step(&[left(-100.0)]).unwrap();
        let rows = oc.step(&[left(-99.0)]).unwrap();
        // x1 + y1 + x2 + y2 + score < 0: the Kalman box, not the detection, is written.
        assert_ne!(rows[0].corners, [-99.0, -300.0, -59.0, -200.0]);
        assert!(oc.tracks[0].velocity.is_none(), "no velocity from a placeholder");
    }
}

//! The multi-target tracker: one frame at a time, predict every track, associate in stages
//! (appearance cascade, overlap stage, then the occlusion memory when configured), update
//! the lifecycle and the appearance galleries. One type serves every variant; the
//! [`TrackerConfig`] decides the overlap metric and whether the memory runs.

use crate::geometry::{Tlwh, Xyah, dice, iou};
use crate::track::config::{MemoryConfig, OverlapMetric, TrackerConfig};
use crate::track::matching::{Workspace, matching_cascade, min_cost_matching};
use crate::track::memory::OcclusionMemory;
use crate::track::track::{Track, TrackState};

/// A detection as the tracker sees it.
#[derive(Debug, Clone, Copy)]
pub struct Detection<'a> {
    /// The box.
    pub tlwh: Tlwh,
    /// The box in measurement space.
    pub xyah: Xyah,
    /// The L2-normalised appearance feature.
    pub feature: &'a [f32],
}

impl<'a> Detection<'a> {
    /// A detection from its box and normalised feature.
    pub fn new(tlwh: Tlwh, feature: &'a [f32]) -> Self {
        Self { tlwh, xyah: tlwh.to_xyah(), feature }
    }
}

/// One output row: a confirmed track's box in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBox {
    /// Track identity.
    pub id: u64,
    /// The box written.
    pub tlwh: Tlwh,
}

/// Counters a run reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TrackerStats {
    /// Detections matched by the occlusion memory (identities given back).
    pub reidentifications: u64,
    /// Of those, tracks that Deep SORT had already deleted and that were restored.
    pub restored: u64,
    /// Track ids handed out.
    pub ids_created: u64,
}

/// The tracker state of one sequence.
#[derive(Debug)]
pub struct Tracker {
    config: TrackerConfig,
    tracks: Vec<Track>,
    memory: OcclusionMemory,
    next_id: u64,
    workspace: Workspace,
    stats: TrackerStats,
}

fn overlap(metric: OverlapMetric, a: &Tlwh, b: &Tlwh) -> f64 {
    match metric {
        OverlapMetric::Iou => iou(a, b),
        OverlapMetric::Dice => dice(a, b),
    }
}

impl Tracker {
    /// A tracker with no tracks; ids start at 1.
    pub fn new(config: TrackerConfig) -> Self {
        Self {
            config,
            tracks: Vec::new(),
            memory: OcclusionMemory::new(),
            next_id: 1,
            workspace: Workspace::new(),
            stats: TrackerStats::default(),
        }
    }

    /// The live tracks, in list order (creation order, restored tracks appended).
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// The occlusion memory.
    pub fn memory(&self) -> &OcclusionMemory {
        &self.memory
    }

    /// Counters so far.
    pub fn stats(&self) -> TrackerStats {
        self.stats
    }

    /// Processes one frame's detections (already filtered and ordered) and returns the
    /// boxes to write: confirmed tracks updated in this frame or missed in this frame only.
    pub fn step(&mut self, frame: u32, detections: &[Detection<'_>]) -> Vec<TrackBox> {
        for track in &mut self.tracks {
            track.predict();
        }
        self.memory.predict();
        if let MemoryConfig::Dice { memory_max_age, .. } = self.config.memory {
            self.memory.forget_older_than(frame, memory_max_age);
        }

        let (mut matches, mut unmatched_tracks, unmatched_detections) = self.associate(detections);
        let unmatched_detections = self.reidentify(&mut matches, unmatched_detections, detections);
        unmatched_tracks.retain(|t| !matches.iter().any(|&(m, _)| m == *t));

        let n_init = self.config.lifecycle.n_init;
        let max_age = self.config.lifecycle.max_age;
        for &(t, d) in &matches {
            let track = &mut self.tracks[t];
            track.update(&detections[d].xyah, detections[d].feature, frame, n_init);
            self.memory.remove(track.id);
        }
        let memory_on = self.memory_enabled();
        for &t in &unmatched_tracks {
            let track = &mut self.tracks[t];
            if memory_on && track.is_confirmed() && track.time_since_update == 1 {
                self.memory.remember(track);
            }
            track.mark_missed(max_age);
        }
        for &d in &unmatched_detections {
            let track = Track::new(self.next_id, &detections[d].xyah, detections[d].feature, frame);
            self.tracks.push(track);
            self.next_id += 1;
            self.stats.ids_created += 1;
        }

        let budget = self.config.appearance.nn_budget;
        let deleted: Vec<Track> = self.tracks.extract_if(.., |track| track.state == TrackState::Deleted).collect();
        if memory_on {
            for track in deleted {
                // A remembered track is parked in the memory; others are dropped.
                let _ = self.memory.park(track);
            }
        }
        for track in &mut self.tracks {
            if track.is_confirmed() {
                track.flush_features(budget);
            }
        }

        self.tracks
            .iter()
            .filter(|t| t.is_confirmed() && t.time_since_update <= 1)
            .map(|t| TrackBox { id: t.id, tlwh: t.tlwh() })
            .collect()
    }

    fn memory_enabled(&self) -> bool {
        matches!(self.config.memory, MemoryConfig::Dice { .. })
    }

    /// The cascade and the overlap stage: (matches, unmatched tracks, unmatched detections).
    fn associate(&mut self, detections: &[Detection<'_>]) -> (Vec<(usize, usize)>, Vec<usize>, Vec<usize>) {
        let (confirmed, unconfirmed): (Vec<usize>, Vec<usize>) =
            (0..self.tracks.len()).partition(|&k| self.tracks[k].is_confirmed());
        let appearance = &self.config.appearance;
        let tracks = &self.tracks;
        let cascade = matching_cascade(
            &mut self.workspace,
            appearance.max_cosine_distance,
            self.config.lifecycle.max_age,
            &confirmed,
            detections.len(),
            |k| tracks[k].time_since_update,
            |t, d| {
                let track = &tracks[t];
                let detection = &detections[d];
                // The gate replaces the cost, so the cosine distance is only needed inside it.
                // `!(d <= gate)` also gates a NaN distance.
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                if !(track.kalman.gating_distance(&detection.xyah) <= appearance.gating_threshold) {
                    return None;
                }
                track.gallery.min_cosine_distance(detection.feature)
            },
        );
        let (recent, stale): (Vec<usize>, Vec<usize>) =
            cascade.unmatched_tracks.iter().partition(|&&k| tracks[k].time_since_update == 1);
        let candidates: Vec<usize> = unconfirmed.iter().chain(&recent).copied().collect();
        let metric = self.config.overlap.metric;
        let stage = min_cost_matching(
            &mut self.workspace,
            self.config.overlap.max_distance,
            &candidates,
            &cascade.unmatched_detections,
            |t, d| {
                let track = &tracks[t];
                if track.time_since_update > 1 {
                    return None;
                }
                Some(1.0 - overlap(metric, &track.tlwh(), &detections[d].tlwh))
            },
        );
        let mut matches = cascade.matches;
        matches.extend(stage.matches);
        let mut unmatched_tracks = stale;
        unmatched_tracks.extend(stage.unmatched_tracks);
        (matches, unmatched_tracks, stage.unmatched_detections)
    }

    /// The memory's re-identification stage; returns the detections still unmatched.
    /// Restored tracks are appended to the live list and their matches added.
    fn reidentify(
        &mut self,
        matches: &mut Vec<(usize, usize)>,
        unmatched_detections: Vec<usize>,
        detections: &[Detection<'_>],
    ) -> Vec<usize> {
        let MemoryConfig::Dice { memory_max_distance, memory_max_cosine_distance, memory_gate_mahalanobis, .. } =
            self.config.memory
        else {
            return unmatched_detections;
        };
        if self.memory.is_empty() || unmatched_detections.is_empty() {
            return unmatched_detections;
        }
        // Entries whose track a stage matched in this frame leave the memory now.
        let matched_ids: Vec<u64> = matches.iter().map(|&(t, _)| self.tracks[t].id).collect();
        let candidates: Vec<u64> = self.memory.ids().into_iter().filter(|id| !matched_ids.contains(id)).collect();
        if candidates.is_empty() {
            return unmatched_detections;
        }
        let live_index = |tracks: &[Track], id: u64| tracks.iter().position(|t| t.id == id);
        let candidate_tracks: Vec<&Track> = candidates
            .iter()
            .filter_map(|&id| self.memory.parked(id).or_else(|| live_index(&self.tracks, id).map(|k| &self.tracks[k])))
            .collect();
        let gating_threshold = self.config.appearance.gating_threshold;
        let rows: Vec<usize> = (0..candidate_tracks.len()).collect();
        let stage =
            min_cost_matching(&mut self.workspace, memory_max_distance, &rows, &unmatched_detections, |r, d| {
                let track = candidate_tracks[r];
                let detection = &detections[d];
                #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN counts as gated
                if memory_gate_mahalanobis && !(track.kalman.gating_distance(&detection.xyah) <= gating_threshold) {
                    return None;
                }
                if let Some(max_cosine) = memory_max_cosine_distance.0 {
                    match track.gallery.min_cosine_distance(detection.feature) {
                        Some(distance) if distance <= max_cosine => {}
                        _ => return None,
                    }
                }
                Some(1.0 - dice(&track.tlwh(), &detection.tlwh))
            });
        let matched_candidates: Vec<(u64, usize)> =
            stage.matches.iter().map(|&(r, d)| (candidate_tracks[r].id, d)).collect();
        for (id, d) in matched_candidates {
            self.stats.reidentifications += 1;
            let index = match live_index(&self.tracks, id) {
                Some(index) => index,
                None => {
                    let Some(entry) = self.memory.remove(id) else { continue };
                    let Some(mut track) = entry.parked else { continue };
                    track.state = TrackState::Confirmed;
                    self.tracks.push(track);
                    self.stats.restored += 1;
                    self.tracks.len() - 1
                }
            };
            matches.push((index, d));
        }
        stage.unmatched_detections
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::appearance::normalize;
    use crate::track::config::{OptionalGate, TrackerConfig};

    fn config(name: &str) -> TrackerConfig {
        TrackerConfig::built_in(name).unwrap().config
    }

    fn with_memory(mut config: TrackerConfig, cosine: Option<f64>, mahalanobis: bool) -> TrackerConfig {
        if let MemoryConfig::Dice { memory_max_cosine_distance, memory_gate_mahalanobis, .. } = &mut config.memory {
            *memory_max_cosine_distance = OptionalGate(cosine);
            *memory_gate_mahalanobis = mahalanobis;
        }
        config
    }

    fn feature(axis: usize) -> Vec<f32> {
        let mut v = vec![0.01_f32; 8];
        v[axis] = 1.0;
        normalize(&v)
    }

    /// One standing person at (100, 100, 50, 100), visible in frames `1..=visible`, hidden
    /// for `hidden` frames, then visible again for 5 frames with box `back` and `back_feature`.
    /// Returns the ids written per frame.
    fn occlusion(
        config: TrackerConfig,
        visible: u32,
        hidden: u32,
        back: Tlwh,
        back_feature: usize,
    ) -> (Vec<Vec<u64>>, Tracker) {
        let before = Tlwh::new(100.0, 100.0, 50.0, 100.0);
        let original = feature(0);
        let returned = feature(back_feature);
        let mut tracker = Tracker::new(config);
        let mut ids = Vec::new();
        for frame in 1..=visible + hidden + 5 {
            let detections: Vec<Detection<'_>> = if frame <= visible {
                vec![Detection::new(before, &original)]
            } else if frame > visible + hidden {
                vec![Detection::new(back, &returned)]
            } else {
                Vec::new()
            };
            ids.push(tracker.step(frame, &detections).iter().map(|b| b.id).collect());
        }
        (ids, tracker)
    }

    const SAME_PLACE: Tlwh = Tlwh::new(100.0, 100.0, 50.0, 100.0);

    #[test]
    fn an_object_hidden_longer_than_max_age_keeps_its_id_only_with_memory() {
        // Hidden 40 frames: Deep SORT deletes the track after 31, the memory keeps it 60.
        let (baseline, _) = occlusion(config("baseline"), 10, 40, SAME_PLACE, 1);
        let (memory, tracker) = occlusion(config("dice-memory"), 10, 40, SAME_PLACE, 1);
        assert_eq!(baseline[9], vec![1]);
        assert_eq!(memory[9], vec![1]);
        // Baseline: a new tentative track, confirmed (and written) two frames later, id 2.
        assert!(baseline[50].is_empty());
        assert_eq!(baseline[52], vec![2]);
        // Memory: written at once with the old id.
        assert_eq!(memory[50], vec![1]);
        assert_eq!(memory[54], vec![1]);
        assert_eq!(tracker.stats().reidentifications, 1);
        assert_eq!(tracker.stats().restored, 1);
        assert_eq!(tracker.stats().ids_created, 1, "the id counter does not move");
        assert!(tracker.memory().is_empty(), "a matched entry leaves the memory");
    }

    #[test]
    fn a_short_occlusion_behaves_like_the_baseline() {
        // Hidden 10 frames: the cascade finds the track again in every variant.
        for name in ["baseline", "dice", "dice-memory"] {
            let (ids, _) = occlusion(config(name), 10, 10, SAME_PLACE, 0);
            assert_eq!(ids[20], vec![1], "{name}");
        }
    }

    #[test]
    fn an_entry_older_than_memory_max_age_is_gone() {
        // Hidden 70 frames > memory_max_age 60: a new id even with memory.
        let (ids, tracker) = occlusion(config("dice-memory"), 10, 70, SAME_PLACE, 1);
        assert!(ids[80].is_empty());
        assert_eq!(ids[82], vec![2]);
        assert_eq!(tracker.stats().reidentifications, 0);
        // Boundary: last seen in frame 10, back in frame 70 = 10 + 60 is still remembered.
        let (ids, _) = occlusion(config("dice-memory"), 10, 59, SAME_PLACE, 1);
        assert_eq!(ids[69], vec![1]);
        let (ids, _) = occlusion(config("dice-memory"), 10, 60, SAME_PLACE, 1);
        assert_ne!(ids[70], vec![1], "frame 71 - 10 = 61 > 60");
    }

    #[test]
    fn a_tentative_track_never_enters_memory() {
        let config = config("dice-memory");
        let mut tracker = Tracker::new(config);
        let f = feature(0);
        // Two hits only (n_init = 3): still tentative when it disappears.
        for frame in 1..=2 {
            tracker.step(frame, &[Detection::new(SAME_PLACE, &f)]);
        }
        tracker.step(3, &[]);
        assert!(tracker.memory().is_empty());
        assert!(tracker.tracks().is_empty(), "a tentative track dies on its first miss");
        for frame in 4..=40 {
            tracker.step(frame, &[]);
        }
        tracker.step(41, &[Detection::new(SAME_PLACE, &f)]);
        assert_eq!(tracker.tracks()[0].id, 2);
        assert_eq!(tracker.stats().reidentifications, 0);
    }

    #[test]
    fn a_confirmed_track_enters_memory_on_its_first_miss() {
        let mut tracker = Tracker::new(config("dice-memory"));
        let f = feature(0);
        for frame in 1..=5 {
            tracker.step(frame, &[Detection::new(SAME_PLACE, &f)]);
        }
        assert!(tracker.memory().is_empty());
        tracker.step(6, &[]);
        assert!(tracker.memory().contains(1));
        assert!(tracker.memory().parked(1).is_none(), "still alive: the entry is the live track");
        for frame in 7..=37 {
            tracker.step(frame, &[]);
        }
        assert!(tracker.tracks().is_empty(), "Deep SORT deleted it");
        let parked = tracker.memory().parked(1).expect("the memory keeps the deleted track");
        assert_eq!(parked.time_since_update, 32, "parked tracks are predicted every frame");
        assert_eq!(parked.gallery.len(), 5);
    }

    #[test]
    fn the_restored_gallery_is_used_by_the_next_cascade() {
        // The re-identifying detection looks different (axis 1); the track's gallery
        // still holds the original samples, so the original appearance matches at once.
        let (_, tracker) = occlusion(config("dice-memory"), 10, 40, SAME_PLACE, 1);
        let track = &tracker.tracks()[0];
        assert_eq!(track.id, 1);
        assert_eq!(track.gallery.len(), 10 + 5, "ten old samples restored plus five new");
        assert!(track.gallery.min_cosine_distance(&feature(0)).unwrap() < 1e-6);
        // Behaviour: after the restore, a detection with the original appearance at the
        // same place is matched by the cascade (appearance), keeping id 1.
        let mut tracker = tracker;
        let original = feature(0);
        let boxes = tracker.step(56, &[Detection::new(SAME_PLACE, &original)]);
        assert_eq!(boxes.iter().map(|b| b.id).collect::<Vec<_>>(), vec![1]);
    }

    #[test]
    fn memory_max_cosine_distance_rejects_a_different_appearance() {
        let gated = with_memory(config("dice-memory"), Some(0.3), false);
        let (ids, tracker) = occlusion(gated.clone(), 10, 40, SAME_PLACE, 1);
        assert_eq!(tracker.stats().reidentifications, 0, "axis 1 is far from axis 0");
        assert_eq!(ids[52], vec![2]);
        let (ids, tracker) = occlusion(gated, 10, 40, SAME_PLACE, 0);
        assert_eq!(tracker.stats().reidentifications, 1, "same appearance passes the gate");
        assert_eq!(ids[50], vec![1]);
    }

    #[test]
    fn memory_gate_mahalanobis_rejects_an_implausible_shape_change() {
        // Same centre and height, aspect 0.5 -> 1.0: Dice 2/3 passes, Mahalanobis does not.
        let wider = Tlwh::new(75.0, 100.0, 100.0, 100.0);
        let (ids, tracker) = occlusion(with_memory(config("dice-memory"), None, false), 10, 40, wider, 0);
        assert_eq!(tracker.stats().reidentifications, 1);
        assert_eq!(ids[50], vec![1]);
        let (ids, tracker) = occlusion(with_memory(config("dice-memory"), None, true), 10, 40, wider, 0);
        assert_eq!(tracker.stats().reidentifications, 0);
        assert!(ids[50].is_empty());
    }

    #[test]
    fn dice_admits_overlaps_that_iou_rejects() {
        // A track and a detection with IoU 0.25 (1 - IoU = 0.75 > 0.7) but Dice 0.4.
        let a = Tlwh::new(0.0, 0.0, 100.0, 100.0);
        let b = Tlwh::new(60.0, 0.0, 100.0, 100.0);
        assert!((iou(&a, &b) - 0.25).abs() < 1e-12);
        assert!((dice(&a, &b) - 0.4).abs() < 1e-12);
        let f = feature(0);
        let g = feature(3); // a different appearance, so the cascade cannot match
        for (name, expected_id) in [("baseline", 2), ("dice", 1)] {
            let mut tracker = Tracker::new(config(name));
            tracker.step(1, &[Detection::new(a, &f)]);
            tracker.step(2, &[Detection::new(b, &g)]);
            assert_eq!(tracker.tracks().last().map(|t| t.id), Some(expected_id), "{name}");
        }
    }
}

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
        let mut kept = Vec::with_capacity(self.tracks.len());
        for mut track in self.tracks.drain(..) {
            if track.state == TrackState::Deleted {
                if memory_on {
                    // A remembered track is parked in the memory; others are dropped.
                    let _ = self.memory.park(track);
                }
                continue;
            }
            if track.is_confirmed() {
                track.flush_features(budget);
            }
            kept.push(track);
        }
        self.tracks = kept;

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
                if track.kalman.gating_distance(&detection.xyah) > appearance.gating_threshold {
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
        let stage = min_cost_matching(&mut self.workspace, memory_max_distance, &rows, &unmatched_detections, |r, d| {
            let track = candidate_tracks[r];
            let detection = &detections[d];
            if memory_gate_mahalanobis && track.kalman.gating_distance(&detection.xyah) > gating_threshold {
                return None;
            }
            if let Some(max_cosine) = memory_max_cosine_distance.0 {
                match track.gallery.min_cosine_distance(detection.feature) {
                    Some(distance) if !(distance > max_cosine) => {}
                    _ => return None,
                }
            }
            Some(1.0 - dice(&track.tlwh(), &detection.tlwh))
        });
        let matched_candidates: Vec<(u64, usize)> = stage.matches.iter().map(|&(r, d)| (candidate_tracks[r].id, d)).collect();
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

//! The occlusion memory of `dice-memory` (variants.md §3), its whole policy: confirmed
//! tracks that stopped matching are kept with their whole state so that a reappearing
//! object gets its old identity back, even after the lifecycle deleted the track.
//!
//! - A confirmed track that no stage matched, on its first missed frame, is remembered.
//! - Every frame the parked (deleted) tracks are predicted, and entries with
//!   `frame - last_seen > max_age` are forgotten.
//! - As a stage (after the cascade and the overlap stage): the detections left are matched
//!   (same min-cost matching, gate `max_distance`) against the entries whose track no stage
//!   matched in this frame, in ascending id order, by `1 - overlap(predicted box,
//!   detection)`, optionally gated by appearance and Mahalanobis distance. A match updates
//!   the track, confirms it, keeps its id and appearance and, if it had been deleted,
//!   appends it to the track list.
//! - An entry leaves when its track is matched.
//!
//! An entry whose track is still in the live list is only a marker (the live track *is*
//! the entry and is predicted once, as a live track); an entry whose track was deleted
//! owns the [`Track`] (motion state, hits, appearance) and is predicted here.

use crate::config::{OverlapMetric, SolverKind};
use crate::matching::{Association, SolverError, min_cost_matching};
use crate::stages::{Stage, StageContext, overlap, within};
use crate::track::{Track, TrackState};
use std::collections::BTreeMap;

/// One remembered track.
#[derive(Debug, Clone)]
pub struct MemoryEntry {
    /// The frame of the track's last update.
    pub last_seen: u32,
    /// The track itself once Deep SORT deleted it; `None` while it is still live.
    pub parked: Option<Track>,
}

/// Remembered tracks by id (ascending id is the candidate order).
#[derive(Debug, Clone, Default)]
pub struct OcclusionMemory {
    entries: BTreeMap<u64, MemoryEntry>,
}

impl OcclusionMemory {
    pub fn new() -> Self {
        Self::default()
    }

    /// True when nothing is remembered.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// True when the track `id` is remembered.
    #[cfg(test)]
    pub fn contains(&self, id: u64) -> bool {
        self.entries.contains_key(&id)
    }

    /// Remembers a live confirmed track that no stage matched in this frame.
    pub fn remember(&mut self, track: &Track) {
        self.entries.entry(track.id).or_insert(MemoryEntry { last_seen: track.last_seen, parked: None });
    }

    /// Takes over a track that Deep SORT deletes; returns it back if it is not remembered.
    pub fn park(&mut self, track: Track) -> Option<Track> {
        match self.entries.get_mut(&track.id) {
            Some(entry) => {
                entry.parked = Some(track);
                None
            }
            None => Some(track),
        }
    }

    /// Moves every parked track by a camera-motion warp (live ones are warped with the list).
    pub fn warp(&mut self, warp: &crate::camera::Warp) {
        for entry in self.entries.values_mut() {
            if let Some(track) = entry.parked.as_mut() {
                track.motion.warp(warp);
            }
        }
    }

    /// Advances every parked track by one frame (live ones are predicted with the list).
    pub fn predict(&mut self) {
        for entry in self.entries.values_mut() {
            if let Some(track) = entry.parked.as_mut() {
                track.predict();
            }
        }
    }

    /// Forgets entries with `frame - last_seen > max_age`.
    pub fn forget_older_than(&mut self, frame: u32, max_age: u32) {
        self.entries.retain(|_, entry| frame.saturating_sub(entry.last_seen) <= max_age);
    }

    /// Removes the entry of `id` (its track was matched), returning it.
    pub fn remove(&mut self, id: u64) -> Option<MemoryEntry> {
        self.entries.remove(&id)
    }

    /// Ids of all entries, ascending.
    pub fn ids(&self) -> Vec<u64> {
        self.entries.keys().copied().collect()
    }

    /// The parked track of `id`, if Deep SORT deleted it.
    pub fn parked(&self, id: u64) -> Option<&Track> {
        self.entries.get(&id).and_then(|entry| entry.parked.as_ref())
    }
}

/// The memory's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryRule {
    /// Entries with `frame - last_seen > max_age` are forgotten.
    pub max_age: u32,
    pub metric: OverlapMetric,
    /// Gate on `1 - overlap`.
    pub max_distance: f64,
    /// Optional appearance gate.
    pub max_cosine_distance: Option<f64>,
    /// Optional squared-Mahalanobis gate.
    pub gating_threshold: Option<f64>,
    pub solver: SolverKind,
}

/// The `memory` stage: the rule and the remembered tracks.
#[derive(Debug, Clone)]
pub struct MemoryStage {
    rule: MemoryRule,
    memory: OcclusionMemory,
}

impl MemoryStage {
    /// An empty memory with `rule`.
    pub fn new(rule: MemoryRule) -> Self {
        Self { rule, memory: OcclusionMemory::new() }
    }
}

impl Stage for MemoryStage {
    fn begin_frame(&mut self, frame: u32) {
        self.memory.predict();
        self.memory.forget_older_than(frame, self.rule.max_age);
    }

    fn camera_moved(&mut self, warp: &crate::camera::Warp) {
        self.memory.warp(warp);
    }

    fn associate(
        &mut self,
        context: &mut StageContext<'_, '_>,
        association: &mut Association,
    ) -> Result<(), SolverError> {
        if self.memory.is_empty() || association.unmatched_detections.is_empty() {
            return Ok(());
        }
        // Entries whose track a stage matched in this frame leave the memory afterwards.
        let matched_ids: Vec<u64> = association.matches.iter().map(|&(t, _)| context.tracks[t].id).collect();
        let candidates: Vec<u64> = self.memory.ids().into_iter().filter(|id| !matched_ids.contains(id)).collect();
        if candidates.is_empty() {
            return Ok(());
        }
        let live_index = |tracks: &[Track], id: u64| tracks.iter().position(|t| t.id == id);
        let tracks = &*context.tracks;
        let candidate_tracks: Vec<&Track> = candidates
            .iter()
            .filter_map(|&id| self.memory.parked(id).or_else(|| live_index(tracks, id).map(|k| &tracks[k])))
            .collect();
        let rule = self.rule;
        let detections = context.detections;
        let rows: Vec<usize> = (0..candidate_tracks.len()).collect();
        let step = min_cost_matching(
            context.workspace,
            rule.solver,
            rule.max_distance,
            &rows,
            &association.unmatched_detections,
            |r, d| {
                let track = candidate_tracks[r];
                let detection = &detections[d];
                if let Some(gate) = rule.gating_threshold
                    && !within(track.motion.gating_distance(&detection.xyah)?, gate)
                {
                    return None;
                }
                if let Some(gate) = rule.max_cosine_distance
                    && !within(track.appearance.distance(detection.feature, detection.feature64)?, gate)
                {
                    return None;
                }
                Some(1.0 - overlap(rule.metric, &track.tlwh(), &detection.tlwh))
            },
        )?;
        let matched_candidates: Vec<(u64, usize)> =
            step.matches.iter().map(|&(r, d)| (candidate_tracks[r].id, d)).collect();
        for (id, d) in matched_candidates {
            context.stats.reidentifications += 1;
            let index = match live_index(context.tracks, id) {
                Some(index) => index,
                None => {
                    let Some(entry) = self.memory.remove(id) else { continue };
                    let Some(mut track) = entry.parked else { continue };
                    track.state = TrackState::Confirmed;
                    context.tracks.push(track);
                    context.stats.restored += 1;
                    context.tracks.len() - 1
                }
            };
            association.matches.push((index, d));
            association.unmatched_tracks.retain(|&t| t != index);
        }
        association.unmatched_detections = step.unmatched_detections;
        Ok(())
    }

    fn track_matched(&mut self, track: &Track) {
        self.memory.remove(track.id);
    }

    fn track_missed(&mut self, track: &Track) {
        if track.is_confirmed() && track.time_since_update == 1 {
            self.memory.remember(track);
        }
    }

    fn track_deleted(&mut self, track: Track) -> Option<Track> {
        self.memory.park(track)
    }

    #[cfg(test)]
    fn memory(&self) -> Option<&OcclusionMemory> {
        Some(&self.memory)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::appearance::TrackAppearance;
    use crate::config::MotionConfig;
    use crate::detection::Detection;
    use crate::motion::MotionModel;
    use mottrack_core::geometry::Tlwh;

    fn confirmed(id: u64, frame: u32) -> Track {
        let detection = Detection::without_feature(Tlwh::new(5.0, 0.0, 10.0, 20.0), 1.0);
        let motion = MotionModel::new(&MotionConfig::DeepSort { cmc: crate::config::CameraMotionSource::Off })
            .initiate(&detection);
        let mut track = Track::new(id, motion, TrackAppearance::None, frame);
        track.state = TrackState::Confirmed;
        track
    }

    #[test]
    fn parks_only_remembered_tracks_and_forgets_old_entries() {
        let mut memory = OcclusionMemory::new();
        let kept = confirmed(3, 10);
        memory.remember(&kept);
        assert!(memory.park(kept).is_none());
        assert!(memory.park(confirmed(4, 10)).is_some(), "an unremembered track is not parked");
        memory.predict();
        assert_eq!(memory.parked(3).map(|t| t.time_since_update), Some(1));
        memory.forget_older_than(70, 60);
        assert!(memory.contains(3), "70 - 10 = 60 is not older than 60");
        memory.forget_older_than(71, 60);
        assert!(memory.is_empty());
    }
}

//! The occlusion memory of `dice-memory` (variants.md §3): confirmed tracks that stopped
//! matching, kept with their whole state so that a reappearing object gets its old
//! identity back, even after Deep SORT deleted the track.
//!
//! An entry whose track is still in the live list is only a marker (the live track *is*
//! the entry and is predicted once, as a live track); an entry whose track Deep SORT
//! deleted owns the [`Track`] (Kalman state, hits, gallery) and is predicted here.

use crate::track::track::Track;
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
    /// An empty memory.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when nothing is remembered.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// True when the track `id` is remembered.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Xyah;
    use crate::track::track::TrackState;

    fn confirmed(id: u64, frame: u32) -> Track {
        let mut track = Track::new(id, &Xyah { cx: 10.0, cy: 10.0, a: 0.5, h: 20.0 }, &[1.0], frame);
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

//! One track: identity, motion state, lifecycle counters and appearance state. What the
//! counters mean for birth and death is the lifecycle's rule (`lifecycle.rs`).

use crate::appearance::TrackAppearance;
use crate::detection::Detection;
use crate::motion::Motion;
use mottrack_core::geometry::Tlwh;

/// Lifecycle state of a track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackState {
    /// New, not yet confirmed.
    Tentative,
    /// Confirmed: written to the output and matched by appearance.
    Confirmed,
    /// To be removed at the end of the frame.
    Deleted,
}

/// ByteTrack's state of a track (`STrack.state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ByteStatus {
    /// In the tracked list.
    Tracked,
    /// In the lost list.
    Lost,
    /// Removed (a lost track may linger one step in the lost list).
    Removed,
}

/// The per-track state of ByteTrack's lifecycle (unused by the other families).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ByteState {
    /// `STrack.state`.
    pub status: ByteStatus,
    /// `is_activated`: matched at least once after birth (or born in the first step).
    pub activated: bool,
    /// The step of the last update (`STrack.frame_id`).
    pub last_step: u64,
    /// The step of birth (`start_frame`).
    pub start_step: u64,
    /// In the lost list (as of the end of the previous step).
    pub in_lost_list: bool,
    /// Its id is in the tracker's `removed_stracks` list (forever).
    pub listed_removed: bool,
}

impl Default for ByteState {
    fn default() -> Self {
        Self {
            status: ByteStatus::Tracked,
            activated: false,
            last_step: 0,
            start_step: 0,
            in_lost_list: false,
            listed_removed: false,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Track {
    /// The identity written to the output (1-based, per sequence).
    pub id: u64,
    pub motion: Motion,
    /// Number of detections associated so far.
    pub hits: u32,
    /// Frames since the track was created.
    pub age: u32,
    /// Frames since the last associated detection.
    pub time_since_update: u32,
    /// Consecutive frames with an associated detection (SORT's `hit_streak`: 0 at birth,
    /// reset by a prediction after a missed frame).
    pub hit_streak: u32,
    pub state: TrackState,
    /// The frame of the last associated detection.
    pub last_seen: u32,
    /// The appearance state the appearance stages compare against.
    pub appearance: TrackAppearance,
    /// ByteTrack's lifecycle state.
    pub byte: ByteState,
    /// The detection (index into the step's detections) that updated or started the track
    /// in the latest step, `None` when it had none then (what [`crate::OnlineTracker`]
    /// reports per output row).
    pub detection: Option<usize>,
}

impl Track {
    /// A new tentative track from an unmatched detection seen in `frame`.
    pub fn new(id: u64, motion: Motion, appearance: TrackAppearance, frame: u32) -> Self {
        Self {
            id,
            motion,
            hits: 1,
            age: 1,
            time_since_update: 0,
            hit_streak: 0,
            state: TrackState::Tentative,
            last_seen: frame,
            appearance,
            byte: ByteState::default(),
            detection: None,
        }
    }

    /// Advances the state by one frame.
    #[inline]
    pub fn predict(&mut self) {
        self.motion.predict();
        self.age += 1;
        if self.time_since_update > 0 {
            self.hit_streak = 0;
        }
        self.time_since_update += 1;
    }

    /// Associates a detection: motion update, appearance update, counters.
    pub fn update(&mut self, detection: &Detection<'_>, frame: u32) {
        self.motion.update(detection);
        self.appearance.update(detection.feature, detection.feature64, detection.confidence);
        self.hits += 1;
        self.hit_streak += 1;
        self.time_since_update = 0;
        self.last_seen = frame;
    }

    /// True for a confirmed track.
    #[inline]
    pub fn is_confirmed(&self) -> bool {
        self.state == TrackState::Confirmed
    }

    /// The current (predicted or updated) box.
    #[inline]
    pub fn tlwh(&self) -> Tlwh {
        self.motion.tlwh()
    }
}

//! One track: identity, motion state, lifecycle counters and appearance state. What the
//! counters mean for birth and death is the lifecycle's rule (`lifecycle.rs`).

use crate::geometry::Tlwh;
use crate::track::appearance::TrackAppearance;
use crate::track::detection::Detection;
use crate::track::motion::Motion;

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

/// A single target.
#[derive(Debug, Clone)]
pub struct Track {
    /// The identity written to the output (1-based, per sequence).
    pub id: u64,
    /// The motion state.
    pub motion: Motion,
    /// Number of detections associated so far.
    pub hits: u32,
    /// Frames since the track was created.
    pub age: u32,
    /// Frames since the last associated detection.
    pub time_since_update: u32,
    /// Lifecycle state.
    pub state: TrackState,
    /// The frame of the last associated detection.
    pub last_seen: u32,
    /// The appearance state the appearance stages compare against.
    pub appearance: TrackAppearance,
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
            state: TrackState::Tentative,
            last_seen: frame,
            appearance,
        }
    }

    /// Advances the state by one frame.
    #[inline]
    pub fn predict(&mut self) {
        self.motion.predict();
        self.age += 1;
        self.time_since_update += 1;
    }

    /// Associates a detection: motion update, appearance update, counters.
    pub fn update(&mut self, detection: &Detection<'_>, frame: u32) {
        self.motion.update(detection);
        self.appearance.update(detection.feature, detection.feature64);
        self.hits += 1;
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

//! One track: its Kalman state, identity, lifecycle state and appearance (the gallery of
//! confirmed samples plus the features gathered since the last gallery update).

use crate::geometry::{Tlwh, Xyah};
use crate::track::appearance::Gallery;
use crate::track::kalman::KalmanState;

/// Lifecycle state of a track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackState {
    /// New, not yet confirmed; deleted on its first miss.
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
    /// The Kalman state.
    pub kalman: KalmanState,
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
    /// Appearance samples that the matching cascade compares against.
    pub gallery: Gallery,
    /// Features associated since the gallery was last updated (flattened).
    pub pending_features: Vec<f32>,
}

impl Track {
    /// A new tentative track from an unmatched detection seen in `frame`.
    pub fn new(id: u64, measurement: &Xyah, feature: &[f32], frame: u32) -> Self {
        Self {
            id,
            kalman: KalmanState::initiate(measurement),
            hits: 1,
            age: 1,
            time_since_update: 0,
            state: TrackState::Tentative,
            last_seen: frame,
            gallery: Gallery::new(feature.len()),
            pending_features: feature.to_vec(),
        }
    }

    /// Advances the state by one frame.
    pub fn predict(&mut self) {
        self.kalman.predict();
        self.age += 1;
        self.time_since_update += 1;
    }

    /// Associates a detection: Kalman update, feature kept, confirmation after `n_init` hits.
    pub fn update(&mut self, measurement: &Xyah, feature: &[f32], frame: u32, n_init: u32) {
        self.kalman.update(measurement);
        self.pending_features.extend_from_slice(feature);
        self.hits += 1;
        self.time_since_update = 0;
        self.last_seen = frame;
        if self.state == TrackState::Tentative && self.hits >= n_init {
            self.state = TrackState::Confirmed;
        }
    }

    /// Records a frame without association: tentative tracks die at once, confirmed ones
    /// after more than `max_age` frames.
    pub fn mark_missed(&mut self, max_age: u32) {
        if self.state == TrackState::Tentative || self.time_since_update > max_age {
            self.state = TrackState::Deleted;
        }
    }

    /// Moves the pending features into the gallery (at most `budget` samples kept).
    pub fn flush_features(&mut self, budget: usize) {
        self.gallery.extend(&self.pending_features, budget);
        self.pending_features.clear();
    }

    /// True for a confirmed track.
    pub fn is_confirmed(&self) -> bool {
        self.state == TrackState::Confirmed
    }

    /// The current (predicted or updated) box.
    pub fn tlwh(&self) -> Tlwh {
        self.kalman.xyah().to_tlwh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn z() -> Xyah {
        Xyah { cx: 50.0, cy: 50.0, a: 0.5, h: 100.0 }
    }

    #[test]
    fn confirms_on_the_second_update_with_n_init_three() {
        let mut track = Track::new(1, &z(), &[1.0], 1);
        track.predict();
        track.update(&z(), &[1.0], 2, 3);
        assert_eq!(track.state, TrackState::Tentative);
        track.predict();
        track.update(&z(), &[1.0], 3, 3);
        assert_eq!(track.state, TrackState::Confirmed);
        assert_eq!(track.pending_features.len(), 3);
    }

    #[test]
    fn tentative_dies_on_first_miss_confirmed_after_max_age() {
        let mut tentative = Track::new(1, &z(), &[1.0], 1);
        tentative.predict();
        tentative.mark_missed(30);
        assert_eq!(tentative.state, TrackState::Deleted);
        let mut confirmed = Track::new(2, &z(), &[1.0], 1);
        confirmed.state = TrackState::Confirmed;
        for _ in 0..30 {
            confirmed.predict();
            confirmed.mark_missed(30);
        }
        assert_eq!(confirmed.state, TrackState::Confirmed, "matchable up to 30 frames");
        confirmed.predict();
        confirmed.mark_missed(30);
        assert_eq!(confirmed.state, TrackState::Deleted, "deleted 31 frames after the last update");
    }
}

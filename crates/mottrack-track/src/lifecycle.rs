//! The lifecycle rule: when a track is confirmed and when it dies (the config's
//! `[lifecycle]` table). Births (one tentative track per unmatched detection, ids counted
//! per tracker from 1) are the tracker's; this decides the state changes, which detections
//! may start a track, and which tracks are predicted.

use crate::config::LifecycleConfig;
use crate::detection::Detection;
use crate::track::{ByteStatus, Track, TrackState};

/// The lifecycle rule chosen by the config.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lifecycle {
    config: LifecycleConfig,
}

impl Lifecycle {
    pub fn new(config: &LifecycleConfig) -> Self {
        Self { config: *config }
    }

    /// Before the prediction of a step: whether the track is predicted. ByteTrack predicts
    /// only the activated tracked and the lost tracks, and stops the height velocity of
    /// those not tracked (`mean_state[7] = 0`).
    #[inline]
    pub fn predicts(&self, track: &mut Track) -> bool {
        match self.config {
            LifecycleConfig::ByteTrack { .. } => match track.byte.status {
                ByteStatus::Tracked => track.byte.activated,
                ByteStatus::Lost | ByteStatus::Removed => {
                    track.motion.stop_height_velocity();
                    true
                }
            },
            LifecycleConfig::DeepSort { .. } | LifecycleConfig::Sort { .. } => true,
        }
    }

    /// Whether an unmatched detection starts a track (ByteTrack: `score >= det_thresh`).
    #[inline]
    pub fn admits(&self, detection: &Detection<'_>) -> bool {
        match self.config {
            LifecycleConfig::ByteTrack { birth_score, .. } => detection.confidence >= birth_score,
            LifecycleConfig::DeepSort { .. } | LifecycleConfig::Sort { .. } => true,
        }
    }

    /// A track was born in step `step` (ByteTrack: activated at once only in step 1).
    #[inline]
    pub fn born(&self, track: &mut Track, step: u64) {
        if let LifecycleConfig::ByteTrack { .. } = self.config {
            track.byte.activated = step == 1;
            track.byte.last_step = step;
            track.byte.start_step = step;
            if track.byte.activated {
                track.state = TrackState::Confirmed;
            }
        }
    }

    /// After a track was updated with a detection in step `step`.
    #[inline]
    pub fn matched(&self, track: &mut Track, step: u64) {
        match self.config {
            LifecycleConfig::DeepSort { n_init, .. } => {
                if track.state == TrackState::Tentative && track.hits >= n_init {
                    track.state = TrackState::Confirmed;
                }
            }
            LifecycleConfig::Sort { .. } => {}
            LifecycleConfig::ByteTrack { .. } => {
                track.byte.status = ByteStatus::Tracked;
                track.byte.activated = true;
                track.byte.last_step = step;
                track.state = TrackState::Confirmed;
            }
        }
    }

    /// After a frame in which no stage matched the track (ByteTrack: an activated tracked
    /// track is lost, an unconfirmed one removed at once).
    #[inline]
    pub fn missed(&self, track: &mut Track) {
        match self.config {
            LifecycleConfig::DeepSort { max_age, .. } => {
                if track.state == TrackState::Tentative || track.time_since_update > max_age {
                    track.state = TrackState::Deleted;
                }
            }
            LifecycleConfig::Sort { max_age, .. } => {
                if track.time_since_update > max_age {
                    track.state = TrackState::Deleted;
                }
            }
            LifecycleConfig::ByteTrack { .. } => {
                if track.byte.status == ByteStatus::Tracked {
                    if track.byte.activated {
                        track.byte.status = ByteStatus::Lost;
                    } else {
                        track.byte.status = ByteStatus::Removed;
                        track.state = TrackState::Deleted;
                    }
                }
            }
        }
    }

    /// True when [`Lifecycle::end_frame`] has work to do.
    #[inline]
    pub fn has_end_frame(&self) -> bool {
        matches!(self.config, LifecycleConfig::Sort { .. } | LifecycleConfig::ByteTrack { .. })
    }

    /// After births and deletions, with `steps` the number of tracker steps so far: SORT's
    /// per-frame confirmation (`hit_streak >= min_hits or frame_count <= min_hits`);
    /// ByteTrack's removals and list order ([`crate::byte_lists::end_step`]).
    pub fn end_frame(&self, tracks: &mut Vec<Track>, steps: u64) {
        match self.config {
            LifecycleConfig::Sort { min_hits, .. } => {
                let early = steps <= u64::from(min_hits);
                for track in tracks {
                    track.state = if early || track.hit_streak >= min_hits {
                        TrackState::Confirmed
                    } else {
                        TrackState::Tentative
                    };
                }
            }
            LifecycleConfig::ByteTrack { max_time_lost, duplicate_distance, .. } => {
                crate::byte_lists::end_step(tracks, steps, max_time_lost, duplicate_distance)
            }
            LifecycleConfig::DeepSort { .. } => {}
        }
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

    fn track(id: u64) -> (Track, Detection<'static>) {
        let detection = Detection::without_feature(Tlwh::new(25.0, 0.0, 50.0, 100.0), 1.0);
        let motion = MotionModel::new(&MotionConfig::DeepSort { cmc: crate::config::CameraMotionSource::Off })
            .initiate(&detection);
        (Track::new(id, motion, TrackAppearance::None, 1), detection)
    }

    #[test]
    fn confirms_on_the_second_update_with_n_init_three() {
        let rule = Lifecycle::new(&LifecycleConfig::DeepSort { max_age: 30, n_init: 3 });
        let (mut track, detection) = track(1);
        track.predict();
        track.update(&detection, 2);
        rule.matched(&mut track, 2);
        assert_eq!(track.state, TrackState::Tentative);
        track.predict();
        track.update(&detection, 3);
        rule.matched(&mut track, 2);
        assert_eq!(track.state, TrackState::Confirmed);
    }

    #[test]
    fn tentative_dies_on_first_miss_confirmed_after_max_age() {
        let rule = Lifecycle::new(&LifecycleConfig::DeepSort { max_age: 30, n_init: 3 });
        let (mut tentative, _) = track(1);
        tentative.predict();
        rule.missed(&mut tentative);
        assert_eq!(tentative.state, TrackState::Deleted);
        let (mut confirmed, _) = track(2);
        confirmed.state = TrackState::Confirmed;
        for _ in 0..30 {
            confirmed.predict();
            rule.missed(&mut confirmed);
        }
        assert_eq!(confirmed.state, TrackState::Confirmed, "matchable up to 30 frames");
        confirmed.predict();
        rule.missed(&mut confirmed);
        assert_eq!(confirmed.state, TrackState::Deleted, "deleted 31 frames after the last update");
    }
}

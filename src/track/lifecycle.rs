//! The lifecycle rule: when a track is confirmed and when it dies (the config's
//! `[lifecycle]` table). Births (one tentative track per unmatched detection, ids counted
//! per tracker from 1) are the tracker's; this decides the state changes.

use crate::track::config::LifecycleConfig;
use crate::track::track::{Track, TrackState};

/// The lifecycle rule chosen by the config.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lifecycle {
    /// Deep SORT: confirmed after `n_init` hits; a tentative track dies on its first miss,
    /// a confirmed one after more than `max_age` frames without an update.
    DeepSort {
        /// Frames without an update a confirmed track survives.
        max_age: u32,
        /// Hits needed for confirmation.
        n_init: u32,
    },
}

impl Lifecycle {
    /// The rule a config asks for.
    pub fn new(config: &LifecycleConfig) -> Self {
        match *config {
            LifecycleConfig::DeepSort { max_age, n_init } => Self::DeepSort { max_age, n_init },
        }
    }

    /// After a track was updated with a detection.
    #[inline]
    pub fn matched(&self, track: &mut Track) {
        match *self {
            Self::DeepSort { n_init, .. } => {
                if track.state == TrackState::Tentative && track.hits >= n_init {
                    track.state = TrackState::Confirmed;
                }
            }
        }
    }

    /// After a frame in which no stage matched the track.
    #[inline]
    pub fn missed(&self, track: &mut Track) {
        match *self {
            Self::DeepSort { max_age, .. } => {
                if track.state == TrackState::Tentative || track.time_since_update > max_age {
                    track.state = TrackState::Deleted;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Tlwh;
    use crate::track::appearance::TrackAppearance;
    use crate::track::config::MotionConfig;
    use crate::track::detection::Detection;
    use crate::track::motion::MotionModel;

    fn track(id: u64) -> (Track, Detection<'static>) {
        let detection = Detection::without_feature(Tlwh::new(25.0, 0.0, 50.0, 100.0), 1.0);
        let motion = MotionModel::new(&MotionConfig::DeepSort {}).initiate(&detection);
        (Track::new(id, motion, TrackAppearance::None, 1), detection)
    }

    #[test]
    fn confirms_on_the_second_update_with_n_init_three() {
        let rule = Lifecycle::DeepSort { max_age: 30, n_init: 3 };
        let (mut track, detection) = track(1);
        track.predict();
        track.update(&detection, 2);
        rule.matched(&mut track);
        assert_eq!(track.state, TrackState::Tentative);
        track.predict();
        track.update(&detection, 3);
        rule.matched(&mut track);
        assert_eq!(track.state, TrackState::Confirmed);
    }

    #[test]
    fn tentative_dies_on_first_miss_confirmed_after_max_age() {
        let rule = Lifecycle::DeepSort { max_age: 30, n_init: 3 };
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

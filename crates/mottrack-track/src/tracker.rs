//! The multi-target tracker: one type for every variant, assembled from the parts its
//! [`TrackerConfig`] chooses (motion model, appearance state, association stages,
//! lifecycle, output rule). See the [`crate`] module doc for the frame loop.

use crate::appearance::TrackAppearance;
use crate::camera::{CameraMotion, Warp};
use crate::config::TrackerConfig;
use crate::detection::Detection;
use crate::lifecycle::Lifecycle;
use crate::matching::{Association, SolverError, Workspace};
use crate::motion::MotionModel;
use crate::output::{TrackBox, frame_rows};
use crate::stages::{self, Stage, StageContext, TrackerStats};
use crate::track::{Track, TrackState};

/// The tracker state of one sequence.
#[derive(Debug)]
pub struct Tracker {
    config: TrackerConfig,
    motion: MotionModel,
    lifecycle: Lifecycle,
    stages: Vec<Box<dyn Stage>>,
    /// Whether tracks keep an appearance state (some stage compares features).
    appearance: bool,
    tracks: Vec<Track>,
    next_id: u64,
    workspace: Workspace,
    /// The frame's association (its vectors reused from frame to frame).
    association: Association,
    stats: TrackerStats,
    /// Steps so far (frames given to [`Tracker::step`]).
    steps: u64,
    /// The camera motion, one warp per step, when the config compensates it.
    camera: Option<std::sync::Arc<CameraMotion>>,
    /// The config compensates camera motion (a step without a warp fails).
    needs_camera: bool,
    /// The warp of the next step, given frame by frame ([`Tracker::set_next_warp`]); it
    /// takes the place of [`Tracker::camera`]'s line.
    next_warp: Option<Warp>,
}

impl Tracker {
    /// A tracker with no tracks; ids start at 1.
    #[cfg(test)]
    pub fn new(config: TrackerConfig) -> Self {
        Self::with_camera(config, None)
    }

    /// [`Tracker::new`] with the camera motion of the sequence (used when the config's
    /// `motion.cmc` is `"file"`; ignored otherwise).
    pub fn with_camera(config: TrackerConfig, camera: Option<std::sync::Arc<CameraMotion>>) -> Self {
        let needs_camera = config.motion.cmc() == crate::config::CameraMotionSource::File;
        Self {
            camera: camera.filter(|_| needs_camera),
            needs_camera,
            next_warp: None,
            motion: MotionModel::new(&config.motion),
            lifecycle: Lifecycle::new(&config.lifecycle),
            stages: stages::build(&config),
            appearance: config.needs_features(),
            config,
            tracks: Vec::new(),
            next_id: 1,
            workspace: Workspace::new(),
            association: Association::default(),
            stats: TrackerStats::default(),
            steps: 0,
        }
    }

    /// The live tracks, in list order (creation order, restored tracks appended).
    #[cfg(test)]
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// The occlusion memory, when a memory stage is configured.
    #[cfg(test)]
    pub fn memory(&self) -> Option<&stages::memory::OcclusionMemory> {
        self.stages.iter().find_map(|stage| stage.memory())
    }

    /// The config the tracker was built from.
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    pub fn stats(&self) -> TrackerStats {
        self.stats
    }

    /// The camera's warp from the previous step's frame to the next step's, for a tracker
    /// fed frame by frame (it takes the place of the camera-motion file's line; ignored
    /// when the config does not compensate camera motion).
    pub fn set_next_warp(&mut self, warp: Warp) {
        self.next_warp = Some(warp);
    }

    /// Drops a warp given for a frame the tracker does not step (an empty frame under
    /// `skip_empty_frames`), so that it cannot move the next frame's tracks.
    pub(crate) fn discard_next_warp(&mut self) {
        self.next_warp = None;
    }

    /// Processes one frame's detections (already filtered and ordered) and returns the
    /// boxes to write (the output rule's tracks, in track-list order). Fails when a stage's
    /// solver fails (the tracker is then in the middle of the frame: the run of the sequence
    /// ends with the error).
    pub fn step(&mut self, frame: u32, detections: &[Detection<'_>]) -> Result<Vec<TrackBox>, SolverError> {
        self.steps += 1;
        let before_prediction = self.motion.warps_before_prediction();
        if before_prediction {
            // Deep OC-SORT: the frame's line (`file_affines[name][frame - 1]`), before predicting.
            self.move_camera(u64::from(frame))?;
        }
        for track in &mut self.tracks {
            track.detection = None;
            if self.lifecycle.predicts(track) {
                track.predict();
            }
        }
        if self.motion.drops_invalid_predictions() {
            // SORT: tracks whose predicted box is not a number are dropped.
            self.tracks.retain(|t| !t.motion.corners().iter().any(|v| v.is_nan()));
        }
        for stage in &mut self.stages {
            stage.begin_frame(frame);
        }
        if !before_prediction {
            self.move_camera(self.steps)?;
        }

        let mut association = std::mem::take(&mut self.association);
        association.start(self.tracks.len(), detections.len());
        let mut context = StageContext {
            tracks: &mut self.tracks,
            detections,
            workspace: &mut self.workspace,
            stats: &mut self.stats,
        };
        for stage in &mut self.stages {
            stage.associate(&mut context, &mut association)?;
        }

        for &(t, d) in &association.matches {
            let track = &mut self.tracks[t];
            track.update(&detections[d], frame);
            track.detection = Some(d);
            self.lifecycle.matched(track, self.steps);
            for stage in &mut self.stages {
                stage.track_matched(track);
            }
        }
        for &t in &association.unmatched_tracks {
            let track = &mut self.tracks[t];
            track.motion.missed();
            for stage in &mut self.stages {
                stage.track_missed(track);
            }
            self.lifecycle.missed(track);
        }
        for &d in &association.unmatched_detections {
            let detection = &detections[d];
            if !self.lifecycle.admits(detection) {
                continue;
            }
            let appearance = if self.appearance {
                TrackAppearance::new(&self.config.appearance, detection.feature, detection.feature64)
            } else {
                TrackAppearance::None
            };
            let mut track = Track::new(self.next_id, self.motion.initiate(detection), appearance, frame);
            track.detection = Some(d);
            self.lifecycle.born(&mut track, self.steps);
            self.tracks.push(track);
            self.next_id += 1;
            self.stats.ids_created += 1;
        }

        self.association = association;
        if self.tracks.iter().any(|t| t.state == TrackState::Deleted) {
            let deleted: Vec<Track> = self.tracks.extract_if(.., |t| t.state == TrackState::Deleted).collect();
            for track in deleted {
                // A stage may keep a deleted track (the memory parks it); others are dropped.
                let mut offered = Some(track);
                for stage in &mut self.stages {
                    let Some(track) = offered.take() else { break };
                    offered = stage.track_deleted(track);
                }
            }
        }
        for track in &mut self.tracks {
            if track.is_confirmed() {
                track.appearance.end_frame();
            }
        }
        if self.lifecycle.has_end_frame() {
            self.lifecycle.end_frame(&mut self.tracks, self.steps);
        }

        Ok(frame_rows(&self.config.output, &self.tracks))
    }

    /// Moves every track (and the tracks stages keep) by the warp given for this step
    /// ([`Tracker::set_next_warp`]), else line `line` (1-based) of the camera motion, when the
    /// config compensates it.
    fn move_camera(&mut self, line: u64) -> Result<(), SolverError> {
        let warp = match (self.next_warp.take(), &self.camera) {
            (Some(warp), _) => Some(warp),
            (None, Some(camera)) => {
                Some(*camera.warp(line).ok_or(SolverError::NoCameraMotion { step: line, lines: camera.warps.len() })?)
            }
            (None, None) => None,
        };
        if self.needs_camera && warp.is_none() {
            return Err(SolverError::CameraMotionMissing);
        }
        // An identity warp leaves every state as it is (exactly so in BoT-SORT's and Deep
        // OC-SORT's products; the box round trip of the xyah rule would round).
        if let Some(warp) = warp.filter(|w| *w != crate::camera::IDENTITY)
            && self.needs_camera
        {
            for track in &mut self.tracks {
                track.motion.warp(&warp);
            }
            for stage in &mut self.stages {
                stage.camera_moved(&warp);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{OptionalGate, StageConfig, TrackerConfig};
    use mottrack_core::geometry::{Tlwh, dice, iou};
    use mottrack_core::numeric::normalize;

    const BUILT_IN_BASELINE: &str = crate::config::BUILT_IN[0].1;

    fn config(name: &str) -> TrackerConfig {
        crate::config::VariantConfig::built_in(name).unwrap().config
    }

    fn with_memory(mut config: TrackerConfig, cosine: Option<f64>, mahalanobis: bool) -> TrackerConfig {
        for stage in &mut config.stages {
            if let StageConfig::Memory { max_cosine_distance, gating_threshold, .. } = stage {
                *max_cosine_distance = OptionalGate(cosine);
                *gating_threshold = OptionalGate(mahalanobis.then_some(9.4877));
            }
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
            ids.push(tracker.step(frame, &detections).unwrap().iter().map(|b| b.id).collect());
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
        assert!(tracker.memory().unwrap().is_empty(), "a matched entry leaves the memory");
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
            tracker.step(frame, &[Detection::new(SAME_PLACE, &f)]).unwrap();
        }
        tracker.step(3, &[]).unwrap();
        assert!(tracker.memory().unwrap().is_empty());
        assert!(tracker.tracks().is_empty(), "a tentative track dies on its first miss");
        for frame in 4..=40 {
            tracker.step(frame, &[]).unwrap();
        }
        tracker.step(41, &[Detection::new(SAME_PLACE, &f)]).unwrap();
        assert_eq!(tracker.tracks()[0].id, 2);
        assert_eq!(tracker.stats().reidentifications, 0);
    }

    #[test]
    fn a_confirmed_track_enters_memory_on_its_first_miss() {
        let mut tracker = Tracker::new(config("dice-memory"));
        let f = feature(0);
        for frame in 1..=5 {
            tracker.step(frame, &[Detection::new(SAME_PLACE, &f)]).unwrap();
        }
        assert!(tracker.memory().unwrap().is_empty());
        tracker.step(6, &[]).unwrap();
        assert!(tracker.memory().unwrap().contains(1));
        assert!(tracker.memory().unwrap().parked(1).is_none(), "still alive: the entry is the live track");
        for frame in 7..=37 {
            tracker.step(frame, &[]).unwrap();
        }
        assert!(tracker.tracks().is_empty(), "Deep SORT deleted it");
        let parked = tracker.memory().unwrap().parked(1).expect("the memory keeps the deleted track");
        assert_eq!(parked.time_since_update, 32, "parked tracks are predicted every frame");
        assert_eq!(parked.appearance.gallery().unwrap().len(), 5);
    }

    #[test]
    fn the_restored_gallery_is_used_by_the_next_cascade() {
        // The re-identifying detection looks different (axis 1); the track's gallery
        // still holds the original samples, so the original appearance matches at once.
        let (_, tracker) = occlusion(config("dice-memory"), 10, 40, SAME_PLACE, 1);
        let track = &tracker.tracks()[0];
        assert_eq!(track.id, 1);
        assert_eq!(track.appearance.gallery().unwrap().len(), 10 + 5, "ten old samples restored plus five new");
        assert!(track.appearance.gallery().unwrap().min_cosine_distance(&feature(0)).unwrap() < 1e-6);
        // Behaviour: after the restore, a detection with the original appearance at the
        // same place is matched by the cascade (appearance), keeping id 1.
        let mut tracker = tracker;
        let original = feature(0);
        let boxes = tracker.step(56, &[Detection::new(SAME_PLACE, &original)]).unwrap();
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
            tracker.step(1, &[Detection::new(a, &f)]).unwrap();
            tracker.step(2, &[Detection::new(b, &g)]).unwrap();
            assert_eq!(tracker.tracks().last().map(|t| t.id), Some(expected_id), "{name}");
        }
    }

    #[test]
    fn a_config_without_appearance_stages_runs_without_features() {
        let text: String = BUILT_IN_BASELINE
            .replace("kind = \"nearest\"", "kind = \"none\"")
            .split("[[stages]]")
            .enumerate()
            .filter(|(k, _)| *k != 1) // drop the cascade
            .map(|(_, part)| part.to_string())
            .collect::<Vec<_>>()
            .join("[[stages]]")
            .lines()
            .filter(|l| !l.starts_with("nn_budget"))
            .map(|l| format!("{l}\n"))
            .collect();
        let config = TrackerConfig::from_toml(&text, "overlap-only").unwrap();
        assert_eq!(config.stages.len(), 1);
        assert!(!config.needs_features());
        let mut tracker = Tracker::new(config);
        let mut written = Vec::new();
        for frame in 1..=10 {
            let b = Tlwh::new(100.0 + 3.0 * f64::from(frame), 100.0, 50.0, 100.0);
            let boxes = tracker.step(frame, &[Detection::without_feature(b, 0.9)]).unwrap();
            written.extend(boxes.into_iter().map(|b| b.id));
        }
        assert_eq!(written, vec![1; 8], "confirmed at the third frame, one id throughout");
        assert_eq!(tracker.tracks()[0].appearance, TrackAppearance::None);
    }

    fn person(x: f64, score: f64) -> Detection<'static> {
        Detection::without_feature(Tlwh::new(x, 100.0, 40.0, 100.0), score)
    }

    fn step_ids(tracker: &mut Tracker, frame: u32, detections: &[Detection<'_>]) -> Vec<u64> {
        tracker.step(frame, detections).unwrap().iter().map(|b| b.id).collect()
    }

    #[test]
    fn sort_writes_everything_in_the_first_min_hits_frames_then_needs_a_streak() {
        let mut sort = Tracker::new(config("sort"));
        // Frames 1-3: written at once, newest track first.
        assert_eq!(step_ids(&mut sort, 1, &[person(0.0, 0.9), person(300.0, 0.9)]), vec![2, 1]);
        assert_eq!(step_ids(&mut sort, 2, &[person(1.0, 0.9), person(301.0, 0.9)]), vec![2, 1]);
        assert_eq!(step_ids(&mut sort, 3, &[person(2.0, 0.9), person(302.0, 0.9), person(900.0, 0.9)]), vec![3, 2, 1]);
        // Frame 4: track 3 has one hit, so it is not written; a missed track is not written.
        assert_eq!(step_ids(&mut sort, 4, &[person(3.0, 0.9), person(901.0, 0.9)]), vec![1]);
        // max_age 1: track 2 (missed in frame 4) survives one more frame, then is deleted.
        step_ids(&mut sort, 5, &[person(4.0, 0.9), person(902.0, 0.9)]);
        let ids = step_ids(&mut sort, 6, &[person(5.0, 0.9), person(903.0, 0.9), person(305.0, 0.9)]);
        assert_eq!(ids, vec![3, 1], "track 3 has its third hit; the returning person gets a new id");
        assert_eq!(sort.stats().ids_created, 4);
    }

    #[test]
    fn ocsort_writes_the_last_observation() {
        let mut oc = Tracker::new(config("ocsort"));
        let rows = oc.step(1, &[person(300.0, 0.61)]).unwrap();
        // A new track has only the placeholder observation: its Kalman box is written
        // (r = w / (h + 1e-6), so not exactly the detection).
        let b = rows[0].tlwh;
        assert!((b.x - 300.0).abs() < 1e-3 && b.x != 300.0, "{b:?}");
        let rows = oc.step(2, &[person(302.5, 0.9)]).unwrap();
        assert_eq!(rows[0].tlwh, Tlwh::new(302.5, 100.0, 40.0, 100.0), "the matched detection itself");
    }

    #[test]
    fn a_negative_observation_sum_counts_as_no_observation() {
        let mut oc = Tracker::new(config("ocsort"));
        let left = |x: f64| Detection::without_feature(Tlwh::new(x, -300.0, 40.0, 100.0), 0.9);
        oc.step(1, &[left(-100.0)]).unwrap();
        let rows = oc.step(2, &[left(-99.0)]).unwrap();
        // x1 + y1 + x2 + y2 + score < 0: the Kalman box, not the detection, is written.
        assert_ne!(rows[0].tlwh, Tlwh::new(-99.0, -300.0, 40.0, 100.0));
        let record = oc.tracks()[0].motion.observations().unwrap();
        assert!(record.velocity.is_none(), "no velocity from a placeholder");
    }

    /// One ByteTrack step on `[x1, y1, x2, y2, score]` boxes, through the preprocessing.
    fn byte_step(tracker: &mut Tracker, frame: u32, boxes: &[[f64; 5]]) -> Vec<u64> {
        let detections: Vec<Detection<'_>> = boxes
            .iter()
            .filter(|b| b[4] > 0.1)
            .map(|b| Detection::without_feature(Tlwh::new(b[0], b[1], b[2] - b[0], b[3] - b[1]), b[4]))
            .collect();
        tracker.step(frame, &detections).unwrap().iter().map(|b| b.id).collect()
    }

    fn standing(x: f64, score: f64) -> [f64; 5] {
        [x, 100.0, x + 40.0, 200.0, score]
    }

    #[test]
    fn bytetrack_first_frame_tracks_are_active_later_births_need_a_second_hit() {
        let mut byte = Tracker::new(config("bytetrack"));
        // 0.7 is a birth (>=); 0.65 is high but below the birth threshold.
        assert_eq!(byte_step(&mut byte, 1, &[standing(0.0, 0.7), standing(300.0, 0.65)]), vec![1]);
        let ids = byte_step(&mut byte, 2, &[standing(1.0, 0.9), standing(600.0, 0.9)]);
        assert_eq!(ids, vec![1], "track 2 is unconfirmed");
        assert_eq!(byte_step(&mut byte, 3, &[standing(2.0, 0.9), standing(601.0, 0.9)]), vec![1, 2]);
        assert_eq!(byte.stats().ids_created, 2);
    }

    #[test]
    fn bytetrack_scores_of_exactly_0_6_are_in_neither_band() {
        use crate::track::ByteStatus;
        let mut byte = Tracker::new(config("bytetrack"));
        byte_step(&mut byte, 1, &[standing(0.0, 0.9)]);
        // A low-score detection keeps the track (second stage)...
        assert_eq!(byte_step(&mut byte, 2, &[standing(1.0, 0.3)]), vec![1]);
        // ... a score of exactly 0.6 is neither high nor low: the track is lost.
        assert!(byte_step(&mut byte, 3, &[standing(2.0, 0.6)]).is_empty());
        assert_eq!(byte.tracks().len(), 1);
        assert_eq!(byte.tracks()[0].byte.status, ByteStatus::Lost);
        // Re-found by a high-score detection with its old id.
        assert_eq!(byte_step(&mut byte, 4, &[standing(3.0, 0.9)]), vec![1]);
        assert_eq!(byte.tracks()[0].byte.status, ByteStatus::Tracked);
    }

    #[test]
    fn bytetrack_removes_a_lost_track_after_max_time_lost_steps_one_step_late() {
        use crate::track::ByteStatus;
        let mut byte = Tracker::new(config("bytetrack"));
        byte_step(&mut byte, 1, &[standing(0.0, 0.9)]);
        for frame in 2..=32 {
            byte_step(&mut byte, frame, &[standing(900.0, 0.2)]);
        }
        // Lost in step 2, last seen in step 1: removed when step - 1 > 30, at step 32, but
        // still in the lost list until the next step.
        assert_eq!(byte.tracks().len(), 1);
        assert_eq!(byte.tracks()[0].byte.status, ByteStatus::Removed);
        byte_step(&mut byte, 33, &[standing(900.0, 0.2)]);
        assert!(byte.tracks().is_empty());
    }

    #[test]
    fn bytetrack_keeps_the_list_order_tracked_then_lost() {
        let mut byte = Tracker::new(config("bytetrack"));
        byte_step(&mut byte, 1, &[standing(0.0, 0.9), standing(300.0, 0.9), standing(600.0, 0.9)]);
        // Track 1 is lost; tracks 2 and 3 stay tracked, so the list is [2, 3, 1].
        byte_step(&mut byte, 2, &[standing(301.0, 0.9), standing(601.0, 0.9)]);
        let ids: Vec<u64> = byte.tracks().iter().map(|t| t.id).collect();
        assert_eq!(ids, vec![2, 3, 1]);
        // Re-found tracks join the tracked list after the births.
        let ids = byte_step(&mut byte, 3, &[standing(2.0, 0.9), standing(302.0, 0.9), standing(602.0, 0.9)]);
        assert_eq!(ids, vec![2, 3, 1]);
    }

    #[test]
    fn a_config_with_camera_motion_and_no_camera_fails_instead_of_ignoring_it() {
        let d = [Detection::without_feature(SAME_PLACE, 0.9)];
        let mut tracker = Tracker::new(config("botsort"));
        assert_eq!(tracker.step(1, &d).unwrap_err(), SolverError::CameraMotionMissing);
        let camera = std::sync::Arc::new(CameraMotion {
            path: "GMC-X.txt".into(),
            warps: vec![crate::camera::IDENTITY, [1.0, 0.0, 5.0, 0.0, 1.0, 0.0]],
        });
        let mut tracker = Tracker::with_camera(config("botsort"), Some(camera));
        let first = tracker.step(1, &d).unwrap();
        assert_eq!(first.len(), 1);
        // Frame 2 without detections: the track is predicted and moved 5 pixels right.
        let before = tracker.tracks()[0].tlwh();
        tracker.step(2, &[]).unwrap();
        let after = tracker.tracks()[0].tlwh();
        assert!((after.x - before.x - 5.0).abs() < 1e-9, "{before:?} {after:?}");
        assert_eq!(tracker.step(3, &d).unwrap_err(), SolverError::NoCameraMotion { step: 3, lines: 2 });
    }
}

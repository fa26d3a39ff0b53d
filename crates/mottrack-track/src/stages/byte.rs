//! ByteTrack's association step (`matching.linear_assignment`, yolox/tracker/matching.py):
//! `lapjv(cost, extend_cost=True, cost_limit=thresh)`, which minimises the sum of
//! `cost - thresh` over the pairs it keeps; no post-filter. Its three uses differ only in
//! the cost (`1 - IoU` with the +1 convention, fused with the detection score or not) and
//! the threshold: high-score detections against tracked and lost tracks (fused,
//! `match_thresh`), low-score detections against the still unmatched tracked ones (plain,
//! 0.5), and the remaining high-score ones against unconfirmed tracks (fused, 0.7).
//! [`ByteStage`] is one such association as an engine stage (`kind = "byte"`).

use crate::config::{ByteTracks, ScoreBand};
use crate::corners::{Corners, iou_plus_one, tlwh_corners};
use crate::matching::{Association, SolverError, check_matrix_size};
use crate::motion::corner_round_trip;
use crate::stages::box_costs::fuse_score;
use crate::stages::lap::lapjv;
use crate::stages::{Stage, StageContext};
use crate::track::{ByteStatus, Track};

/// The `byte` stage: the chosen tracks (in track-list order) against the unmatched
/// detections of one score band (in file order).
#[derive(Debug, Clone)]
pub struct ByteStage {
    pub tracks: ByteTracks,
    pub scores: ScoreBand,
    pub track_thresh: f64,
    /// Fuse the score into the distance.
    pub fuse_score: bool,
    /// `lapjv`'s cost limit.
    pub match_thresh: f64,
    /// BoT-SORT's appearance term.
    pub reid: Option<Reid>,
    /// Reused per-frame vectors.
    pub buffers: Buffers,
}

/// BoT-SORT's ReID gates.
#[derive(Debug, Clone, Copy)]
pub struct Reid {
    /// Pairs with `1 - IoU` above this take no appearance cost.
    pub proximity_thresh: f64,
    /// Halved cosine distances above this count as 1.
    pub appearance_thresh: f64,
}

impl ByteStage {
    fn takes(&self, track: &Track) -> bool {
        let b = &track.byte;
        match self.tracks {
            ByteTracks::TrackedAndLost => b.status != ByteStatus::Tracked || b.activated,
            ByteTracks::Tracked => b.status == ByteStatus::Tracked && b.activated,
            ByteTracks::Unconfirmed => b.status == ByteStatus::Tracked && !b.activated,
        }
    }

    fn in_band(&self, score: f64) -> bool {
        match self.scores {
            ScoreBand::High => score > self.track_thresh,
            ScoreBand::Low => score < self.track_thresh,
        }
    }
}

impl Stage for ByteStage {
    fn associate(&mut self, context: &mut StageContext<'_, '_>, frame: &mut Association) -> Result<(), SolverError> {
        let mut buffers = std::mem::take(&mut self.buffers);
        let result = self.associate_with(&mut buffers, context, frame);
        self.buffers = buffers;
        result
    }
}

impl ByteStage {
    /// [`Stage::associate`] with this stage's reused per-frame buffers.
    fn associate_with(
        &self,
        buffers: &mut Buffers,
        context: &StageContext<'_, '_>,
        frame: &mut Association,
    ) -> Result<(), SolverError> {
        let Buffers { tracks, detections, track_boxes, detection_boxes, scores, cost, plain, matched } = buffers;
        tracks.clear();
        tracks.extend(frame.unmatched_tracks.iter().copied().filter(|&k| self.takes(&context.tracks[k])));
        detections.clear();
        detections.extend(
            frame.unmatched_detections.iter().copied().filter(|&d| self.in_band(context.detections[d].confidence)),
        );
        if tracks.is_empty() || detections.is_empty() {
            return Ok(());
        }
        check_matrix_size(tracks.len(), detections.len())?;
        track_boxes.clear();
        track_boxes.extend(tracks.iter().map(|&k| context.tracks[k].motion.corners()));
        detection_boxes.clear();
        detection_boxes
            .extend(detections.iter().map(|&d| tlwh_corners(&corner_round_trip(&context.detections[d].tlwh))));
        scores.clear();
        scores.extend(detections.iter().map(|&d| context.detections[d].confidence));
        let fused = self.fuse_score.then_some(scores.as_slice());
        distances_into(track_boxes, detection_boxes, if self.reid.is_some() { None } else { fused }, cost);
        if let Some(reid) = self.reid {
            // The unfused distances, and from them the fused ones (the same `fuse_score`).
            plain.clone_from(cost);
            if let Some(scores) = fused {
                for (cost, score) in cost.chunks_exact_mut(detections.len()).flat_map(|row| row.iter_mut().zip(scores))
                {
                    *cost = fuse_score(*cost, *score);
                }
            }
            // np.minimum of the cost and the gated embedding distance: a NaN on either side
            // gives NaN.
            let combine = |cost: &mut f64, distance: Option<f64>| {
                let embedding = distance.map_or(1.0, |distance| distance.max(0.0) / 2.0);
                let embedding = if embedding > reid.appearance_thresh { 1.0 } else { embedding };
                *cost = if cost.is_nan() || embedding.is_nan() { f64::NAN } else { cost.min(embedding) };
            };
            let features = |col: usize| {
                let detection = &context.detections[detections[col]];
                (detection.feature, detection.feature64)
            };
            let width = detections.len();
            for (row, &k) in tracks.iter().enumerate() {
                let appearance = &context.tracks[k].appearance;
                let (cost, plain) = (&mut cost[row * width..][..width], &plain[row * width..][..width]);
                // A pair beyond the proximity gate takes 1 whatever its appearance distance
                // (even NaN: `max(0.0)` drops it), so that is not computed; the others
                // four at a time.
                let mut near = [0; 4];
                let mut count = 0;
                for col in 0..width {
                    if plain[col] > reid.proximity_thresh {
                        combine(&mut cost[col], None);
                        continue;
                    }
                    near[count] = col;
                    count += 1;
                    if count == 4 {
                        let distances = appearance.distances4([
                            features(near[0]),
                            features(near[1]),
                            features(near[2]),
                            features(near[3]),
                        ]);
                        for (&col, distance) in near.iter().zip(distances) {
                            combine(&mut cost[col], distance);
                        }
                        count = 0;
                    }
                }
                for &col in &near[..count] {
                    let (feature, feature64) = features(col);
                    combine(&mut cost[col], appearance.distance(feature, feature64));
                }
            }
        }
        let solution = lapjv(tracks.len(), detections.len(), cost, Some(self.match_thresh))?;
        let first = frame.matches.len();
        frame.matches.extend(solution.pairs().map(|(t, d)| (tracks[t], detections[d])));
        if frame.matches.len() == first {
            return Ok(());
        }
        // One flag per track then per detection: matched in this stage.
        let (n_tracks, n_detections) = (context.tracks.len(), context.detections.len());
        matched.clear();
        matched.resize(n_tracks + n_detections, false);
        for &(k, d) in &frame.matches[first..] {
            matched[k] = true;
            matched[n_tracks + d] = true;
        }
        frame.unmatched_tracks.retain(|&k| !matched[k]);
        frame.unmatched_detections.retain(|&d| !matched[n_tracks + d]);
        Ok(())
    }
}

/// The per-frame vectors of a [`ByteStage`], kept between frames so that a frame does not
/// allocate them anew.
#[derive(Debug, Clone, Default)]
pub struct Buffers {
    tracks: Vec<usize>,
    detections: Vec<usize>,
    track_boxes: Vec<Corners>,
    detection_boxes: Vec<Corners>,
    scores: Vec<f64>,
    cost: Vec<f64>,
    plain: Vec<f64>,
    matched: Vec<bool>,
}

/// The `1 - IoU` distance matrix of tracks (rows) and detections (columns) into `cost`
/// (cleared first), fused with the detection scores (`fuse_score`) when `scores` is given.
fn distances_into(tracks: &[Corners], detections: &[Corners], scores: Option<&[f64]>, cost: &mut Vec<f64>) {
    cost.clear();
    cost.reserve(tracks.len() * detections.len());
    for track in tracks {
        for (d, detection) in detections.iter().enumerate() {
            let distance = 1.0 - iou_plus_one(track, detection);
            cost.push(match scores {
                Some(scores) => fuse_score(distance, scores[d]),
                None => distance,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_at_or_above_the_limit_are_left_unmatched() {
        // Costs 0.2 (kept) and 0.95 (above the 0.9 limit: left unmatched).
        let cost = [0.2, 1.0, 1.0, 0.95];
        let solution = lapjv(2, 2, &cost, Some(0.9)).unwrap();
        assert_eq!(solution.pairs().collect::<Vec<_>>(), vec![(0, 0)]);
        assert_eq!((solution.x[1], solution.y[1]), (None, None));
    }

    #[test]
    fn fused_distance_uses_the_detection_score() {
        let tracks = [[0.0, 0.0, 9.0, 9.0]];
        let detections = [[0.0, 0.0, 9.0, 9.0], [0.0, 0.0, 9.0, 9.0]];
        let mut cost = vec![7.0];
        distances_into(&tracks, &detections, Some(&[0.8, 0.5]), &mut cost);
        assert_eq!(cost, vec![1.0 - 0.8, 1.0 - 0.5]);
    }
}

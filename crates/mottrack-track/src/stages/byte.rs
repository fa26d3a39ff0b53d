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
use mottrack_core::assignment::lapjv::LapjvError;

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
        let tracks: Vec<usize> =
            frame.unmatched_tracks.iter().copied().filter(|&k| self.takes(&context.tracks[k])).collect();
        let detections: Vec<usize> = frame
            .unmatched_detections
            .iter()
            .copied()
            .filter(|&d| self.in_band(context.detections[d].confidence))
            .collect();
        if tracks.is_empty() || detections.is_empty() {
            return Ok(());
        }
        check_matrix_size(tracks.len(), detections.len())?;
        let track_boxes: Vec<Corners> = tracks.iter().map(|&k| context.tracks[k].motion.corners()).collect();
        let detection_boxes: Vec<Corners> =
            detections.iter().map(|&d| tlwh_corners(&corner_round_trip(&context.detections[d].tlwh))).collect();
        let scores: Vec<f64> = detections.iter().map(|&d| context.detections[d].confidence).collect();
        let fused = self.fuse_score.then_some(scores.as_slice());
        let mut cost = if self.reid.is_some() {
            distances(&track_boxes, &detection_boxes, None)
        } else {
            distances(&track_boxes, &detection_boxes, fused)
        };
        if let Some(reid) = self.reid {
            // The unfused distances, and from them the fused ones (the same `fuse_score`).
            let plain = cost.clone();
            if let Some(scores) = fused {
                for (cost, score) in cost.chunks_exact_mut(detections.len()).flat_map(|row| row.iter_mut().zip(scores))
                {
                    *cost = fuse_score(*cost, *score);
                }
            }
            for (row, &k) in tracks.iter().enumerate() {
                let appearance = &context.tracks[k].appearance;
                for (col, &d) in detections.iter().enumerate() {
                    let detection = &context.detections[d];
                    let at = row * detections.len() + col;
                    // A pair beyond the proximity gate takes 1 whatever its appearance
                    // distance (even NaN: `max(0.0)` drops it), so that is not computed.
                    let embedding = if plain[at] > reid.proximity_thresh {
                        1.0
                    } else {
                        let embedding = appearance
                            .distance(detection.feature, detection.feature64)
                            .map_or(1.0, |distance| distance.max(0.0) / 2.0);
                        if embedding > reid.appearance_thresh { 1.0 } else { embedding }
                    };
                    // np.minimum: a NaN on either side gives NaN.
                    cost[at] = if cost[at].is_nan() || embedding.is_nan() { f64::NAN } else { cost[at].min(embedding) };
                }
            }
        }
        let result = linear_assignment(tracks.len(), detections.len(), &cost, self.match_thresh)?;
        if result.matches.is_empty() {
            return Ok(());
        }
        let mut matched_tracks = vec![false; context.tracks.len()];
        let mut matched_detections = vec![false; context.detections.len()];
        for &(t, d) in &result.matches {
            frame.matches.push((tracks[t], detections[d]));
            matched_tracks[tracks[t]] = true;
            matched_detections[detections[d]] = true;
        }
        frame.unmatched_tracks.retain(|&k| !matched_tracks[k]);
        frame.unmatched_detections.retain(|&d| !matched_detections[d]);
        Ok(())
    }
}

/// The `1 - IoU` distance matrix of tracks (rows) and detections (columns), fused with the
/// detection scores (`fuse_score`) when `scores` is given.
pub fn distances(tracks: &[Corners], detections: &[Corners], scores: Option<&[f64]>) -> Vec<f64> {
    let mut cost = Vec::with_capacity(tracks.len() * detections.len());
    for track in tracks {
        for (d, detection) in detections.iter().enumerate() {
            let distance = 1.0 - iou_plus_one(track, detection);
            cost.push(match scores {
                Some(scores) => fuse_score(distance, scores[d]),
                None => distance,
            });
        }
    }
    cost
}

/// `linear_assignment(cost, thresh)` on a `tracks x detections` matrix: the matches
/// ascending by track, the unmatched tracks (rows) and detections (columns) ascending.
pub fn linear_assignment(
    tracks: usize,
    detections: usize,
    cost: &[f64],
    threshold: f64,
) -> Result<Association, LapjvError> {
    if tracks == 0 || detections == 0 {
        let (tracks, detections): (Vec<usize>, Vec<usize>) = ((0..tracks).collect(), (0..detections).collect());
        return Ok(Association::unmatched(&tracks, &detections));
    }
    let solution = lapjv(tracks, detections, cost, Some(threshold))?;
    Ok(Association {
        matches: solution.pairs().collect(),
        unmatched_tracks: (0..tracks).filter(|&t| solution.x[t].is_none()).collect(),
        unmatched_detections: (0..detections).filter(|&d| solution.y[d].is_none()).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_at_or_above_the_limit_are_left_unmatched() {
        // Costs 0.2 (kept) and 0.95 (above the 0.9 limit: left unmatched).
        let cost = [0.2, 1.0, 1.0, 0.95];
        let m = linear_assignment(2, 2, &cost, 0.9).unwrap();
        assert_eq!(m.matches, vec![(0, 0)]);
        assert_eq!(m.unmatched_tracks, vec![1]);
        assert_eq!(m.unmatched_detections, vec![1]);
    }

    #[test]
    fn empty_sides_leave_everything_unmatched() {
        let m = linear_assignment(0, 3, &[], 0.9).unwrap();
        assert_eq!(m.unmatched_detections, vec![0, 1, 2]);
    }

    #[test]
    fn fused_distance_uses_the_detection_score() {
        let tracks = [[0.0, 0.0, 9.0, 9.0]];
        let detections = [[0.0, 0.0, 9.0, 9.0], [0.0, 0.0, 9.0, 9.0]];
        let cost = distances(&tracks, &detections, Some(&[0.8, 0.5]));
        assert_eq!(cost, vec![1.0 - 0.8, 1.0 - 0.5]);
    }
}

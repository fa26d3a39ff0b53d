//! OC-SORT's observation-centric recovery (OCR, ocsort.py `update`): detections and tracks
//! left by the first round are matched by IoU against each track's *last observation*
//! (not its prediction). Runs only when the best IoU exceeds the threshold; then
//! `lapjv(-iou)` pairs with `iou >= threshold` match, and both unmatched lists are
//! re-sorted ascending (`np.setdiff1d`).

use crate::corners::{Corners, iou, tlwh_corners};
use crate::matching::{Association, SolverError, check_matrix_size};
use crate::stages::lap::lapjv;
use crate::stages::{Stage, StageContext};
use mottrack_core::assignment::lapjv::LapjvError;

/// The `ocr` stage (needs the last observations of the `ocsort` or `deepocsort` motion model).
#[derive(Debug, Clone, Default)]
pub struct Ocr {
    /// Minimum IoU of a match.
    pub iou_threshold: f64,
}

impl Stage for Ocr {
    fn associate(&mut self, context: &mut StageContext<'_, '_>, frame: &mut Association) -> Result<(), SolverError> {
        if frame.unmatched_detections.is_empty() || frame.unmatched_tracks.is_empty() {
            return Ok(());
        }
        check_matrix_size(frame.unmatched_detections.len(), frame.unmatched_tracks.len())?;
        let detections: Vec<Corners> = context.detections.iter().map(|d| tlwh_corners(&d.tlwh)).collect();
        let placeholder = [-1.0; 4];
        let last: Vec<Corners> = context
            .tracks
            .iter()
            .map(|t| {
                t.motion.observations().map_or(placeholder, |r| crate::motion::ocsort::corners(&r.last_observation()))
            })
            .collect();
        let matches = recover(
            &detections,
            &last,
            &mut frame.unmatched_detections,
            &mut frame.unmatched_tracks,
            self.iou_threshold,
        )?;
        frame.matches.extend(matches.into_iter().map(|(d, t)| (t, d)));
        Ok(())
    }
}

/// Runs the stage; `unmatched_detections` / `unmatched_tracks` are updated in place and the
/// new `(detection, track)` matches returned in solver row order.
pub fn recover(
    detections: &[Corners],
    last_observations: &[Corners],
    unmatched_detections: &mut Vec<usize>,
    unmatched_tracks: &mut Vec<usize>,
    threshold: f64,
) -> Result<Vec<(usize, usize)>, LapjvError> {
    if unmatched_detections.is_empty() || unmatched_tracks.is_empty() {
        return Ok(Vec::new());
    }
    let (rows, cols) = (unmatched_detections.len(), unmatched_tracks.len());
    let mut overlaps = Vec::with_capacity(rows * cols);
    for &d in unmatched_detections.iter() {
        for &t in unmatched_tracks.iter() {
            overlaps.push(iou(&detections[d], &last_observations[t]));
        }
    }
    // `iou_left.max() > threshold` (NaN never passes: numpy's max propagates it).
    let best = overlaps
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, |m, v| if v.is_nan() || m.is_nan() { f64::NAN } else { m.max(v) });
    if best.is_nan() || best <= threshold {
        return Ok(Vec::new());
    }
    let cost: Vec<f64> = overlaps.iter().map(|&v| -v).collect();
    let mut matches = Vec::new();
    for (r, c) in lapjv(rows, cols, &cost, None)?.pairs() {
        if overlaps[r * cols + c] < threshold {
            continue;
        }
        matches.push((unmatched_detections[r], unmatched_tracks[c]));
    }
    let set_difference = |list: &[usize], removed: &[usize]| {
        let mut kept: Vec<usize> = list.iter().copied().filter(|v| !removed.contains(v)).collect();
        kept.sort_unstable();
        kept.dedup();
        kept
    };
    let used_detections: Vec<usize> = matches.iter().map(|m| m.0).collect();
    let used_tracks: Vec<usize> = matches.iter().map(|m| m.1).collect();
    *unmatched_detections = set_difference(unmatched_detections, &used_detections);
    *unmatched_tracks = set_difference(unmatched_tracks, &used_tracks);
    Ok(matches)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_against_the_last_observation_and_sorts_the_leftovers() {
        let detections = [[0.0, 0.0, 10.0, 10.0], [100.0, 0.0, 110.0, 10.0], [50.0, 0.0, 60.0, 10.0]];
        let last = [[1.0, 0.0, 11.0, 10.0], [-1.0, -1.0, -1.0, -1.0]];
        let mut dets = vec![2, 0, 1];
        let mut trks = vec![1, 0];
        let matches = recover(&detections, &last, &mut dets, &mut trks, 0.3).unwrap();
        assert_eq!(matches, vec![(0, 0)]);
        assert_eq!(dets, vec![1, 2]);
        assert_eq!(trks, vec![1]);
    }

    #[test]
    fn below_the_threshold_nothing_changes_not_even_the_order() {
        let detections = [[0.0, 0.0, 10.0, 10.0], [100.0, 0.0, 110.0, 10.0]];
        let last = [[8.0, 0.0, 18.0, 10.0]];
        let mut dets = vec![1, 0];
        let mut trks = vec![0];
        assert!(recover(&detections, &last, &mut dets, &mut trks, 0.3).unwrap().is_empty());
        assert_eq!(dets, vec![1, 0]);
    }
}

//! SORT's association (`associate_detections_to_trackers`, sort.py), which OC-SORT's first
//! round (`associate`, with its velocity-direction term) shares: if the `iou > threshold`
//! indicator has at most one 1 in every row and column, those pairs are the matches;
//! otherwise `lapjv(-(iou + extra), extend_cost=True)`, and pairs with `iou < threshold`
//! are rejected (so IoU exactly at the threshold passes on the solver path only).
//! `sort-iou-reid` is Deep OC-SORT's first round: the objective also adds the weighted
//! embedding similarity ([`embedding_term`]).

use crate::corners::{Corners, iou, tlwh_corners};
use crate::matching::{Association, SolverError, check_matrix_size};
use crate::stages::box_costs::velocity_direction_cost;
use crate::stages::lap::lapjv;
use crate::stages::{Stage, StageContext};
use mottrack_core::assignment::lapjv::LapjvError;

/// The `sort-iou` stage: SORT's association, or OC-SORT's first round with `inertia`.
#[derive(Debug, Clone, Default)]
pub struct SortIou {
    /// Minimum IoU of a match.
    pub iou_threshold: f64,
    /// OC-SORT's velocity-direction weight (needs the `ocsort` motion model).
    pub inertia: Option<f64>,
    /// Deep OC-SORT's embedding term.
    pub reid: Option<EmbeddingWeights>,
}

/// The weights of Deep OC-SORT's embedding term.
#[derive(Debug, Clone, Copy, Default)]
pub struct EmbeddingWeights {
    /// `w_association_emb`.
    pub weight: f64,
    /// `aw_param` (`None`: `aw_off`).
    pub max_bonus: Option<f64>,
}

impl Stage for SortIou {
    fn associate(&mut self, context: &mut StageContext<'_, '_>, frame: &mut Association) -> Result<(), SolverError> {
        let dets = &frame.unmatched_detections;
        let trks = &frame.unmatched_tracks;
        let (rows, cols) = (dets.len(), trks.len());
        check_matrix_size(rows, cols)?;
        let det_boxes: Vec<Corners> = dets.iter().map(|&d| tlwh_corners(&context.detections[d].tlwh)).collect();
        let trk_boxes: Vec<Corners> = trks.iter().map(|&t| context.tracks[t].motion.corners()).collect();
        let mut overlaps = Vec::with_capacity(rows * cols);
        for det in &det_boxes {
            for trk in &trk_boxes {
                overlaps.push(iou(det, trk));
            }
        }
        let mut extra = Vec::new();
        if let Some(inertia) = self.inertia {
            let records: Vec<_> = trks
                .iter()
                .map(|&t| {
                    let record = context.tracks[t].motion.observations();
                    let velocity = record.and_then(|r| r.velocity).unwrap_or([0.0, 0.0]);
                    let previous = record.map_or(crate::motion::ocsort::PLACEHOLDER, |r| r.previous_observation());
                    // valid_mask[previous_obs[:, 4] < 0] = 0 (a NaN score stays valid).
                    let valid = previous[4] >= 0.0 || previous[4].is_nan();
                    (velocity, [previous[0], previous[1], previous[2], previous[3]], valid)
                })
                .collect();
            extra.reserve(rows * cols);
            for (k, det) in det_boxes.iter().enumerate() {
                let score = context.detections[dets[k]].confidence;
                for (velocity, previous, valid) in &records {
                    extra.push(velocity_direction_cost(*velocity, previous, *valid, det, score, inertia));
                }
            }
        }
        let mut terms = vec![extra];
        if let Some(weights) = self.reid {
            let det_features: Vec<&[f64]> = dets.iter().map(|&d| context.detections[d].feature64).collect();
            let trk_features: Vec<&[f64]> =
                trks.iter().map(|&t| context.tracks[t].appearance.embedding().unwrap_or(&[])).collect();
            terms.push(embedding_term(&det_features, &trk_features, weights));
        }
        terms.retain(|t| !t.is_empty());
        let result = associate(rows, cols, &overlaps, &terms, self.iou_threshold)?;
        frame.matches.extend(result.matches.iter().map(|&(t, d)| (trks[t], dets[d])));
        let unmatched_detections = result.unmatched_detections.iter().map(|&d| dets[d]).collect();
        let unmatched_tracks = result.unmatched_tracks.iter().map(|&t| trks[t]).collect();
        frame.unmatched_detections = unmatched_detections;
        frame.unmatched_tracks = unmatched_tracks;
        Ok(())
    }
}

/// Deep OC-SORT's embedding term of the objective (`associate`, grid off): the similarity
/// `emb = det . track` (rows detections, columns tracks), times `weight` plus, with
/// `max_bonus`, `compute_aw_new_metric`'s bonus: half of `min(best - second best,
/// max_bonus)` of the row (when there are two columns or more) plus the same of the
/// column (two rows or more). A missing feature counts as similarity 0.
pub fn embedding_term(detections: &[&[f64]], tracks: &[&[f64]], weights: EmbeddingWeights) -> Vec<f64> {
    let (rows, cols) = (detections.len(), tracks.len());
    let mut emb = Vec::with_capacity(rows * cols);
    let dot = |det: &[f64], trk: &[f64]| if det.len() == trk.len() { crate::appearance::dot64(det, trk) } else { 0.0 };
    for det in detections {
        // Four tracks at a time where all have the detection's length (the same sums).
        let mut quads = tracks.chunks_exact(4);
        for quad in quads.by_ref() {
            if quad.iter().all(|trk| trk.len() == det.len()) {
                emb.extend(crate::appearance::dot64_x4(det, [quad[0], quad[1], quad[2], quad[3]]));
            } else {
                emb.extend(quad.iter().map(|trk| dot(det, trk)));
            }
        }
        emb.extend(quads.remainder().iter().map(|trk| dot(det, trk)));
    }
    let Some(max_bonus) = weights.max_bonus else {
        return emb.into_iter().map(|e| e * weights.weight).collect();
    };
    // The gap between the two largest values of a line (argsort(-line)[0] and [1]).
    let gap = |values: &mut dyn Iterator<Item = f64>| {
        let (mut best, mut second) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for v in values {
            if v > best {
                second = best;
                best = v;
            } else if v > second {
                second = v;
            }
        }
        let difference = best - second;
        // Python's min(difference, max_diff): the first unless the second is smaller.
        if max_bonus < difference { max_bonus } else { difference }
    };
    let mut bonus = vec![0.0; rows * cols];
    if cols >= 2 {
        for r in 0..rows {
            let half = gap(&mut emb[r * cols..(r + 1) * cols].iter().copied()) / 2.0;
            for b in &mut bonus[r * cols..(r + 1) * cols] {
                *b += half;
            }
        }
    }
    if rows >= 2 {
        for c in 0..cols {
            let half = gap(&mut (0..rows).map(|r| emb[r * cols + c])) / 2.0;
            for r in 0..rows {
                bonus[r * cols + c] += half;
            }
        }
    }
    emb.iter().zip(&bonus).map(|(&e, &b)| e * (weights.weight + b)).collect()
}

/// Associates `detections` rows with `tracks` columns of the row-major `iou` matrix;
/// each of `extra` (same shape) is added in turn to the IoU in the solver's objective only. The
/// matches come ascending by detection; the unmatched detections are those no pair used
/// (ascending), then those of rejected pairs (pair order), which is the order new tracks
/// are created in; the unmatched tracks likewise.
pub fn associate(
    detections: usize,
    tracks: usize,
    iou: &[f64],
    extra: &[Vec<f64>],
    threshold: f64,
) -> Result<Association, LapjvError> {
    if tracks == 0 {
        return Ok(Association::unmatched(&[], &(0..detections).collect::<Vec<_>>()));
    }
    let mut candidates: Vec<(usize, usize)> = Vec::new();
    if detections > 0 {
        let mut row_counts = vec![0_usize; detections];
        let mut col_counts = vec![0_usize; tracks];
        for d in 0..detections {
            for t in 0..tracks {
                if iou[d * tracks + t] > threshold {
                    row_counts[d] += 1;
                    col_counts[t] += 1;
                }
            }
        }
        let row_max = row_counts.iter().copied().max().unwrap_or(0);
        let col_max = col_counts.iter().copied().max().unwrap_or(0);
        if row_max == 1 && col_max == 1 {
            for d in 0..detections {
                for t in 0..tracks {
                    if iou[d * tracks + t] > threshold {
                        candidates.push((d, t));
                    }
                }
            }
        } else {
            // -(iou + vdc + emb), added left to right.
            let cost: Vec<f64> =
                (0..iou.len()).map(|i| -extra.iter().fold(iou[i], |sum, term| sum + term[i])).collect();
            candidates = lapjv(detections, tracks, &cost, None)?.pairs().collect();
        }
    }
    Ok(split(&candidates, iou, detections, tracks, threshold))
}

/// Splits candidate pairs into matches and unmatched lists as the reference does.
fn split(candidates: &[(usize, usize)], iou: &[f64], detections: usize, tracks: usize, threshold: f64) -> Association {
    let mut det_used = vec![false; detections];
    let mut trk_used = vec![false; tracks];
    for &(d, t) in candidates {
        det_used[d] = true;
        trk_used[t] = true;
    }
    let mut unmatched_detections: Vec<usize> = (0..detections).filter(|&d| !det_used[d]).collect();
    let mut unmatched_tracks: Vec<usize> = (0..tracks).filter(|&t| !trk_used[t]).collect();
    let mut matches = Vec::with_capacity(candidates.len());
    for &(d, t) in candidates {
        if iou[d * tracks + t] < threshold {
            unmatched_detections.push(d);
            unmatched_tracks.push(t);
        } else {
            matches.push((t, d));
        }
    }
    Association { matches, unmatched_tracks, unmatched_detections }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_tracks_means_every_detection_is_new() {
        let a = associate(3, 0, &[], &[] as &[Vec<f64>], 0.3).unwrap();
        assert_eq!(a.unmatched_detections, vec![0, 1, 2]);
        assert!(a.matches.is_empty() && a.unmatched_tracks.is_empty());
    }

    #[test]
    fn a_unique_indicator_is_taken_without_the_solver() {
        // 2 detections x 2 tracks, one IoU above 0.3 in each row and column.
        let iou = [0.0, 0.8, 0.5, 0.0];
        let a = associate(2, 2, &iou, &[] as &[Vec<f64>], 0.3).unwrap();
        let by_detection: Vec<(usize, usize)> = a.matches.iter().map(|&(t, d)| (d, t)).collect();
        assert_eq!(by_detection, vec![(0, 1), (1, 0)]);
        assert!(a.unmatched_detections.is_empty());
    }

    #[test]
    fn solver_pairs_below_the_threshold_are_rejected_after_the_unused_ones() {
        // Detection 0 overlaps both tracks; detection 1 overlaps nothing (IoU 0 pair);
        // detection 2 is left out by the solver.
        let iou = [0.6, 0.5, 0.0, 0.1, 0.0, 0.0];
        let a = associate(3, 2, &iou, &[] as &[Vec<f64>], 0.3).unwrap();
        assert_eq!(a.matches.len(), 1);
        assert_eq!(a.matches[0].1, 0, "detection 0");
        // The solver's left-out detection first, then the rejected pair's.
        assert_eq!(a.unmatched_detections.len(), 2);
        assert_eq!(a.unmatched_tracks.len(), 1);
    }

    #[test]
    fn iou_exactly_at_the_threshold_passes_the_solver_path_only() {
        let iou = [0.3];
        let a = associate(1, 1, &iou, &[] as &[Vec<f64>], 0.3).unwrap();
        // Indicator all zero: max row count 0 != 1, so the solver runs and keeps the pair.
        assert_eq!(a.matches, vec![(0, 0)]);
    }

    #[test]
    fn the_embedding_similarity_is_each_plain_dot_product_and_zero_for_a_missing_feature() {
        let v =
            |seed: usize| -> Vec<f64> { (0..16).map(|i| (((i * 31 + seed * 17) % 23) as f64 - 11.0) / 3.0).collect() };
        let (dets, trks): (Vec<Vec<f64>>, Vec<Vec<f64>>) = ((0..2).map(v).collect(), (2..11).map(v).collect());
        let mut trk_refs: Vec<&[f64]> = trks.iter().map(Vec::as_slice).collect();
        let det_refs: Vec<&[f64]> = dets.iter().map(Vec::as_slice).collect();
        // Nine tracks: two groups of four (the second holds one without a feature) and one.
        trk_refs[5] = &[];
        let emb = embedding_term(&det_refs, &trk_refs, EmbeddingWeights { weight: 1.0, max_bonus: None });
        for (d, det) in det_refs.iter().enumerate() {
            for (t, trk) in trk_refs.iter().enumerate() {
                let want = if trk.is_empty() { 0.0 } else { crate::appearance::dot64(det, trk) };
                assert_eq!(emb[d * trk_refs.len() + t].to_bits(), want.to_bits(), "detection {d}, track {t}");
            }
        }
    }
}

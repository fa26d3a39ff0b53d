//! One global appearance matching over the confirmed tracks: StrongSORT's `--woC` (the
//! cascade replaced by a single min-cost matching), with its `--MC` cost
//! `appearance_weight * appearance + (1 - appearance_weight) * mahalanobis`.
//!
//! The reference sets gated entries (squared Mahalanobis distance above the gate) to 1e5
//! *before* mixing, so they cost `0.98e5 + ...`, far above any `max_cosine_distance`, and
//! are clipped and rejected like any cost above the gate: here they are simply gated.
//! Leftover confirmed tracks follow the tentative ones in CPython's set order, as the
//! reference's `matching_cascade` returns them.

use crate::track::config::SolverKind;
use crate::track::matching::min_cost_matching;
use crate::track::pyset::set_difference_order;
use crate::track::stages::{Association, Stage, StageContext, split_confirmed, within};

/// The `appearance` stage.
#[derive(Debug, Clone)]
pub struct GlobalAppearance {
    /// Gate on the (mixed) cost.
    pub max_cosine_distance: f64,
    /// Squared-Mahalanobis gate.
    pub gating_threshold: f64,
    /// Weight of the appearance distance.
    pub appearance_weight: f64,
    /// Solver.
    pub solver: SolverKind,
}

impl Stage for GlobalAppearance {
    fn associate(&mut self, context: &mut StageContext<'_, '_>, association: &mut Association) {
        let (confirmed, unconfirmed) = split_confirmed(context.tracks, association);
        let tracks = &*context.tracks;
        let detections = context.detections;
        let (gate, weight) = (self.gating_threshold, self.appearance_weight);
        let step = min_cost_matching(
            context.workspace,
            self.solver,
            self.max_cosine_distance,
            &confirmed,
            &association.unmatched_detections,
            |t, d| {
                let track = &tracks[t];
                let detection = &detections[d];
                let mahalanobis = track.motion.gating_distance(&detection.xyah)?;
                if !within(mahalanobis, gate) {
                    return None;
                }
                let appearance = track.appearance.distance(detection.feature, detection.feature64)?;
                Some(weight * appearance + (1.0 - weight) * mahalanobis)
            },
        );
        let matched: Vec<usize> = step.matches.iter().map(|&(t, _)| t).collect();
        association.matches.extend(step.matches);
        association.unmatched_tracks = unconfirmed;
        association.unmatched_tracks.extend(set_difference_order(&confirmed, &matched));
        association.unmatched_detections = step.unmatched_detections;
    }
}

//! Deep SORT's matching cascade (deepsort.md): the confirmed tracks are matched by
//! appearance, those missed for one frame first, then two, ..., `cascade_depth`; pairs
//! beyond the squared-Mahalanobis gate are excluded. The tracks left over follow the
//! tentative tracks, in CPython's set order, as the reference hands them on.

use crate::track::config::SolverKind;
use crate::track::matching::{matching_cascade, track_gates};
use crate::track::motion::deepsort::Gate;
use crate::track::stages::{Association, Stage, StageContext, split_confirmed, within};

/// The `cascade` stage.
#[derive(Debug, Clone)]
pub struct Cascade {
    /// Appearance gate.
    pub max_cosine_distance: f64,
    /// Squared-Mahalanobis gate.
    pub gating_threshold: f64,
    /// Number of levels.
    pub cascade_depth: u32,
    /// Solver.
    pub solver: SolverKind,
}

impl Stage for Cascade {
    fn associate(&mut self, context: &mut StageContext<'_, '_>, association: &mut Association) {
        let (confirmed, unconfirmed) = split_confirmed(context.tracks, association);
        let tracks = &*context.tracks;
        let detections = context.detections;
        let gate = self.gating_threshold;
        // The track side of the gating distance, once per track (not per pair).
        let gates: Vec<Option<Gate>> = track_gates(tracks, &confirmed);
        let step = matching_cascade(
            context.workspace,
            self.solver,
            self.max_cosine_distance,
            self.cascade_depth,
            &confirmed,
            &association.unmatched_detections,
            |k| tracks[k].time_since_update,
            |t, d| {
                let track = &tracks[t];
                let detection = &detections[d];
                // The gate replaces the cost, so the appearance distance is only needed inside it.
                let inside = match &gates[t] {
                    Some(g) => g.within(&detection.xyah, gate),
                    None => within(track.motion.gating_distance(&detection.xyah)?, gate),
                };
                if !inside {
                    return None;
                }
                track.appearance.distance(detection.feature, detection.feature64)
            },
        );
        association.matches.extend(step.matches);
        association.unmatched_tracks = unconfirmed;
        association.unmatched_tracks.extend(step.unmatched_tracks);
        association.unmatched_detections = step.unmatched_detections;
    }
}

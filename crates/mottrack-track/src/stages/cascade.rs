//! Deep SORT's matching cascade (deepsort.md): the confirmed tracks are matched by
//! appearance, those missed for one frame first, then two, ..., `cascade_depth`; pairs
//! beyond the squared-Mahalanobis gate are excluded. The tracks left over follow the
//! tentative tracks, in CPython's set order, as the reference hands them on.

use crate::config::SolverKind;
use crate::matching::{Association, SolverError, matching_cascade, track_gates};
use crate::motion::deepsort::Gate;
use crate::stages::{Stage, StageContext, split_confirmed, within};

/// The `cascade` stage.
#[derive(Debug, Clone)]
pub struct Cascade {
    /// Appearance gate.
    pub max_cosine_distance: f64,
    /// Squared-Mahalanobis gate.
    pub gating_threshold: f64,
    pub cascade_depth: u32,
    pub solver: SolverKind,
}

impl Stage for Cascade {
    fn associate(
        &mut self,
        context: &mut StageContext<'_, '_>,
        association: &mut Association,
    ) -> Result<(), SolverError> {
        let (confirmed, unconfirmed) = split_confirmed(context.tracks, association);
        let tracks = &*context.tracks;
        let detections = context.detections;
        let gate = self.gating_threshold;
        // The track side of the gating distance, once per track (not per pair).
        let gates: Vec<Option<Gate>> = track_gates(tracks, &confirmed);
        let mut by_cx: Vec<(f64, usize)> = Vec::new();
        let step = matching_cascade(
            context.workspace,
            self.solver,
            self.max_cosine_distance,
            self.cascade_depth,
            &confirmed,
            &association.unmatched_detections,
            |k| tracks[k].time_since_update,
            |r, t, dets, row| {
                if r == 0 {
                    // A new matrix (cascade level): its columns, sorted by centre x.
                    by_cx.clear();
                    by_cx.extend(
                        dets.iter().enumerate().map(|(c, &d)| (detections[d].xyah.cx, c)).filter(|(x, _)| !x.is_nan()),
                    );
                    by_cx.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
                }
                let track = &tracks[t];
                let max_distance = self.max_cosine_distance;
                let pair = |c: usize, slot: &mut f64| {
                    let detection = &detections[dets[c]];
                    // The gate replaces the cost, so the appearance distance is only needed
                    // inside it.
                    let inside = match &gates[t] {
                        Some(g) => g.within(&detection.xyah, gate),
                        None => track.motion.gating_distance(&detection.xyah).is_some_and(|m| within(m, gate)),
                    };
                    if inside
                        && let Some(cost) = track.appearance.distance(detection.feature, detection.feature64)
                        && cost <= max_distance
                    {
                        *slot = cost;
                    }
                };
                match gates[t].and_then(|g| g.cx_window(gate)) {
                    // Only the columns whose centre can pass the gate (a NaN centre never does).
                    Some((lo, hi)) => {
                        let first = by_cx.partition_point(|&(x, _)| x < lo);
                        for &(x, c) in &by_cx[first..] {
                            if x > hi {
                                break;
                            }
                            pair(c, &mut row[c]);
                        }
                    }
                    None => {
                        for (c, slot) in row.iter_mut().enumerate() {
                            pair(c, slot);
                        }
                    }
                }
            },
        )?;
        association.matches.extend(step.matches);
        association.unmatched_tracks = unconfirmed;
        association.unmatched_tracks.extend(step.unmatched_tracks);
        association.unmatched_detections = step.unmatched_detections;
        Ok(())
    }
}

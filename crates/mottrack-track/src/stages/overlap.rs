//! Deep SORT's overlap stage: the tentative tracks and the tracks missed only in this frame
//! (in the order the previous stage left them) against the detections left, cost
//! `1 - overlap(predicted box, detection box)` (IoU, or Dice for the thesis' variants).
//! Tracks missed for longer skip the stage and stay unmatched, ahead of its leftovers.

use crate::config::{OverlapMetric, SolverKind};
use crate::matching::{Association, SolverError, min_cost_matching};
use crate::stages::{Stage, StageContext, overlap};

/// The `overlap` stage.
#[derive(Debug, Clone)]
pub struct Overlap {
    /// IoU or Dice.
    pub metric: OverlapMetric,
    /// Gate on `1 - overlap`.
    pub max_distance: f64,
    pub solver: SolverKind,
}

impl Stage for Overlap {
    fn associate(
        &mut self,
        context: &mut StageContext<'_, '_>,
        association: &mut Association,
    ) -> Result<(), SolverError> {
        let tracks = &*context.tracks;
        let (candidates, stale): (Vec<usize>, Vec<usize>) = association
            .unmatched_tracks
            .iter()
            .partition(|&&k| !tracks[k].is_confirmed() || tracks[k].time_since_update == 1);
        let detections = context.detections;
        let metric = self.metric;
        let step = min_cost_matching(
            context.workspace,
            self.solver,
            self.max_distance,
            &candidates,
            &association.unmatched_detections,
            |t, d| {
                let track = &tracks[t];
                if track.time_since_update > 1 {
                    return None;
                }
                Some(1.0 - overlap(metric, &track.tlwh(), &detections[d].tlwh))
            },
        )?;
        association.matches.extend(step.matches);
        association.unmatched_tracks = stale;
        association.unmatched_tracks.extend(step.unmatched_tracks);
        association.unmatched_detections = step.unmatched_detections;
        Ok(())
    }
}

//! One global appearance matching over the confirmed tracks: StrongSORT's `--woC` (the
//! cascade replaced by a single min-cost matching), with its `--MC` cost
//! `appearance_weight * appearance + (1 - appearance_weight) * mahalanobis`.
//!
//! The reference sets gated entries (squared Mahalanobis distance above the gate) to 1e5
//! *before* mixing, so they cost `0.98e5 + ...`, far above any `max_cosine_distance`, and
//! are clipped and rejected like any cost above the gate: here they are simply gated.
//! Leftover confirmed tracks follow the tentative ones in CPython's set order, as the
//! reference's `matching_cascade` returns them.

use crate::config::SolverKind;
use crate::matching::{Association, SolverError, min_cost_matching, track_gates};
use crate::pyset::set_difference_order;
use crate::stages::{Stage, StageContext, split_confirmed, within};

/// The `appearance` stage.
#[derive(Debug, Clone)]
pub struct GlobalAppearance {
    /// Gate on the (mixed) cost.
    pub max_cosine_distance: f64,
    /// Squared-Mahalanobis gate.
    pub gating_threshold: f64,
    /// Weight of the appearance distance.
    pub appearance_weight: f64,
    pub solver: SolverKind,
}

impl Stage for GlobalAppearance {
    fn associate(
        &mut self,
        context: &mut StageContext<'_, '_>,
        association: &mut Association,
    ) -> Result<(), SolverError> {
        let (confirmed, unconfirmed) = split_confirmed(context.tracks, association);
        let tracks = &*context.tracks;
        let detections = context.detections;
        let (gate, weight) = (self.gating_threshold, self.appearance_weight);
        let gates = track_gates(tracks, &confirmed);
        let step = min_cost_matching(
            context.workspace,
            self.solver,
            self.max_cosine_distance,
            &confirmed,
            &association.unmatched_detections,
            |t, d| {
                let track = &tracks[t];
                let detection = &detections[d];
                if let Some(g) = &gates[t]
                    && !g.within(&detection.xyah, gate)
                {
                    return None;
                }
                let mahalanobis = track.motion.gating_distance(&detection.xyah)?;
                if !within(mahalanobis, gate) {
                    return None;
                }
                let appearance = track.appearance.distance(detection.feature, detection.feature64)?;
                Some(weight * appearance + (1.0 - weight) * mahalanobis)
            },
        )?;
        let matched: Vec<usize> = step.matches.iter().map(|&(t, _)| t).collect();
        association.matches.extend(step.matches);
        association.unmatched_tracks = unconfirmed;
        association.unmatched_tracks.extend(set_difference_order(&confirmed, &matched));
        association.unmatched_detections = step.unmatched_detections;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::appearance::TrackAppearance;
    use crate::config::{AppearanceConfig, MotionConfig};
    use crate::detection::Detection;
    use crate::matching::Workspace;
    use crate::motion::MotionModel;
    use crate::stages::TrackerStats;
    use crate::track::{Track, TrackState};
    use mottrack_core::geometry::Tlwh;

    const PLACE: Tlwh = Tlwh::new(100.0, 100.0, 40.0, 100.0);

    /// One confirmed EMA track with feature (1, 0) at `PLACE`, predicted into the next frame,
    /// against one detection; returns whether the stage matched them.
    fn matched(stage: &mut GlobalAppearance, tlwh: Tlwh, feature: [f64; 2]) -> bool {
        let start = Detection { feature64: &[1.0, 0.0], ..Detection::without_feature(PLACE, 0.9) };
        let motion = MotionModel::new(&MotionConfig::DeepSortNsa { cmc: crate::config::CameraMotionSource::Off })
            .initiate(&start);
        let appearance = TrackAppearance::new(&AppearanceConfig::Ema { alpha: 0.9 }, &[], start.feature64);
        let mut track = Track::new(1, motion, appearance, 1);
        track.state = TrackState::Confirmed;
        track.predict();
        let mut tracks = vec![track];
        let detections = [Detection { feature64: &feature, ..Detection::without_feature(tlwh, 0.9) }];
        let (mut workspace, mut stats) = (Workspace::new(), TrackerStats::default());
        let mut context =
            StageContext { tracks: &mut tracks, detections: &detections, workspace: &mut workspace, stats: &mut stats };
        let mut association =
            Association { matches: Vec::new(), unmatched_tracks: vec![0], unmatched_detections: vec![0] };
        stage.associate(&mut context, &mut association).unwrap();
        assert_eq!(association.matches.len() + association.unmatched_tracks.len(), 1);
        !association.matches.is_empty()
    }

    #[test]
    fn the_cost_mixes_appearance_with_mahalanobis_and_the_gate_excludes() {
        let mut mixed = GlobalAppearance {
            max_cosine_distance: 0.35,
            gating_threshold: 9.4877,
            appearance_weight: 0.98,
            solver: SolverKind::Munkres,
        };
        let mut pure = GlobalAppearance { appearance_weight: 1.0, ..mixed.clone() };
        // Cosine distance 0.355 at the predicted place (Mahalanobis 0): 0.98 * 0.355 < 0.35.
        let slightly_off = [0.645, (1.0_f64 - 0.645 * 0.645).sqrt()];
        assert!(matched(&mut mixed, PLACE, slightly_off));
        assert!(!matched(&mut pure, PLACE, slightly_off));
        // The same appearance far away is beyond the Mahalanobis gate.
        assert!(matched(&mut mixed, PLACE, [1.0, 0.0]));
        assert!(!matched(&mut mixed, Tlwh::new(300.0, 100.0, 40.0, 100.0), [1.0, 0.0]));
    }
}

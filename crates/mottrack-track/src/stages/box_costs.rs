//! Cost terms of ByteTrack and OC-SORT on `[x1, y1, x2, y2]` corner boxes, each in its
//! reference's arithmetic order.

use crate::corners::{Corners, speed_direction};

/// ByteTrack's `fuse_score` of an IoU distance: `1 - (1 - distance) * score`.
pub fn fuse_score(distance: f64, score: f64) -> f64 {
    1.0 - (1.0 - distance) * score
}

/// OC-SORT's velocity-direction-consistency cost (`associate`): the track's inertia
/// direction `velocity = (dy, dx)` against the direction from its observation
/// `previous` (the one `delta_t` ages back) to the detection, as
/// `((pi/2 - |angle|) / pi) * inertia * score`; 0 when `previous` is a placeholder
/// (`valid` false: its score is negative).
pub fn velocity_direction_cost(
    velocity: [f64; 2],
    previous: &Corners,
    valid: bool,
    detection: &Corners,
    score: f64,
    inertia: f64,
) -> f64 {
    // speed_direction_batch(dets, tracks): det centre minus track centre.
    let [dy, dx] = speed_direction(previous, detection);
    let cos = (velocity[1] * dx + velocity[0] * dy).clamp(-1.0, 1.0);
    let angle = cos.acos();
    let diff = (std::f64::consts::PI / 2.0 - angle.abs()) / std::f64::consts::PI;
    let mask = if valid { 1.0 } else { 0.0 };
    ((mask * diff) * inertia) * score
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuse_score_scales_similarity() {
        assert_eq!(fuse_score(0.25, 0.5), 1.0 - 0.75 * 0.5);
        assert_eq!(fuse_score(1.0, 0.9), 1.0);
    }

    #[test]
    fn direction_cost_rewards_consistent_motion() {
        let previous = [0.0, 0.0, 10.0, 10.0];
        let ahead = [10.0, 0.0, 20.0, 10.0]; // moved right
        let behind = [-10.0, 0.0, 0.0, 10.0];
        let right = [0.0, 1.0];
        let same = velocity_direction_cost(right, &previous, true, &ahead, 1.0, 0.2);
        let opposite = velocity_direction_cost(right, &previous, true, &behind, 1.0, 0.2);
        // cos = 10 / (10 + 1e-6): the angle is not quite 0 (nor pi).
        let angle = (10.0_f64 / (10.0 + 1e-6)).acos();
        let expected = ((std::f64::consts::PI / 2.0 - angle) / std::f64::consts::PI) * 0.2;
        assert_eq!(same, expected);
        assert!((same - 0.1).abs() < 1e-3 && (opposite + 0.1).abs() < 1e-3, "{same} {opposite}");
        assert_eq!(velocity_direction_cost(right, &previous, false, &ahead, 1.0, 0.2), 0.0);
        assert_eq!(speed_direction(&previous, &ahead), [0.0, 10.0 / (10.0 + 1e-6)]);
    }
}

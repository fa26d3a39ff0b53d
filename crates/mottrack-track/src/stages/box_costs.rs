//! Box overlap and cost terms of SORT, ByteTrack and OC-SORT, on `[x1, y1, x2, y2]` corner
//! boxes, each in its reference's arithmetic order.

use crate::motion::xysr::Corners;

/// Continuous IoU of SORT / OC-SORT (`iou_batch(bb_test, bb_gt)`): `a` is the row box
/// (the detection), `b` the column box; areas `(x2 - x1)(y2 - y1)`.
pub fn iou(a: &Corners, b: &Corners) -> f64 {
    let xx1 = a[0].max(b[0]);
    let yy1 = a[1].max(b[1]);
    let xx2 = a[2].min(b[2]);
    let yy2 = a[3].min(b[3]);
    let w = numpy_maximum0(xx2 - xx1);
    let h = numpy_maximum0(yy2 - yy1);
    let wh = w * h;
    wh / (((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1])) - wh)
}

/// `np.maximum(0., v)`: NaN propagates.
fn numpy_maximum0(v: f64) -> f64 {
    if v.is_nan() { v } else { v.max(0.0) }
}

/// IoU with the "+1 pixel" convention of cython_bbox's `bbox_overlaps(boxes, query_boxes)`
/// (ByteTrack): `box` is the row (track), `query` the column (detection); zero unless the
/// `+1` intersection width and height are positive.
pub fn iou_plus_one(boxes: &Corners, query: &Corners) -> f64 {
    let query_area = (query[2] - query[0] + 1.0) * (query[3] - query[1] + 1.0);
    let iw = boxes[2].min(query[2]) - boxes[0].max(query[0]) + 1.0;
    if iw > 0.0 {
        let ih = boxes[3].min(query[3]) - boxes[1].max(query[1]) + 1.0;
        if ih > 0.0 {
            let union = (boxes[2] - boxes[0] + 1.0) * (boxes[3] - boxes[1] + 1.0) + query_area - iw * ih;
            return iw * ih / union;
        }
    }
    0.0
}

/// ByteTrack's `fuse_score` of an IoU distance: `1 - (1 - distance) * score`.
pub fn fuse_score(distance: f64, score: f64) -> f64 {
    1.0 - (1.0 - distance) * score
}

/// The unit direction `(dy, dx)` from the centre of `from` to the centre of `to`, with
/// `norm + 1e-6` in the denominator (OC-SORT's `speed_direction`; the batch version has the
/// same arithmetic).
pub fn speed_direction(from: &Corners, to: &Corners) -> [f64; 2] {
    let (cx1, cy1) = ((from[0] + from[2]) / 2.0, (from[1] + from[3]) / 2.0);
    let (cx2, cy2) = ((to[0] + to[2]) / 2.0, (to[1] + to[3]) / 2.0);
    let (dy, dx) = (cy2 - cy1, cx2 - cx1);
    let norm = (dy * dy + dx * dx).sqrt() + 1e-6;
    [dy / norm, dx / norm]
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
    fn continuous_iou_of_hand_computed_boxes() {
        let a = [0.0, 0.0, 4.0, 4.0];
        let b = [2.0, 0.0, 6.0, 4.0];
        assert_eq!(iou(&a, &b), 8.0 / 24.0);
        assert_eq!(iou(&a, &[10.0, 10.0, 11.0, 11.0]), 0.0);
        // OC-SORT's placeholder last observation [-1, -1, -1, -1] overlaps nothing.
        assert_eq!(iou(&a, &[-1.0, -1.0, -1.0, -1.0]), 0.0);
    }

    #[test]
    fn plus_one_iou_counts_pixels() {
        // 0..=3 and 2..=5: 4 x 4 pixel boxes overlapping in 2 x 4.
        let a = [0.0, 0.0, 3.0, 3.0];
        let b = [2.0, 0.0, 5.0, 3.0];
        assert_eq!(iou_plus_one(&a, &b), 8.0 / 24.0);
        // Touching edges share a pixel column under +1.
        assert_eq!(iou_plus_one(&a, &[3.0, 0.0, 6.0, 3.0]), 4.0 / 28.0);
        assert_eq!(iou_plus_one(&a, &[4.0, 0.0, 6.0, 3.0]), 0.0);
    }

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

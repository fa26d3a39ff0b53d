//! Boxes as `[x1, y1, x2, y2]` corners, the form SORT, ByteTrack and OC-SORT compute in:
//! the conversions from and to `tlwh` and the overlap and direction terms on them, each in
//! its reference's arithmetic order.

use mottrack_core::geometry::Tlwh;

/// A box as `[x1, y1, x2, y2]` (top-left and bottom-right corners).
pub type Corners = [f64; 4];

/// `[x1, y1, x2, y2]` of a box as SORT's family builds it from `tlwh`.
#[inline]
pub fn tlwh_corners(b: &Tlwh) -> Corners {
    [b.x, b.y, b.x + b.w, b.y + b.h]
}

/// `tlwh` of `[x1, y1, x2, y2]`.
#[inline]
pub fn corners_tlwh(c: &Corners) -> Tlwh {
    Tlwh::new(c[0], c[1], c[2] - c[0], c[3] - c[1])
}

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
}

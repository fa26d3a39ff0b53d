//! The gt x tracker IoU of one frame as TrackEval computes it ([`box_iou`] on [`Corners`]),
//! and the `Sweep` (crate-internal) that finds a gt box's non-zero IoUs without trying every
//! tracker box:
//! the tracker boxes sorted by left edge, a bucket table to start the scan, and a cheap
//! rejection of boxes apart in y.

use mottrack_core::geometry::Tlwh;
use mottrack_core::numeric::EPS;

/// A box as TrackEval's `_calculate_box_ious` sees it: corners `x0, y0, x1 = x0 + w,
/// y1 = y0 + h` and `area = (x1 - x0) * (y1 - y0)` (not `w * h`, which can differ in the
/// last bit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    area: f64,
}

impl From<&Tlwh> for Corners {
    fn from(b: &Tlwh) -> Self {
        let x1 = b.x + b.w;
        let y1 = b.y + b.h;
        Self { x0: b.x, y0: b.y, x1, y1, area: (x1 - b.x) * (y1 - b.y) }
    }
}

/// TrackEval's box IoU: intersection 0 when an area or the union is `<= eps`, union 1 when
/// `<= eps`; no "+1" pixel convention.
#[inline]
pub fn box_iou(a: &Corners, b: &Corners) -> f64 {
    let width = a.x1.min(b.x1) - a.x0.max(b.x0);
    let height = a.y1.min(b.y1) - a.y0.max(b.y0);
    if width <= 0.0 || height <= 0.0 {
        // Intersection 0: the IoU is 0 / union or 0 / 1, i.e. 0.
        return 0.0;
    }
    let mut intersection = width * height;
    let mut union = (a.area + b.area) - intersection;
    if a.area <= EPS || b.area <= EPS || union <= EPS {
        intersection = 0.0;
    }
    if union <= EPS {
        union = 1.0;
    }
    intersection / union
}

/// The tracker boxes of one frame sorted by left edge, to find the non-zero IoUs of a gt
/// box without trying every pair.
#[derive(Debug, Default)]
pub(crate) struct Sweep {
    boxes: Vec<Corners>,
    order: Vec<(u64, u32)>,
    by_left: Vec<(Corners, u32)>,
    /// The left edges of `by_left` (a dense array for the binary search).
    lefts: Vec<f64>,
    reach: f64,
    row: Vec<(u32, f64)>,
    /// Scratch: the candidates of one row (positions in `by_left`).
    kept: Vec<u32>,
    /// Where to start scanning, by bucket of the scan's lower bound (see
    /// [`Sweep::bucket`]): `starts[b]` boxes have a left edge in a bucket before `b`.
    /// Empty when the edges are not finite (the binary search is used then).
    starts: Vec<u32>,
    base: f64,
    cell: f64,
}

impl Sweep {
    /// Sorts the frame's tracker boxes (numbered in the given order).
    pub(crate) fn set_tracker(&mut self, boxes: impl Iterator<Item = Corners>) {
        self.boxes.clear();
        self.boxes.extend(boxes);
        // Sorting (key, index) pairs moves 16 bytes, not a whole box; the key orders as
        // `f64::total_cmp` does. The order of equal left edges does not matter (rows are
        // sorted by index, and the scan stops at a left edge).
        self.order.clear();
        self.order.extend(self.boxes.iter().enumerate().map(|(j, b)| (total_order_key(b.x0), j as u32)));
        self.order.sort_unstable();
        self.by_left.clear();
        self.by_left.extend(self.order.iter().map(|&(_, j)| (self.boxes[j as usize], j)));
        self.lefts.clear();
        self.lefts.extend(self.by_left.iter().map(|(b, _)| b.x0));
        self.reach = left_reach(&self.by_left);
        self.starts.clear();
        let (Some(&first), Some(&last)) = (self.lefts.first(), self.lefts.last()) else { return };
        let buckets = self.lefts.len();
        (self.base, self.cell) = (first, (last - first) / buckets as f64);
        if !(self.cell > 0.0 && self.cell.is_finite() && self.reach.is_finite()) {
            return;
        }
        self.starts.resize(buckets + 3, 0);
        for k in 0..self.lefts.len() {
            let b = self.bucket(self.lefts[k]);
            self.starts[b + 1] += 1;
        }
        for b in 1..self.starts.len() {
            self.starts[b] += self.starts[b - 1];
        }
    }

    /// The bucket of `x`: `(x - base) / cell` rounded down, within `0..=len + 1`; it never
    /// decreases as `x` grows (every step is monotonic), so the boxes in buckets before
    /// that of `x` have left edges below `x`.
    #[inline]
    fn bucket(&self, x: f64) -> usize {
        let f = (x - self.base) / self.cell;
        if f > 0.0 { (f as usize).min(self.lefts.len() + 1) } else { 0 }
    }

    /// `(tracker index, IoU)` of every tracker box with a non-zero IoU with `a`, by index.
    pub(crate) fn row(&mut self, a: &Corners) -> &[(u32, f64)] {
        self.row.clear();
        // A gt box only meets tracker boxes that start left of its right edge (the others
        // have IoU exactly 0, see `box_iou`), nor those whose right edge is at or left of
        // its left edge: with every span `x1 - x0` at most `reach` (plus a slack far above
        // rounding error), the boxes with `x0 < a.x0 - reach` are such a prefix. A
        // non-finite box disables the skip.
        // Starting earlier only scans more boxes (each still tested exactly): the bucket
        // table gives a start at or before the first box with `x0 >= a.x0 - reach`.
        let bound = a.x0 - self.reach;
        let first = if self.starts.is_empty() {
            self.lefts.partition_point(|&x0| x0 < bound)
        } else {
            self.starts[self.bucket(bound)] as usize
        };
        // The candidates first, without a branch on the unpredictable test: every box is
        // written to the next slot, which only a kept one takes.
        self.kept.resize(self.by_left.len(), 0);
        let mut kept = 0;
        for (k, (b, _)) in self.by_left.iter().enumerate().skip(first) {
            if b.x0 >= a.x1 {
                break;
            }
            // Boxes apart in y, or ending left of `a`: `box_iou` finds a width or height
            // `<= 0` for them and returns 0 (a cheaper test, rejecting only those; NaN
            // compares false and goes to `box_iou`).
            let apart = (b.x1 <= a.x0) | (b.y0 >= a.y1) | (b.y1 <= a.y0);
            self.kept[kept] = k as u32;
            kept += !apart as usize;
        }
        for &k in &self.kept[..kept] {
            let (b, j) = &self.by_left[k as usize];
            let iou = box_iou(a, b);
            if iou != 0.0 {
                self.row.push((*j, iou));
            }
        }
        // By index (the indices are distinct). A row usually holds a few entries: insertion
        // sort; a long one (boxes piled on each other) would make that quadratic per row.
        if self.row.len() > SHORT_ROW {
            self.row.sort_unstable_by_key(|&(j, _)| j);
        } else {
            for k in 1..self.row.len() {
                let mut q = k;
                while q > 0 && self.row[q - 1].0 > self.row[q].0 {
                    self.row.swap(q - 1, q);
                    q -= 1;
                }
            }
        }
        &self.row
    }
}

/// The longest IoU row [`Sweep::row`] sorts by insertion.
pub(crate) const SHORT_ROW: usize = 16;

/// An unsigned key that orders as [`f64::total_cmp`] orders `x`.
#[inline]
fn total_order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 { !bits } else { bits | (1 << 63) }
}

/// How far left of a box's left edge a box that overlaps it can start: the largest span
/// `x1 - x0` of `boxes` plus a slack of 1e-6 of the coordinates' size (rounding errors are
/// about 1e-16 of it); infinite when a coordinate is not finite.
fn left_reach(boxes: &[(Corners, u32)]) -> f64 {
    let (mut span, mut size) = (0.0f64, 1.0f64);
    for (b, _) in boxes {
        if !(b.x0.is_finite() && b.x1.is_finite()) {
            return f64::INFINITY;
        }
        span = span.max(b.x1 - b.x0);
        size = size.max(b.x0.abs()).max(b.x1.abs());
    }
    span + 1e-6 * size
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iou_follows_trackeval() {
        let a = Corners::from(&Tlwh::new(0.0, 0.0, 2.0, 2.0));
        let b = Corners::from(&Tlwh::new(1.0, 1.0, 2.0, 2.0));
        assert_eq!(box_iou(&a, &b), 1.0 / 7.0);
        let empty = Corners::from(&Tlwh::new(0.0, 0.0, 0.0, 5.0));
        assert_eq!(box_iou(&a, &empty), 0.0);
        assert_eq!(box_iou(&empty, &empty), 0.0);
        let negative = Corners::from(&Tlwh::new(0.0, 0.0, -2.0, -2.0));
        assert_eq!(box_iou(&negative, &negative), 0.0);
    }

    #[test]
    fn the_sort_key_orders_as_total_cmp() {
        let values = [-f64::INFINITY, -3.5, -0.0, 0.0, 1e-300, 2.0, 1e300, f64::INFINITY, f64::NAN, -f64::NAN];
        for a in values {
            for b in values {
                assert_eq!(total_order_key(a).cmp(&total_order_key(b)), a.total_cmp(&b), "{a} {b}");
            }
        }
    }
}

//! Box formats and overlap measures. The format is in the type: [`Tlwh`] is
//! `(top-left x, top-left y, width, height)` in pixels, [`Xyah`] is
//! `(centre x, centre y, aspect ratio w/h, height)`, the Kalman measurement space.

/// A box as `(x, y, w, h)`: top-left corner, width and height, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tlwh {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

/// A box as `(cx, cy, a, h)`: centre, aspect ratio `w / h` and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xyah {
    pub cx: f64,
    pub cy: f64,
    pub a: f64,
    pub h: f64,
}

impl Tlwh {
    pub const fn new(x: f64, y: f64, w: f64, h: f64) -> Self {
        Self { x, y, w, h }
    }

    /// Converts to `(cx, cy, a, h)`: `cx = x + w/2`, `cy = y + h/2`, `a = w/h`.
    pub fn to_xyah(&self) -> Xyah {
        Xyah { cx: self.x + self.w / 2.0, cy: self.y + self.h / 2.0, a: self.w / self.h, h: self.h }
    }

    /// Right edge `x + w`.
    pub fn right(&self) -> f64 {
        self.x + self.w
    }

    /// Bottom edge `y + h`.
    pub fn bottom(&self) -> f64 {
        self.y + self.h
    }

    /// Whether a point is inside (half-open on the right and bottom).
    pub fn contains_point(&self, px: f64, py: f64) -> bool {
        px >= self.x && px < self.right() && py >= self.y && py < self.bottom()
    }

    /// Area `w * h`.
    pub fn area(&self) -> f64 {
        self.w * self.h
    }

    /// Intersection area with `other` (zero when they do not overlap).
    pub fn intersection(&self, other: &Tlwh) -> f64 {
        let left = self.x.max(other.x);
        let top = self.y.max(other.y);
        let right = (self.x + self.w).min(other.x + other.w);
        let bottom = (self.y + self.h).min(other.y + other.h);
        let width = (right - left).max(0.0);
        let height = (bottom - top).max(0.0);
        width * height
    }
}

impl Xyah {
    /// Converts back to `(x, y, w, h)`: `w = a*h` first, then the corner `c - (w, h)/2`.
    pub fn to_tlwh(&self) -> Tlwh {
        let w = self.a * self.h;
        Tlwh { x: self.cx - w / 2.0, y: self.cy - self.h / 2.0, w, h: self.h }
    }
}

/// Intersection over union, `inter / ((area_a + area_b) - inter)`, as Deep SORT computes it
/// (no "+1" pixel convention).
pub fn iou(a: &Tlwh, b: &Tlwh) -> f64 {
    let inter = a.intersection(b);
    inter / ((a.area() + b.area()) - inter)
}

/// Sørensen–Dice coefficient `2 inter / (area_a + area_b)`, 0 when both areas are 0.
pub fn dice(a: &Tlwh, b: &Tlwh) -> f64 {
    let inter = a.intersection(b);
    let denominator = a.area() + b.area();
    if denominator == 0.0 { 0.0 } else { 2.0 * inter / denominator }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn hand_computed_overlaps() {
        let a = Tlwh::new(0.0, 0.0, 4.0, 4.0);
        let b = Tlwh::new(2.0, 0.0, 4.0, 4.0);
        assert_eq!(a.intersection(&b), 8.0);
        assert_eq!(iou(&a, &b), 8.0 / 24.0);
        assert_eq!(dice(&a, &b), 2.0 * 8.0 / 32.0);
        let far = Tlwh::new(10.0, 10.0, 1.0, 1.0);
        assert_eq!(iou(&a, &far), 0.0);
        assert_eq!(dice(&a, &far), 0.0);
        assert_eq!(dice(&a, &a), 1.0);
        let empty = Tlwh::new(0.0, 0.0, 0.0, 0.0);
        assert_eq!(dice(&empty, &empty), 0.0);
    }

    #[test]
    fn xyah_round_trip() {
        let b = Tlwh::new(10.0, 20.0, 30.0, 60.0);
        let z = b.to_xyah();
        assert_eq!(z, Xyah { cx: 25.0, cy: 50.0, a: 0.5, h: 60.0 });
        assert_eq!(z.to_tlwh(), b);
    }

    fn boxes() -> impl Strategy<Value = Tlwh> {
        (-50.0..50.0f64, -50.0..50.0f64, 0.1..40.0f64, 0.1..40.0f64).prop_map(|(x, y, w, h)| Tlwh::new(x, y, w, h))
    }

    proptest! {
        #[test]
        fn overlaps_are_symmetric_and_bounded(a in boxes(), b in boxes()) {
            prop_assert_eq!(iou(&a, &b), iou(&b, &a));
            prop_assert_eq!(dice(&a, &b), dice(&b, &a));
            let (j, d) = (iou(&a, &b), dice(&a, &b));
            prop_assert!((0.0..=1.0).contains(&j));
            prop_assert!((0.0..=1.0).contains(&d));
            prop_assert!(d >= j);
            prop_assert!((d - 2.0 * j / (1.0 + j)).abs() < 1e-12);
        }
    }
}

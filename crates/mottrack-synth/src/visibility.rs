//! How much of a box is visible: the part of a `Tlwh` box that is inside the image and not
//! covered by any nearer rectangle (occluders, nearer people), computed exactly on the grid
//! of all rectangle edges.

use mottrack_core::geometry::Tlwh;

/// The visible part of a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Visibility {
    /// Visible area over box area, in [0, 1].
    pub fraction: f64,
    /// The bounding box of the visible part (`None` when nothing is visible).
    pub visible_box: Option<Tlwh>,
}

/// The visibility of `target` inside an image of `width` x `height`, behind `covers`.
pub fn visibility(target: Tlwh, covers: &[Tlwh], width: f64, height: f64) -> Visibility {
    let area = target.w * target.h;
    if area <= 0.0 {
        return Visibility { fraction: 0.0, visible_box: None };
    }
    let image = Tlwh { x: 0.0, y: 0.0, w: width, h: height };
    let mut xs = vec![target.x, target.right(), 0.0, width];
    let mut ys = vec![target.y, target.bottom(), 0.0, height];
    for cover in covers {
        xs.extend([cover.x, cover.right()]);
        ys.extend([cover.y, cover.bottom()]);
    }
    let clip_sort = |values: &mut Vec<f64>, low: f64, high: f64| {
        values.retain(|v| *v >= low && *v <= high);
        values.sort_by(f64::total_cmp);
        values.dedup();
    };
    clip_sort(&mut xs, target.x, target.right());
    clip_sort(&mut ys, target.y, target.bottom());
    let mut visible_area = 0.0;
    let (mut left, mut top, mut right, mut bottom) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for column in xs.windows(2) {
        for row in ys.windows(2) {
            let (cx, cy) = ((column[0] + column[1]) / 2.0, (row[0] + row[1]) / 2.0);
            let hidden = !image.contains_point(cx, cy) || covers.iter().any(|c| c.contains_point(cx, cy));
            if hidden {
                continue;
            }
            visible_area += (column[1] - column[0]) * (row[1] - row[0]);
            left = left.min(column[0]);
            right = right.max(column[1]);
            top = top.min(row[0]);
            bottom = bottom.max(row[1]);
        }
    }
    let fraction = (visible_area / area).clamp(0.0, 1.0);
    let visible_box = (visible_area > 0.0).then_some(Tlwh { x: left, y: top, w: right - left, h: bottom - top });
    Visibility { fraction, visible_box }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX: Tlwh = Tlwh { x: 100.0, y: 100.0, w: 40.0, h: 100.0 };

    #[test]
    fn an_uncovered_box_is_fully_visible() {
        let v = visibility(BOX, &[], 1920.0, 1080.0);
        assert_eq!(v, Visibility { fraction: 1.0, visible_box: Some(BOX) });
    }

    #[test]
    fn overlapping_covers_are_counted_once() {
        let lower_half = Tlwh { x: 0.0, y: 150.0, w: 500.0, h: 100.0 };
        let left_quarter = Tlwh { x: 90.0, y: 0.0, w: 20.0, h: 400.0 };
        let v = visibility(BOX, &[lower_half, left_quarter, lower_half], 1920.0, 1080.0);
        // Visible: x 110..140 over y 100..150 = 30 * 50 of 40 * 100.
        assert_eq!(v.fraction, 30.0 * 50.0 / (40.0 * 100.0));
        assert_eq!(v.visible_box, Some(Tlwh { x: 110.0, y: 100.0, w: 30.0, h: 50.0 }));
    }

    #[test]
    fn the_image_border_truncates() {
        let entering = Tlwh { x: -30.0, y: 0.0, w: 40.0, h: 10.0 };
        assert_eq!(visibility(entering, &[], 1920.0, 1080.0).fraction, 10.0 / 40.0);
        let hidden = visibility(BOX, &[Tlwh { x: 0.0, y: 0.0, w: 1000.0, h: 1000.0 }], 1920.0, 1080.0);
        assert_eq!(hidden, Visibility { fraction: 0.0, visible_box: None });
    }

    proptest::proptest! {
        #[test]
        fn visibility_is_a_fraction_and_the_visible_part_lies_in_the_box(
            x in -100.0f64..2000.0, y in -100.0f64..1100.0, w in 1.0f64..300.0, h in 1.0f64..500.0,
            covers in proptest::collection::vec((0.0f64..1900.0, 0.0f64..1000.0, 1.0f64..400.0, 1.0f64..400.0), 0..6),
        ) {
            let target = Tlwh { x, y, w, h };
            let covers: Vec<Tlwh> = covers.into_iter().map(|(x, y, w, h)| Tlwh { x, y, w, h }).collect();
            let v = visibility(target, &covers, 1920.0, 1080.0);
            proptest::prop_assert!((0.0..=1.0).contains(&v.fraction));
            if let Some(part) = v.visible_box {
                proptest::prop_assert!(part.x >= x && part.y >= y && part.right() <= x + w + 1e-9 && part.bottom() <= y + h + 1e-9);
                proptest::prop_assert!(part.w * part.h >= v.fraction * w * h - 1e-6);
            } else {
                proptest::prop_assert_eq!(v.fraction, 0.0);
            }
        }
    }
}

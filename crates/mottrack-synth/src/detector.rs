//! A simulated pedestrian detector over the ground truth: it finds a person with a
//! probability that falls with occlusion (and for small boxes), places an amodal box with
//! noise that grows with occlusion and drifts toward the visible part, scores it, adds a
//! few doubled boxes and false positives, and gives every detection an appearance feature.
//! It also fires on the distractors (standing people, cyclists, reflections), as a real
//! detector does, so the evaluation's distractor removal matters.

use super::appearance::{Feature, base_vectors, observe, random_unit};
use super::ground_truth::GtRow;
use super::scene::{Kind, Scene};
use mottrack_core::geometry::Tlwh;
use mottrack_core::random::Random;

/// Below this visible fraction a person is never detected.
const MIN_DETECTABLE_VISIBILITY: f64 = 0.25;
/// From this visible fraction on, a person is detected with [`DETECTION_RATE`].
const FULL_DETECTION_VISIBILITY: f64 = 0.6;
/// The detection probability of a well visible, not small person.
const DETECTION_RATE: f64 = 0.94;
/// Boxes lower than this are "small": detected less often, scored lower, noisier.
const SMALL_HEIGHT: f64 = 90.0;
/// Detection probability factor for small boxes.
const SMALL_DETECTION_FACTOR: f64 = 0.85;
/// Box centre noise, as a fraction of the box height, for a fully visible person.
const CENTRE_NOISE: f64 = 0.012;
/// Extra centre noise for a fully hidden person.
const OCCLUDED_CENTRE_NOISE: f64 = 0.04;
/// Relative size noise for a fully visible person.
const SIZE_NOISE: f64 = 0.03;
/// Extra relative size noise for a fully hidden person.
const OCCLUDED_SIZE_NOISE: f64 = 0.05;
/// How far a partly hidden person's box moves toward its visible part, per hidden fraction.
const VISIBLE_PART_PULL: f64 = 0.5;
/// Noise floor in pixels (small boxes are relatively noisier).
const PIXEL_NOISE: f64 = 0.8;
/// Probability that a detection comes with a second, shifted, low-scored box.
const DOUBLE_BOX_RATE: f64 = 0.015;
/// Probability of a false positive in a frame (and again of a second one).
const FALSE_POSITIVE_RATE: f64 = 0.2;
/// Probability of a second false positive in a frame that has one.
const SECOND_FALSE_POSITIVE_RATE: f64 = 0.25;
/// Extra feature noise of a reflection (a blurred mirror image of its model).
const REFLECTION_FEATURE_NOISE: f64 = 0.03;
/// Smallest box side kept after clipping to the image.
const MIN_BOX_SIDE: f64 = 4.0;

/// One detection (`frame,-1,x,y,w,h,score,-1,-1,-1` plus its feature).
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// The frame (1-based).
    pub frame: u32,
    /// The box, rounded to 2 decimals as written.
    pub tlwh: Tlwh,
    /// The score in [0, 1], rounded to 3 decimals as written.
    pub score: f64,
    /// The unit appearance feature.
    pub feature: Feature,
    /// The gt id it was made from (`None` for false positives), for statistics only.
    pub source: Option<u32>,
    /// Whether this is a doubled box rather than the main detection of its source.
    pub doubled: bool,
}

/// Rounds to `decimals` decimals the way the files are written, so the `.npy` rows equal
/// the `det.txt` rows.
fn rounded(value: f64, decimals: usize) -> f64 {
    format!("{value:.decimals$}").parse().unwrap_or(value)
}

/// The detections of `scene` given its ground truth, frame by frame (shuffled within a frame).
pub fn detect(scene: &Scene, gt: &[GtRow], random: &mut Random) -> Vec<Detection> {
    let mut appearance_random = Random::new(random.next_u64());
    let bases = base_vectors(scene, &mut appearance_random);
    let (width, height) = (f64::from(scene.width), f64::from(scene.height));
    let mut detections = Vec::new();
    let mut frame_start = 0;
    for frame in 1..=scene.frames {
        for row in gt.iter().filter(|r| r.frame == frame) {
            let Some(kind) = row.kind else { continue };
            let visible = row.visibility.fraction;
            if !random.chance(detection_probability(visible, row.tlwh.h)) {
                continue;
            }
            let tlwh = noisy_box(row, random);
            let score = (0.30 + 0.55 * visible + 0.08 * random.normal()
                - if row.tlwh.h < SMALL_HEIGHT { 0.12 } else { 0.0 })
            .clamp(0.02, 0.99);
            let extra_noise = if kind == Kind::Reflection { REFLECTION_FEATURE_NOISE } else { 0.0 };
            let base = bases.get(&row.id).copied().unwrap_or_else(|| random_unit(&mut appearance_random));
            if let Some(detection) = finish(
                frame,
                tlwh,
                score,
                observe(&base, visible, extra_noise, &mut appearance_random),
                Some(row.id),
                width,
                height,
            ) {
                detections.push(detection);
            }
            if random.chance(DOUBLE_BOX_RATE) {
                let doubled = Tlwh {
                    x: tlwh.x + random.range(-0.25, 0.25) * tlwh.w,
                    y: tlwh.y + random.range(0.0, 0.15) * tlwh.h,
                    w: tlwh.w * random.range(0.8, 1.1),
                    h: tlwh.h * random.range(0.7, 0.95),
                };
                let score = random.range(0.05, 0.4);
                let feature = observe(&base, visible * 0.6, extra_noise, &mut appearance_random);
                if let Some(mut detection) = finish(frame, doubled, score, feature, Some(row.id), width, height) {
                    detection.doubled = true;
                    detections.push(detection);
                }
            }
        }
        let mut false_positives = usize::from(random.chance(FALSE_POSITIVE_RATE));
        if false_positives == 1 && random.chance(SECOND_FALSE_POSITIVE_RATE) {
            false_positives = 2;
        }
        for _ in 0..false_positives {
            let foot_y = random.range(scene.horizon + 60.0, height);
            let h = scene.person_height(foot_y) * random.range(0.5, 1.1);
            let w = h * random.range(0.3, 0.55);
            let tlwh = Tlwh { x: random.range(-0.2 * w, width - 0.8 * w), y: foot_y - h, w, h };
            let score = random.range(0.02, 0.5);
            if let Some(detection) =
                finish(frame, tlwh, score, random_unit(&mut appearance_random), None, width, height)
            {
                detections.push(detection);
            }
        }
        random.shuffle(&mut detections[frame_start..]);
        frame_start = detections.len();
    }
    detections
}

/// The probability of detecting a person with `visible` fraction and box height `h`.
fn detection_probability(visible: f64, h: f64) -> f64 {
    let ramp = (visible - MIN_DETECTABLE_VISIBILITY) / (FULL_DETECTION_VISIBILITY - MIN_DETECTABLE_VISIBILITY);
    let small = if h < SMALL_HEIGHT { SMALL_DETECTION_FACTOR } else { 1.0 };
    DETECTION_RATE * ramp.clamp(0.0, 1.0) * small
}

/// The detector's box for a gt row: the full box pulled toward the visible part, with noise.
fn noisy_box(row: &GtRow, random: &mut Random) -> Tlwh {
    let full = row.tlwh;
    let hidden = 1.0 - row.visibility.fraction;
    let target = match row.visibility.visible_box {
        Some(part) => {
            let pull = VISIBLE_PART_PULL * hidden;
            Tlwh {
                x: full.x + (part.x - full.x) * pull,
                y: full.y + (part.y - full.y) * pull,
                w: full.w + (part.w - full.w) * pull,
                h: full.h + (part.h - full.h) * pull,
            }
        }
        None => full,
    };
    let centre_sigma = (CENTRE_NOISE + OCCLUDED_CENTRE_NOISE * hidden) * target.h + PIXEL_NOISE;
    let size_sigma = SIZE_NOISE + OCCLUDED_SIZE_NOISE * hidden;
    let w = target.w * (1.0 + size_sigma * random.normal()) + PIXEL_NOISE * random.normal();
    let h = target.h * (1.0 + size_sigma * random.normal()) + PIXEL_NOISE * random.normal();
    let cx = target.x + target.w / 2.0 + centre_sigma * 0.6 * random.normal();
    let cy = target.y + target.h / 2.0 + centre_sigma * random.normal();
    Tlwh { x: cx - w / 2.0, y: cy - h / 2.0, w, h }
}

/// Clips a box to the image, rounds it and the score as written, and makes the detection;
/// `None` when too little of the box is left.
pub fn finish(
    frame: u32,
    tlwh: Tlwh,
    score: f64,
    feature: Feature,
    source: Option<u32>,
    width: f64,
    height: f64,
) -> Option<Detection> {
    let left = tlwh.x.max(0.0);
    let top = tlwh.y.max(0.0);
    let right = tlwh.right().min(width);
    let bottom = tlwh.bottom().min(height);
    if right - left < MIN_BOX_SIDE || bottom - top < MIN_BOX_SIDE {
        return None;
    }
    let (x, y) = (rounded(left, 2), rounded(top, 2));
    let tlwh = Tlwh { x, y, w: rounded(right - left, 2), h: rounded(bottom - top, 2) };
    Some(Detection { frame, tlwh, score: rounded(score, 3), feature, source, doubled: false })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detection_probability_falls_with_occlusion() {
        assert_eq!(detection_probability(1.0, 200.0), DETECTION_RATE);
        assert_eq!(detection_probability(0.2, 200.0), 0.0);
        assert!(detection_probability(0.4, 200.0) < detection_probability(0.5, 200.0));
        assert!(detection_probability(1.0, 50.0) < DETECTION_RATE);
    }

    #[test]
    fn boxes_are_clipped_and_rounded() {
        let feature = [0.0; 128];
        let d = finish(3, Tlwh { x: -10.0, y: 5.123456, w: 50.0, h: 100.0 }, 0.12345, feature, None, 1920.0, 1080.0)
            .unwrap();
        assert_eq!(d.tlwh, Tlwh { x: 0.0, y: 5.12, w: 40.0, h: 100.0 });
        assert_eq!(d.score, 0.123);
        assert!(finish(3, Tlwh { x: 1918.0, y: 5.0, w: 50.0, h: 100.0 }, 0.5, feature, None, 1920.0, 1080.0).is_none());
    }
}

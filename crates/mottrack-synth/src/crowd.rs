//! Crowded scenes for speed and exactness tests at MOT20 density: one sequence `CROWD-K`
//! with K people walking through a 1920x1080 frame at constant velocity. Whoever leaves the
//! frame is replaced in the same frame by a new person entering from the left or right edge,
//! so every frame holds exactly K gt boxes. Nearer people (lower feet) hide farther ones;
//! the detector misses people as they are hidden, jitters every box, adds a few low-scored
//! false positives, and gives each detection its person's appearance feature with a little
//! noise (so Deep SORT's appearance stage matches). Everything comes from the seed's
//! [`Random`] streams, so a seed gives the same bytes on every platform.

use super::appearance::{Feature, observe, random_unit};
use super::detector::{Detection, finish};
use super::files;
use super::ground_truth::GtRow;
use super::scene::Kind;
use super::visibility::visibility;
use crate::SynthError;
use mottrack_core::geometry::Tlwh;
use mottrack_core::random::Random;
use mottrack_data::io::atomic::write_atomic;
use std::path::{Path, PathBuf};

/// Image width of a crowd sequence.
const WIDTH: u32 = 1920;
/// Image height of a crowd sequence.
const HEIGHT: u32 = 1080;
/// Frames per second written to `seqinfo.ini`.
const FRAME_RATE: u32 = 25;
/// Box heights are drawn uniformly from this range (pixels).
const HEIGHT_RANGE: (f64, f64) = (60.0, 170.0);
/// Width over height of a person's box (MOT pedestrians are about 0.41), before a ±10 % spread.
const ASPECT: f64 = 0.41;
/// Horizontal speed range in pixels per frame (direction random).
const SPEED_RANGE: (f64, f64) = (1.0, 6.0);
/// Largest vertical speed in pixels per frame.
const MAX_VERTICAL_SPEED: f64 = 0.8;
/// Below this visible fraction a person is never detected.
const MIN_DETECTABLE_VISIBILITY: f64 = 0.2;
/// From this visible fraction on, a person is detected with [`DETECTION_RATE`].
const FULL_DETECTION_VISIBILITY: f64 = 0.5;
/// Detection probability of a well visible person.
const DETECTION_RATE: f64 = 0.95;
/// Box centre jitter: this fraction of the box height plus [`PIXEL_NOISE`] (standard deviation).
const CENTRE_NOISE: f64 = 0.01;
/// Relative size jitter (standard deviation).
const SIZE_NOISE: f64 = 0.02;
/// Jitter floor in pixels.
const PIXEL_NOISE: f64 = 0.5;
/// One chance of a false positive per this many people, per frame.
const PEOPLE_PER_FALSE_POSITIVE_CHANCE: usize = 25;
/// Probability of each false-positive chance.
const FALSE_POSITIVE_RATE: f64 = 0.2;

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CrowdSpec {
    /// People in every frame (K).
    pub people: usize,
    /// Frames (1..=frames).
    pub frames: u32,
    /// Seed of every random choice.
    pub seed: u64,
}

impl CrowdSpec {
    /// The sequence name, `CROWD-K`.
    pub fn name(&self) -> String {
        format!("CROWD-{}", self.people)
    }
}

/// Numbers that describe a generated crowd.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CrowdStats {
    pub name: String,
    pub frames: u32,
    /// gt rows (people × frames).
    pub gt_rows: usize,
    /// Distinct people.
    pub ids: usize,
    /// Detections (rows of det.txt and of the .npy).
    pub detections: usize,
    /// gt boxes without a detection.
    pub missed: usize,
    /// Detections that come from no person.
    pub false_positives: usize,
    /// Detections scored below Deep SORT's `min_confidence` 0.3.
    pub low_scores: usize,
}

/// A generated crowd: its files (path relative to the output folder, bytes; sorted) and numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Crowd {
    /// `train/CROWD-K/{seqinfo.ini,gt/gt.txt,det/det.txt}` and `detections/CROWD-K.npy`.
    pub files: Vec<(PathBuf, Vec<u8>)>,
    pub stats: CrowdStats,
}

/// One person: a box moving at constant velocity from the frame it entered.
#[derive(Debug, Clone)]
struct Walker {
    id: u32,
    start: u32,
    origin: Tlwh,
    velocity: (f64, f64),
    base: Feature,
}

impl Walker {
    fn tlwh(&self, frame: u32) -> Tlwh {
        let t = f64::from(frame - self.start);
        Tlwh { x: self.origin.x + self.velocity.0 * t, y: self.origin.y + self.velocity.1 * t, ..self.origin }
    }
}

/// Whether a box lies wholly outside the image.
fn outside(b: &Tlwh) -> bool {
    b.right() <= 0.0 || b.x >= f64::from(WIDTH) || b.bottom() <= 0.0 || b.y >= f64::from(HEIGHT)
}

/// Draws a new person's size, speed and appearance; `entering` puts it at the left or right
/// edge (partly inside, walking in), otherwise anywhere in the image.
fn new_walker(id: u32, start: u32, entering: bool, motion: &mut Random, appearance: &mut Random) -> Walker {
    let h = motion.range(HEIGHT_RANGE.0, HEIGHT_RANGE.1);
    let w = h * ASPECT * motion.range(0.9, 1.1);
    let speed = motion.range(SPEED_RANGE.0, SPEED_RANGE.1);
    let rightward = motion.chance(0.5);
    let vy = motion.range(-MAX_VERTICAL_SPEED, MAX_VERTICAL_SPEED);
    let y = motion.range(0.0, f64::from(HEIGHT) - h);
    let x = if !entering {
        motion.range(0.0, f64::from(WIDTH) - w)
    } else if rightward {
        -w * motion.range(0.3, 0.9)
    } else {
        f64::from(WIDTH) - w * motion.range(0.1, 0.7)
    };
    let vx = if rightward { speed } else { -speed };
    Walker { id, start, origin: Tlwh { x, y, w, h }, velocity: (vx, vy), base: random_unit(appearance) }
}

/// The detection probability at visible fraction `visible`.
fn detection_probability(visible: f64) -> f64 {
    let ramp = (visible - MIN_DETECTABLE_VISIBILITY) / (FULL_DETECTION_VISIBILITY - MIN_DETECTABLE_VISIBILITY);
    DETECTION_RATE * ramp.clamp(0.0, 1.0)
}

/// The detector's jittered box for a person's true box.
fn jittered(b: Tlwh, random: &mut Random) -> Tlwh {
    let centre_sigma = CENTRE_NOISE * b.h + PIXEL_NOISE;
    let w = b.w * (1.0 + SIZE_NOISE * random.normal());
    let h = b.h * (1.0 + SIZE_NOISE * random.normal());
    let cx = b.x + b.w / 2.0 + centre_sigma * random.normal();
    let cy = b.y + b.h / 2.0 + centre_sigma * random.normal();
    Tlwh { x: cx - w / 2.0, y: cy - h / 2.0, w, h }
}

/// Whether two boxes overlap with positive area.
fn overlaps(a: &Tlwh, b: &Tlwh) -> bool {
    a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom()
}

/// A uniform grid over the image of the boxes of one frame, for the occlusion test: the
/// boxes that may overlap a box are those sharing a cell with it (boxes reaching outside
/// the image are clamped to the border cells, which keeps every overlap).
struct Grid {
    columns: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
}

/// The grid's cell side in pixels (about the smallest person's height).
const CELL: f64 = 64.0;

impl Grid {
    fn new(width: f64, height: f64) -> Self {
        let columns = (width / CELL).ceil() as usize;
        let rows = (height / CELL).ceil() as usize;
        Self { columns, rows, cells: vec![Vec::new(); columns * rows] }
    }

    /// The cells `b` touches: columns and rows, inclusive.
    fn span(&self, b: &Tlwh) -> (usize, usize, usize, usize) {
        let cell = |v: f64, count: usize| ((v / CELL).floor().max(0.0) as usize).min(count - 1);
        (cell(b.x, self.columns), cell(b.right(), self.columns), cell(b.y, self.rows), cell(b.bottom(), self.rows))
    }

    fn fill(&mut self, boxes: &[Tlwh]) {
        self.cells.iter_mut().for_each(Vec::clear);
        for (index, b) in boxes.iter().enumerate() {
            let (x0, x1, y0, y1) = self.span(b);
            for row in y0..=y1 {
                for column in x0..=x1 {
                    self.cells[row * self.columns + column].push(index as u32);
                }
            }
        }
    }

    /// The boxes sharing a cell with `b`, ascending, each once.
    fn near(&self, b: &Tlwh, out: &mut Vec<u32>) {
        out.clear();
        let (x0, x1, y0, y1) = self.span(b);
        for row in y0..=y1 {
            for column in x0..=x1 {
                out.extend_from_slice(&self.cells[row * self.columns + column]);
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// Generates the crowd for `spec` (in memory; the `.npy` holds 138 `<f4` columns a detection).
pub fn generate(spec: CrowdSpec) -> Result<Crowd, SynthError> {
    if spec.people == 0 || spec.frames == 0 {
        return Err(SynthError::Empty { people: spec.people, frames: spec.frames });
    }
    let mut motion = Random::derived(spec.seed, 1);
    let mut detector = Random::derived(spec.seed, 2);
    let mut appearance = Random::derived(spec.seed, 3);
    let (width, height) = (f64::from(WIDTH), f64::from(HEIGHT));
    let mut next_id = 1u32;
    let mut walkers: Vec<Walker> = (0..spec.people)
        .map(|_| {
            next_id += 1;
            new_walker(next_id - 1, 1, false, &mut motion, &mut appearance)
        })
        .collect();
    let mut gt = Vec::with_capacity(spec.people * spec.frames as usize);
    let mut det_text = String::new();
    let mut npy_rows = Vec::new();
    let (mut detections, mut missed, mut false_positives, mut low_scores) = (0, 0, 0, 0);
    let mut frame_detections: Vec<Detection> = Vec::new();
    let mut grid = Grid::new(width, height);
    let mut near = Vec::new();
    for frame in 1..=spec.frames {
        for walker in walkers.iter_mut() {
            if outside(&walker.tlwh(frame)) {
                next_id += 1;
                *walker = new_walker(next_id - 1, frame, true, &mut motion, &mut appearance);
            }
        }
        let boxes: Vec<Tlwh> = walkers.iter().map(|w| w.tlwh(frame)).collect();
        grid.fill(&boxes);
        frame_detections.clear();
        for (index, walker) in walkers.iter().enumerate() {
            let target = boxes[index];
            let foot = target.bottom();
            grid.near(&target, &mut near);
            let covers: Vec<Tlwh> = near
                .iter()
                .map(|&other| (other as usize, &boxes[other as usize]))
                .filter(|&(other, b)| {
                    other != index
                        && (b.bottom() > foot || (b.bottom() == foot && other < index))
                        && overlaps(b, &target)
                })
                .map(|(_, b)| *b)
                .collect();
            let seen = visibility(target, &covers, width, height);
            gt.push(GtRow {
                frame,
                id: walker.id,
                tlwh: target,
                considered: true,
                class: Kind::Pedestrian.class(),
                visibility: seen,
                kind: Some(Kind::Pedestrian),
            });
            let visible = seen.fraction;
            let found = detector.chance(detection_probability(visible));
            let tlwh = jittered(target, &mut detector);
            let score = (0.2 + 0.6 * visible + 0.08 * detector.normal()).clamp(0.02, 0.99);
            let feature = observe(&walker.base, 0.5 + 0.5 * visible, 0.0, &mut appearance);
            match finish(frame, tlwh, score, feature, Some(walker.id), width, height) {
                Some(detection) if found => frame_detections.push(detection),
                _ => missed += 1,
            }
        }
        for _ in 0..spec.people.div_ceil(PEOPLE_PER_FALSE_POSITIVE_CHANCE) {
            if !detector.chance(FALSE_POSITIVE_RATE) {
                continue;
            }
            let h = detector.range(HEIGHT_RANGE.0, HEIGHT_RANGE.1);
            let w = h * ASPECT * detector.range(0.8, 1.3);
            let tlwh = Tlwh { x: detector.range(0.0, width - w), y: detector.range(0.0, height - h), w, h };
            let score = detector.range(0.02, 0.45);
            if let Some(detection) = finish(frame, tlwh, score, random_unit(&mut appearance), None, width, height) {
                false_positives += 1;
                frame_detections.push(detection);
            }
        }
        detector.shuffle(&mut frame_detections);
        detections += frame_detections.len();
        low_scores += frame_detections.iter().filter(|d| d.score < super::MIN_CONFIDENCE).count();
        det_text.push_str(&files::det_text(&frame_detections));
        for detection in &frame_detections {
            files::push_npy_row(detection, &mut npy_rows);
        }
    }
    let name = spec.name();
    let mut npy = files::npy_header(detections);
    npy.extend_from_slice(&npy_rows);
    drop(npy_rows);
    let dir = Path::new("train").join(&name);
    let seqinfo = format!(
        "[Sequence]\nname={name}\nimDir=img1\nframeRate={FRAME_RATE}\nseqLength={}\nimWidth={WIDTH}\nimHeight={HEIGHT}\nimExt=.jpg\n",
        spec.frames
    );
    let mut crowd_files = vec![
        (dir.join("seqinfo.ini"), seqinfo.into_bytes()),
        (dir.join("gt/gt.txt"), files::gt_text(&gt).into_bytes()),
        (dir.join("det/det.txt"), det_text.into_bytes()),
        (Path::new("detections").join(format!("{name}.npy")), npy),
    ];
    crowd_files.sort_by(|a, b| a.0.cmp(&b.0));
    let stats = CrowdStats {
        name,
        frames: spec.frames,
        gt_rows: gt.len(),
        ids: next_id as usize - 1,
        detections,
        missed,
        false_positives,
        low_scores,
    };
    Ok(Crowd { files: crowd_files, stats })
}

/// Generates the crowd for `spec` and writes its files under `out` (each atomically);
/// returns its numbers and the files written with their sizes.
pub fn write_crowd(out: &Path, spec: CrowdSpec) -> Result<(CrowdStats, Vec<(PathBuf, usize)>), SynthError> {
    let crowd = generate(spec)?;
    let mut written = Vec::new();
    for (relative, bytes) in &crowd.files {
        let path = out.join(relative);
        write_atomic(&path, bytes)?;
        written.push((path, bytes.len()));
    }
    Ok((crowd.stats, written))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::appearance::cosine_distance;

    fn spec(people: usize, frames: u32, seed: u64) -> CrowdSpec {
        CrowdSpec { people, frames, seed }
    }

    fn file<'a>(crowd: &'a Crowd, suffix: &str) -> &'a [u8] {
        &crowd.files.iter().find(|(p, _)| p.to_string_lossy().ends_with(suffix)).unwrap().1
    }

    #[test]
    fn every_frame_holds_k_people_and_people_come_and_go() {
        let crowd = generate(spec(30, 200, 7)).unwrap();
        let gt = String::from_utf8(file(&crowd, "gt.txt").to_vec()).unwrap();
        let mut per_frame = vec![0usize; 201];
        for line in gt.lines() {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 9);
            assert_eq!(&fields[6..8], ["1", "1"], "every row is an evaluated pedestrian");
            per_frame[fields[0].parse::<usize>().unwrap()] += 1;
        }
        assert!(per_frame[1..].iter().all(|&n| n == 30), "{per_frame:?}");
        assert_eq!(crowd.stats.gt_rows, 30 * 200);
        assert!(crowd.stats.ids > 35, "people leave and new ones enter: {:?}", crowd.stats);
        let s = &crowd.stats;
        assert!(s.missed > 0 && s.false_positives > 0 && s.low_scores > 0, "{s:?}");
        assert_eq!(s.detections + s.missed, s.gt_rows + s.false_positives);
        assert!(s.missed * 4 < s.gt_rows, "most people are detected: {s:?}");
    }

    #[test]
    fn the_same_seed_gives_the_same_bytes_and_another_seed_does_not() {
        let a = generate(spec(20, 50, 3)).unwrap();
        assert_eq!(a, generate(spec(20, 50, 3)).unwrap());
        let b = generate(spec(20, 50, 4)).unwrap();
        assert_ne!(file(&a, ".npy"), file(&b, ".npy"));
        let names: Vec<String> = a.files.iter().map(|(p, _)| p.display().to_string()).collect();
        assert_eq!(
            names,
            [
                "detections/CROWD-20.npy",
                "train/CROWD-20/det/det.txt",
                "train/CROWD-20/gt/gt.txt",
                "train/CROWD-20/seqinfo.ini"
            ]
        );
        assert!(String::from_utf8_lossy(file(&a, "seqinfo.ini")).contains("seqLength=50\nimWidth=1920\nimHeight=1080"));
    }

    #[test]
    fn npy_rows_equal_det_rows() {
        let crowd = generate(spec(10, 20, 1)).unwrap();
        let npy = npyz::NpyFile::new(file(&crowd, ".npy")).unwrap();
        assert_eq!(npy.shape(), &[crowd.stats.detections as u64, 138]);
        let values: Vec<f32> = npy.into_vec().unwrap();
        let det = String::from_utf8(file(&crowd, "det.txt").to_vec()).unwrap();
        for (row, line) in values.chunks(138).zip(det.lines()) {
            let fields: Vec<f32> = line.split(',').map(|f| f.parse().unwrap()).collect();
            assert_eq!(&row[..10], &fields[..]);
            let norm: f32 = row[10..].iter().map(|v| v * v).sum::<f32>().sqrt();
            assert!((norm - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn a_person_looks_like_themself_and_not_like_others() {
        let mut motion = Random::new(1);
        let mut appearance = Random::new(2);
        let a = new_walker(1, 1, false, &mut motion, &mut appearance);
        let b = new_walker(2, 1, true, &mut motion, &mut appearance);
        let (a1, a2) = (observe(&a.base, 0.8, 0.0, &mut appearance), observe(&a.base, 1.0, 0.0, &mut appearance));
        assert!(cosine_distance(&a1, &a2) < 0.15, "within the 0.2 gate: {}", cosine_distance(&a1, &a2));
        assert!(cosine_distance(&a1, &observe(&b.base, 1.0, 0.0, &mut appearance)) > 0.6);
        assert!(b.origin.x < 0.0 || b.origin.right() > f64::from(WIDTH), "entering at an edge: {:?}", b.origin);
        assert!(!outside(&b.tlwh(1)));
    }

    #[test]
    fn an_empty_crowd_is_refused() {
        assert!(generate(spec(0, 10, 1)).is_err());
        assert!(generate(spec(10, 0, 1)).is_err());
    }
}

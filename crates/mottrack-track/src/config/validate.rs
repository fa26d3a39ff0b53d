//! Validation of a parsed config: every numeric value against its documented range
//! ([`RANGES`]), and the rules on which parts fit together.

use super::ConfigError;
use super::schema::{
    AppearanceConfig, LifecycleConfig, MotionConfig, OptionalGate, OutputBox, OutputTracks, StageConfig, TrackerConfig,
};

/// The longest config name accepted, in bytes (it is a folder name).
const MAX_NAME_BYTES: usize = 100;

/// The largest `postprocess.interpolate_max_gap` accepted.
const MAX_INTERPOLATION_GAP: u32 = 10_000;

/// The largest frame count a config may name (ages, depths, `delta_t`): 10 000 frames.
const MAX_FRAMES: u32 = 10_000;

/// The accepted values of a numeric config key: `low..=high`, optionally also `-inf` (a
/// filter switched off); integers are checked the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub low: f64,
    pub high: f64,
    /// Whether the low end is exclusive (`(0, high]`: must be positive).
    pub low_exclusive: bool,
    /// Whether `-inf` (no filter) is accepted too.
    pub minus_infinity: bool,
}

impl Range {
    const fn closed(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, minus_infinity: false }
    }

    const fn positive(high: f64) -> Self {
        Self { low: 0.0, high, low_exclusive: true, minus_infinity: false }
    }

    const fn or_off(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, minus_infinity: true }
    }

    /// Whether `value` is accepted (NaN never is).
    pub fn contains(&self, value: f64) -> bool {
        (self.minus_infinity && value == f64::NEG_INFINITY)
            || (value <= self.high && (value > self.low || (!self.low_exclusive && value == self.low)))
    }

    /// The range as the error messages and the README write it, e.g. `0..=1`, `(0, 1e6]`.
    pub fn describe(&self) -> String {
        let number = |v: f64| if v.abs() >= 1e5 { format!("{v:e}") } else { format!("{v}") };
        let mut text = if self.low_exclusive {
            format!("({}, {}]", number(self.low), number(self.high))
        } else {
            format!("{}..={}", number(self.low), number(self.high))
        };
        if self.minus_infinity {
            text.push_str(" (or -inf: off)");
        }
        text
    }
}

/// One numeric config key and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyRange {
    /// The key's path; a stage key is `stages.<kind>.<key>`.
    pub key: &'static str,
    pub range: Range,
    /// What the value is, for the documentation.
    pub unit: &'static str,
}

const F: f64 = MAX_FRAMES as f64;

/// The documented range of every numeric config key, checked by [`TrackerConfig::validate`]
/// (so also for `--set` and both ends of every tune range). Frames and ages are at most
/// [`MAX_FRAMES`]; IoUs, overlaps and `1 - IoU` distances lie in 0..=1; cosine distances in
/// 0..=2; detection scores are any value up to 1e9 in magnitude.
pub const RANGES: &[KeyRange] = &[
    KeyRange { key: "detections.min_confidence", range: Range::or_off(-1e9, 1e9), unit: "score" },
    KeyRange { key: "detections.nms_max_overlap", range: Range::closed(0.0, 1.0), unit: "overlap" },
    KeyRange { key: "detections.min_height", range: Range::or_off(-1e9, 1e9), unit: "pixels" },
    KeyRange { key: "detections.score_above", range: Range::closed(-1e9, 1e9), unit: "score (or \"off\")" },
    KeyRange { key: "motion.ratio_epsilon", range: Range::closed(0.0, 1.0), unit: "pixels" },
    KeyRange { key: "motion.delta_t", range: Range::closed(1.0, F), unit: "frames" },
    KeyRange { key: "appearance.nn_budget", range: Range::closed(1.0, 1000.0), unit: "features per track" },
    KeyRange { key: "appearance.alpha", range: Range::closed(0.0, 1.0), unit: "weight" },
    KeyRange { key: "stages.cascade.max_cosine_distance", range: Range::closed(0.0, 2.0), unit: "cosine distance" },
    KeyRange { key: "stages.cascade.gating_threshold", range: Range::positive(1e6), unit: "squared Mahalanobis" },
    KeyRange { key: "stages.cascade.cascade_depth", range: Range::closed(1.0, F), unit: "frames" },
    KeyRange { key: "stages.appearance.max_cosine_distance", range: Range::closed(0.0, 2.0), unit: "cost" },
    KeyRange { key: "stages.appearance.gating_threshold", range: Range::positive(1e6), unit: "squared Mahalanobis" },
    KeyRange { key: "stages.appearance.appearance_weight", range: Range::closed(0.0, 1.0), unit: "weight" },
    KeyRange { key: "stages.overlap.max_distance", range: Range::closed(0.0, 1.0), unit: "1 - overlap" },
    KeyRange { key: "stages.memory.max_age", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "stages.memory.max_distance", range: Range::closed(0.0, 1.0), unit: "1 - overlap" },
    KeyRange {
        key: "stages.memory.max_cosine_distance",
        range: Range::closed(0.0, 2.0),
        unit: "cosine distance (or \"off\")",
    },
    KeyRange {
        key: "stages.memory.gating_threshold",
        range: Range::positive(1e6),
        unit: "squared Mahalanobis (or \"off\")",
    },
    KeyRange { key: "stages.sort-iou.iou_threshold", range: Range::closed(0.0, 1.0), unit: "IoU" },
    KeyRange { key: "stages.sort-iou.inertia", range: Range::closed(0.0, 10.0), unit: "weight (or \"off\")" },
    KeyRange { key: "stages.ocr.iou_threshold", range: Range::closed(0.0, 1.0), unit: "IoU" },
    KeyRange { key: "stages.byte.track_thresh", range: Range::closed(0.0, 2.0), unit: "score" },
    KeyRange { key: "stages.byte.match_thresh", range: Range::closed(0.0, 2.0), unit: "cost" },
    KeyRange { key: "lifecycle.max_age", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "lifecycle.n_init", range: Range::closed(1.0, F), unit: "hits" },
    KeyRange { key: "lifecycle.min_hits", range: Range::closed(0.0, F), unit: "hits" },
    KeyRange { key: "lifecycle.max_time_lost", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "lifecycle.birth_score", range: Range::closed(0.0, 2.0), unit: "score" },
    KeyRange { key: "lifecycle.duplicate_distance", range: Range::closed(0.0, 1.0), unit: "1 - IoU" },
    KeyRange { key: "output.max_time_since_update", range: Range::closed(0.0, F), unit: "frames" },
    KeyRange { key: "output.tracks.activated.min_box_area", range: Range::closed(0.0, 1e12), unit: "square pixels" },
    KeyRange { key: "output.tracks.activated.max_aspect_ratio", range: Range::positive(1e6), unit: "w / h" },
    KeyRange {
        key: "postprocess.interpolate_max_gap",
        range: Range::closed(0.0, MAX_INTERPOLATION_GAP as f64),
        unit: "frames",
    },
    KeyRange { key: "postprocess.interpolate_min_track_len", range: Range::closed(0.0, 1e6), unit: "rows" },
];

impl TrackerConfig {
    /// Checks value ranges (see [`RANGES`]) and that the parts fit together.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.name.is_empty()
            || self.name.contains(['/', '\\'])
            || self.name.starts_with('.')
            || self.name.chars().any(char::is_control)
            || self.name.len() > MAX_NAME_BYTES
        {
            bail!(
                "name {} must be a plain folder name (no '/', '\\', leading '.', control characters; at most {MAX_NAME_BYTES} bytes)",
                mottrack_core::error::quote_str(&self.name)
            );
        }
        self.check_ranges()?;
        if self.stages.is_empty() {
            bail!("no [[stages]]: a tracker needs at least one association stage");
        }
        let kalman = matches!(
            self.motion,
            MotionConfig::DeepSort {} | MotionConfig::DeepSortNsa {} | MotionConfig::ByteTrack {}
        );
        for (index, stage) in self.stages.iter().enumerate() {
            if stage.uses_appearance() && self.appearance == (AppearanceConfig::None {}) {
                bail!("stage {index} ({}) compares appearance, but appearance.kind is \"none\"", stage.kind());
            }
            if stage.uses_mahalanobis() && !kalman {
                bail!("stage {index} ({}) needs a Mahalanobis gate, which this motion model has not", stage.kind());
            }
            let ocsort = matches!(self.motion, MotionConfig::OcSort { .. });
            match stage {
                StageConfig::SortIou { inertia: OptionalGate(Some(_)), .. } if !ocsort => {
                    bail!("stages.{index}.inertia (sort-iou) needs the observation history of motion.kind = \"ocsort\"")
                }
                StageConfig::Ocr { .. } if !ocsort => {
                    bail!("stage {index} (ocr) needs the last observations of motion.kind = \"ocsort\"")
                }
                StageConfig::Byte { .. } if !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) => {
                    bail!("stage {index} (byte) needs the track states of lifecycle.kind = \"bytetrack\"")
                }
                _ => {}
            }
        }
        if self.stages.iter().filter(|s| matches!(s, StageConfig::Memory { .. })).count() > 1 {
            bail!("at most one memory stage");
        }
        if matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) && self.motion != (MotionConfig::ByteTrack {}) {
            bail!("lifecycle.kind = \"bytetrack\" needs motion.kind = \"bytetrack\"");
        }
        if matches!(self.output.tracks, OutputTracks::Activated { .. })
            && !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
        {
            bail!("output.tracks.activated needs lifecycle.kind = \"bytetrack\"");
        }
        if self.output.box_ == OutputBox::LastObservation && !matches!(self.motion, MotionConfig::OcSort { .. }) {
            bail!("output.box = \"last-observation\" needs motion.kind = \"ocsort\"");
        }
        Ok(())
    }

    /// Checks every value against its range in [`RANGES`].
    fn check_ranges(&self) -> Result<(), ConfigError> {
        // (the key as the error names it, the key of its range in RANGES, the value)
        let mut checks: Vec<(String, String, f64)> = Vec::new();
        let mut add = |range_key: Option<String>, key: &str, value: f64| {
            checks.push((key.to_string(), range_key.unwrap_or_else(|| key.to_string()), value))
        };
        let d = &self.detections;
        add(None, "detections.min_confidence", d.min_confidence);
        add(None, "detections.nms_max_overlap", d.nms_max_overlap);
        add(None, "detections.min_height", d.min_height);
        if let Some(value) = d.score_above.0 {
            add(None, "detections.score_above", value);
        }
        match self.motion {
            MotionConfig::Xysr { ratio_epsilon } => add(None, "motion.ratio_epsilon", ratio_epsilon),
            MotionConfig::OcSort { ratio_epsilon, delta_t } => {
                add(None, "motion.ratio_epsilon", ratio_epsilon);
                add(None, "motion.delta_t", delta_t as f64);
            }
            MotionConfig::DeepSort {} | MotionConfig::DeepSortNsa {} | MotionConfig::ByteTrack {} => {}
        }
        match self.appearance {
            AppearanceConfig::None {} => {}
            AppearanceConfig::Nearest { nn_budget } => add(None, "appearance.nn_budget", nn_budget as f64),
            AppearanceConfig::Ema { alpha } => add(None, "appearance.alpha", alpha),
        }
        for (index, stage) in self.stages.iter().enumerate() {
            let kind = stage.kind();
            let mut add_stage = |key: &str, value: f64| {
                add(Some(format!("stages.{kind}.{key}")), &format!("stages.{index}.{key} ({kind})"), value)
            };
            match *stage {
                StageConfig::Cascade { max_cosine_distance, gating_threshold, cascade_depth, .. } => {
                    add_stage("max_cosine_distance", max_cosine_distance);
                    add_stage("gating_threshold", gating_threshold);
                    add_stage("cascade_depth", f64::from(cascade_depth));
                }
                StageConfig::Appearance { max_cosine_distance, gating_threshold, appearance_weight, .. } => {
                    add_stage("max_cosine_distance", max_cosine_distance);
                    add_stage("gating_threshold", gating_threshold);
                    add_stage("appearance_weight", appearance_weight);
                }
                StageConfig::Overlap { max_distance, .. } => add_stage("max_distance", max_distance),
                StageConfig::Memory { max_age, max_distance, max_cosine_distance, gating_threshold, .. } => {
                    add_stage("max_age", f64::from(max_age));
                    add_stage("max_distance", max_distance);
                    if let Some(value) = max_cosine_distance.0 {
                        add_stage("max_cosine_distance", value);
                    }
                    if let Some(value) = gating_threshold.0 {
                        add_stage("gating_threshold", value);
                    }
                }
                StageConfig::SortIou { iou_threshold, inertia } => {
                    add_stage("iou_threshold", iou_threshold);
                    if let Some(value) = inertia.0 {
                        add_stage("inertia", value);
                    }
                }
                StageConfig::Ocr { iou_threshold } => add_stage("iou_threshold", iou_threshold),
                StageConfig::Byte { track_thresh, match_thresh, .. } => {
                    add_stage("track_thresh", track_thresh);
                    add_stage("match_thresh", match_thresh);
                }
            }
        }
        match self.lifecycle {
            LifecycleConfig::DeepSort { max_age, n_init } => {
                add(None, "lifecycle.max_age", f64::from(max_age));
                add(None, "lifecycle.n_init", f64::from(n_init));
            }
            LifecycleConfig::Sort { max_age, min_hits } => {
                add(None, "lifecycle.max_age", f64::from(max_age));
                add(None, "lifecycle.min_hits", f64::from(min_hits));
            }
            LifecycleConfig::ByteTrack { max_time_lost, birth_score, duplicate_distance } => {
                add(None, "lifecycle.max_time_lost", max_time_lost as f64);
                add(None, "lifecycle.birth_score", birth_score);
                add(None, "lifecycle.duplicate_distance", duplicate_distance);
            }
        }
        add(None, "output.max_time_since_update", f64::from(self.output.max_time_since_update));
        if let OutputTracks::Activated { min_box_area, max_aspect_ratio } = self.output.tracks {
            add(None, "output.tracks.activated.min_box_area", min_box_area);
            add(None, "output.tracks.activated.max_aspect_ratio", max_aspect_ratio);
        }
        add(None, "postprocess.interpolate_max_gap", f64::from(self.postprocess.interpolate_max_gap));
        add(None, "postprocess.interpolate_min_track_len", f64::from(self.postprocess.interpolate_min_track_len));
        for (key, range_key, value) in checks {
            let Some(&KeyRange { range, unit, .. }) = RANGES.iter().find(|r| r.key == range_key) else {
                bail!("{key}: no documented range (a bug: add it to RANGES)");
            };
            if !range.contains(value) {
                if unit == "frames" {
                    bail!("{key} = {value} must be from {} to {} frames", range.low, range.high);
                }
                bail!("{key} = {value} is outside {} ({unit})", range.describe());
            }
        }
        Ok(())
    }
}

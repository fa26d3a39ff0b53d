//! Tracker configuration as data: a config file (`configs/*.toml`) chooses every part of the
//! tracker and records every parameter. Parsing is strict: unknown keys are errors and no key
//! has a default, so a config records everything that ran and a results folder (which keeps
//! a copy of the exact text) can be reproduced from it.
//!
//! # Schema
//!
//! ```toml
//! name = "baseline"                 # the variant name: results go to <out>/<name>/
//!
//! [detections]                      # which detections of a frame enter the tracker
//! min_confidence = 0.3              # keep conf >= this
//! nms_max_overlap = 1.0             # Deep SORT NMS (1.0: no suppression, still sorts)
//! min_height = 0.0                  # drop boxes lower than this (-inf: no filter)
//! score_above = "off"               # or keep conf > this (strict; OC-SORT)
//! order = "confidence"              # "confidence" (NMS order) | "file"
//! skip_empty_frames = false         # true: frames without rows are no tracker step
//!
//! [motion]                          # the motion model of every track
//! kind = "deepsort"                 # "deepsort" | "deepsort-nsa" | "xysr" | "ocsort" | "bytetrack" | "botsort"
//!                                   # | "deepocsort"
//! cmc = "none"                      # "file": camera-motion compensation from GMC-<VIDEO>.txt
//!
//! [appearance]                      # the appearance state of every track
//! kind = "nearest"                  # "none" | "nearest" (nn_budget) | "ema" (alpha) | "ema-above" | "ema-trust"
//! nn_budget = 100
//!
//! [[stages]]                        # association stages, run in this order
//! kind = "cascade"                  # "cascade" | "appearance" | "overlap" | "memory" | "sort-iou"
//!                                   # | "sort-iou-reid" | "ocr" | "byte" | "byte-reid"
//! ...                               # the stage's own parameters (see StageConfig)
//!
//! [lifecycle]                       # birth, confirmation, deletion
//! kind = "deepsort"                 # "deepsort" (n_init) | "sort" (min_hits) | "bytetrack"
//! max_age = 30
//! n_init = 3
//!
//! [output]                          # which tracks are written, and how
//! tracks = "confirmed"              # or a [output.tracks.activated] table (ByteTrack)
//! max_time_since_update = 1
//! box = "kalman"                    # "kalman" | "last-observation"
//! order = "tracks"                  # "tracks" | "reversed"
//! format = "%.2f"
//!
//! [postprocess]                     # applied to a sequence's rows before writing/evaluating
//! interpolate_max_gap = 0           # dti gap filling: gaps of at most this many frames; 0 = off
//! interpolate_min_track_len = 0     # only in tracks with at least this many rows
//! smoothing = "none"                # "gsi": StrongSORT's Gaussian-smoothed interpolation
//! gsi_interval = 20                 # GSI's interval (gaps of at most 18 frames filled)
//! gsi_tau = 10.0                    # GSI's tau (RBF length scale)
//! ```
//!
//! # Parameter paths
//!
//! Every parameter has a dotted path (used by [`set_parameter`] and [`parameter`], for
//! `--set` and tuning):
//! `section.key` for the tables (`detections.min_confidence`, `motion.kind`,
//! `appearance.nn_budget`, `lifecycle.max_age`, `output.max_time_since_update`), and
//! `stages.<stage>.key` for a stage, where `<stage>` is the stage's `kind` when exactly one
//! stage has that kind (`stages.cascade.max_cosine_distance`, `stages.overlap.max_distance`,
//! `stages.memory.max_age`) or its 0-based position (`stages.1.max_distance`).
//!
//! Adding a part: add a variant to the matching enum here ([`MotionConfig`],
//! [`AppearanceConfig`], [`StageConfig`], [`LifecycleConfig`], or a value of an
//! [`OutputConfig`] field, in `schema.rs`), each numeric field naming its unit
//! (`units.rs`, which owns the ranges);
//! implement it in its own file of the tracker's modules, which builds its part from the
//! config (`MotionModel::new`, `stages::build`, `Lifecycle::new`). This module imports none
//! of the parts.
//!
//! The schema's types are in `schema.rs` (the stages' in `stage.rs`), the units of numeric values and their ranges
//! in `units.rs`, the rules on how parts fit together in `validate.rs`, dotted-path editing in `paths.rs`, reading (text, files, the
//! built-in configs) and its errors in `load.rs`.

mod load;
mod paths;
mod ranges;
mod rules;
mod schema;
mod stage;
#[cfg(test)]
mod tests;
mod units;
mod validate;

pub use load::{BUILT_IN, ConfigError, KeyRange, VariantConfig, built_in_names, documented_ranges};
pub use paths::{parameter, set_parameter, unit_at};
pub use rules::{PathError, Rule};
pub use schema::{
    AppearanceConfig, CameraMotionSource, DetectionConfig, DetectionOrder, LifecycleConfig, MotionConfig, OutputBox,
    OutputConfig, OutputFormat, OutputOrder, OutputTracks, PostprocessConfig, Smoothing, TrackerConfig,
};
pub use stage::{ByteTracks, OptionalGate, OverlapMetric, ScoreBand, SolverKind, StageConfig};
pub use units::{Range, Unit};

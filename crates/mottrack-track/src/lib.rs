//! The tracker, as data: one tracker (`tracker.rs`) assembled from parts that its
//! [`config::TrackerConfig`] (a `configs/*.toml` file) chooses. [`track_sequence`] and
//! [`track_frames`] run it over a sequence; [`postprocess`] turns the rows into the result
//! file text; [`variants`] chooses built-in configs by name and applies `--set` changes.
//!
//! # The frame loop (`Tracker::step`)
//!
//! 1. `preprocess.rs` selects the frame's detections (confidence, height, NMS order); the
//!    sequence runner (`sequence.rs`) turns them into `Detection`s.
//! 2. Every live track is predicted by its motion model (`motion/`); every stage's
//!    `begin_frame` hook runs (the memory predicts its parked tracks and forgets old ones).
//! 3. The association stages (`stages/`) run in config order on one `Association`
//!    (`matching.rs`: matches, unmatched tracks, unmatched detections, in the exact orders
//!    the references produce); each stage owns its rule and solver (`matching.rs`: gated
//!    min-cost matching with scipy's tie-breaking, the cascade). A solver that fails ends
//!    the frame and the sequence's run with a [`SolverError`].
//! 4. Matched tracks are updated (motion, appearance) and the lifecycle rule
//!    (`lifecycle.rs`) confirms them; unmatched tracks are offered to the stages'
//!    `track_missed` hook, then the lifecycle marks them missed (and may delete them); every
//!    unmatched detection starts a tentative track with the next id.
//! 5. Deleted tracks are offered to the stages (`track_deleted`: the memory parks them),
//!    then dropped; confirmed tracks end the frame in their appearance state
//!    (`appearance.rs`: Deep SORT's gallery takes the pending features).
//! 6. The output rule (`output.rs`) picks the rows written.
//!
//! # Parts
//!
//! Each part is built from its config table by its own module; the config (`config/`)
//! imports none of them.
//!
//! - `[motion]` → `MotionModel` / `Motion` (`motion/`: Deep SORT's xyah Kalman filter,
//!   StrongSORT's NSA variant, SORT's and OC-SORT's xysr filters);
//! - `[appearance]` → `TrackAppearance` (`appearance.rs`: none, Deep SORT's float32
//!   gallery, StrongSORT's float64 EMA); only kept when some stage compares appearance
//!   ([`config::TrackerConfig::needs_features`]);
//! - `[[stages]]` → `Vec<Box<dyn Stage>>` built by `stages::build`;
//! - `[lifecycle]` → `Lifecycle` (`lifecycle.rs`); `[output]` → `output::frame_rows` and
//!   the number format of [`postprocess::format_output`]; `[postprocess]` →
//!   [`postprocess::result_text`].
//!
//! To add a tracker family: add its parts (a motion model file under `motion/`, stage files
//! under `stages/`, lifecycle/output variants) and the config enum variants that select
//! them, then write its `configs/<name>.toml` and list it in [`config::BUILT_IN`].
//!
//! # The peer trackers as configs (peers.md)
//!
//! - SORT (`configs/sort.toml`): `[appearance] kind = "none"`; detections in file order,
//!   unfiltered; motion `xysr` (filterpy's `[x, y, s, r]` filter, tracks with a NaN
//!   prediction dropped); one `sort-iou` stage (one-to-one shortcut, lapjv,
//!   `iou < threshold` rejection); lifecycle `sort` (`hit_streak >= min_hits` or the first
//!   `min_hits` steps confirm for the frame, `time_since_update > max_age` deletes); output
//!   of tracks updated in the frame, in reversed track order.
//! - OC-SORT (`configs/ocsort.toml`): SORT's parts with `score_above = 0.6`, empty frames
//!   skipped, the `ocsort` motion model (ORU re-update and the observation record), a
//!   `sort-iou` stage with `inertia` (VDC), the `ocr` stage on last observations, and
//!   `box = "last-observation"`.
//! - ByteTrack (`configs/bytetrack.toml`): detections with `score > 0.1` in file order,
//!   empty frames skipped; motion `bytetrack` (Deep SORT's xyah filter measuring the corner
//!   round trip); three `byte` stages (high-score detections against activated tracked and
//!   lost tracks with the fused score, low-score ones against the remaining tracked ones,
//!   the high-score leftovers against unconfirmed tracks); lifecycle `bytetrack` (births
//!   with `score >= 0.7`, tracked/lost/removed states on `ByteState` in `track.rs`, the
//!   reference's list order and duplicate removal in `byte_lists.rs`, only activated and
//!   lost tracks predicted); output of activated tracked tracks through the box-size filter.
//! - BoT-SORT (`configs/botsort.toml`, `botsort-reid.toml`): ByteTrack's parts on the `botsort`
//!   motion model (the xywh filter, `motion/xywh.rs`) with `cmc = "file"` (`camera.rs`: every
//!   track warped after the prediction), the output of every tracked track
//!   (`[output.tracks.tracked]`); with ReID, `byte-reid` stages and the `ema-above` appearance.
//! - Deep OC-SORT (`configs/deepocsort.toml`): OC-SORT's parts on the `deepocsort` motion
//!   model (the new xywh filter with ORU, `motion/deepocsort.rs`, warped before the
//!   prediction), the `ema-trust` appearance, a `sort-iou-reid` first round (VDC plus the
//!   adaptively weighted embedding similarity) and the `[output.tracks.confirmed-filtered]`
//!   box filter.
//!
//! Stage-local state (the memory's entries, an observation history) lives in the stage;
//! per-track state that several parts read (hits, `time_since_update`, the motion state)
//! lives in the track (`track.rs`).

mod appearance;
mod byte_lists;
pub mod camera;
pub mod config;
mod corners;
mod detection;
mod lifecycle;
mod matching;
mod motion;
mod output;
pub mod postprocess;
mod preprocess;
mod pyset;
mod sequence;
mod stages;
mod track;
mod tracker;
pub mod variants;

pub use appearance::Gallery;
pub use matching::SolverError;
pub use motion::deepsort::KalmanState;
pub use preprocess::passes;
pub use sequence::{
    OnlineTracker, SequenceOutput, TrackError, track_frames, track_frames_with_camera, track_sequence,
    track_sequence_with_camera,
};
pub use stages::TrackerStats;

//! The tracker, as data: one [`tracker::Tracker`] assembled from parts that its
//! [`config::TrackerConfig`] (a `configs/*.toml` file) chooses.
//!
//! # The frame loop ([`tracker::Tracker::step`])
//!
//! 1. [`preprocess`] selects the frame's detections (confidence, height, NMS order); the
//!    [`sequence`] runner turns them into [`detection::Detection`]s.
//! 2. Every live track is predicted by its motion model ([`motion`]); every stage's
//!    `begin_frame` hook runs (the memory predicts its parked tracks and forgets old ones).
//! 3. The association stages ([`stages`]) run in config order on one
//!    [`stages::Association`] (matches, unmatched tracks, unmatched detections, in the
//!    exact orders the references produce); each stage owns its rule and solver
//!    ([`matching`]: gated min-cost matching with scipy's tie-breaking, the cascade).
//! 4. Matched tracks are updated (motion, appearance) and the [`lifecycle`] rule confirms
//!    them; unmatched tracks are offered to the stages' `track_missed` hook, then the
//!    lifecycle marks them missed (and may delete them); every unmatched detection starts a
//!    tentative track with the next id.
//! 5. Deleted tracks are offered to the stages (`track_deleted`: the memory parks them),
//!    then dropped; confirmed tracks end the frame in their appearance state
//!    ([`appearance`]: Deep SORT's gallery takes the pending features).
//! 6. The [`output`] rule picks the rows written.
//!
//! # Parts
//!
//! - `[motion]` → [`motion::MotionModel`] / [`motion::Motion`] (Deep SORT's xyah Kalman
//!   filter, StrongSORT's NSA variant);
//! - `[appearance]` → [`appearance::TrackAppearance`] (none, Deep SORT's float32 gallery,
//!   StrongSORT's float64 EMA); only kept when some stage compares appearance
//!   ([`config::TrackerConfig::needs_features`]);
//! - `[[stages]]` → `Vec<Box<dyn stages::Stage>>` built by [`stages::build`];
//! - `[lifecycle]` → [`lifecycle::Lifecycle`]; `[output]` → [`output::frame_rows`] and the
//!   number format of [`sequence::format_rows`].
//!
//! To add a tracker family: add its parts (a motion model file under `motion/`, stage files
//! under `stages/`, lifecycle/output variants) and the config enum variants that select
//! them, then write its `configs/<name>.toml` and list it in [`config::BUILT_IN`].
//!
//! # How the peer trackers map onto the parts (peers.md)
//!
//! - SORT: `[appearance] kind = "none"`; motion `xysr` (filterpy's `[x, y, s, r]` filter);
//!   one IoU stage (`solver = "lapjv"`, SORT's one-match shortcut and `>= iou_threshold`
//!   rejection as the stage's rule); a lifecycle with `hit_streak`/`min_hits` and
//!   `time_since_update > max_age` deletion; an output rule with the "first `min_hits`
//!   update calls output every matched track" condition and reversed track order.
//! - OC-SORT: SORT's parts with the `ocsort` motion model (ORU re-update), a first stage
//!   whose cost adds the velocity-direction term, the OCR stage on last observations, a
//!   `score > det_thresh` detection rule, and `box = last observation`, `round(., 1)` output.
//! - ByteTrack: a detection split into high (`> track_thresh`) and low bands, each stage
//!   choosing its band; fused `1 - IoU * score` costs with +1-pixel IoU; `lapjv` with
//!   `cost_limit`; a lifecycle with Tracked/Lost states, `max_time_lost`, a birth threshold
//!   and "activate at once in the first frame"; duplicate removal as an end-of-frame hook.
//!
//! Stage-local state (the memory's entries, an observation history) lives in the stage;
//! per-track state that several parts read (hits, `time_since_update`, the motion state)
//! lives in [`track::Track`].

pub mod appearance;
pub mod config;
pub mod detection;
pub mod lifecycle;
pub mod matching;
pub mod motion;
pub mod output;
pub mod peers;
pub mod preprocess;
pub mod pyset;
pub mod sequence;
pub mod stages;
#[allow(clippy::module_inception)] // track::track::Track, one concept per file
pub mod track;
pub mod tracker;
pub mod variant;

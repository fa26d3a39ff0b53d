//! The Deep SORT tracker and its variants: Kalman motion model, appearance galleries,
//! scipy-exact association stages, track lifecycle and the occlusion memory, configured
//! by a [`config::TrackerConfig`].

pub mod appearance;
pub mod config;
pub mod kalman;
pub mod matching;
pub mod memory;
pub mod motion;
pub mod peers;
pub mod preprocess;
pub mod pyset;
pub mod sequence;
pub mod stages;
#[allow(clippy::module_inception)] // track::track::Track, one concept per file
pub mod track;
pub mod tracker;
pub mod variant;

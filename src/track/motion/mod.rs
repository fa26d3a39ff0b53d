//! Motion models of the trackers.

pub mod ocsort;
pub mod xysr;

//! Detection gaps: for every evaluated pedestrian, the runs of frames between its first and
//! last detection in which the detector did not find it. Their lengths decide which tracker
//! can keep the identity: Deep SORT's cascade reaches tracks missed up to 29 frames
//! (max_age 30), the occlusion memory up to 59 (memory_max_age 60), nothing beyond.

use super::detector::Detection;
use super::ground_truth::GtRow;
use std::collections::{BTreeMap, BTreeSet};

/// Gaps shorter than this are detector flicker rather than an occlusion.
pub const FLICKER_BELOW: u32 = 5;
/// Gaps of at least this many frames are beyond the baseline (max_age 30: a track missed
/// for 30 frames is no longer in the matching cascade).
pub const BASELINE_LIMIT: u32 = 30;
/// Gaps of at least this many frames are beyond the occlusion memory (memory_max_age 60).
pub const MEMORY_LIMIT: u32 = 60;

/// One run of missed frames of one identity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gap {
    pub id: u32,
    /// The first missed frame.
    pub first: u32,
    /// Number of missed frames.
    pub length: u32,
}

/// Gap counts by length class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GapCounts {
    /// 1 to 4 frames (flicker).
    pub flicker: usize,
    /// 5 to 29 frames: the baseline can keep the identity.
    pub short: usize,
    /// 30 to 59 frames: only the occlusion memory can.
    pub medium: usize,
    /// 60 frames and more: neither.
    pub long: usize,
}

impl GapCounts {
    /// Counts `gaps` by length class.
    pub fn of(gaps: &[Gap]) -> Self {
        let mut counts = Self::default();
        for gap in gaps {
            match gap.length {
                length if length < FLICKER_BELOW => counts.flicker += 1,
                length if length < BASELINE_LIMIT => counts.short += 1,
                length if length < MEMORY_LIMIT => counts.medium += 1,
                _ => counts.long += 1,
            }
        }
        counts
    }
}

/// The gaps of every evaluated pedestrian (gt conf 1, class 1), by id then frame.
pub fn detection_gaps(gt: &[GtRow], detections: &[Detection]) -> Vec<Gap> {
    let evaluated: BTreeSet<u32> = gt.iter().filter(|r| r.considered && r.class == 1).map(|r| r.id).collect();
    let mut detected: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for detection in detections.iter().filter(|d| !d.doubled) {
        if let Some(id) = detection.source.filter(|id| evaluated.contains(id)) {
            detected.entry(id).or_default().insert(detection.frame);
        }
    }
    let mut gaps = Vec::new();
    for (id, frames) in detected {
        let frames: Vec<u32> = frames.into_iter().collect();
        for pair in frames.windows(2) {
            if pair[1] > pair[0] + 1 {
                gaps.push(Gap { id, first: pair[0] + 1, length: pair[1] - pair[0] - 1 });
            }
        }
    }
    gaps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_are_classified_at_the_tracker_limits() {
        let gap = |length| Gap { id: 1, first: 1, length };
        let counts = GapCounts::of(&[gap(1), gap(4), gap(5), gap(29), gap(30), gap(59), gap(60), gap(200)]);
        assert_eq!(counts, GapCounts { flicker: 2, short: 2, medium: 2, long: 2 });
    }
}

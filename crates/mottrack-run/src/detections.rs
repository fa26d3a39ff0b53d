//! A job's detections as the plan checked them: a `.npy` index (read frame by frame by each
//! job) or a `det/det.txt` held in memory.

use mottrack_data::io::detections::{DetectionFile, DetectionIndex, Layout};

/// A job's detections, as the plan checked them.
#[derive(Debug)]
pub enum Detections {
    /// A Deep SORT `.npy`: checked whole, then read frame by frame by each job, so a job holds
    /// one frame's detections at a time (or the checked boxes of a small file are kept instead).
    Npy(DetectionIndex),
    /// A sequence's `det/det.txt` (text, no features), held in memory.
    Text(DetectionFile),
}

impl Detections {
    pub fn len(&self) -> usize {
        match self {
            Self::Npy(index) => index.len(),
            Self::Text(file) => file.len(),
        }
    }

    /// True without detections.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The frames of the sequence.
    pub fn length(&self) -> u32 {
        match self {
            Self::Npy(index) => index.length,
            Self::Text(file) => file.frames.len() as u32,
        }
    }

    pub fn layout(&self) -> Layout {
        match self {
            Self::Npy(index) => index.layout,
            Self::Text(file) => file.layout,
        }
    }

    /// The highest detection confidence (`None` without detections).
    pub fn max_confidence(&self) -> Option<f64> {
        match self {
            Self::Npy(index) => index.max_confidence,
            Self::Text(file) => file.max_confidence(),
        }
    }
}

//! A detection as the tracker sees it: its box (also in measurement space), confidence and
//! appearance feature (absent when the config uses no appearance).

use mottrack_core::geometry::{Tlwh, Xyah};

/// One detection of a frame, after the confidence filter and NMS.
#[derive(Debug, Clone, Copy)]
pub struct Detection<'a> {
    pub tlwh: Tlwh,
    /// The box in measurement space `(cx, cy, a, h)`.
    pub xyah: Xyah,
    /// The detector confidence.
    pub confidence: f64,
    /// The L2-normalised float32 feature (Deep SORT's appearance); empty when not loaded.
    pub feature: &'a [f32],
    /// The L2-normalised float64 feature (StrongSORT's appearance); empty when not loaded.
    pub feature64: &'a [f64],
}

#[cfg(test)]
impl<'a> Detection<'a> {
    /// A detection from its box and normalised float32 feature (confidence 1).
    pub fn new(tlwh: Tlwh, feature: &'a [f32]) -> Self {
        Self { tlwh, xyah: tlwh.to_xyah(), confidence: 1.0, feature, feature64: &[] }
    }

    /// A detection without an appearance feature.
    pub fn without_feature(tlwh: Tlwh, confidence: f64) -> Self {
        Self { tlwh, xyah: tlwh.to_xyah(), confidence, feature: &[], feature64: &[] }
    }
}

//! Deep SORT detection files `<detections>/<SEQ>.npy`: a 2-D C-order float64 (or float32)
//! matrix, one row per detection, in one of two layouts told apart by the column count:
//!
//! - [`Layout::Mot16Poi`], N x (10 + D): `frame, -1, x, y, w, h, conf, -1, -1, -1, f_0..f_D`
//!   (the MOT16_POI files and `generate_detections.py` output);
//! - [`Layout::Mot17`], N x (7 + D): `frame, -1, x, y, w, h, conf, f_0..f_D` (the MOT17
//!   FRCNN/SDP files).
//!
//! [`DetectionIndex::check`] validates every value of a file in one pass over 64 KiB blocks
//! and keeps only where each frame's rows are (no box, no feature): a checked file costs
//! memory for its frames, not its detections (or, by [`DetectionIndex::check_holding`], also
//! keeps the checked rows of a small file, only their leading columns when no feature is
//! wanted, so that the file is read once). In a process that enabled maps
//! ([`crate::io::map`]) a file is instead checked and streamed in place from a map of it,
//! with no read. A job then reads one frame at a time through a
//! [`DetectionStream`], which decodes the frame's rows with the same row decoder that
//! checked them (file order kept, L2-normalised float32 features); a [`DetectionFile`] holds
//! every frame in memory for callers that track the same file many times (`mottrack tune`),
//! and is also what a featureless reader yields (a sequence's `det/det.txt`). Both hand the
//! tracker [`Frame`]s through [`FrameSource`].
//!
//! This module owns the detection row types ([`DetectionRow`], [`Frame`], [`Features`],
//! [`Layout`]); its children decode rows (`decoder`), check a file (`index`), stream it
//! (`stream`) and hold it whole (`file`).

mod decoder;
mod file;
mod index;
mod stream;

pub use file::DetectionFile;
pub use index::{DetectionIndex, Stamp};
pub use stream::{DetectionStream, ReadAt};

use mottrack_core::error::InputError;
use mottrack_core::geometry::Tlwh;
use std::path::Path;

/// Box coordinates beyond this many pixels are rejected as corrupt (they would overflow
/// the overlap and Kalman arithmetic).
pub const MAX_COORDINATE: f64 = 1e7;
/// The column layout of a detection matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// 10 MOT columns, then the feature.
    Mot16Poi,
    /// 7 MOT columns, then the feature.
    Mot17,
    /// A sequence's own `det/det.txt` (`frame,-1,x,y,w,h,conf,...`): no features.
    DetTxt,
}

impl Layout {
    /// Number of MOT columns before the feature.
    pub(crate) fn leading_columns(self) -> usize {
        match self {
            Self::Mot16Poi => 10,
            Self::Mot17 | Self::DetTxt => 7,
        }
    }

    /// A human description for logs.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Mot16Poi => "MOT16_POI layout (10 MOT columns + features)",
            Self::Mot17 => "MOT17 layout (7 MOT columns + features)",
            Self::DetTxt => "det/det.txt (no appearance features)",
        }
    }
}

/// One detection of a frame, as read (before confidence filtering and NMS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionRow {
    /// The box in pixels.
    pub tlwh: Tlwh,
    pub confidence: f64,
    /// Position of this detection in its frame's rows in file order: its feature is
    /// [`Frame::feature`] of it.
    pub feature_index: usize,
}

/// What a reader decodes of each detection's appearance feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Features {
    /// Boxes and scores only: the feature columns are neither validated nor decoded.
    None,
    /// L2-normalised float32 features (Deep SORT's appearance).
    Float32,
    /// Features normalised in float64 (the EMA appearances: StrongSORT, BoT-SORT, Deep
    /// OC-SORT), without the float32 ones. It validates what [`Features::Float32`] does.
    Float64,
}

/// One frame's detections (file order) and their features, as a [`FrameSource`] lends them.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// The detections, in file order.
    pub rows: &'a [DetectionRow],
    features: &'a [f32],
    features64: &'a [f64],
    dimension: usize,
}

impl<'a> Frame<'a> {
    /// A frame of `rows` whose features are `features` (`dimension` values per row, in row
    /// order; empty without features) and `features64` (empty unless read as float64).
    pub fn new(rows: &'a [DetectionRow], features: &'a [f32], features64: &'a [f64], dimension: usize) -> Self {
        Self { rows, features, features64, dimension }
    }

    /// The normalised float32 feature of `row` (empty unless read with [`Features::Float32`]).
    pub fn feature(&self, row: &DetectionRow) -> &'a [f32] {
        let range = row.feature_index * self.dimension..(row.feature_index + 1) * self.dimension;
        self.features.get(range).unwrap_or(&[])
    }

    /// The float64-normalised feature of `row` (empty unless read with [`Features::Float64`]).
    pub fn feature64(&self, row: &DetectionRow) -> &'a [f64] {
        let range = row.feature_index * self.dimension..(row.feature_index + 1) * self.dimension;
        self.features64.get(range).unwrap_or(&[])
    }
}

/// Where a tracker gets its detections, one frame at a time, in frame order.
pub trait FrameSource {
    /// The file the detections come from (for error messages).
    fn path(&self) -> &Path;
    /// The number of frames, `1..=length`.
    fn length(&self) -> u32;
    /// Frame `frame` (1-based). A streamed file that changed since it was checked fails here.
    fn frame(&mut self, frame: u32) -> Result<Frame<'_>, InputError>;

    /// Called after the last frame: a streamed file that changed while it was read (rewritten
    /// in place, so that its rows may mix two versions) fails here.
    fn finish(&mut self) -> Result<(), InputError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests;

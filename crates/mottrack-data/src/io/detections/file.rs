//! A detection file held whole in memory, frame by frame: for callers that track the same
//! detections many times (`mottrack tune`, the benchmarks), and for a sequence's own
//! `det/det.txt` (no features). It is read through a [`DetectionStream`] after the check, so
//! its rows and features are exactly what a streamed run sees.

use super::index::DetectionIndex;
use super::stream::{DetectionStream, ReadAt};
use super::{DetectionRow, Features, Frame, FrameSource, Layout};
use mottrack_core::error::InputError;
use std::path::{Path, PathBuf};

/// Every frame of a detection file.
#[derive(Debug, Clone)]
pub struct DetectionFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The column layout found.
    pub layout: Layout,
    /// Feature values kept per detection (0 without features).
    pub dimension: usize,
    /// `frames[f - 1]` holds frame f's detections in file order, for f in 1..=length.
    pub frames: Vec<Vec<DetectionRow>>,
    /// `starts[f - 1]`: the number of detections before frame f (`starts[length]` = all).
    starts: Vec<usize>,
    features: Vec<f32>,
    features64: Vec<f64>,
}

impl DetectionFile {
    /// Number of detections in the file.
    pub fn len(&self) -> usize {
        self.starts.last().copied().unwrap_or(0)
    }

    /// True when the file has no detection.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the detections carry appearance features.
    pub fn has_features(&self) -> bool {
        self.dimension > 0
    }

    /// The highest detection confidence (`None` without detections).
    pub fn max_confidence(&self) -> Option<f64> {
        self.frames.iter().flatten().map(|d| d.confidence).reduce(f64::max)
    }

    /// A detection file without appearance features (`dimension` 0, [`Layout::DetTxt`]):
    /// what a reader of a featureless format (a sequence's `det/det.txt`) yields. Each row's
    /// [`DetectionRow::feature_index`] becomes its position in its frame.
    pub(crate) fn without_features(path: &Path, mut frames: Vec<Vec<DetectionRow>>) -> Self {
        for rows in &mut frames {
            for (position, row) in rows.iter_mut().enumerate() {
                row.feature_index = position;
            }
        }
        Self::assemble(path, Layout::DetTxt, 0, frames, Vec::new(), Vec::new())
    }

    /// Reads and validates `path` for a sequence of `length` frames with features of
    /// `dimension` values, keeping the normalised float32 features.
    pub fn read(path: &Path, length: u32, dimension: usize) -> Result<Self, InputError> {
        Self::read_as(path, length, dimension, Features::Float32)
    }

    /// [`DetectionFile::read`], keeping every feature as float64 instead (normalised in
    /// float64), for trackers whose appearance is float64 (StrongSORT).
    pub fn read_with_float64(path: &Path, length: u32, dimension: usize) -> Result<Self, InputError> {
        Self::read_as(path, length, dimension, Features::Float64)
    }

    /// Reads and validates `path`, decoding what `features` says.
    pub fn read_as(path: &Path, length: u32, dimension: usize, features: Features) -> Result<Self, InputError> {
        let index = DetectionIndex::check(path, length, dimension, features, |_| {})?;
        if let Some(stream) = index.held_stream(features) {
            return Self::collect(&index, stream);
        }
        let file = index.open()?;
        Self::load(&index, &file)
    }

    /// Validates a row-major `rows x columns` float64 matrix as [`DetectionFile::read`] does.
    #[cfg(test)]
    pub(crate) fn from_matrix(
        path: &Path,
        rows: usize,
        columns: usize,
        values: &[f64],
        length: u32,
        dimension: usize,
    ) -> Result<Self, InputError> {
        use crate::io::npy::{Element, NpyHeader};
        if values.len() != rows * columns {
            return Err(InputError::file(path, format!("expected {} values, found {}", rows * columns, values.len())));
        }
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let header = NpyHeader { rows, columns, element: Element::F8, data_offset: 0 };
        let index =
            DetectionIndex::check_stream(path, &header, &mut &bytes[..], length, dimension, Features::Float32, |_| {})?;
        Self::load(&index, &bytes[..])
    }

    /// Every frame of `index`, read from `source`.
    fn load<R: ReadAt + ?Sized>(index: &DetectionIndex, source: &R) -> Result<Self, InputError> {
        Self::collect(index, DetectionStream::new(index, source, index.decoder.features()))
    }

    /// Every frame of `index`, from `stream`.
    fn collect<R: ReadAt + ?Sized>(
        index: &DetectionIndex,
        mut stream: DetectionStream<'_, R>,
    ) -> Result<Self, InputError> {
        let features = index.decoder.features();
        let dimension = index.decoder.kept_dimension(features);
        let mut frames = Vec::with_capacity(index.length as usize);
        let (mut features, mut features64) = (Vec::new(), Vec::new());
        for frame in 1..=index.length {
            let read = stream.frame(frame)?;
            frames.push(read.rows.to_vec());
            for row in read.rows {
                features.extend_from_slice(read.feature(row));
                features64.extend_from_slice(read.feature64(row));
            }
        }
        // A file changed while it was read is refused, as a streamed run refuses it.
        stream.finish()?;
        Ok(Self::assemble(&index.path, index.layout, dimension, frames, features, features64))
    }

    fn assemble(
        path: &Path,
        layout: Layout,
        dimension: usize,
        frames: Vec<Vec<DetectionRow>>,
        features: Vec<f32>,
        features64: Vec<f64>,
    ) -> Self {
        let mut starts = Vec::with_capacity(frames.len() + 1);
        let mut total = 0;
        starts.push(0);
        for rows in &frames {
            total += rows.len();
            starts.push(total);
        }
        Self { path: path.to_path_buf(), layout, dimension, frames, starts, features, features64 }
    }

    /// Frame `frame` (1-based; an empty frame outside `1..=length`).
    pub fn frame(&self, frame: u32) -> Frame<'_> {
        let Some(f) = frame.checked_sub(1).map(|f| f as usize).filter(|&f| f < self.frames.len()) else {
            return Frame::new(&[], &[], &[], self.dimension);
        };
        let (from, to) = (self.starts[f] * self.dimension, self.starts[f + 1] * self.dimension);
        let features = if self.features.is_empty() { &[][..] } else { &self.features[from..to] };
        let features64 = if self.features64.is_empty() { &[][..] } else { &self.features64[from..to] };
        Frame::new(&self.frames[f], features, features64, self.dimension)
    }
}

impl FrameSource for &DetectionFile {
    fn path(&self) -> &Path {
        &self.path
    }

    fn length(&self) -> u32 {
        self.frames.len() as u32
    }

    fn frame(&mut self, frame: u32) -> Result<Frame<'_>, InputError> {
        Ok(DetectionFile::frame(self, frame))
    }
}

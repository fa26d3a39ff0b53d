//! Deep SORT detection files `<detections>/<SEQ>.npy`: a 2-D C-order float64 (or float32)
//! matrix, one row per detection, in one of two layouts told apart by the column count:
//!
//! - [`Layout::Mot16Poi`], N x (10 + D): `frame, -1, x, y, w, h, conf, -1, -1, -1, f_0..f_D`
//!   (the MOT16_POI files and `generate_detections.py` output);
//! - [`Layout::Mot17`], N x (7 + D): `frame, -1, x, y, w, h, conf, f_0..f_D` (the MOT17
//!   FRCNN/SDP files).
//!
//! The reader validates every value and hands the tracker one list of detections per frame
//! (file order kept) and L2-normalised float32 features.

use crate::error::InputError;
use crate::geometry::Tlwh;
use crate::numeric::{normalize, normalize64};
use std::path::{Path, PathBuf};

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
    pub fn leading_columns(self) -> usize {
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
    /// The detector confidence.
    pub confidence: f64,
    /// Index of this detection's feature in [`DetectionFile::feature`].
    pub feature_index: usize,
}

/// A validated detection file, grouped by frame.
#[derive(Debug, Clone)]
pub struct DetectionFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The column layout found.
    pub layout: Layout,
    /// Feature dimension D.
    pub dimension: usize,
    /// `frames[f - 1]` holds frame f's detections in file order, for f in 1..=length.
    pub frames: Vec<Vec<DetectionRow>>,
    features: Vec<f32>,
    count: usize,
    /// The float64 features, L2-normalised in float64 (StrongSORT's appearance); empty
    /// unless read with [`DetectionFile::read_with_float64`].
    features64: Vec<f64>,
}

impl DetectionFile {
    /// Number of detections in the file.
    pub fn len(&self) -> usize {
        self.count
    }

    /// A detection file without appearance features (`dimension` 0, [`Layout::DetTxt`]):
    /// what the det.txt reader ([`crate::mot::det_txt`]) yields.
    pub fn without_features(path: &Path, frames: Vec<Vec<DetectionRow>>) -> Self {
        let count = frames.iter().map(Vec::len).sum();
        Self {
            path: path.to_path_buf(),
            layout: Layout::DetTxt,
            dimension: 0,
            frames,
            features: Vec::new(),
            count,
            features64: Vec::new(),
        }
    }

    /// Whether the detections carry appearance features.
    pub fn has_features(&self) -> bool {
        self.dimension > 0
    }

    /// The highest detection confidence (`None` without detections).
    pub fn max_confidence(&self) -> Option<f64> {
        self.frames.iter().flatten().map(|d| d.confidence).reduce(f64::max)
    }

    /// True when the file has no detection.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The normalised feature of a detection.
    pub fn feature(&self, index: usize) -> &[f32] {
        &self.features[index * self.dimension..(index + 1) * self.dimension]
    }

    /// The float64-normalised feature of a detection; empty unless the file was read with
    /// [`DetectionFile::read_with_float64`].
    pub fn feature64(&self, index: usize) -> &[f64] {
        self.features64.get(index * self.dimension..(index + 1) * self.dimension).unwrap_or(&[])
    }

    /// Reads and validates `path` for a sequence of `length` frames with features of
    /// `dimension` values.
    pub fn read(path: &Path, length: u32, dimension: usize) -> Result<Self, InputError> {
        Self::read_features(path, length, dimension, false)
    }

    /// [`DetectionFile::read`], also keeping every feature as float64 (normalised in
    /// float64), for trackers whose appearance is float64 (StrongSORT).
    pub fn read_with_float64(path: &Path, length: u32, dimension: usize) -> Result<Self, InputError> {
        Self::read_features(path, length, dimension, true)
    }

    /// [`DetectionFile::read`] without the features (still `dimension` columns, neither
    /// validated nor kept; [`DetectionFile::feature`] is empty): for trackers that use boxes
    /// and scores only.
    pub fn read_boxes(path: &Path, length: u32, dimension: usize) -> Result<Self, InputError> {
        Self::read_features(path, length, dimension, None)
    }

    fn read_features(
        path: &Path,
        length: u32,
        dimension: usize,
        float64: impl Into<Option<bool>>,
    ) -> Result<Self, InputError> {
        let file = std::fs::File::open(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                InputError::file(path, "detection file not found (expected <detections>/<SEQ>.npy)")
            } else {
                InputError::file(path, format!("cannot read detection file: {e}"))
            }
        })?;
        // Rows are decoded as they stream in: no copy of the whole file in memory.
        let file_length = file.metadata().map(|m| m.len()).unwrap_or(u64::MAX);
        let mut matrix = NpyRows::open(path, std::io::BufReader::with_capacity(1 << 16, file))?;
        // A corrupt header must not make us reserve memory the file cannot fill.
        let needed = (matrix.rows as u64).saturating_mul(matrix.buffer.len() as u64);
        if needed > file_length {
            return Err(InputError::file(
                path,
                format!(
                    "truncated data: the header announces {} rows of {} values, more than the file's {file_length} bytes hold",
                    matrix.rows, matrix.columns
                ),
            ));
        }
        let (rows, columns) = (matrix.rows, matrix.columns);
        let fill = |index, row: &mut [f64]| matrix.next_row(path, index, row);
        Self::from_rows(path, rows, columns, fill, length, dimension, float64.into())
    }

    /// Validates a row-major `rows x columns` matrix (see [`DetectionFile::read`]).
    pub fn from_matrix(
        path: &Path,
        rows: usize,
        columns: usize,
        values: &[f64],
        length: u32,
        dimension: usize,
    ) -> Result<Self, InputError> {
        if values.len() != rows * columns {
            return Err(InputError::file(path, format!("expected {} values, found {}", rows * columns, values.len())));
        }
        let row_values = |index: usize, row: &mut [f64]| {
            row.copy_from_slice(&values[index * columns..(index + 1) * columns]);
            Ok(())
        };
        Self::from_rows(path, rows, columns, row_values, length, dimension, Some(false))
    }

    /// Validates `rows` rows of `columns` values, each fetched by `fill(row index, buffer)`.
    fn from_rows(
        path: &Path,
        rows: usize,
        columns: usize,
        mut fill: impl FnMut(usize, &mut [f64]) -> Result<(), InputError>,
        length: u32,
        dimension: usize,
        features: Option<bool>,
    ) -> Result<Self, InputError> {
        // None: no features kept; Some(float64): float32 features, and float64 ones too.
        let float64 = features == Some(true);
        let layout = if columns == 10 + dimension {
            Layout::Mot16Poi
        } else if columns == 7 + dimension {
            Layout::Mot17
        } else {
            let found = match (columns.checked_sub(10), columns.checked_sub(7)) {
                (Some(poi), Some(mot17)) if poi > 0 => format!(
                    "the features are {poi}-dimensional in the 10-column MOT16_POI layout or {mot17}-dimensional \
                     in the 7-column MOT17 layout: pass --feature-dim {poi} (or {mot17})"
                ),
                (_, Some(mot17)) if mot17 > 0 => {
                    format!(
                        "the features are {mot17}-dimensional in the 7-column MOT17 layout: pass --feature-dim {mot17}"
                    )
                }
                _ => "too few columns for any feature".to_string(),
            };
            return Err(InputError::file(
                path,
                format!(
                    "expected {} (10 + {dimension}) or {} (7 + {dimension}) columns, found {columns} \
                     with --feature-dim {dimension}: {found}",
                    10 + dimension,
                    7 + dimension
                ),
            ));
        };
        if rows == 0 {
            return Err(InputError::file(path, "the detection file holds no detections"));
        }
        let lead = layout.leading_columns();
        let mut frames = vec![Vec::new(); length as usize];
        let kept = if features.is_some() { dimension } else { 0 };
        let keep_features = features.is_some();
        let mut features = Vec::with_capacity(rows.saturating_mul(kept).min(1 << 26));
        let mut features64 = Vec::with_capacity(if float64 { rows.saturating_mul(dimension).min(1 << 26) } else { 0 });
        let mut raw = vec![0.0_f32; dimension];
        let mut row = vec![0.0_f64; columns];
        for index in 0..rows {
            fill(index, &mut row)?;
            let row = &row[..];
            let row_number = index + 1;
            if let Some(column) = row.iter().position(|v| !v.is_finite()) {
                return Err(InputError::row(
                    path,
                    row_number,
                    format!("non-finite value {} in column {}", row[column], column + 1),
                ));
            }
            let frame = row[0];
            if frame.fract() != 0.0 || frame < 1.0 || frame > f64::from(length) {
                return Err(InputError::row(
                    path,
                    row_number,
                    format!("frame {frame} is outside the sequence's frames 1..={length}"),
                ));
            }
            let tlwh = Tlwh::new(row[2], row[3], row[4], row[5]);
            if !(tlwh.w > 0.0 && tlwh.h > 0.0 && (tlwh.w * tlwh.h).is_normal()) {
                return Err(InputError::row(
                    path,
                    row_number,
                    format!("box width and height must be positive, found w={} h={}", tlwh.w, tlwh.h),
                ));
            }
            let coordinates = [("x", tlwh.x), ("y", tlwh.y), ("w", tlwh.w), ("h", tlwh.h)];
            if let Some((name, value)) = coordinates.iter().find(|(_, v)| v.abs() > MAX_COORDINATE) {
                return Err(InputError::row(
                    path,
                    row_number,
                    format!("box {name} = {value:e} lies beyond {MAX_COORDINATE:e} pixels"),
                ));
            }
            if !keep_features {
                frames[frame as usize - 1].push(DetectionRow { tlwh, confidence: row[6], feature_index: index });
                continue;
            }
            // Features are float32 values stored as float64: the cast is exact for them.
            for (slot, &v) in raw.iter_mut().zip(&row[lead..]) {
                *slot = v as f32;
            }
            let normalized = normalize(&raw);
            if normalized.iter().any(|v| !v.is_finite()) {
                return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
            }
            features.extend_from_slice(&normalized);
            if float64 {
                features64.extend_from_slice(&normalize64(&row[lead..]));
            }
            frames[frame as usize - 1].push(DetectionRow { tlwh, confidence: row[6], feature_index: index });
        }
        let dimension = kept;
        Ok(Self { path: path.to_path_buf(), layout, dimension, frames, features, count: rows, features64 })
    }
}

/// The element type of a `.npy` matrix.
#[derive(Debug, Clone, Copy)]
enum Element {
    F8,
    F4,
}

/// A `.npy` matrix read row by row from a stream, decoding the little-endian values.
struct NpyRows<R: std::io::Read> {
    rows: usize,
    columns: usize,
    element: Element,
    reader: R,
    buffer: Vec<u8>,
}

impl<R: std::io::Read> NpyRows<R> {
    /// Reads and checks the header (2-D, C order, '<f8' or '<f4').
    fn open(path: &Path, reader: R) -> Result<Self, InputError> {
        let npy =
            npyz::NpyFile::new(reader).map_err(|e| InputError::file(path, format!("not a valid .npy file: {e}")))?;
        if npy.order() == npyz::Order::Fortran {
            return Err(InputError::file(path, "Fortran-order arrays are not supported; save the matrix in C order"));
        }
        let shape = npy.shape().to_vec();
        let [rows, columns] = shape[..] else {
            return Err(InputError::file(path, format!("expected a 2-D matrix, found shape {shape:?}")));
        };
        let (rows, columns) = (rows as usize, columns as usize);
        let descr = match npy.dtype() {
            npyz::DType::Plain(type_str) => type_str.to_string(),
            other => return Err(InputError::file(path, format!("expected dtype <f8 or <f4, found {}", other.descr()))),
        };
        let element = match descr.as_str() {
            "<f8" => Element::F8,
            "<f4" => Element::F4,
            other => return Err(InputError::file(path, format!("expected dtype <f8 or <f4, found {other}"))),
        };
        let size = match element {
            Element::F8 => 8,
            Element::F4 => 4,
        };
        let row_bytes = columns
            .checked_mul(size)
            .filter(|&b| b <= 1 << 24)
            .ok_or_else(|| InputError::file(path, format!("expected a detection matrix, found {columns} columns")))?;
        Ok(Self { rows, columns, element, reader: npy.into_inner(), buffer: vec![0; row_bytes] })
    }

    /// Reads row `index` (rows come in order) into `row` (length `columns`).
    fn next_row(&mut self, path: &Path, index: usize, row: &mut [f64]) -> Result<(), InputError> {
        self.reader.read_exact(&mut self.buffer).map_err(|e| {
            if e.kind() == std::io::ErrorKind::UnexpectedEof {
                InputError::file(
                    path,
                    format!(
                        "truncated data: the header announces {} rows of {} values, the data ends in row {}",
                        self.rows,
                        self.columns,
                        index + 1
                    ),
                )
            } else {
                InputError::file(path, format!("cannot read detection file: {e}"))
            }
        })?;
        match self.element {
            Element::F8 => {
                for (value, chunk) in row.iter_mut().zip(self.buffer.chunks_exact(8)) {
                    *value = f64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]));
                }
            }
            Element::F4 => {
                for (value, chunk) in row.iter_mut().zip(self.buffer.chunks_exact(4)) {
                    *value = f64::from(f32::from_le_bytes(chunk.try_into().unwrap_or([0; 4])));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matrix(rows: &[Vec<f64>]) -> (usize, usize, Vec<f64>) {
        (rows.len(), rows[0].len(), rows.concat())
    }

    fn row(frame: f64, columns: usize) -> Vec<f64> {
        let mut r = vec![frame, -1.0, 10.0, 20.0, 30.0, 60.0, 0.9];
        r.resize(columns, 0.5);
        r
    }

    #[test]
    fn layout_follows_the_column_count() {
        let p = Path::new("d.npy");
        let (n, c, v) = matrix(&[row(1.0, 12), row(2.0, 12), row(1.0, 12)]);
        let file = DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap();
        assert_eq!(file.layout, Layout::Mot16Poi);
        assert_eq!(file.frames[0].len(), 2);
        assert_eq!(file.frames[0][1].feature_index, 2, "file order is kept inside a frame");
        let (n, c, v) = matrix(&[row(1.0, 9)]);
        assert_eq!(DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap().layout, Layout::Mot17);
    }

    #[test]
    fn bad_rows_are_reported_by_row() {
        let p = Path::new("d.npy");
        let mut bad = row(2.0, 12);
        bad[4] = f64::NAN;
        let (n, c, v) = matrix(&[row(1.0, 12), bad]);
        let error = DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap_err();
        assert_eq!(error.to_string(), "d.npy: row 2: non-finite value NaN in column 5");
        let (n, c, v) = matrix(&[row(4.0, 12)]);
        let error = DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap_err();
        assert_eq!(error.to_string(), "d.npy: row 1: frame 4 is outside the sequence's frames 1..=3");
        let (n, c, v) = matrix(&[row(1.0, 11)]);
        assert!(DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap_err().to_string().contains("found 11"));
    }
}

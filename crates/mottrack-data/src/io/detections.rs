//! Deep SORT detection files `<detections>/<SEQ>.npy`: a 2-D C-order float64 (or float32)
//! matrix, one row per detection, in one of two layouts told apart by the column count:
//!
//! - [`Layout::Mot16Poi`], N x (10 + D): `frame, -1, x, y, w, h, conf, -1, -1, -1, f_0..f_D`
//!   (the MOT16_POI files and `generate_detections.py` output);
//! - [`Layout::Mot17`], N x (7 + D): `frame, -1, x, y, w, h, conf, f_0..f_D` (the MOT17
//!   FRCNN/SDP files).
//!
//! [`DetectionIndex::check`] validates every value of a file in one pass over 1 MiB blocks
//! and keeps only where each frame's rows are (no box, no feature): a checked file costs
//! memory for its frames, not its detections. A job then reads one frame at a time through a
//! [`crate::io::detection_stream::DetectionStream`], which decodes the frame's rows with the
//! same [`RowDecoder`] (file order kept, L2-normalised float32 features); a
//! [`crate::io::detection_file::DetectionFile`] holds every frame in memory for callers that
//! track the same file many times (`mottrack tune`). Both hand the tracker [`Frame`]s
//! through [`FrameSource`].

use mottrack_core::error::InputError;
use mottrack_core::geometry::Tlwh;
use crate::io::npy::{Element, NpyHeader, decode_f32, finite_f32, finite_f32_bytes, finite_f64_bytes, read_full};
use mottrack_core::numeric::normalize_in_place;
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
    /// The float32 ones and float64 ones normalised in float64 (StrongSORT's appearance).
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

    /// The normalised float32 feature of `row` (empty without features).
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

/// A file's size and modification time: what tells a checked file from a rewritten one.
pub type Stamp = (u64, Option<std::time::SystemTime>);

/// The [`Stamp`] of an open file (`None` when it cannot be read).
pub fn stamp_of(file: &std::fs::File) -> Option<Stamp> {
    let metadata = file.metadata().ok()?;
    Some((metadata.len(), metadata.modified().ok()))
}

/// Decodes and validates the rows of one detection matrix: the one place a row's values
/// are checked, for the checking pass and for every later read of the same rows.
#[derive(Debug, Clone)]
pub struct RowDecoder {
    path: PathBuf,
    element: Element,
    columns: usize,
    lead: usize,
    dimension: usize,
    length: u32,
    features: Features,
}

impl RowDecoder {
    /// Bytes per row.
    pub fn row_bytes(&self) -> usize {
        self.columns * self.element.size()
    }

    /// What the check validated of the features: the most a reader of these rows may decode.
    pub fn features(&self) -> Features {
        self.features
    }

    /// The feature values kept per row when decoding `features` (0 with [`Features::None`]).
    pub fn kept_dimension(&self, features: Features) -> usize {
        if features == Features::None { 0 } else { self.dimension }
    }

    /// Decodes and checks the row of 0-based matrix index `index` held in `bytes`; its
    /// features, when `features` keeps them, are appended to `out` (and `out64`); the row's
    /// [`DetectionRow::feature_index`] is `position`. Returns the row's frame and the row.
    /// `features` above what the rows were checked for is lowered to it.
    pub fn decode(
        &self,
        index: usize,
        bytes: &[u8],
        position: usize,
        features: Features,
        out: &mut Vec<f32>,
        out64: &mut Vec<f64>,
    ) -> Result<(u32, DetectionRow), InputError> {
        self.decode_row(index, bytes, position, features.min(self.features), false, out, out64)
    }

    /// Checks the row of 0-based matrix index `index` held in `bytes` (its features too, when
    /// the decoder validates them) without decoding its features: the check of a whole file.
    pub fn check(&self, index: usize, bytes: &[u8]) -> Result<(u32, DetectionRow), InputError> {
        self.decode_row(
            index,
            bytes,
            0,
            Features::None,
            self.features != Features::None,
            &mut Vec::new(),
            &mut Vec::new(),
        )
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn decode_row(
        &self,
        index: usize,
        bytes: &[u8],
        position: usize,
        features: Features,
        validate_features: bool,
        out: &mut Vec<f32>,
        out64: &mut Vec<f64>,
    ) -> Result<(u32, DetectionRow), InputError> {
        let path = &self.path;
        let (element, lead, length) = (self.element, self.lead, self.length);
        let row_number = index + 1;
        let size = element.size();
        let mut head = [0.0_f64; 10];
        match element {
            Element::F8 => {
                for (slot, b) in head[..lead].iter_mut().zip(bytes.as_chunks::<8>().0) {
                    *slot = f64::from_le_bytes(*b);
                }
            }
            Element::F4 => {
                for (slot, b) in head[..lead].iter_mut().zip(bytes.as_chunks::<4>().0) {
                    *slot = f64::from(f32::from_le_bytes(*b));
                }
            }
        }
        let feature_bytes = &bytes[lead * size..];
        let keep_features = features != Features::None;
        let first = out.len();
        // Float32 features checked for zero in the same pass as for finiteness (a file
        // without features, `--feature-dim 0`, has none to check).
        let mut zero = false;
        let validate_features = validate_features && !feature_bytes.is_empty();
        let features_finite = match element {
            // Decoded straight into the feature list when kept (checked there).
            Element::F4 if keep_features => {
                out.resize(first + self.dimension, 0.0);
                decode_f32(feature_bytes, &mut out[first..]);
                finite_f32(&out[first..])
            }
            Element::F4 if validate_features => {
                let (finite, nonzero) = finite_and_nonzero_square_f32_bytes(feature_bytes);
                zero = !nonzero;
                finite
            }
            Element::F4 => finite_f32_bytes(feature_bytes),
            Element::F8 => {
                let finite = finite_f64_bytes(feature_bytes);
                zero = finite && validate_features && normalises_to_nan(feature_bytes);
                finite
            }
        };
        let finite = head[..lead].iter().all(|v| v.is_finite()) && features_finite;
        if !finite {
            let column = (0..self.columns).find(|&c| !element.value(bytes, c).is_finite()).unwrap_or(0);
            return Err(InputError::row(
                path,
                row_number,
                format!("non-finite value {} in column {}", element.value(bytes, column), column + 1),
            ));
        }
        let frame = head[0];
        if frame.fract() != 0.0 {
            return Err(InputError::row(path, row_number, format!("frame {frame} (column 1) is not an integer")));
        }
        if frame < 1.0 || frame > f64::from(length) {
            return Err(InputError::row(
                path,
                row_number,
                format!("frame {frame} is outside the sequence's frames 1..={length}"),
            ));
        }
        let tlwh = Tlwh::new(head[2], head[3], head[4], head[5]);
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
        if zero {
            return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
        }
        if keep_features {
            // Features are float32 values (stored as float32, decoded above, or as float64
            // whose cast is exact for them).
            if let Element::F8 = element {
                out.extend(feature_bytes.as_chunks::<8>().0.iter().map(|b| f64::from_le_bytes(*b) as f32));
            }
            let feature = &mut out[first..];
            normalize_in_place(feature);
            if !finite_f32(feature) {
                return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
            }
            if features == Features::Float64 {
                let first = out64.len();
                match element {
                    Element::F8 => {
                        out64.extend(feature_bytes.as_chunks::<8>().0.iter().map(|b| f64::from_le_bytes(*b)))
                    }
                    Element::F4 => {
                        out64.extend(feature_bytes.as_chunks::<4>().0.iter().map(|b| f64::from(f32::from_le_bytes(*b))))
                    }
                }
                normalize_in_place(&mut out64[first..]);
            }
        }
        let row = DetectionRow { tlwh, confidence: head[6], feature_index: position };
        Ok((frame as u32, row))
    }
}

/// Whether the float32 L2 normalisation of a float64 feature of finite values (the feature
/// bytes of a row) yields a non-finite value, without computing it: exactly when a value is
/// not finite as float32 (beyond its range) or every float32 square is zero (the norm is
/// then 0). Otherwise the sum of the non-negative squares is at least the largest of them,
/// so no value divided by the norm exceeds 1 by more than rounding.
fn normalises_to_nan(feature_bytes: &[u8]) -> bool {
    let (mut any_square, mut infinite) = (false, false);
    for b in feature_bytes.as_chunks::<8>().0 {
        let v = f64::from_le_bytes(*b) as f32;
        any_square |= v * v != 0.0;
        infinite |= !v.is_finite();
    }
    infinite || !any_square
}

/// For little-endian float32 bytes: whether every value is finite, and whether some value's
/// float32 square is not zero (see [`normalises_to_nan`]: a feature of finite values with no
/// such square normalises to NaN). `v * v` rounds to zero exactly when `|v| <= 2^-75`
/// (`v^2 <= 2^-150`, half the smallest subnormal, which rounds to even, zero), so the test
/// is an integer comparison of the magnitude bits, in one pass with the finiteness test.
fn finite_and_nonzero_square_f32_bytes(bytes: &[u8]) -> (bool, bool) {
    const EXPONENT: u32 = 0x7f80_0000;
    const TWO_TO_MINUS_75: u32 = (127 - 75) << 23;
    // Signed 32-bit lanes (magnitudes fit), so that the loop vectorises with SSE2 compares.
    let (mut bad, mut nonzero) = (0_i32, 0_i32);
    for b in bytes.as_chunks::<4>().0 {
        let magnitude = (u32::from_le_bytes(*b) & 0x7fff_ffff) as i32;
        bad |= i32::from(magnitude >= EXPONENT as i32);
        nonzero |= i32::from(magnitude > TWO_TO_MINUS_75 as i32);
    }
    (bad == 0, nonzero != 0)
}

/// A run of consecutive matrix rows of one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// The 0-based matrix index of the first row.
    pub first: usize,
    /// How many rows.
    pub count: usize,
}

/// A checked `.npy` detection file: every value validated, and where each frame's rows are
/// (runs of consecutive rows; one per frame in a file sorted by frame). Holds no detection.
#[derive(Debug, Clone)]
pub struct DetectionIndex {
    /// Where it was read from.
    pub path: PathBuf,
    /// The column layout found.
    pub layout: Layout,
    /// The frames of the sequence, `1..=length`.
    pub length: u32,
    /// The decoder of its rows.
    pub decoder: RowDecoder,
    /// Where the matrix data starts in the file.
    pub data_offset: u64,
    /// `runs[f - 1]`: frame f's rows, in file order.
    pub runs: Vec<Vec<Run>>,
    /// The number of detections.
    pub count: usize,
    /// The highest detection confidence (`None` without detections).
    pub max_confidence: Option<f64>,
    /// The file's size and modification time when it was checked; a stream refuses a file
    /// that no longer has them (`None`: checked from bytes in memory, nothing to compare).
    pub stamp: Option<Stamp>,
}

impl DetectionIndex {
    /// Checks `path`, the detections of a sequence of `length` frames with features of
    /// `dimension` values, validating what `features` will read; `visit` sees every row.
    pub fn check(
        path: &Path,
        length: u32,
        dimension: usize,
        features: Features,
        visit: impl FnMut(&DetectionRow),
    ) -> Result<Self, InputError> {
        let mut file = std::fs::File::open(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                InputError::file(path, "detection file not found (expected <detections>/<SEQ>.npy)")
            } else {
                InputError::file(path, format!("cannot read detection file: {e}"))
            }
        })?;
        let stamp = stamp_of(&file);
        let file_length = stamp.map_or(u64::MAX, |(length, _)| length);
        let header = NpyHeader::read(path, &mut file)?;
        // A corrupt header must not make us reserve memory the file cannot fill.
        let needed = (header.rows as u64).saturating_mul(header.row_bytes() as u64);
        if needed > file_length {
            return Err(InputError::file(
                path,
                format!(
                    "truncated data: the header announces {} rows of {} values, more than the file's {file_length} bytes hold",
                    header.rows, header.columns
                ),
            ));
        }
        let mut index = Self::check_stream(path, &header, &mut file, length, dimension, features, visit)?;
        index.stamp = stamp;
        Ok(index)
    }

    /// [`DetectionIndex::check`] on the matrix that `reader` holds after `header`.
    pub fn check_stream(
        path: &Path,
        header: &NpyHeader,
        reader: &mut impl std::io::Read,
        length: u32,
        dimension: usize,
        features: Features,
        mut visit: impl FnMut(&DetectionRow),
    ) -> Result<Self, InputError> {
        let (rows, columns) = (header.rows, header.columns);
        let layout = Self::layout(path, columns, dimension)?;
        if rows == 0 {
            return Err(InputError::file(path, "the detection file holds no detections"));
        }
        let decoder = RowDecoder {
            path: path.to_path_buf(),
            element: header.element,
            columns,
            lead: layout.leading_columns(),
            dimension,
            length,
            features,
        };
        let row_bytes = header.row_bytes();
        let mut runs: Vec<Vec<Run>> = vec![Vec::new(); length as usize];
        let mut max_confidence: Option<f64> = None;
        let block_rows = ((1 << 20) / row_bytes.max(1)).clamp(1, rows);
        let mut block = vec![0_u8; block_rows * row_bytes];
        let mut start = 0;
        while start < rows {
            let wanted = block_rows.min(rows - start);
            let got = read_full(reader, &mut block[..wanted * row_bytes])
                .map_err(|e| InputError::file(path, format!("cannot read detection file: {e}")))?;
            let complete = got / row_bytes;
            for (offset, bytes) in block[..complete * row_bytes].chunks_exact(row_bytes).enumerate() {
                let index = start + offset;
                let (frame, row) = decoder.check(index, bytes)?;
                visit(&row);
                max_confidence = Some(max_confidence.map_or(row.confidence, |m| m.max(row.confidence)));
                let frame_runs = &mut runs[frame as usize - 1];
                match frame_runs.last_mut() {
                    Some(run) if run.first + run.count == index => run.count += 1,
                    _ => frame_runs.push(Run { first: index, count: 1 }),
                }
            }
            if complete < wanted {
                return Err(InputError::file(
                    path,
                    format!(
                        "truncated data: the header announces {rows} rows of {columns} values, the data ends in row {}",
                        start + complete + 1
                    ),
                ));
            }
            start += wanted;
        }
        Ok(Self {
            path: path.to_path_buf(),
            layout,
            length,
            decoder,
            data_offset: header.data_offset,
            runs,
            count: rows,
            max_confidence,
            stamp: None,
        })
    }

    /// The number of detections.
    pub fn len(&self) -> usize {
        self.count
    }

    /// True when the file has no detection (never, for a checked file).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The most rows any frame has.
    pub fn max_frame_rows(&self) -> usize {
        self.runs.iter().map(|runs| runs.iter().map(|r| r.count).sum::<usize>()).max().unwrap_or(0)
    }

    /// The layout that `columns` columns with `dimension`-value features have.
    fn layout(path: &Path, columns: usize, dimension: usize) -> Result<Layout, InputError> {
        if columns == 10 + dimension {
            return Ok(Layout::Mot16Poi);
        }
        if columns == 7 + dimension {
            return Ok(Layout::Mot17);
        }
        let found = match (columns.checked_sub(10), columns.checked_sub(7)) {
            (Some(poi), Some(mot17)) if poi > 0 => format!(
                "the features are {poi}-dimensional in the 10-column MOT16_POI layout or {mot17}-dimensional \
                 in the 7-column MOT17 layout: pass --feature-dim {poi} (or {mot17})"
            ),
            (_, Some(mot17)) if mot17 > 0 => {
                format!("the features are {mot17}-dimensional in the 7-column MOT17 layout: pass --feature-dim {mot17}")
            }
            _ => "too few columns for any feature".to_string(),
        };
        Err(InputError::file(
            path,
            format!(
                "expected {} (10 + {dimension}) or {} (7 + {dimension}) columns, found {columns} \
                 with --feature-dim {dimension}: {found}",
                10 + dimension,
                7 + dimension
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::detection_file::DetectionFile;

    fn matrix(rows: &[Vec<f64>]) -> (usize, usize, Vec<f64>) {
        (rows.len(), rows[0].len(), rows.concat())
    }

    fn row(frame: f64, columns: usize) -> Vec<f64> {
        let mut r = vec![frame, -1.0, 10.0, 20.0, 30.0, 60.0, 0.9];
        r.resize(columns, 0.5);
        r
    }

    #[test]
    fn the_zero_square_test_is_the_float32_multiplication() {
        assert_eq!(f32::from_bits((127 - 75) << 23), 2.0_f32.powi(-75));
        let around = |v: f32| [v, f32::from_bits(v.to_bits() - 1), f32::from_bits(v.to_bits() + 1)];
        let mut values: Vec<f32> = [2.0_f32.powi(-75), 2.0_f32.powi(-74), 1.5 * 2.0_f32.powi(-75), 1e-30, 1.0]
            .into_iter()
            .flat_map(around)
            .collect();
        values.extend([0.0, -0.0, f32::MIN_POSITIVE, 1e-45, -3e-23, f32::MAX, f32::INFINITY, f32::NAN]);
        // Every float32 within 2^20 representable steps of the threshold, both signs.
        let threshold = (127 - 75) << 23;
        values.extend(
            (threshold - (1 << 20)..threshold + (1 << 20)).flat_map(|b| [f32::from_bits(b), -f32::from_bits(b)]),
        );
        for v in values {
            let bytes = v.to_le_bytes();
            let (finite, nonzero) = finite_and_nonzero_square_f32_bytes(&bytes);
            assert_eq!(finite, v.is_finite(), "{v:e}");
            if v.is_finite() {
                assert_eq!(nonzero, v * v != 0.0, "{v:e}");
            }
        }
    }

    #[test]
    fn a_file_without_features_is_valid_when_features_are_checked() {
        // `--feature-dim 0`: seven columns, nothing to normalise.
        let (n, c, v) = matrix(&[row(1.0, 7), row(2.0, 7)]);
        let file = DetectionFile::from_matrix(Path::new("d.npy"), n, c, &v, 2, 0).unwrap();
        assert_eq!((file.len(), file.layout, file.dimension), (2, Layout::Mot17, 0));
        assert!(file.frame(1).feature(&file.frames[0][0]).is_empty());
    }

    #[test]
    fn layout_follows_the_column_count() {
        let p = Path::new("d.npy");
        let (n, c, v) = matrix(&[row(1.0, 12), row(2.0, 12), row(1.0, 12)]);
        let file = DetectionFile::from_matrix(p, n, c, &v, 3, 2).unwrap();
        assert_eq!(file.layout, Layout::Mot16Poi);
        assert_eq!(file.frames[0].len(), 2);
        assert_eq!(file.frames[0][1].feature_index, 1, "the position in its frame");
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

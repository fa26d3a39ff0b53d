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
use crate::numeric::{normalize_in_place, normalize64};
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
        let mut file = std::fs::File::open(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                InputError::file(path, "detection file not found (expected <detections>/<SEQ>.npy)")
            } else {
                InputError::file(path, format!("cannot read detection file: {e}"))
            }
        })?;
        let file_length = file.metadata().map(|m| m.len()).unwrap_or(u64::MAX);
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
        Self::from_stream(path, &header, &mut file, length, dimension, float64.into())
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
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let header = NpyHeader { rows, columns, element: Element::F8 };
        Self::from_stream(path, &header, &mut &bytes[..], length, dimension, Some(false))
    }

    /// Validates the `header.rows` rows of the matrix that `reader` holds after its header,
    /// read in blocks of about 1 MiB and decoded straight from the bytes.
    fn from_stream(
        path: &Path,
        header: &NpyHeader,
        reader: &mut impl std::io::Read,
        length: u32,
        dimension: usize,
        features: Option<bool>,
    ) -> Result<Self, InputError> {
        let (rows, columns) = (header.rows, header.columns);
        // None: no features kept; Some(float64): float32 features, and float64 ones too.
        let float64 = features == Some(true);
        let layout = Self::layout(path, columns, dimension)?;
        if rows == 0 {
            return Err(InputError::file(path, "the detection file holds no detections"));
        }
        let lead = layout.leading_columns();
        let element = header.element;
        let size = element.size();
        let row_bytes = header.row_bytes();
        let mut frames = vec![Vec::new(); length as usize];
        let kept = if features.is_some() { dimension } else { 0 };
        let keep_features = features.is_some();
        let mut features = Vec::with_capacity(rows.saturating_mul(kept).min(1 << 26));
        let mut features64 = Vec::with_capacity(if float64 { rows.saturating_mul(dimension).min(1 << 26) } else { 0 });
        let mut wide = vec![0.0_f64; dimension];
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
                let row_number = index + 1;
                let mut head = [0.0_f64; 10];
                for (c, slot) in head[..lead].iter_mut().enumerate() {
                    *slot = element.value(bytes, c);
                }
                let feature_bytes = &bytes[lead * size..];
                let features_finite = match element {
                    // Decoded straight into the feature list when kept (checked there).
                    Element::F4 if keep_features => {
                        let first = features.len();
                        features.resize(first + dimension, 0.0);
                        decode_f32(feature_bytes, &mut features[first..]);
                        finite_f32(&features[first..])
                    }
                    Element::F4 => finite_f32_bytes(feature_bytes),
                    Element::F8 => finite_f64_bytes(feature_bytes),
                };
                let finite = head[..lead].iter().all(|v| v.is_finite()) && features_finite;
                if !finite {
                    let column = (0..columns).find(|&c| !element.value(bytes, c).is_finite()).unwrap_or(0);
                    return Err(InputError::row(
                        path,
                        row_number,
                        format!("non-finite value {} in column {}", element.value(bytes, column), column + 1),
                    ));
                }
                let frame = head[0];
                if frame.fract() != 0.0 {
                    return Err(InputError::row(
                        path,
                        row_number,
                        format!("frame {frame} (column 1) is not an integer"),
                    ));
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
                let detection = DetectionRow { tlwh, confidence: head[6], feature_index: index };
                if keep_features {
                    // Features are float32 values (stored as float32, decoded above, or as
                    // float64 whose cast is exact for them).
                    if let Element::F8 = element {
                        features.extend(feature_bytes.as_chunks::<8>().0.iter().map(|b| f64::from_le_bytes(*b) as f32));
                    }
                    let feature = &mut features[index * dimension..];
                    normalize_in_place(feature);
                    if !finite_f32(feature) {
                        return Err(InputError::row(path, row_number, "the appearance feature is all zeros"));
                    }
                    if float64 {
                        for (c, slot) in wide.iter_mut().enumerate() {
                            *slot = element.value(bytes, lead + c);
                        }
                        features64.extend_from_slice(&normalize64(&wide));
                    }
                }
                frames[frame as usize - 1].push(detection);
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
        let dimension = kept;
        Ok(Self { path: path.to_path_buf(), layout, dimension, frames, features, count: rows, features64 })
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

/// Reads into `buffer` until it is full or the stream ends; returns the bytes read.
fn read_full(reader: &mut impl std::io::Read, buffer: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match reader.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// Whether no value is infinite or NaN (all exponent bits set): an integer OR over the
/// values without an early exit, so that it vectorises (most rows are valid).
#[inline(always)]
fn finite_f32(values: &[f32]) -> bool {
    let mut bad = 0_u32;
    for v in values {
        bad |= u32::from(v.to_bits() & 0x7f80_0000 == 0x7f80_0000);
    }
    bad == 0
}

/// [`finite_f32`] on little-endian float32 bytes.
#[inline(always)]
fn finite_f32_bytes(bytes: &[u8]) -> bool {
    let mut bad = 0_u32;
    for b in bytes.as_chunks::<4>().0 {
        bad |= u32::from(u32::from_le_bytes(*b) & 0x7f80_0000 == 0x7f80_0000);
    }
    bad == 0
}

/// [`finite_f32`] on little-endian float64 bytes.
#[inline(always)]
fn finite_f64_bytes(bytes: &[u8]) -> bool {
    let mut bad = 0_u32;
    for b in bytes.as_chunks::<8>().0 {
        const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
        bad |= u32::from(u64::from_le_bytes(*b) & EXPONENT == EXPONENT);
    }
    bad == 0
}

/// Decodes little-endian float32 bytes (`4 * out.len()` of them) into `out`.
#[inline(always)]
fn decode_f32(bytes: &[u8], out: &mut [f32]) {
    let bytes = &bytes[..4 * out.len()];
    #[cfg(target_endian = "little")]
    // SAFETY: `bytes` holds exactly `out.len()` float32 values' bytes, `out` is valid for
    // that many bytes of writes, the two do not overlap, and every bit pattern is a valid f32.
    unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), out.as_mut_ptr().cast::<u8>(), bytes.len());
    }
    #[cfg(not(target_endian = "little"))]
    for (slot, b) in out.iter_mut().zip(bytes.as_chunks::<4>().0) {
        *slot = f32::from_le_bytes(*b);
    }
}

#[inline(always)]
fn f32_at(bytes: &[u8]) -> f32 {
    f32::from_le_bytes(bytes.try_into().unwrap_or([0; 4]))
}

#[inline(always)]
fn f64_at(bytes: &[u8]) -> f64 {
    f64::from_le_bytes(bytes.try_into().unwrap_or([0; 8]))
}

/// The element type of a `.npy` matrix.
#[derive(Debug, Clone, Copy)]
enum Element {
    F8,
    F4,
}

impl Element {
    fn size(self) -> usize {
        match self {
            Element::F8 => 8,
            Element::F4 => 4,
        }
    }

    /// Value `column` of a row's bytes, widened to f64.
    #[inline(always)]
    fn value(self, row: &[u8], column: usize) -> f64 {
        match self {
            Element::F8 => f64_at(&row[column * 8..column * 8 + 8]),
            Element::F4 => f64::from(f32_at(&row[column * 4..column * 4 + 4])),
        }
    }
}

/// numpy refuses headers longer than this by default (`max_header_size`); so do we, before
/// reading them.
pub const MAX_NPY_HEADER: usize = 10_000;

/// The checked header of a 2-D C-order `<f8` / `<f4` `.npy` matrix.
#[derive(Debug)]
struct NpyHeader {
    rows: usize,
    columns: usize,
    element: Element,
}

impl NpyHeader {
    fn row_bytes(&self) -> usize {
        self.columns * self.element.size()
    }

    /// Reads the magic, version and header dictionary; the stream is left at the data.
    fn read(path: &Path, reader: &mut impl std::io::Read) -> Result<Self, InputError> {
        let invalid = |why: String| InputError::file(path, format!("not a valid .npy file: {why}"));
        let io = |e: std::io::Error| InputError::file(path, format!("cannot read detection file: {e}"));
        let mut preamble = [0_u8; 8];
        if read_full(reader, &mut preamble).map_err(io)? < 8 || &preamble[..6] != b"\x93NUMPY" {
            return Err(invalid("it does not start with the .npy magic string".into()));
        }
        let (major, minor) = (preamble[6], preamble[7]);
        let header_length = match major {
            1 => {
                let mut length = [0_u8; 2];
                if read_full(reader, &mut length).map_err(io)? < 2 {
                    return Err(invalid("the header length is missing".into()));
                }
                usize::from(u16::from_le_bytes(length))
            }
            2 | 3 => {
                let mut length = [0_u8; 4];
                if read_full(reader, &mut length).map_err(io)? < 4 {
                    return Err(invalid("the header length is missing".into()));
                }
                u32::from_le_bytes(length) as usize
            }
            _ => return Err(invalid(format!("unsupported format version {major}.{minor}"))),
        };
        if header_length > MAX_NPY_HEADER {
            return Err(invalid(format!(
                "the header is {header_length} bytes long, more than the {MAX_NPY_HEADER} numpy accepts"
            )));
        }
        let mut text = vec![0_u8; header_length];
        if read_full(reader, &mut text).map_err(io)? < header_length {
            return Err(invalid(format!("the file ends inside its {header_length}-byte header")));
        }
        let dict = npy_header::parse(&text).map_err(invalid)?;
        if dict.fortran_order {
            return Err(InputError::file(path, "Fortran-order arrays are not supported; save the matrix in C order"));
        }
        let [rows, columns] = dict.shape[..] else {
            return Err(InputError::file(path, format!("expected a 2-D matrix, found shape {:?}", dict.shape)));
        };
        let element = match dict.descr.as_str() {
            "<f8" => Element::F8,
            "<f4" => Element::F4,
            other => {
                return Err(InputError::file(
                    path,
                    format!("expected dtype <f8 or <f4, found {}", npy_header::quote(other)),
                ));
            }
        };
        let too_big = || InputError::file(path, format!("expected a detection matrix, found {columns} columns"));
        let columns = usize::try_from(columns).map_err(|_| too_big())?;
        if columns.checked_mul(element.size()).is_none_or(|b| b > 1 << 24) {
            return Err(too_big());
        }
        let rows = usize::try_from(rows)
            .map_err(|_| InputError::file(path, format!("expected a detection matrix, found {rows} rows")))?;
        Ok(Self { rows, columns, element })
    }
}

/// The `.npy` header dictionary (`{'descr': '<f4', 'fortran_order': False, 'shape': (N, M), }`),
/// parsed in one left-to-right pass (linear time, bounded nesting).
mod npy_header {
    /// The three keys numpy writes.
    #[derive(Debug)]
    pub struct Dict {
        pub descr: String,
        pub fortran_order: bool,
        pub shape: Vec<u64>,
    }

    /// A header's text in an error: at most [`crate::error::QUOTE_CHARS`] characters, escaped.
    pub use crate::error::excerpt as quote;

    enum Value {
        Str(String),
        Bool(bool),
        Tuple(Vec<u64>),
        /// A list or any other value (a structured dtype): only its text is kept.
        Other(String),
    }

    struct Parser<'a> {
        text: &'a [u8],
        at: usize,
    }

    impl Parser<'_> {
        fn skip_space(&mut self) {
            while self.text.get(self.at).is_some_and(|b| b.is_ascii_whitespace()) {
                self.at += 1;
            }
        }

        fn peek(&mut self) -> Option<u8> {
            self.skip_space();
            self.text.get(self.at).copied()
        }

        fn expect(&mut self, byte: u8) -> Result<(), String> {
            match self.peek() {
                Some(b) if b == byte => {
                    self.at += 1;
                    Ok(())
                }
                Some(b) => Err(format!(
                    "expected '{}' at byte {} of the header, found '{}'",
                    byte as char,
                    self.at,
                    (b as char).escape_debug()
                )),
                None => Err(format!("the header ends where '{}' was expected", byte as char)),
            }
        }

        fn string(&mut self) -> Result<String, String> {
            let Some(q @ (b'\'' | b'"')) = self.peek() else {
                return Err(format!("expected a quoted string at byte {} of the header", self.at));
            };
            let begin = self.at + 1;
            let Some(length) = self.text[begin..].iter().position(|&b| b == q || b == b'\\') else {
                return Err("a string in the header is not closed".into());
            };
            if self.text[begin + length] == b'\\' {
                return Err("escapes in header strings are not supported".into());
            }
            self.at = begin + length + 1;
            String::from_utf8(self.text[begin..begin + length].to_vec()).map_err(|_| "the header is not UTF-8".into())
        }

        fn integer(&mut self) -> Result<u64, String> {
            self.skip_space();
            let begin = self.at;
            while self.text.get(self.at).is_some_and(u8::is_ascii_digit) {
                self.at += 1;
            }
            let digits = std::str::from_utf8(&self.text[begin..self.at]).unwrap_or("");
            let value =
                digits.parse::<u64>().map_err(|_| format!("expected a dimension at byte {begin} of the header"))?;
            if self.text.get(self.at) == Some(&b'L') {
                self.at += 1;
            }
            Ok(value)
        }

        fn value(&mut self) -> Result<Value, String> {
            match self.peek() {
                Some(b'\'' | b'"') => Ok(Value::Str(self.string()?)),
                Some(b'(') => {
                    self.at += 1;
                    let mut items = Vec::new();
                    loop {
                        if self.peek() == Some(b')') {
                            self.at += 1;
                            return Ok(Value::Tuple(items));
                        }
                        items.push(self.integer()?);
                        match self.peek() {
                            Some(b',') => self.at += 1,
                            Some(b')') => {}
                            _ => return Err(format!("expected ',' or ')' in the shape at byte {}", self.at)),
                        }
                    }
                }
                Some(b'[') => {
                    // A structured dtype: skip the balanced brackets (strings may hold any byte).
                    let begin = self.at;
                    let mut depth = 0_usize;
                    while let Some(&b) = self.text.get(self.at) {
                        match b {
                            b'[' | b'(' => depth += 1,
                            b']' | b')' => depth -= 1,
                            b'\'' | b'"' => {
                                self.string()?;
                                continue;
                            }
                            _ => {}
                        }
                        self.at += 1;
                        if depth == 0 {
                            let text = String::from_utf8_lossy(&self.text[begin..self.at]).into_owned();
                            return Ok(Value::Other(text));
                        }
                    }
                    Err("a list in the header is not closed".into())
                }
                _ => {
                    let rest = &self.text[self.at..];
                    for (word, value) in [(&b"True"[..], true), (&b"False"[..], false)] {
                        if rest.starts_with(word) {
                            self.at += word.len();
                            return Ok(Value::Bool(value));
                        }
                    }
                    Err(format!("unexpected value at byte {} of the header", self.at))
                }
            }
        }
    }

    /// Parses the header bytes (after the length field).
    pub fn parse(text: &[u8]) -> Result<Dict, String> {
        let mut parser = Parser { text, at: 0 };
        parser.expect(b'{')?;
        let (mut descr, mut fortran_order, mut shape) = (None, None, None);
        loop {
            if parser.peek() == Some(b'}') {
                parser.at += 1;
                break;
            }
            let key = parser.string()?;
            parser.expect(b':')?;
            let value = parser.value()?;
            match (key.as_str(), value) {
                ("descr", Value::Str(s) | Value::Other(s)) => descr = Some(s),
                ("fortran_order", Value::Bool(b)) => fortran_order = Some(b),
                ("shape", Value::Tuple(t)) => shape = Some(t),
                ("descr" | "fortran_order" | "shape", _) => {
                    return Err(format!("the header's '{}' has the wrong type", quote(&key)));
                }
                _ => return Err(format!("the header has an unexpected key '{}'", quote(&key))),
            }
            match parser.peek() {
                Some(b',') => parser.at += 1,
                Some(b'}') => {}
                _ => return Err(format!("expected ',' or '}}' at byte {} of the header", parser.at)),
            }
        }
        if parser.text[parser.at..].iter().any(|b| !b.is_ascii_whitespace()) {
            return Err("the header has text after its dictionary".into());
        }
        let missing = |key: &str| format!("the header has no '{key}'");
        Ok(Dict {
            descr: descr.ok_or_else(|| missing("descr"))?,
            fortran_order: fortran_order.ok_or_else(|| missing("fortran_order"))?,
            shape: shape.ok_or_else(|| missing("shape"))?,
        })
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

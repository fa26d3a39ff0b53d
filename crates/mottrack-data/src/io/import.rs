//! Bringing your own detections and embeddings into Deep SORT's feature layout
//! (`mottrack import`): a float64 `.npy` of N rows `frame, -1, x, y, w, h, score, -1, -1, -1`
//! followed by the D embedding values of each box, rows in frame order, with a small sidecar
//! `<SEQ>.source.toml` saying where it came from.
//!
//! The formats read:
//! - `mot`: a MOTChallenge `det.txt` (`frame,id,x,y,w,h,score,...`, comma or space separated);
//! - `bytetrack`: ByteTrack/YOLOX-style result files, the same columns (the id is dropped);
//! - `boxmot`: BoxMOT's cached `dets/<SEQ>.txt` (`#` comment lines, then
//!   `frame x1 y1 x2 y2 conf cls` per row, corners converted to `(x, y, w, h)`);
//!
//! each with an optional row-aligned embeddings file: an N x D `.npy` (float16, float32 or
//! float64, any D) or, for BoxMOT's `embs/<reid>/<SEQ>.txt`, a text matrix.

use crate::io::atomic::{WriteError, write_atomic};
use crate::io::npy;
use crate::mot::text;
use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use std::path::{Path, PathBuf};

/// A format `mottrack import` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImportFormat {
    /// A MOTChallenge det.txt.
    Mot,
    /// ByteTrack/YOLOX-style `frame,id,x,y,w,h,score,...` files.
    Bytetrack,
    /// BoxMOT's cached detections (`frame x1 y1 x2 y2 conf cls`).
    Boxmot,
}

impl mottrack_core::named::Named for ImportFormat {
    const NAMES: &'static [(Self, &'static str)] =
        &[(ImportFormat::Mot, "mot"), (ImportFormat::Bytetrack, "bytetrack"), (ImportFormat::Boxmot, "boxmot")];
}

/// What to import.
#[derive(Debug, Clone)]
pub struct ImportRequest {
    pub format: ImportFormat,
    /// The detections file.
    pub detections: PathBuf,
    /// The row-aligned embeddings (`.npy`, or text), if any.
    pub features: Option<PathBuf>,
    /// The sequence's `seqLength`: every frame must lie in `1..=length`.
    pub length: u32,
    /// The `.npy` to write.
    pub output: PathBuf,
}

/// What an import wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Imported {
    /// Detections written.
    pub rows: usize,
    /// Embedding values per detection (0 without features).
    pub dimension: usize,
    /// The sidecar file.
    pub sidecar: PathBuf,
}

/// Why an import failed: a bad input (naming file and line or row), or a failed write.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// A problem in an input file.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The detections and embeddings have different row counts.
    #[error("{} has {detections} detections but {} has {features} embedding rows; they must be row-aligned", detections_path.shown(), features_path.shown())]
    RowCount {
        /// The detections file.
        detections_path: PathBuf,
        /// Its rows.
        detections: usize,
        /// The embeddings file.
        features_path: PathBuf,
        /// Its rows.
        features: usize,
    },
    /// The output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// One detection as read: `(frame, [x, y, w, h], score, line)`.
type Detection = (u32, [f64; 4], f64, usize);

/// Imports `request` (see the module documentation): checks row counts, frames against
/// `seqLength`, finite values, positive sizes and duplicate rows, then writes the `.npy` and
/// its sidecar atomically.
pub fn import(request: &ImportRequest) -> Result<Imported, ImportError> {
    let detections = read_detections(request)?;
    let (dimension, features) = match &request.features {
        None => (0, Vec::new()),
        Some(path) => {
            let (rows, columns, values) = if path.extension().is_some_and(|e| e == "npy") {
                npy::read_matrix(path)?
            } else {
                read_text_matrix(path)?
            };
            if rows != detections.len() {
                return Err(ImportError::RowCount {
                    detections_path: request.detections.clone(),
                    detections: detections.len(),
                    features_path: path.clone(),
                    features: rows,
                });
            }
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                let message = format!("embedding value {} of the row is not finite ({})", k % columns + 1, values[k]);
                return Err(InputError::row(path, k / columns.max(1) + 1, message).into());
            }
            (columns, values)
        }
    };
    // Stable by frame: within a frame the input order is kept (Deep SORT's per-frame mask).
    let mut order: Vec<usize> = (0..detections.len()).collect();
    order.sort_by_key(|&k| detections[k].0);
    let columns = 10 + dimension;
    let mut values = Vec::with_capacity(detections.len() * columns);
    for &k in &order {
        let (frame, [x, y, w, h], score, _) = detections[k];
        values.extend_from_slice(&[f64::from(frame), -1.0, x, y, w, h, score, -1.0, -1.0, -1.0]);
        values.extend_from_slice(&features[k * dimension..(k + 1) * dimension]);
    }
    write_atomic(&request.output, &npy::matrix_bytes(columns, &values))?;
    let sidecar = request.output.with_extension("source.toml");
    write_atomic(&sidecar, sidecar_text(request, detections.len(), dimension).as_bytes())?;
    Ok(Imported { rows: detections.len(), dimension, sidecar })
}

fn sidecar_text(request: &ImportRequest, rows: usize, dimension: usize) -> String {
    let quoted = |path: &Path| toml_string(&path.display().to_string());
    let features = request.features.as_deref().map_or_else(|| "\"\"".to_string(), quoted);
    let format = mottrack_core::named::Named::name(request.format);
    format!(
        "# Written by mottrack import: where {} came from.\nformat = \"{format}\"\ndetections = {}\nfeatures = {features}\nrows = {rows}\nfeature_dim = {dimension}\nseq_length = {}\n",
        request.output.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        quoted(&request.detections),
        request.length
    )
}

fn toml_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The detections of `request`, checked, in file order.
fn read_detections(request: &ImportRequest) -> Result<Vec<Detection>, InputError> {
    let path = &request.detections;
    let text = text::read_string(path, |e| format!("cannot read the detections: {e}"))?;
    let mut found: Vec<Detection> = Vec::new();
    let mut seen: std::collections::HashMap<[u64; 6], usize> = std::collections::HashMap::new();
    for (number, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || (request.format == ImportFormat::Boxmot && line.starts_with('#')) {
            continue;
        }
        let error = |message: String| InputError::line(path, number + 1, message);
        let fields = text::fields(line);
        let (needed, names) = match request.format {
            ImportFormat::Boxmot => (6, "frame x1 y1 x2 y2 conf [cls]"),
            _ => (7, "frame,id,x,y,w,h,score"),
        };
        if fields.len() < needed {
            return Err(error(format!("expected at least {needed} columns ({names}), found {}", fields.len())));
        }
        let values: [f64; 7] = text::finite_numbers(&fields).map_err(|(column, field)| {
            error(format!("column {column} is not a finite number: {}", mottrack_core::error::quote_str(field)))
        })?;
        let (frame, tlwh, score) = match request.format {
            ImportFormat::Boxmot => {
                let [frame, x1, y1, x2, y2, score, _] = values;
                (frame, [x1, y1, x2 - x1, y2 - y1], score)
            }
            _ => {
                let [frame, _, x, y, w, h, score] = values;
                (frame, [x, y, w, h], score)
            }
        };
        if frame.fract() != 0.0 || frame < 1.0 || frame > f64::from(request.length) {
            return Err(error(format!("frame {frame} is not a whole number in 1..={} (seqLength)", request.length)));
        }
        if tlwh[2] <= 0.0 || tlwh[3] <= 0.0 {
            return Err(error(format!("the box has width {} and height {}; both must be positive", tlwh[2], tlwh[3])));
        }
        let key = [frame, tlwh[0], tlwh[1], tlwh[2], tlwh[3], score].map(f64::to_bits);
        if let Some(first) = seen.insert(key, number + 1) {
            return Err(error(format!("the same detection as line {first} (frame, box and score); remove duplicates")));
        }
        found.push((frame as u32, tlwh, score, number + 1));
    }
    Ok(found)
}

/// A whitespace- (or comma-) separated text matrix, `#` lines skipped (BoxMOT's embeddings).
fn read_text_matrix(path: &Path) -> Result<(usize, usize, Vec<f64>), InputError> {
    let text = text::read_string(path, |e| format!("cannot read the embeddings: {e}"))?;
    let (mut rows, mut columns, mut values) = (0, None, Vec::new());
    for (number, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let before = values.len();
        for field in line.split(|c: char| c == ',' || c.is_whitespace()).filter(|f| !f.is_empty()) {
            let value = field.parse::<f64>().map_err(|_| {
                InputError::line(path, number + 1, format!("not a number: {}", mottrack_core::error::quote_str(field)))
            })?;
            values.push(value);
        }
        let width = values.len() - before;
        match columns {
            None => columns = Some(width),
            Some(expected) if expected != width => {
                return Err(InputError::line(
                    path,
                    number + 1,
                    format!("{width} values, but the first row has {expected}"),
                ));
            }
            _ => {}
        }
        rows += 1;
    }
    Ok((rows, columns.unwrap_or(0), values))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(dir: &Path, format: ImportFormat, detections: &str, features: Option<(&str, &[u8])>) -> ImportRequest {
        std::fs::write(dir.join("det.txt"), detections).unwrap();
        let features = features.map(|(name, bytes)| {
            std::fs::write(dir.join(name), bytes).unwrap();
            dir.join(name)
        });
        ImportRequest { format, detections: dir.join("det.txt"), features, length: 3, output: dir.join("out/S.npy") }
    }

    #[test]
    fn boxmot_corners_become_boxes_and_rows_are_sorted_by_frame() {
        let dir = tempfile::tempdir().unwrap();
        let text = "# source\n2 10 20 14 30 0.9 0\n1 0 0 2 4 0.5 0\n";
        let r = request(dir.path(), ImportFormat::Boxmot, text, Some(("e.txt", b"1 2\n3 4\n")));
        let imported = import(&r).unwrap();
        assert_eq!((imported.rows, imported.dimension), (2, 2));
        let (rows, columns, values) = npy::read_matrix(&r.output).unwrap();
        assert_eq!((rows, columns), (2, 12));
        assert_eq!(&values[..12], &[1.0, -1.0, 0.0, 0.0, 2.0, 4.0, 0.5, -1.0, -1.0, -1.0, 3.0, 4.0]);
        assert_eq!(&values[12..18], &[2.0, -1.0, 10.0, 20.0, 4.0, 10.0]);
        let sidecar = std::fs::read_to_string(&imported.sidecar).unwrap();
        assert!(sidecar.contains("format = \"boxmot\"") && sidecar.contains("rows = 2"), "{sidecar}");
    }

    #[test]
    fn bad_inputs_name_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            ("1,-1,0,0,2,4,0.9\n4,-1,0,0,2,4,0.9\n", "det.txt:2: frame 4 is not a whole number in 1..=3"),
            ("1,-1,0,0,2,4,0.9\n1,-1,0,0,2,4,0.9\n", "det.txt:2: the same detection as line 1"),
            ("1,-1,0,0,2,inf,0.9\n", "det.txt:1: column 6 is not a finite number"),
            ("1,-1,0,0,0,4,0.9\n", "det.txt:1: the box has width 0"),
        ];
        for (text, expected) in cases {
            let error = import(&request(dir.path(), ImportFormat::Mot, text, None)).unwrap_err().to_string();
            assert!(error.contains(expected), "{error}");
        }
        let features = npy::matrix_bytes(2, &[1.0, 2.0]);
        let r =
            request(dir.path(), ImportFormat::Mot, "1,-1,0,0,2,4,0.9\n2,-1,0,0,2,4,0.9\n", Some(("f.npy", &features)));
        let error = import(&r).unwrap_err().to_string();
        assert!(error.contains("has 2 detections but") && error.contains("f.npy has 1 embedding rows"), "{error}");
        assert!(!r.output.exists(), "nothing is written on an error");
    }

    #[test]
    fn half_precision_embeddings_are_read_exactly() {
        // A <f2 matrix of 1.0 (0x3c00) and -2.5 (0xc100).
        let header = "{'descr': '<f2', 'fortran_order': False, 'shape': (2, 1), }";
        let mut bytes = Vec::new();
        bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
        bytes.extend_from_slice(&(header.len() as u16 + 1).to_le_bytes());
        bytes.extend_from_slice(header.as_bytes());
        bytes.push(b'\n');
        bytes.extend_from_slice(&[0x00, 0x3c, 0x00, 0xc1]);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("h.npy"), &bytes).unwrap();
        assert_eq!(npy::read_matrix(&dir.path().join("h.npy")).unwrap(), (2, 1, vec![1.0, -2.5]));
    }
}

//! Checking a `.npy` detection file: [`DetectionIndex::check`] validates every row and keeps
//! where each frame's rows are.

use super::decoder::RowDecoder;
use super::{DetectionRow, Features, Layout};
use crate::io::map::{self, Map};
use crate::io::npy::{NpyHeader, read_full};
use mottrack_core::error::InputError;
use std::path::{Path, PathBuf};

/// The bytes a stream reads at once when its next frame continues a file sorted by frame:
/// about 60 frames of a bundled sequence, a few of a MOT17 one. The check reads through a
/// block of the same size, which the first stream after it then takes as its window
/// ([`DetectionIndex::take_spare`]). At most 64 KiB, these buffers share the allocator's
/// pages with other small buffers instead of each taking (and faulting in) a large page:
/// that costs more than the extra reads.
pub(crate) const WINDOW: usize = 64 << 10;

/// A file's size and modification time: what tells a checked file from a rewritten one.
pub type Stamp = (u64, Option<std::time::SystemTime>);

/// The [`Stamp`] of an open file (`None` when it cannot be read).
pub(super) fn stamp_of(file: &std::fs::File) -> Option<Stamp> {
    file.metadata().ok().map(|metadata| stamp(&metadata))
}

/// The [`Stamp`] of the file now at `path` (`None` when there is none).
pub(super) fn stamp_at(path: &Path) -> Option<Stamp> {
    std::fs::metadata(path).ok().map(|metadata| stamp(&metadata))
}

fn stamp(metadata: &std::fs::Metadata) -> Stamp {
    (metadata.len(), metadata.modified().ok())
}

/// A run of consecutive matrix rows of one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Run {
    /// The 0-based matrix index of the first row.
    pub first: usize,
    /// How many rows.
    pub(crate) count: usize,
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
    pub(crate) decoder: RowDecoder,
    /// Where the matrix data starts in the file.
    pub(crate) data_offset: u64,
    /// `runs[f - 1]`: frame f's rows, in file order.
    pub(crate) runs: Vec<Vec<Run>>,
    /// The number of detections.
    pub(crate) count: usize,
    /// The highest detection confidence (`None` without detections).
    pub max_confidence: Option<f64>,
    /// The file's size and modification time when it was checked; a stream refuses a file
    /// that no longer has them (`None`: checked from bytes in memory, nothing to compare).
    pub(crate) stamp: Option<Stamp>,
    /// The checked rows, when kept ([`DetectionIndex::check_holding`]): streams decode these
    /// instead of reading the file again.
    pub(crate) held: Option<std::sync::Arc<Held>>,
    /// The block the check read through (when it held no rows), until a stream takes it.
    pub(crate) spare: std::sync::Arc<std::sync::Mutex<Vec<u8>>>,
}

/// The rows of a checked file kept in memory: every row's bytes, or only those of its
/// leading columns (frame, id, box, confidence) when no feature was checked; or a map of the
/// file ([`crate::io::map`]).
#[derive(Debug)]
pub(crate) struct Held {
    kept: Kept,
    /// The bytes kept per row.
    pub(crate) row_bytes: usize,
}

#[derive(Debug)]
enum Kept {
    /// The rows' bytes, copied by the check.
    Copied(Vec<u8>),
    /// The mapped file, whose rows start at `data_offset`.
    Mapped { map: Map, data_offset: usize },
}

impl Held {
    /// The bytes of `count` rows from the 0-based matrix index `first` on.
    pub(crate) fn rows(&self, first: usize, count: usize) -> &[u8] {
        let (bytes, offset) = match &self.kept {
            Kept::Copied(bytes) => (&bytes[..], 0),
            Kept::Mapped { map, data_offset } => (map.bytes(), *data_offset),
        };
        let start = offset + first * self.row_bytes;
        &bytes[start..start + count * self.row_bytes]
    }

    /// The mapped file, when the rows are a map of it: bytes that may have changed since
    /// the check, to be decoded as read ones.
    pub(crate) fn mapped(&self) -> Option<&std::fs::File> {
        match &self.kept {
            Kept::Copied(_) => None,
            Kept::Mapped { map, .. } => Some(map.file()),
        }
    }
}

/// Where [`DetectionIndex::check_rows`] takes the matrix's rows from.
enum Rows<'a, R> {
    /// Read through a block.
    Read(&'a mut R),
    /// The bytes from the first row on (a map of the file), decoded in place.
    Bytes(&'a [u8]),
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
        Self::check_holding(path, length, dimension, features, |_| false, visit)
    }

    /// [`DetectionIndex::check`], keeping the checked rows in memory when `hold`, told the
    /// bytes that takes (every row's, or only its leading columns' without features), says
    /// so: the file is then read once, and its streams read nothing
    /// ([`DetectionIndex::is_held`]).
    pub fn check_holding(
        path: &Path,
        length: u32,
        dimension: usize,
        features: Features,
        hold: impl FnOnce(u64) -> bool,
        visit: impl FnMut(&DetectionRow),
    ) -> Result<Self, InputError> {
        Self::check_mapping(path, length, dimension, features, map::enabled(), hold, visit)
    }

    /// [`DetectionIndex::check_holding`], through a map of the file when `mapping` and
    /// [`Map::of`] gives one: the index then holds the map, whatever `hold` says.
    pub(crate) fn check_mapping(
        path: &Path,
        length: u32,
        dimension: usize,
        features: Features,
        mapping: bool,
        hold: impl FnOnce(u64) -> bool,
        visit: impl FnMut(&DetectionRow),
    ) -> Result<Self, InputError> {
        let mut file = crate::io::entry::open_input(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                InputError::file(path, "detection file not found (expected <detections>/<SEQ>.npy)")
            } else {
                InputError::file(path, format!("cannot read detection file: {e}"))
            }
        })?;
        let stamp = stamp_of(&file);
        let file_length = stamp.map_or(u64::MAX, |(length, _)| length);
        let mapped = stamp.filter(|_| mapping).and_then(|(length, _)| Map::of(&file, path, length));
        let header = match &mapped {
            Some(map) => NpyHeader::read(path, &mut map.bytes())?,
            None => NpyHeader::read(path, &mut file)?,
        };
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
        if let Some(map) = mapped {
            let data_offset = usize::try_from(header.data_offset).unwrap_or(usize::MAX);
            let data = map.bytes().get(data_offset..).unwrap_or(&[]);
            let mut index =
                Self::check_rows(path, &header, Rows::<&[u8]>::Bytes(data), length, dimension, features, None, visit)?;
            let kept = Kept::Mapped { map, data_offset };
            index.held = Some(std::sync::Arc::new(Held { kept, row_bytes: header.row_bytes() }));
            index.stamp = stamp;
            return Ok(index);
        }
        let kept_row_bytes = if features == Features::None {
            header.element.size() * Self::layout(path, header.columns, dimension)?.leading_columns()
        } else {
            header.row_bytes()
        };
        let mut held = (stamp.is_some() && hold((header.rows as u64).saturating_mul(kept_row_bytes as u64)))
            .then(|| (Vec::new(), kept_row_bytes));
        let rows = Rows::Read(&mut file);
        let mut index = Self::check_rows(path, &header, rows, length, dimension, features, held.as_mut(), visit)?;
        index.held = held.map(|(bytes, row_bytes)| std::sync::Arc::new(Held { kept: Kept::Copied(bytes), row_bytes }));
        index.stamp = stamp;
        Ok(index)
    }

    /// True when the checked bytes are kept in memory ([`DetectionIndex::check_holding`]).
    pub fn is_held(&self) -> bool {
        self.held.is_some()
    }

    /// [`DetectionIndex::check`] on the matrix that `reader` holds after `header`.
    #[cfg(test)]
    pub(crate) fn check_stream(
        path: &Path,
        header: &NpyHeader,
        reader: &mut impl std::io::Read,
        length: u32,
        dimension: usize,
        features: Features,
        visit: impl FnMut(&DetectionRow),
    ) -> Result<Self, InputError> {
        Self::check_rows(path, header, Rows::Read(reader), length, dimension, features, None, visit)
    }

    /// [`DetectionIndex::check_stream`] on `rows`, appending to `keep.0` the first `keep.1`
    /// bytes of every row checked.
    #[allow(clippy::too_many_arguments)]
    fn check_rows<R: std::io::Read>(
        path: &Path,
        header: &NpyHeader,
        mut source: Rows<'_, R>,
        length: u32,
        dimension: usize,
        features: Features,
        mut keep: Option<&mut (Vec<u8>, usize)>,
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
        // In place from bytes: one block of every row they hold.
        let in_place = matches!(source, Rows::Bytes(_));
        let block_rows = if in_place { rows.max(1) } else { (WINDOW / row_bytes.max(1)).clamp(1, rows) };
        // Read without held rows: as large as a stream's window over small frames, for the
        // stream to take.
        let spare = if keep.is_some() || in_place { 0 } else { WINDOW.min(rows * row_bytes) };
        let mut block = if in_place { Vec::new() } else { vec![0_u8; (block_rows * row_bytes).max(spare)] };
        if let Some((kept, width)) = keep.as_deref_mut() {
            // Reserved after the small buffers above: a large allocation placed before them
            // pushes them into memory no earlier allocation touched (one more page fault).
            kept.reserve_exact(rows * *width);
        }
        let mut start = 0;
        while start < rows {
            let wanted = block_rows.min(rows - start);
            let (got, block): (usize, &[u8]) = match &mut source {
                Rows::Bytes(bytes) => (bytes.len().min(rows * row_bytes), bytes),
                Rows::Read(reader) => {
                    let got = read_full(&mut **reader, &mut block[..wanted * row_bytes])
                        .map_err(|e| InputError::file(path, format!("cannot read detection file: {e}")))?;
                    (got, &block[..])
                }
            };
            let complete = got / row_bytes;
            for (offset, bytes) in block[..complete * row_bytes].chunks_exact(row_bytes).enumerate() {
                let index = start + offset;
                let (frame, row) = decoder.check(index, bytes)?;
                if let Some((kept, width)) = keep.as_deref_mut() {
                    kept.extend_from_slice(&bytes[..*width]);
                }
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
            held: None,
            spare: std::sync::Arc::new(std::sync::Mutex::new(if keep.is_some() { Vec::new() } else { block })),
        })
    }

    /// The check's block, for the first stream to take as its window (empty afterwards, and
    /// when the check held its rows).
    pub(crate) fn take_spare(&self) -> Vec<u8> {
        self.spare.lock().map(|mut spare| std::mem::take(&mut *spare)).unwrap_or_default()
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
    pub(crate) fn max_frame_rows(&self) -> usize {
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

//! Reading a checked detection file one frame at a time: a job's memory holds one window of
//! the file and one frame's rows and features, whatever the length of the sequence.
//!
//! Each frame's runs of rows ([`DetectionIndex::runs`]) are read with positioned reads into
//! a window reused from frame to frame ([`WINDOW`] bytes, or one frame if that is larger,
//! so that a sorted file of small frames takes one read for many frames), and decoded by
//! the same row decoder that checked them. A file
//! replaced or rewritten since it was checked is refused when the stream opens
//! (size or modification time differ) or, failing that, when a row no longer decodes to the
//! frame the check found it in. Rows the check kept in memory
//! ([`DetectionIndex::check_holding`]) or mapped ([`crate::io::map`]) are decoded in place,
//! with no read; a map's rows are refused as read ones are when the file changed.

use super::index::{DetectionIndex, Stamp, WINDOW, stamp_at, stamp_of};
use super::{DetectionRow, Features, Frame, FrameSource};
use mottrack_core::error::InputError;
use std::path::Path;

/// Bytes read at an offset: a file, or the bytes of a matrix in memory.
pub trait ReadAt {
    /// Fills `buffer` with the bytes at `offset`.
    fn read_exact_at(&self, buffer: &mut [u8], offset: u64) -> std::io::Result<()>;

    /// The source's [`Stamp`] now (`None` for bytes in memory, which cannot change).
    fn stamp(&self) -> Option<Stamp>;
}

impl ReadAt for std::fs::File {
    fn read_exact_at(&self, buffer: &mut [u8], offset: u64) -> std::io::Result<()> {
        std::os::unix::fs::FileExt::read_exact_at(self, buffer, offset)
    }

    fn stamp(&self) -> Option<Stamp> {
        stamp_of(self)
    }
}

impl ReadAt for [u8] {
    fn read_exact_at(&self, buffer: &mut [u8], offset: u64) -> std::io::Result<()> {
        let start = usize::try_from(offset).unwrap_or(usize::MAX);
        let bytes = start.checked_add(buffer.len()).and_then(|end| self.get(start..end));
        let bytes = bytes.ok_or_else(|| std::io::Error::from(std::io::ErrorKind::UnexpectedEof))?;
        buffer.copy_from_slice(bytes);
        Ok(())
    }

    fn stamp(&self) -> Option<Stamp> {
        None
    }
}

/// A [`FrameSource`] over a checked file: one window of it in memory at a time.
#[derive(Debug)]
pub struct DetectionStream<'a, R: ReadAt + ?Sized> {
    index: &'a DetectionIndex,
    features: Features,
    source: &'a R,
    /// Bytes of the file from `window_offset` on (`window_len` of them valid).
    window: Vec<u8>,
    window_offset: u64,
    window_len: usize,
    rows: Vec<DetectionRow>,
    rows_features: Vec<f32>,
    features64: Vec<f64>,
    /// The mapped file held no longer has the checked stamp: every frame is refused.
    stale: bool,
}

impl DetectionIndex {
    /// The checked file, opened for a stream over it (kept open by the caller for the
    /// stream's lifetime); refused when its size or modification time changed since the check.
    pub fn open(&self) -> Result<std::fs::File, InputError> {
        let path = &self.path;
        let file = crate::io::entry::open_input(path)
            .map_err(|e| InputError::file(path, format!("cannot read detection file: {e}")))?;
        if stamp_of(&file) != self.stamp {
            return Err(changed(path));
        }
        Ok(file)
    }
}

impl DetectionIndex {
    /// A stream over the bytes held since the check ([`DetectionIndex::check_holding`]),
    /// `None` when they were not kept (then [`DetectionIndex::open`] the file).
    /// A map of the file ([`crate::io::map`]) is refused by the stream's first frame, before
    /// any page of it is touched, when the mapped file (truncated, rewritten) or the file now
    /// at its path (replaced) no longer has the checked stamp, as [`DetectionIndex::open`]
    /// refuses it.
    pub fn held_stream(&self, features: Features) -> Option<DetectionStream<'_, [u8]>> {
        let held = self.held.as_ref()?;
        let mut stream = DetectionStream::new(self, &[][..], features);
        stream.stale =
            held.mapped().is_some_and(|file| stamp_of(file) != self.stamp || stamp_at(&self.path) != self.stamp);
        Some(stream)
    }
}

fn changed(path: &Path) -> InputError {
    InputError::file(path, "the detection file changed after it was checked; run again")
}

impl<'a, R: ReadAt + ?Sized> DetectionStream<'a, R> {
    /// A stream of `index`'s frames read from `source` (the file [`DetectionIndex::open`]
    /// gives, or the matrix bytes the index was checked on), decoding `features` of each row (at most what
    /// the check validated).
    pub fn new(index: &'a DetectionIndex, source: &'a R, features: Features) -> Self {
        let features = features.min(index.decoder.features());
        let most = index.max_frame_rows();
        let dimension = index.decoder.kept_dimension(features);
        Self {
            index,
            features,
            source,
            // Held bytes are decoded in place.
            window: if index.held.is_some() {
                Vec::new()
            } else {
                let size = (most * index.decoder.row_bytes()).max(WINDOW.min(index.len() * index.decoder.row_bytes()));
                // The check's block when it is large enough (its bytes are never read before
                // being overwritten).
                let mut window = index.take_spare();
                if window.capacity() < size {
                    window = vec![0; size];
                }
                window.resize(size, 0);
                window
            },
            window_offset: 0,
            window_len: 0,
            rows: Vec::with_capacity(most),
            rows_features: Vec::with_capacity(if features == Features::Float32 { most * dimension } else { 0 }),
            features64: Vec::with_capacity(if features == Features::Float64 { most * dimension } else { 0 }),
            stale: false,
        }
    }
}

impl<R: ReadAt + ?Sized> FrameSource for DetectionStream<'_, R> {
    fn path(&self) -> &Path {
        &self.index.path
    }

    fn length(&self) -> u32 {
        self.index.length
    }

    fn frame(&mut self, frame: u32) -> Result<Frame<'_>, InputError> {
        let index = self.index;
        let decoder = &index.decoder;
        let row_bytes = decoder.row_bytes();
        self.rows.clear();
        self.rows_features.clear();
        self.features64.clear();
        let runs = frame.checked_sub(1).and_then(|f| index.runs.get(f as usize)).map_or(&[][..], Vec::as_slice);
        if self.stale {
            return Err(changed(&index.path));
        }
        let data_end = index.data_offset + (index.len() * row_bytes) as u64;
        for run in runs {
            let length = run.count * row_bytes;
            if let Some(held) = &index.held {
                // A map's bytes are the file's now: each row's frame is checked again, and
                // its values as [`RowDecoder::decode`] checks held ones (the features it keeps).
                let mapped = held.mapped().is_some();
                for (k, bytes) in held.rows(run.first, run.count).chunks_exact(held.row_bytes).enumerate() {
                    let position = self.rows.len();
                    let (found, row) = decoder.decode(
                        run.first + k,
                        bytes,
                        position,
                        self.features,
                        true,
                        &mut self.rows_features,
                        &mut self.features64,
                    )?;
                    if mapped && found != frame {
                        return Err(changed(&index.path));
                    }
                    self.rows.push(row);
                }
                continue;
            }
            let offset = index.data_offset + (run.first * row_bytes) as u64;
            let inside =
                offset >= self.window_offset && offset + length as u64 <= self.window_offset + self.window_len as u64;
            if !inside {
                // Reading on from where the window ends (a file sorted by frame): the run and
                // what follows it, up to the window's size and the end of the rows. Anywhere
                // else (a file in another order, whose frames' rows lie far apart): the run
                // alone, so that a scattered file is not read many times over.
                let window_end = self.window_offset + self.window_len as u64;
                let onward = self.window_len == 0 || (offset >= self.window_offset && offset <= window_end);
                let wanted = if onward {
                    (data_end.saturating_sub(offset) as usize).min(self.window.len()).max(length)
                } else {
                    length
                };
                // Until the read succeeds, the window holds nothing valid.
                self.window_len = 0;
                self.source.read_exact_at(&mut self.window[..wanted], offset).map_err(|e| match e.kind() {
                    std::io::ErrorKind::UnexpectedEof => changed(&index.path),
                    _ => InputError::file(&index.path, format!("cannot read detection file: {e}")),
                })?;
                (self.window_offset, self.window_len) = (offset, wanted);
            }
            let start = (offset - self.window_offset) as usize;
            for (k, bytes) in self.window[start..start + length].chunks_exact(row_bytes).enumerate() {
                let position = self.rows.len();
                let (found, row) = decoder.decode(
                    run.first + k,
                    bytes,
                    position,
                    self.features,
                    false,
                    &mut self.rows_features,
                    &mut self.features64,
                )?;
                if found != frame {
                    return Err(changed(&index.path));
                }
                self.rows.push(row);
            }
        }
        Ok(Frame::new(&self.rows, &self.rows_features, &self.features64, decoder.kept_dimension(self.features)))
    }

    fn finish(&mut self) -> Result<(), InputError> {
        let mapped = self.index.held.as_ref().and_then(|held| held.mapped());
        match mapped.map(stamp_of).unwrap_or_else(|| self.source.stamp()) {
            Some(now) if Some(now) != self.index.stamp => Err(changed(&self.index.path)),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::DetectionFile;
    use super::super::index::Run;
    use super::*;
    use crate::io::npy::{Element, NpyHeader};

    /// Frame, -1, box, confidence, then a 2-value feature (`a`, 1).
    fn row(frame: f64, a: f64) -> Vec<f64> {
        vec![frame, -1.0, a, 20.0, 30.0, 60.0, 0.5 + a / 100.0, a, 1.0]
    }

    fn checked(rows: &[Vec<f64>], length: u32) -> (DetectionIndex, Vec<u8>) {
        let bytes: Vec<u8> = rows.concat().iter().flat_map(|v| v.to_le_bytes()).collect();
        let header = NpyHeader { rows: rows.len(), columns: 9, element: Element::F8, data_offset: 0 };
        let index = DetectionIndex::check_stream(
            Path::new("d.npy"),
            &header,
            &mut &bytes[..],
            length,
            2,
            Features::Float32,
            |_| {},
        )
        .unwrap();
        (index, bytes)
    }

    #[test]
    fn frames_stream_in_file_order_from_runs_of_an_unsorted_file() {
        let rows = [row(2.0, 1.0), row(1.0, 2.0), row(1.0, 3.0), row(2.0, 4.0), row(1.0, 5.0)];
        let (index, bytes) = checked(&rows, 3);
        assert_eq!(index.runs[0], [Run { first: 1, count: 2 }, Run { first: 4, count: 1 }]);
        assert_eq!(index.runs[1], [Run { first: 0, count: 1 }, Run { first: 3, count: 1 }]);
        assert!(index.runs[2].is_empty());
        assert_eq!((index.len(), index.max_frame_rows(), index.max_confidence), (5, 3, Some(0.55)));
        let whole = DetectionFile::from_matrix(Path::new("d.npy"), 5, 9, &rows.concat(), 3, 2).unwrap();
        let mut stream = DetectionStream::new(&index, &bytes[..], Features::Float32);
        for frame in [1, 2, 3, 1] {
            let streamed = stream.frame(frame).unwrap();
            let held = whole.frame(frame);
            assert_eq!(streamed.rows, held.rows);
            let xs: Vec<f64> = streamed.rows.iter().map(|r| r.tlwh.x).collect();
            let expected: &[f64] = match frame {
                1 => &[2.0, 3.0, 5.0],
                2 => &[1.0, 4.0],
                _ => &[],
            };
            assert_eq!(xs, expected, "frame {frame}: file order");
            for (position, r) in streamed.rows.iter().enumerate() {
                assert_eq!(r.feature_index, position);
                assert_eq!(streamed.feature(r), held.feature(r));
                let a = r.tlwh.x as f32;
                let norm = (a * a + 1.0).sqrt();
                assert_eq!(streamed.feature(r), [a / norm, 1.0 / norm]);
            }
        }
    }

    /// Bytes in memory that count the reads made of them and the bytes those read.
    struct Counted<'a> {
        bytes: &'a [u8],
        reads: std::cell::Cell<usize>,
        volume: std::cell::Cell<usize>,
    }

    impl<'a> Counted<'a> {
        fn new(bytes: &'a [u8]) -> Self {
            Self { bytes, reads: Default::default(), volume: Default::default() }
        }
    }

    impl ReadAt for Counted<'_> {
        fn read_exact_at(&self, buffer: &mut [u8], offset: u64) -> std::io::Result<()> {
            self.reads.set(self.reads.get() + 1);
            self.volume.set(self.volume.get() + buffer.len());
            self.bytes.read_exact_at(buffer, offset)
        }

        fn stamp(&self) -> Option<Stamp> {
            None
        }
    }

    /// Streams frames `1..=frames` of `rows`, then the frames `again`, checking each against
    /// the whole file in memory: the file's size, the reads made and the bytes they read.
    fn stream_counted(rows: &[Vec<f64>], frames: u32, again: &[u32]) -> (usize, usize, usize) {
        let (index, bytes) = checked(rows, frames);
        let source = Counted::new(&bytes);
        let whole = DetectionFile::from_matrix(Path::new("d.npy"), rows.len(), 9, &rows.concat(), frames, 2).unwrap();
        let mut stream = DetectionStream::new(&index, &source, Features::Float32);
        for frame in (1..=frames).chain(again.iter().copied()) {
            assert_eq!(stream.frame(frame).unwrap().rows, whole.frame(frame).rows, "frame {frame}");
        }
        (bytes.len(), source.reads.get(), source.volume.get())
    }

    #[test]
    fn one_read_serves_the_frames_a_window_holds() {
        // 3000 frames of two 72-byte rows, sorted: 432 000 bytes, two windows' worth.
        let rows: Vec<Vec<f64>> = (0..6000).map(|i| row(f64::from(i / 2 + 1), f64::from(i % 7))).collect();
        let (size, reads, _) = stream_counted(&rows, 3000, &[]);
        assert_eq!(reads, size.div_ceil(WINDOW));
        // Going back reads that frame's run alone, and still decodes the same rows.
        let (_, reads, _) = stream_counted(&rows, 3000, &[1]);
        assert_eq!(reads, size.div_ceil(WINDOW) + 1);
    }

    #[test]
    fn a_file_in_another_order_is_read_about_once() {
        // 6000 rows of 3000 frames in a scattered order (row i is in frame 1 + 1777 i mod
        // 3000): every frame's two rows lie far apart.
        let rows: Vec<Vec<f64>> = (0..6000).map(|i| row(f64::from(1 + (i * 1777) % 3000), f64::from(i % 7))).collect();
        let (size, _, read) = stream_counted(&rows, 3000, &[]);
        assert!(read <= 2 * size, "{read} bytes read of a {size}-byte file");
    }

    #[test]
    fn a_file_changed_after_its_check_is_refused_not_misread() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("S.npy");
        let write = |rows: &[Vec<f64>]| write_npy(&path, rows);
        write(&[row(1.0, 1.0), row(2.0, 2.0)]);
        let index = DetectionIndex::check(&path, 2, 2, Features::Float32, |_| {}).unwrap();
        let file = index.open().unwrap();
        let mut stream = DetectionStream::new(&index, &file, Features::Float32);
        assert_eq!(stream.frame(2).unwrap().rows.len(), 1);
        stream.finish().unwrap();
        // Rewritten in place while a job reads it (same inode and size, new time): the
        // stream's end refuses it, so a result never mixes two versions of the file.
        std::thread::sleep(std::time::Duration::from_millis(20));
        let bytes = std::fs::read(&path).unwrap();
        std::io::Write::write_all(&mut std::fs::OpenOptions::new().write(true).open(&path).unwrap(), &bytes).unwrap();
        let error = stream.finish().unwrap_err();
        assert!(error.to_string().contains("changed after it was checked"), "{error}");
        // Same size, other frames: the stamp or the frame check catches it.
        std::thread::sleep(std::time::Duration::from_millis(20));
        write(&[row(2.0, 1.0), row(1.0, 2.0)]);
        let refused = match index.open() {
            Err(error) => error,
            Ok(file) => DetectionStream::new(&index, &file, Features::Float32).frame(1).unwrap_err(),
        };
        assert!(refused.to_string().contains("changed after it was checked; run again"), "{refused}");
        // With the stamp of the new file, the frame check still refuses the moved rows.
        let stale = DetectionIndex { stamp: index_stamp(&path), ..index.clone() };
        let file = stale.open().unwrap();
        let error = DetectionStream::new(&stale, &file, Features::Float32).frame(1).unwrap_err();
        assert!(error.to_string().contains("changed after it was checked"), "{error}");
        std::fs::write(&path, b"short").unwrap();
        let truncated = DetectionIndex { stamp: index_stamp(&path), ..index };
        let file = truncated.open().unwrap();
        let error = DetectionStream::new(&truncated, &file, Features::Float32).frame(1).unwrap_err();
        assert!(error.to_string().contains("changed after it was checked"), "{error}");
    }

    /// Writes `rows` as a float64 `.npy` at `path`.
    fn write_npy(path: &Path, rows: &[Vec<f64>]) {
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        let mut dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, 9), }}", rows.len());
        while (10 + dict.len() + 1) % 64 != 0 {
            dict.push(' ');
        }
        dict.push('\n');
        bytes.extend_from_slice(&(dict.len() as u16).to_le_bytes());
        bytes.extend_from_slice(dict.as_bytes());
        bytes.extend(rows.concat().iter().flat_map(|v| v.to_le_bytes()));
        std::fs::write(path, bytes).unwrap();
    }

    #[test]
    fn held_rows_stream_as_the_file_does_and_read_nothing() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("S.npy");
        let rows = [row(2.0, 1.0), row(1.0, 2.0), row(1.0, 3.0), row(2.0, 4.0), row(3.0, 5.0)];
        write_npy(&path, &rows);
        for features in [Features::None, Features::Float32, Features::Float64] {
            let streamed = DetectionIndex::check(&path, 3, 2, features, |_| {}).unwrap();
            let mut asked = None;
            let held = DetectionIndex::check_holding(
                &path,
                3,
                2,
                features,
                |bytes| {
                    asked = Some(bytes);
                    true
                },
                |_| {},
            )
            .unwrap();
            // Without features only the seven leading columns of each row are kept.
            let width = if features == Features::None { 7 * 8 } else { 9 * 8 };
            assert_eq!(asked, Some(5 * width as u64), "{features:?}");
            assert!(held.is_held() && !streamed.is_held());
            let file = streamed.open().unwrap();
            let mut from_file = DetectionStream::new(&streamed, &file, features);
            let mut from_memory = held.held_stream(features).unwrap();
            for frame in [1, 2, 3, 2] {
                let (a, b) = (from_file.frame(frame).unwrap(), from_memory.frame(frame).unwrap());
                assert_eq!(a.rows, b.rows, "{features:?} frame {frame}");
                for r in a.rows {
                    assert_eq!(a.feature(r), b.feature(r));
                    assert_eq!(a.feature64(r), b.feature64(r));
                }
            }
        }
        let held = DetectionIndex::check_holding(&path, 3, 2, Features::Float32, |_| true, |_| {}).unwrap();
        let refused = DetectionIndex::check_holding(&path, 3, 2, Features::Float32, |_| false, |_| {}).unwrap();
        assert!(!refused.is_held() && refused.held_stream(Features::Float32).is_none());
        // The file gone, the held rows still stream.
        std::fs::remove_file(&path).unwrap();
        assert_eq!(held.held_stream(Features::Float32).unwrap().frame(1).unwrap().rows.len(), 2);
    }

    #[test]
    fn a_mapped_file_checks_and_streams_as_the_read_one() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("S.npy");
        let rows = [row(2.0, 1.0), row(1.0, 2.0), row(1.0, 3.0), row(2.0, 4.0), row(3.0, 5.0)];
        write_npy(&path, &rows);
        for features in [Features::None, Features::Float32, Features::Float64] {
            let check = |mapping| {
                let mut seen = Vec::new();
                let index = DetectionIndex::check_mapping(&path, 3, 2, features, mapping, |_| false, |r| seen.push(*r));
                (index.unwrap(), seen)
            };
            let ((read, read_rows), (mapped, mapped_rows)) = (check(false), check(true));
            assert!(mapped.is_held() && !read.is_held() && mapped.held.as_ref().unwrap().mapped().is_some());
            assert_eq!(
                (read_rows, &read.runs, read.max_confidence),
                (mapped_rows, &mapped.runs, mapped.max_confidence)
            );
            let file = read.open().unwrap();
            let mut from_file = DetectionStream::new(&read, &file, features);
            let mut from_map = mapped.held_stream(features).unwrap();
            for frame in [1, 2, 3, 2] {
                let (a, b) = (from_file.frame(frame).unwrap(), from_map.frame(frame).unwrap());
                assert_eq!(a.rows, b.rows, "{features:?} frame {frame}");
                for r in a.rows {
                    assert_eq!((a.feature(r), a.feature64(r)), (b.feature(r), b.feature64(r)));
                }
            }
            from_map.finish().unwrap();
        }
        // Bad files fail the same way either way.
        let mut bad = row(2.0, 1.0);
        bad[3] = f64::INFINITY;
        write_npy(&path, &[row(1.0, 1.0), bad]);
        let mut bytes = std::fs::read(&path).unwrap();
        let error = |mapping| {
            DetectionIndex::check_mapping(&path, 3, 2, Features::Float32, mapping, |_| false, |_| {}).unwrap_err()
        };
        assert_eq!(error(true).to_string(), error(false).to_string());
        assert!(error(true).to_string().contains("row 2: non-finite value inf in column 4"), "{}", error(true));
        bytes.truncate(bytes.len() - 80);
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(error(true).to_string(), error(false).to_string());
        assert!(error(true).to_string().contains("truncated data"), "{}", error(true));
        std::fs::write(&path, &bytes[..40]).unwrap();
        assert_eq!(error(true).to_string(), error(false).to_string());
    }

    #[test]
    fn a_mapped_file_changed_after_its_check_is_refused_before_its_pages_are_read() {
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("S.npy");
        let rows = [row(1.0, 1.0), row(2.0, 2.0), row(3.0, 3.0)];
        let check = || DetectionIndex::check_mapping(&path, 3, 2, Features::Float32, true, |_| false, |_| {}).unwrap();
        let refused = |index: &DetectionIndex| {
            let error = index.held_stream(Features::Float32).unwrap().frame(1).unwrap_err();
            assert!(error.to_string().contains("changed after it was checked; run again"), "{error}");
        };
        // Truncated: refused by the stamp, before a page past the new end is touched (which
        // would raise SIGBUS).
        write_npy(&path, &rows);
        let index = check();
        std::fs::File::options().write(true).open(&path).unwrap().set_len(64).unwrap();
        refused(&index);
        // Replaced by another file at the path.
        write_npy(&path, &rows);
        let index = check();
        std::thread::sleep(std::time::Duration::from_millis(20));
        let other = temp.path().join("T.npy");
        write_npy(&other, &rows);
        std::fs::rename(&other, &path).unwrap();
        refused(&index);
        // Rewritten in place with other frames and the old stamp put back: the map shows the
        // new bytes, whose frames no longer match the check's.
        write_npy(&path, &rows);
        let index = check();
        let modified = std::fs::metadata(&path).unwrap().modified().unwrap();
        let rewrite = |rows: &[Vec<f64>]| {
            let mut bytes = Vec::new();
            write_npy(&other, rows);
            std::io::Read::read_to_end(&mut std::fs::File::open(&other).unwrap(), &mut bytes).unwrap();
            let mut file = std::fs::File::options().write(true).open(&path).unwrap();
            std::io::Write::write_all(&mut file, &bytes).unwrap();
            file.set_modified(modified).unwrap();
        };
        rewrite(&[row(2.0, 1.0), row(1.0, 2.0), row(3.0, 3.0)]);
        refused(&index);
        // Rewritten in place while streamed: its end refuses it.
        rewrite(&rows);
        let index = check();
        let mut stream = index.held_stream(Features::Float32).unwrap();
        assert_eq!(stream.frame(1).unwrap().rows.len(), 1);
        std::thread::sleep(std::time::Duration::from_millis(20));
        std::fs::write(&path, std::fs::read(&path).unwrap()).unwrap();
        let error = stream.finish().unwrap_err();
        assert!(error.to_string().contains("changed after it was checked"), "{error}");
    }

    fn index_stamp(path: &Path) -> Option<Stamp> {
        let metadata = std::fs::metadata(path).unwrap();
        Some((metadata.len(), metadata.modified().ok()))
    }
}

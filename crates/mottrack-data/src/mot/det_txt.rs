//! A sequence's own public detections, `<SEQ>/det/det.txt` (`frame,-1,x,y,w,h,conf,x,y,z`,
//! comma separated, as MOTChallenge ships them), read into the same
//! [`DetectionFile`] structure as the Deep SORT `.npy` files, without appearance features:
//! the input of trackers that need none (SORT, ByteTrack, OC-SORT).

use crate::io::detections::{DetectionFile, DetectionRow, MAX_COORDINATE};
use crate::mot::text;
use mottrack_core::error::{InputError, quote_str};
use mottrack_core::geometry::Tlwh;
use std::path::{Path, PathBuf};

/// `<sequence_dir>/det/det.txt`.
pub fn path(sequence_dir: &Path) -> PathBuf {
    sequence_dir.join("det").join("det.txt")
}

/// Reads and validates a det.txt for a sequence of `length` frames.
pub fn read(path: &Path, length: u32) -> Result<DetectionFile, InputError> {
    let text = text::read_string(path, |e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            "detection file not found (expected <SEQ>/det/det.txt)".to_string()
        } else {
            format!("cannot read detection file: {e}")
        }
    })?;
    parse(path, &text, length)
}

/// Parses the text of a det.txt (see [`read`]); blank lines are skipped. Binary data and
/// lines over 1 MiB are refused ([`crate::mot::text`]).
pub fn parse(path: &Path, text: &str, length: u32) -> Result<DetectionFile, InputError> {
    if text.as_bytes().contains(&0) {
        text::check(path, text.as_bytes())?;
    }
    let mut frames = vec![Vec::new(); length as usize];
    let mut index = 0;
    for (number, raw) in text.lines().enumerate() {
        if raw.len() > text::MAX_LINE_BYTES {
            return Err(InputError::line(
                path,
                number + 1,
                format!("line longer than {} bytes (1 MiB), not a MOTChallenge text file", text::MAX_LINE_BYTES),
            ));
        }
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let error = |message: String| InputError::line(path, number + 1, message);
        let fields = text::fields(line);
        if fields.len() < 7 {
            return Err(error(format!("expected at least 7 columns (frame,id,x,y,w,h,conf), found {}", fields.len())));
        }
        let values: [f64; 7] = text::finite_numbers(&fields).map_err(|(column, field)| {
            error(format!("column {column} must be a finite number, found {}", quote_str(field)))
        })?;
        let frame = values[0];
        if frame.fract() != 0.0 || frame < 1.0 || frame > f64::from(length) {
            return Err(error(format!("frame {frame} is outside the sequence's frames 1..={length}")));
        }
        let tlwh = Tlwh::new(values[2], values[3], values[4], values[5]);
        if !(tlwh.w > 0.0 && tlwh.h > 0.0) {
            return Err(error(format!("box width and height must be positive, found w={} h={}", tlwh.w, tlwh.h)));
        }
        if [tlwh.x, tlwh.y, tlwh.w, tlwh.h].iter().any(|v| v.abs() > MAX_COORDINATE) {
            return Err(error(format!("box coordinates lie beyond {MAX_COORDINATE:e} pixels")));
        }
        frames[frame as usize - 1].push(DetectionRow { tlwh, confidence: values[6], feature_index: index });
        index += 1;
    }
    Ok(DetectionFile::without_features(path, frames))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_motchallenge_layout_by_frame() {
        let text = "1,-1,10,20,30,60,0.9,-1,-1,-1\n3,-1,1,2,3,4,0.5,-1,-1,-1\n1,-1,5,5,5,5,0.1,-1,-1,-1\n";
        let file = parse(Path::new("det.txt"), text, 3).unwrap();
        assert_eq!(file.len(), 3);
        assert!(!file.has_features());
        assert_eq!(file.frames[0].len(), 2);
        assert_eq!(file.frames[0][1].confidence, 0.1);
        assert_eq!(file.frames[2][0].tlwh, Tlwh::new(1.0, 2.0, 3.0, 4.0));
        assert!(file.frame(1).feature(&file.frames[0][1]).is_empty());
        assert_eq!(file.frames[0][1].feature_index, 1, "the position in its frame");
    }

    #[test]
    fn bad_lines_are_named() {
        let error = parse(Path::new("d/det.txt"), "1,-1,1,1,1,1,1\n9,-1,1,1,1,1,1\n", 3).unwrap_err();
        assert_eq!(error.to_string(), "d/det.txt:2: frame 9 is outside the sequence's frames 1..=3");
        let error = parse(Path::new("d/det.txt"), "1,-1,1,1,x,1,1\n", 3).unwrap_err();
        assert!(error.to_string().starts_with("d/det.txt:1: column 5"), "{error}");
    }
}

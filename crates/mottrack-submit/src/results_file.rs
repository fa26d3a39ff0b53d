//! Validation of one MOTChallenge result file (`frame,id,x,y,w,h,conf,x,y,z`, comma or
//! whitespace separated) before it goes into a submission. First the file is read by the
//! evaluator's own reader ([`mottrack_data::mot::parse`], exactly what TrackEval accepts), then the
//! server's rules are added on the rows it read: at most 10 columns, whole frames and ids of
//! at least 1, positive sizes, no id twice in a frame, no non-pedestrian class (the reader
//! itself checks frames within `seqLength`, at least 7 columns, one width per frame,
//! numbers). So every file `submit` packs is one `mottrack eval` (and TrackEval) reads, and
//! every file they read is packed unless a server rule refuses it.

use mottrack_core::error::InputError;
use mottrack_data::mot::parse::{FileKind, parse_checked};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

/// The fewest columns a result row may have (`frame,id,x,y,w,h,conf`): TrackEval reads the
/// confidence column unconditionally, and `mottrack eval` refuses fewer.
pub const MIN_COLUMNS: usize = 7;
/// The most columns of the MOTChallenge result format.
pub const MAX_COLUMNS: usize = 10;
/// The 0-based column TrackEval reads as the class of a tracker row (when there are >= 8).
const CLASS_COLUMN: usize = 7;
/// The highest class value TrackEval accepts in a tracker row (1 = pedestrian).
const MAX_TRACKER_CLASS: i64 = 1;

/// What a valid result file holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResultsFileSummary {
    /// Data rows (blank lines are not rows).
    pub rows: usize,
    /// Distinct frames with at least one row.
    pub frames: usize,
    /// Distinct track ids.
    pub ids: usize,
    /// The largest frame number (0 when the file has no rows).
    pub last_frame: u64,
}

/// Checks the text of one result file. `sequence_length` (from `seqinfo.ini`) bounds the
/// frame numbers when given. Returns the first problem, naming the file and line.
pub fn validate(path: &Path, text: &str, sequence_length: Option<u32>) -> Result<ResultsFileSummary, InputError> {
    validate_bytes(path, text.as_bytes(), sequence_length)
}

/// [`validate`] of the bytes of a file: every row is read by the evaluator's reader
/// ([`mottrack_data::mot::parse::parse_checked`]: delimiter, line ends, trailing commas and empty
/// lines exactly as TrackEval), then the server's rules are checked on it.
pub fn validate_bytes(
    path: &Path,
    bytes: &[u8],
    sequence_length: Option<u32>,
) -> Result<ResultsFileSummary, InputError> {
    let sequence = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let frames_read = sequence_length.unwrap_or(mottrack_data::mot::seqinfo::MAX_LENGTH);
    let mut first_line_of: HashMap<(u64, u64), usize> = HashMap::new();
    let mut frames = BTreeSet::new();
    let mut ids = BTreeSet::new();
    let mut rows = 0;
    let mut last_frame = 0;
    parse_checked(path, bytes, FileKind::Tracker, &sequence, frames_read, |row, raw| {
        let values = &raw.values;
        if raw.columns > MAX_COLUMNS {
            return Err(ServerRule::Columns { found: raw.columns });
        }
        let frame = whole_number(values[0]).filter(|&f| f >= 1).ok_or(ServerRule::Frame { found: values[0] })?;
        let id = whole_number(values[1]).filter(|&i| i >= 1).ok_or(ServerRule::Id { found: values[1] })?;
        if values[4] <= 0.0 || values[5] <= 0.0 {
            return Err(ServerRule::BoxSize { width: values[4], height: values[5] });
        }
        if raw.columns > CLASS_COLUMN && values[CLASS_COLUMN].trunc() as i64 > MAX_TRACKER_CLASS {
            return Err(ServerRule::Class { found: values[CLASS_COLUMN] });
        }
        let line = row.line as usize;
        if let Some(first) = first_line_of.insert((frame, id), line) {
            return Err(ServerRule::RepeatedId { id, frame, first });
        }
        frames.insert(frame);
        ids.insert(id);
        rows += 1;
        last_frame = last_frame.max(frame);
        Ok(())
    })?;
    Ok(ResultsFileSummary { rows, frames: frames.len(), ids: ids.len(), last_frame })
}

/// A rule of the evaluation server that a result row breaks (beyond what the evaluator's
/// reader checks).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum ServerRule {
    #[error("expected {MIN_COLUMNS} to {MAX_COLUMNS} columns (frame,id,x,y,w,h,conf,x,y,z), found {found}")]
    Columns { found: usize },
    #[error("frame must be a whole number >= 1, found {found}")]
    Frame { found: f64 },
    #[error("id must be a whole number >= 1, found {found}")]
    Id { found: f64 },
    #[error("box width and height must be positive, found w={width} h={height}")]
    BoxSize { width: f64, height: f64 },
    #[error("column 8 is {found}: the evaluator reads it as the class and refuses non-pedestrian classes (write -1)")]
    Class { found: f64 },
    #[error("id {id} appears twice in frame {frame} (first on line {first})")]
    RepeatedId { id: u64, frame: u64, first: usize },
}

/// `value` as an integer when it is a whole number that fits (`3` and `3.0`, not `3.5`).
fn whole_number(value: f64) -> Option<u64> {
    (value.fract() == 0.0 && value >= 0.0 && value <= u32::MAX as f64).then_some(value as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<ResultsFileSummary, String> {
        validate(Path::new("r/MOT16-01.txt"), text, Some(10)).map_err(|e| e.to_string())
    }

    #[test]
    fn counts_rows_frames_and_ids() {
        let text = "1,1,10.5,20,30,60,1,-1,-1,-1\n1,2,50,20,30,60,1,-1,-1,-1\n3,1,11,21,30,60,1,-1,-1,-1\n";
        assert_eq!(check(text), Ok(ResultsFileSummary { rows: 3, frames: 2, ids: 2, last_frame: 3 }));
        let text = "1 1 10.5 20 30 60 1 -1 -1 -1\n3 1 11 21 30 60 1 -1 -1 -1\n";
        assert_eq!(check(text).map(|s| s.rows), Ok(2), "space-separated files are read");
        // The evaluator takes the delimiter from the first line: a file mixing them is refused.
        let text = "1,1,10.5,20,30,60,1,-1,-1,-1\n3 1 11 21 30 60 1 -1 -1 -1\n";
        assert!(check(text).unwrap_err().contains("r/MOT16-01.txt:2: sequence MOT16-01: column 1 is not a number"));
        assert_eq!(check(""), Ok(ResultsFileSummary { rows: 0, frames: 0, ids: 0, last_frame: 0 }));
        assert_eq!(check("2.0,7.0,0,0,1,1,1\n").map(|s| s.rows), Ok(1), "seven columns and whole floats are fine");
    }

    #[test]
    fn without_a_seqinfo_the_frame_bound_is_not_called_seqlength() {
        let error = validate(Path::new("r/MOT16-01.txt"), "1000001,1,0,0,10,10,1\n", None).unwrap_err().to_string();
        assert!(
            error.contains("r/MOT16-01.txt:1: sequence MOT16-01: frame 1000001 is outside 1..=1000000 (the largest seqLength accepted)"),
            "{error}"
        );
        let error = validate(Path::new("r/MOT16-01.txt"), "11,1,0,0,10,10,1\n", Some(10)).unwrap_err().to_string();
        assert!(error.contains("frame 11 is outside 1..=10 (seqLength)"), "{error}");
    }

    #[test]
    fn each_problem_names_file_and_line() {
        let ok = "1,1,0,0,10,10,1,-1,-1,-1\n";
        let cases = [
            ("1,1,0,0,10\n", "r/MOT16-01.txt:2: sequence MOT16-01: tracker rows need at least 7 columns"),
            ("2,1,0,0,10,10,1,-1,-1,-1,5\n", "r/MOT16-01.txt:2: expected 7 to 10 columns"),
            ("1,1,0,0,10,nan,1,-1,-1,-1\n", "r/MOT16-01.txt:2: sequence MOT16-01: the height must be a finite number"),
            ("1,1,0,x,10,10,1,-1,-1,-1\n", "r/MOT16-01.txt:2: sequence MOT16-01: column 4 is not a number: \"x\""),
            ("0,1,0,0,10,10,1\n", "r/MOT16-01.txt:2: sequence MOT16-01: frame 0 is outside 1..=10"),
            ("1.5,1,0,0,10,10,1,-1,-1,-1\n", "r/MOT16-01.txt:2: frame must be a whole number >= 1"),
            ("2,0,0,0,10,10,1\n", "r/MOT16-01.txt:2: id must be a whole number >= 1, found 0"),
            ("2,-3,0,0,10,10,1\n", "r/MOT16-01.txt:2: id must be a whole number >= 1, found -3"),
            ("2,1,0,0,0,10,1\n", "r/MOT16-01.txt:2: box width and height must be positive, found w=0 h=10"),
            ("2,1,0,0,10,-1,1\n", "r/MOT16-01.txt:2: box width and height must be positive"),
            ("11,1,0,0,10,10,1\n", "r/MOT16-01.txt:2: sequence MOT16-01: frame 11 is outside 1..=10 (seqLength)"),
            ("1,1,5,5,10,10,1,-1,-1,-1\n", "r/MOT16-01.txt:2: id 1 appears twice in frame 1 (first on line 1)"),
            (
                "1,2,5,5,10,10,1\n",
                "r/MOT16-01.txt:2: sequence MOT16-01: frame 1 mixes rows of 10 columns (line 1) and 7 columns",
            ),
            ("\n1,2,5,5,10,10,1,-1,-1,-1\n", "r/MOT16-01.txt:2: sequence MOT16-01: empty line"),
            ("2,1,0,0,10,10,1,4.48,2,0\n", "r/MOT16-01.txt:2: column 8 is 4.48"),
        ];
        for (second_line, expected) in cases {
            let message = check(&format!("{ok}{second_line}")).unwrap_err();
            assert!(message.starts_with(expected), "{message:?} should start with {expected:?}");
        }
    }

    #[test]
    fn files_the_evaluator_reads_are_packed() {
        // A trailing comma, CR-only and CRLF line ends, runs of spaces: TrackEval reads them.
        let text = "1,1,0,0,10,10,1,-1,-1,-1,\n2,1,0,0,10,10,1,-1,-1,-1,\n";
        assert_eq!(check(text).map(|s| s.rows), Ok(2));
        let text = "1,1,0,0,10,10,1,-1,-1,-1\r2,1,0,0,10,10,1,-1,-1,-1\r";
        assert_eq!(check(text).map(|s| (s.rows, s.last_frame)), Ok((2, 2)));
        let text = "1 1 0 0 10 10 1 -1 -1 -1\r\n2  2 0 0 10 10 1 -1 -1 -1\r\n";
        assert_eq!(check(text).map(|s| s.ids), Ok(2));
        // A comma on line 1 and spaces on line 2: the evaluator refuses it, so does submit.
        let text = "1,1,0,0,10,10,1,-1,-1,-1\n2 1 0 0 10 10 1 -1 -1 -1\n";
        assert!(check(text).unwrap_err().starts_with("r/MOT16-01.txt:2: sequence MOT16-01: column 1 is not a number"));
    }

    #[test]
    fn without_a_sequence_length_any_frame_is_accepted() {
        let summary = validate(Path::new("a.txt"), "900,1,0,0,1,1,1\n", None).unwrap();
        assert_eq!(summary.last_frame, 900);
    }

    proptest::proptest! {
        #[test]
        fn arbitrary_text_is_refused_or_counted_never_a_panic(text in "[-0-9., \n\teEnaif]{0,200}") {
            if let Ok(summary) = validate(Path::new("p.txt"), &text, Some(50)) {
                proptest::prop_assert!(summary.frames <= summary.rows && summary.ids <= summary.rows);
                proptest::prop_assert!(summary.last_frame <= 50);
            }
        }
    }
}

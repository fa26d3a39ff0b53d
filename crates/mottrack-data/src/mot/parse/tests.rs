//! The reader's rows, frames and error messages, from whole files.

use super::*;

fn parse_str(text: &str, kind: FileKind, length: u32) -> Result<FrameTable, InputError> {
    parse(Path::new("f.txt"), text.as_bytes(), kind, "SEQ", length)
}

#[test]
fn groups_rows_by_frame_in_file_order() {
    let text = "2,5,1,2,3,4,1,-1,-1,-1\n1,7,1,2,3,4,1,-1,-1,-1\n2,3,1,2,3,4,1,-1,-1,-1\n";
    let table = parse_str(text, FileKind::Tracker, 3).unwrap();
    assert_eq!(table.num_frames(), 3);
    assert_eq!(table.frame(0).iter().map(|r| r.id).collect::<Vec<_>>(), vec![7]);
    assert_eq!(table.frame(1).iter().map(|r| r.id).collect::<Vec<_>>(), vec![5, 3]);
    assert!(table.frame(2).is_empty());
    assert_eq!(table.frame(1)[1].line, 3);
}

#[test]
fn space_delimited_crlf_and_trailing_comma_are_read() {
    let table = parse_str("1  2 10 20 30 40 1 1 1\r\n", FileKind::GroundTruth, 1).unwrap();
    assert_eq!(table.rows[0].tlwh, Tlwh::new(10.0, 20.0, 30.0, 40.0));
    let table = parse_str("1 2 1e1 20 30 40 1 1 1   \n", FileKind::GroundTruth, 1).unwrap();
    assert_eq!(table.rows[0].tlwh, Tlwh::new(10.0, 20.0, 30.0, 40.0));
    let table = parse_str("1,2,10 ,20,30,40,1,1,1\r\n2,3,1e1,20,30,40,1,1,1", FileKind::GroundTruth, 2).unwrap();
    assert_eq!(table.rows.len(), 2);
    assert_eq!(table.rows[1].tlwh.x, 10.0);
    let table = parse_str("1.0, 2.7, 10, 20, 30, 40, 0.5,\n", FileKind::Tracker, 1).unwrap();
    assert_eq!((table.rows[0].frame, table.rows[0].id, table.rows[0].class,), (1, 2, 1));
    let gt = parse_str("1,2,10,20,30,40,0.5,1\n", FileKind::GroundTruth, 1).unwrap();
    assert!(!gt.rows[0].is_considered(), "int(0.5) == 0");
}

#[test]
fn bad_rows_name_the_line() {
    let error = parse_str("1,2,3,4,5,6,1,1\n0,2,3,4,5,6,1,1\n", FileKind::GroundTruth, 5).unwrap_err();
    assert_eq!(error.location, mottrack_core::error::Location::Line(2));
    assert!(error.message.contains("frame 0 is outside 1..=5"), "{}", error.message);
    let error = parse_str("1,2,3,4,5,6,1\n", FileKind::GroundTruth, 5).unwrap_err();
    assert!(error.message.contains("at least 8 columns"), "{}", error.message);
    let error = parse_str("1,2,3,x,5,6,1,1\n", FileKind::Tracker, 5).unwrap_err();
    assert!(error.message.contains("column 4 is not a number: \"x\""), "{}", error.message);
    let error = parse_str("1,2,3,4,5,6,1\n\n", FileKind::Tracker, 5).unwrap_err();
    assert!(error.to_string().starts_with("f.txt:2: sequence SEQ: empty line"), "{error}");
    let error = parse_str("1,2,3,4,5,6,1,-1,-1,-1\n1,3,3,4,5,6,1\n", FileKind::Tracker, 5).unwrap_err();
    assert!(error.message.contains("mixes rows of 10 columns (line 1) and 7 columns"), "{}", error.message);
}

#[test]
fn empty_file_has_empty_frames() {
    let table = parse_str("", FileKind::Tracker, 4).unwrap();
    assert_eq!(table.num_frames(), 4);
    assert!(table.rows.is_empty());
}

#[test]
fn a_window_keeps_its_frames_renumbered() {
    use crate::mot::benchmark::FrameWindow;
    let text = b"1,1,0,0,1,1,1,1\n3,1,0,0,1,1,1,1\n4,2,0,0,1,1,1,1\n5,1,0,0,1,1,1,1\n";
    let mut table = parse(Path::new("gt.txt"), text, FileKind::GroundTruth, "S", 5).unwrap();
    table.keep(FrameWindow { first: 4, last: 5 });
    assert_eq!(table.num_frames(), 2);
    assert_eq!(table.frame(0).iter().map(|r| (r.frame, r.id, r.line)).collect::<Vec<_>>(), [(1, 2, 3)]);
    assert_eq!(table.frame(1).iter().map(|r| (r.frame, r.line)).collect::<Vec<_>>(), [(2, 4)]);
}

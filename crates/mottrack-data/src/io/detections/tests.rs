//! The checks of a whole detection file, seen through [`DetectionFile`].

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

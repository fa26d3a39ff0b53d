//! The text and bytes of every file the generator writes, with fixed number formatting:
//! `seqinfo.ini`, `gt/gt.txt`, `det/det.txt` and the Deep SORT `.npy` matrix
//! (`<f4`, C order, N x (10 + 128): `frame,-1,x,y,w,h,score,-1,-1,-1,f_0..f_127`).

use super::appearance::FEATURE_DIM;
use super::detector::Detection;
use super::ground_truth::GtRow;
use super::scene::Scene;

/// Detection columns before the feature in the Deep SORT layout.
pub const DETECTION_COLUMNS: usize = 10;

/// The `seqinfo.ini` text of a scene.
pub fn seqinfo_text(scene: &Scene) -> String {
    format!(
        "[Sequence]\nname={}\nimDir=img1\nframeRate={}\nseqLength={}\nimWidth={}\nimHeight={}\nimExt=.jpg\n",
        scene.name, scene.frame_rate, scene.frames, scene.width, scene.height
    )
}

/// A gt coordinate in whole pixels, as MOTChallenge's gt files have them (half away from zero).
fn pixel(value: f64) -> i64 {
    value.round() as i64
}

/// The `gt.txt` text: `frame,id,x,y,w,h,conf,class,visibility`, boxes in whole pixels,
/// sorted by id then frame as MOT17's files are.
pub fn gt_text(rows: &[GtRow]) -> String {
    let mut sorted: Vec<&GtRow> = rows.iter().collect();
    sorted.sort_by_key(|row| (row.id, row.frame));
    let mut text = String::new();
    for row in sorted {
        let b = row.tlwh;
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{:.3}\n",
            row.frame,
            row.id,
            pixel(b.x),
            pixel(b.y),
            pixel(b.w),
            pixel(b.h),
            u8::from(row.considered),
            row.class,
            row.visibility.fraction
        ));
    }
    text
}

/// The `det.txt` text: `frame,-1,x,y,w,h,score,-1,-1,-1`, in detection order.
pub fn det_text(detections: &[Detection]) -> String {
    let mut text = String::new();
    for d in detections {
        let b = d.tlwh;
        text.push_str(&format!("{},-1,{:.2},{:.2},{:.2},{:.2},{:.3},-1,-1,-1\n", d.frame, b.x, b.y, b.w, b.h, d.score));
    }
    text
}

/// The `.npy` bytes (format version 1.0, dtype `<f4`, shape `(N, 138)`), same rows as
/// [`det_text`].
pub fn npy_bytes(detections: &[Detection]) -> Vec<u8> {
    let mut bytes = npy_header(detections.len());
    bytes.reserve(detections.len() * (DETECTION_COLUMNS + FEATURE_DIM) * 4);
    for d in detections {
        push_npy_row(d, &mut bytes);
    }
    bytes
}

/// The `.npy` preamble and header of a `<f4`, C-order, `rows` x 138 matrix, padded so that
/// the data starts at a multiple of 64 bytes as numpy writes it.
pub fn npy_header(rows: usize) -> Vec<u8> {
    let columns = DETECTION_COLUMNS + FEATURE_DIM;
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {columns}), }}");
    let preamble = 6 + 2 + 2;
    while (preamble + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = Vec::with_capacity(preamble + header.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes
}

/// Appends one detection's `.npy` row (`frame,-1,x,y,w,h,score,-1,-1,-1,f_0..f_127` as `<f4`).
pub fn push_npy_row(d: &Detection, bytes: &mut Vec<u8>) {
    let b = d.tlwh;
    let row = [f64::from(d.frame), -1.0, b.x, b.y, b.w, b.h, d.score, -1.0, -1.0, -1.0];
    for value in row {
        bytes.extend_from_slice(&(value as f32).to_le_bytes());
    }
    for value in d.feature {
        bytes.extend_from_slice(&(value as f32).to_le_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::geometry::Tlwh;

    fn detection() -> Detection {
        let mut feature = [0.0; FEATURE_DIM];
        feature[0] = 1.0;
        Detection {
            frame: 7,
            tlwh: Tlwh { x: 1.5, y: 2.25, w: 30.0, h: 75.12 },
            score: 0.875,
            feature,
            source: None,
            doubled: false,
        }
    }

    #[test]
    fn det_rows_have_the_motchallenge_layout() {
        assert_eq!(det_text(&[detection()]), "7,-1,1.50,2.25,30.00,75.12,0.875,-1,-1,-1\n");
    }

    #[test]
    fn npy_is_read_back_by_npyz_with_shape_and_values() {
        let bytes = npy_bytes(&[detection(), detection()]);
        let header_end = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!(header_end % 64, 0);
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[2, 138]);
        assert_eq!(npy.dtype(), npyz::DType::Plain("<f4".parse().unwrap()));
        let values: Vec<f32> = npy.into_vec().unwrap();
        assert_eq!(&values[..11], &[7.0, -1.0, 1.5, 2.25, 30.0, 75.12, 0.875, -1.0, -1.0, -1.0, 1.0]);
    }
}

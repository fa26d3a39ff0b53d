//! Running one tracker configuration over one whole sequence.

use crate::geometry::Tlwh;
use crate::io::detections::DetectionFile;
use crate::track::config::TrackerConfig;
use crate::track::preprocess::select;
use crate::track::tracker::{Detection, Tracker, TrackerStats};

/// One row of a MOTChallenge result file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResultRow {
    /// 1-based frame.
    pub frame: u32,
    /// Track identity.
    pub id: u64,
    /// The box.
    pub tlwh: Tlwh,
}

/// The output of one sequence run.
#[derive(Debug, Clone, Default)]
pub struct SequenceOutput {
    /// Rows in frame order, then track-list order.
    pub rows: Vec<ResultRow>,
    /// Tracker counters.
    pub stats: TrackerStats,
}

/// Tracks every frame `1..=length` of `detections` with `config`; `on_frame` is called
/// after each frame (for progress).
pub fn track_sequence(
    detections: &DetectionFile,
    config: &TrackerConfig,
    mut on_frame: impl FnMut(u32),
) -> SequenceOutput {
    let mut tracker = Tracker::new(config.clone());
    let mut rows = Vec::new();
    for (index, frame_rows) in detections.frames.iter().enumerate() {
        let frame = index as u32 + 1;
        let selected = select(frame_rows, &config.detections);
        let frame_detections: Vec<Detection<'_>> =
            selected.iter().map(|row| Detection::new(row.tlwh, detections.feature(row.feature_index))).collect();
        for output in tracker.step(frame, &frame_detections) {
            rows.push(ResultRow { frame, id: output.id, tlwh: output.tlwh });
        }
        on_frame(frame);
    }
    SequenceOutput { rows, stats: tracker.stats() }
}

/// Formats rows as a MOTChallenge result file: `frame,id,x,y,w,h,1,-1,-1,-1`, boxes with
/// two decimals (Python's `%.2f`: round half to even on the exact binary value).
pub fn format_rows(rows: &[ResultRow]) -> String {
    use std::fmt::Write;
    let mut text = String::with_capacity(rows.len() * 48);
    for row in rows {
        let b = row.tlwh;
        let _ = writeln!(text, "{},{},{:.2},{:.2},{:.2},{:.2},1,-1,-1,-1", row.frame, row.id, b.x, b.y, b.w, b.h);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_like_python_percent_two_f() {
        let rows = [ResultRow { frame: 3, id: 1, tlwh: Tlwh::new(405.0, -0.001, 0.125, 2.675) }];
        // 2.675 is just below the half in binary; 0.125 is an exact tie (to even).
        assert_eq!(format_rows(&rows), "3,1,405.00,-0.00,0.12,2.67,1,-1,-1,-1\n");
    }
}

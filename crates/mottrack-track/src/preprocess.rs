//! Per-frame detection selection before tracking: the height and confidence filters and
//! Deep SORT's non-maximum suppression, which also fixes the detection order (descending
//! confidence, ties by descending file position: what a stable argsort gives).

use crate::config::{DetectionConfig, DetectionOrder};
use mottrack_core::geometry::Tlwh;
use mottrack_data::io::detections::DetectionRow;

/// Whether `row` passes `config`'s height and confidence filters (a frame with such a row
/// enters at least one detection into the tracker: NMS keeps the best of any set).
pub fn passes(row: &DetectionRow, config: &DetectionConfig) -> bool {
    row.tlwh.h >= config.min_height
        && row.confidence >= config.min_confidence
        && config.score_above.0.is_none_or(|a| row.confidence > a)
}

/// The detections of one frame that enter the tracker, in tracker order, into `selected`
/// (cleared first, so that its memory is reused).
pub fn select_into(rows: &[DetectionRow], config: &DetectionConfig, selected: &mut Vec<DetectionRow>) {
    selected.clear();
    selected.extend(rows.iter().filter(|row| passes(row, config)).copied());
    if config.order == DetectionOrder::Confidence {
        let kept = std::mem::take(selected);
        selected.extend(non_max_suppression(&kept, config.nms_max_overlap).into_iter().map(|i| kept[i]));
    }
}

/// Indices of the boxes kept by NMS, highest score first. The overlap of a lower-scored
/// box is its intersection over its own area, both with the "+1" pixel convention; it is
/// suppressed when the overlap exceeds `max_overlap` (strictly).
pub fn non_max_suppression(rows: &[DetectionRow], max_overlap: f64) -> Vec<usize> {
    // Ascending by score; equal scores keep file order (stable), so the highest index of a
    // tie is picked first.
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| rows[a].confidence.total_cmp(&rows[b].confidence));
    let corners = |b: &Tlwh| (b.x, b.y, b.x + b.w, b.y + b.h);
    let area = |b: &Tlwh| {
        let (x1, y1, x2, y2) = corners(b);
        (x2 - x1 + 1.0) * (y2 - y1 + 1.0)
    };
    let mut picked = Vec::with_capacity(rows.len());
    while let Some(best) = order.pop() {
        picked.push(best);
        if max_overlap >= 1.0 {
            // overlap <= 1 always, so nothing can be suppressed: skip the arithmetic.
            continue;
        }
        let (bx1, by1, bx2, by2) = corners(&rows[best].tlwh);
        order.retain(|&j| {
            let other = &rows[j].tlwh;
            let (x1, y1, x2, y2) = corners(other);
            let w = (bx2.min(x2) - bx1.max(x1) + 1.0).max(0.0);
            let h = (by2.min(y2) - by1.max(y1) + 1.0).max(0.0);
            (w * h) / area(other) <= max_overlap
        });
    }
    picked
}

#[cfg(test)]
mod tests {
    use super::*;

    fn select(rows: &[DetectionRow], config: &DetectionConfig) -> Vec<DetectionRow> {
        let mut selected = Vec::new();
        select_into(rows, config, &mut selected);
        selected
    }

    fn row(x: f64, confidence: f64, index: usize) -> DetectionRow {
        DetectionRow { tlwh: Tlwh::new(x, 0.0, 10.0, 20.0), confidence, feature_index: index }
    }

    #[test]
    fn sorts_by_confidence_with_ties_by_descending_position() {
        let rows = [row(0.0, 0.5, 0), row(50.0, 0.9, 1), row(100.0, 0.5, 2), row(150.0, 0.7, 3)];
        assert_eq!(non_max_suppression(&rows, 1.0), vec![1, 3, 2, 0]);
    }

    #[test]
    fn suppresses_overlapping_lower_scores() {
        let rows = [row(0.0, 0.5, 0), row(1.0, 0.9, 1), row(100.0, 0.4, 2)];
        assert_eq!(non_max_suppression(&rows, 0.5), vec![1, 2]);
    }

    #[test]
    fn filters_confidence_inclusively_and_height_strictly() {
        let config = DetectionConfig {
            min_confidence: 0.5,
            nms_max_overlap: 1.0,
            min_height: 20.0,
            score_above: crate::config::OptionalGate(None),
            order: DetectionOrder::Confidence,
            skip_empty_frames: false,
        };
        let rows = [row(0.0, 0.5, 0), row(50.0, 0.49, 1)];
        assert_eq!(select(&rows, &config).len(), 1);
        let config = DetectionConfig { min_height: 20.5, ..config };
        assert!(select(&rows, &config).is_empty());
    }

    #[test]
    fn file_order_keeps_rows_and_score_above_is_strict() {
        let config = DetectionConfig {
            min_confidence: f64::NEG_INFINITY,
            nms_max_overlap: 1.0,
            min_height: f64::NEG_INFINITY,
            score_above: crate::config::OptionalGate(Some(0.6)),
            order: DetectionOrder::File,
            skip_empty_frames: true,
        };
        let rows = [row(0.0, 0.6, 0), row(50.0, 0.61, 1), row(9.0, 0.9, 2), row(1.0, 0.7, 3)];
        let kept: Vec<usize> = select(&rows, &config).iter().map(|r| r.feature_index).collect();
        assert_eq!(kept, vec![1, 2, 3], "0.6 itself is dropped; file order");
    }
}

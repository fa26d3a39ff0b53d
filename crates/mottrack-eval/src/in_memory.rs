//! Evaluating tracker rows held in memory (no result file), for callers that track and
//! score many configurations in one process (`mottrack tune`).
//!
//! [`evaluate_text`] takes the bytes a result file would hold and runs the same parser,
//! checks, preprocessing and metrics as the driver does for a file (the pair path of
//! `pair::evaluate_table`), so its numbers are those of `mottrack eval` on that file, bit
//! for bit. [`evaluate_rows`] takes the parsed rows instead, for callers that hold them.

use crate::error::EvalError;
use crate::evaluation::{MetricSet, Metrics};
use crate::ground_truth::GroundTruth;
use crate::pair::{Workspace, evaluate_table};
use mottrack_core::error::InputError;
use mottrack_data::mot::parse::{self, FileKind, Row};
use std::path::Path;

/// Scores result-file bytes `text` of `gt`'s sequence; `origin` names the rows in errors.
pub fn evaluate_text(
    gt: &GroundTruth,
    text: &[u8],
    origin: &Path,
    metrics: MetricSet,
    work: &mut Workspace,
) -> Result<Metrics, EvalError> {
    let mut table = std::mem::take(&mut work.spare_table);
    let mut scratch = std::mem::take(&mut work.spare_rows);
    let length = gt.num_frames() as u32;
    let parsed =
        parse::parse_with_scratch(origin, text, FileKind::Tracker, &gt.sequence, length, &mut table, &mut scratch);
    work.spare_rows = scratch;
    let result = parsed.map_err(EvalError::from).and_then(|()| evaluate_table(gt, &table, origin, &metrics, work));
    work.spare_table = table;
    work.trim();
    result
}

/// Scores tracker `rows` of `gt`'s sequence (frames must lie in `1..=seqLength`),
/// grouped by frame (in their given order within a frame), as [`evaluate_text`] scores
/// the same rows written out: without text.
pub fn evaluate_rows(
    gt: &GroundTruth,
    rows: &[Row],
    origin: &Path,
    metrics: MetricSet,
    work: &mut Workspace,
) -> Result<Metrics, EvalError> {
    let frames = gt.num_frames();
    let mut counts = vec![0usize; frames + 1];
    for row in rows {
        if row.frame == 0 || row.frame as usize > frames {
            return Err(InputError::line(
                origin,
                row.line as usize,
                format!("sequence {}: frame {} is outside 1..={frames}", gt.sequence, row.frame),
            )
            .into());
        }
        counts[row.frame as usize] += 1;
    }
    let mut table = std::mem::take(&mut work.spare_table);
    table.offsets.clear();
    table.offsets.push(0);
    for count in &counts[1..] {
        let last = *table.offsets.last().expect("pushed");
        table.offsets.push(last + count);
    }
    // A stable counting sort by frame.
    let mut next: Vec<usize> = table.offsets[..frames].to_vec();
    table.rows.clear();
    table.rows.resize(rows.len(), rows.first().copied().unwrap_or(EMPTY_ROW));
    for row in rows {
        let slot = &mut next[row.frame as usize - 1];
        table.rows[*slot] = *row;
        *slot += 1;
    }
    let result = evaluate_table(gt, &table, origin, &metrics, work);
    work.spare_table = table;
    work.trim();
    result
}

const EMPTY_ROW: Row = Row {
    frame: 0,
    id: 0,
    tlwh: mottrack_core::geometry::Tlwh { x: 0.0, y: 0.0, w: 0.0, h: 0.0 },
    class: 1,
    line: 0,
    considered: true,
};

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_data::mot::benchmark::Benchmark;

    #[test]
    fn rows_text_and_file_give_the_same_metrics() {
        let dir = std::env::temp_dir().join(format!("mottrack-in-memory-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let gt_path = dir.join("gt.txt");
        std::fs::write(
            &gt_path,
            "1,1,10,10,20,40,1,1,1\n2,1,12,10,20,40,1,1,1\n1,2,100,10,20,40,1,1,1\n3,2,104,10,20,40,1,1,1\n",
        )
        .unwrap();
        let gt = GroundTruth::read(&gt_path, "X", 3, Benchmark::Mot17).unwrap();
        let text = "2,5,12.5,10,20,40,1,-1,-1,-1\n1,5,10,10,20,40,1,-1,-1,-1\n1,6,99,10,20,40,1,-1,-1,-1\n3,6,104,11,20,40,1,-1,-1,-1\n";
        let result_path = dir.join("X.txt");
        std::fs::write(&result_path, text).unwrap();
        let work = &mut Workspace::new();
        let from_text = evaluate_text(&gt, text.as_bytes(), &result_path, MetricSet::ALL, work).unwrap();
        let table = parse::read(&result_path, FileKind::Tracker, "X", 3).unwrap();
        let from_rows = evaluate_rows(&gt, &table.rows, &result_path, MetricSet::ALL, work).unwrap();
        let mut file_order = parse::parse(&result_path, text.as_bytes(), FileKind::Tracker, "X", 3).unwrap().rows;
        file_order.sort_by_key(|r| r.line);
        let from_unsorted = evaluate_rows(&gt, &file_order, &result_path, MetricSet::ALL, work).unwrap();
        assert_eq!(from_text, from_rows);
        assert_eq!(from_text, from_unsorted);
        let bad = [Row { frame: 4, ..table.rows[0] }];
        assert!(evaluate_rows(&gt, &bad, &result_path, MetricSet::ALL, work).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

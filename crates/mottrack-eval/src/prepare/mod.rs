//! The dataset layer (evaluation.md §1.3-1.5): checks a tracker's parsed rows against the
//! [`GroundTruth`], removes tracker boxes matched to distractors, relabels the tracker ids
//! to `0..T` in sorted order and computes the sparse IoU matrices, into one normalised
//! [`Sequence`] per (tracker, sequence). Metrics only ever see a [`Sequence`].

use crate::EvalError;
use crate::error::MatchError;
use crate::ground_truth::{Duplicate, GroundTruth, IdIndex, first_duplicate, join_ids};
use crate::id_pairs::PairIndex;
use crate::iou::{Corners, Sweep};
use crate::limits::{ID_PAIR_UNITS, MAX_FRAME_PAIRS, MAX_SEQUENCE_PAIRS};
use crate::matching::Matcher;
use crate::sequence::Sequence;
use mottrack_core::error::InputError;
use mottrack_core::numeric::EPS;
use mottrack_data::mot::benchmark::{PEDESTRIAN, VALID_CLASSES};
use mottrack_data::mot::parse::{FrameTable, Row};
use std::path::Path;

/// The buffers [`prepare_into`] reuses from one file to the next, and the sequence budget.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    pairs: Vec<(u32, u32)>,
    removed: Vec<bool>,
    sweep: Sweep,
    removal: Vec<(u32, u32, f64)>,
    relevant: Vec<bool>,
    pair_index: PairIndex,
    kept_tracker: Vec<u32>,
    kept_tracker_offsets: Vec<usize>,
    /// The per-sequence budget; `None`: [`MAX_SEQUENCE_PAIRS`] (tests use a small one).
    pub(crate) sequence_pairs: Option<usize>,
}

impl Scratch {
    /// Drops the per-frame buffer after a sequence of more than `max_frames` frames.
    pub(crate) fn trim(&mut self, max_frames: usize) {
        if self.kept_tracker_offsets.capacity() > max_frames + 1 {
            self.kept_tracker_offsets = Vec::new();
        }
    }
}

/// Checks a tracker's rows against the gt and builds the normalised [`Sequence`] into `out`,
/// reusing its allocations (evaluation.md §1.3): duplicate ids (tracker before gt in each
/// frame), then frame by frame the tracker class check, the gt class check and distractor
/// removal (with `matcher`).
pub(crate) fn prepare_into(
    gt: &GroundTruth,
    tracker: &FrameTable,
    tracker_path: &Path,
    work: &mut Scratch,
    matcher: &mut Matcher,
    out: &mut Sequence,
) -> Result<(), EvalError> {
    let sequence = gt.sequence.as_str();
    let tracker_duplicate = first_duplicate(tracker);
    let duplicate_error = |path: &Path, who: &str, d: &Duplicate| {
        InputError::line(
            path,
            d.line as usize,
            format!(
                "sequence {sequence}, frame {}: {who} the same id more than once in a single timestep (ids: {})",
                d.frame + 1,
                join_ids(&d.ids)
            ),
        )
    };
    match (&tracker_duplicate, &gt.duplicate) {
        (Some(k), Some(g)) if g.frame < k.frame => {
            return Err(duplicate_error(&gt.path, "ground-truth has", g).into());
        }
        (Some(k), _) => return Err(duplicate_error(tracker_path, "tracker predicts", k).into()),
        (None, Some(g)) => return Err(duplicate_error(&gt.path, "ground-truth has", g).into()),
        (None, None) => {}
    }
    if tracker.num_frames() != gt.num_frames() {
        return Err(InputError::file(
            tracker_path,
            format!(
                "sequence {sequence}: tracker table has {} frames, gt has {}",
                tracker.num_frames(),
                gt.num_frames()
            ),
        )
        .into());
    }

    let mut kept_tracker = std::mem::take(&mut work.kept_tracker);
    let mut kept_tracker_offsets = std::mem::take(&mut work.kept_tracker_offsets);
    kept_tracker.clear();
    kept_tracker_offsets.clear();
    kept_tracker_offsets.push(0);
    let result =
        check_and_remove(gt, tracker, tracker_path, work, matcher, &mut kept_tracker, &mut kept_tracker_offsets)
            .map_err(EvalError::from)
            .and_then(|()| fill_sequence(gt, tracker, tracker_path, work, &kept_tracker, &kept_tracker_offsets, out));
    (work.kept_tracker, work.kept_tracker_offsets) = (kept_tracker, kept_tracker_offsets);
    result
}

/// The per-frame checks of [`prepare_into`] and distractor removal: the kept tracker rows
/// (indices into `tracker.rows`), grouped by frame.
fn check_and_remove(
    gt: &GroundTruth,
    tracker: &FrameTable,
    tracker_path: &Path,
    work: &mut Scratch,
    matcher: &mut Matcher,
    kept_tracker: &mut Vec<u32>,
    kept_tracker_offsets: &mut Vec<usize>,
) -> Result<(), InputError> {
    let sequence = gt.sequence.as_str();
    let benchmark = gt.benchmark;
    for t in 0..tracker.num_frames() {
        let tracker_range = tracker.range(t);
        let tracker_rows = &tracker.rows[tracker_range.clone()];
        if let Some(row) = tracker_rows.iter().filter(|r| r.class > PEDESTRIAN).max_by_key(|r| r.class) {
            return Err(InputError::line(
                tracker_path,
                row.line as usize,
                format!(
                    "sequence {sequence}, frame {}: evaluation is only valid for the pedestrian class, found class {} in column 8 (use -1, 0 or 1); TrackEval: Non pedestrian class ({}) found in sequence {sequence} at timestep {t}",
                    t + 1,
                    row.class,
                    row.class
                ),
            ));
        }
        let gt_range = gt.table.range(t);
        work.removed.clear();
        work.removed.resize(tracker_rows.len(), false);
        if benchmark.preprocesses() && !gt_range.is_empty() && !tracker_rows.is_empty() {
            if let Some(index) = gt.invalid_class[t] {
                let row: &Row = &gt.table.rows[index];
                let mut classes: Vec<i32> =
                    gt.table.frame(t).iter().map(|r| r.class).filter(|c| !VALID_CLASSES.contains(c)).collect();
                classes.sort_unstable();
                classes.dedup();
                return Err(InputError::line(
                    &gt.path,
                    row.line as usize,
                    format!(
                        "sequence {sequence}, frame {}: invalid ground-truth class {} (valid classes are 1..13); TrackEval: Attempting to evaluate using invalid gt classes, found in timestep {t}: {}",
                        t + 1,
                        row.class,
                        join_ids(&classes)
                    ),
                ));
            }
            if gt.has_distractor[t] {
                remove_distractors(gt, gt_range, tracker_rows, work, matcher).map_err(|e| {
                    InputError::file(tracker_path, format!("sequence {sequence}, frame {}: {e}", t + 1))
                })?;
            }
        }
        for (offset, removed) in work.removed.iter().enumerate() {
            if !removed {
                kept_tracker.push((tracker_range.start + offset) as u32);
            }
        }
        kept_tracker_offsets.push(kept_tracker.len());
    }
    Ok(())
}

/// The normalised sequence from the kept rows.
#[allow(clippy::too_many_arguments)]
fn fill_sequence(
    gt: &GroundTruth,
    tracker: &FrameTable,
    tracker_path: &Path,
    work: &mut Scratch,
    kept_tracker: &[u32],
    kept_tracker_offsets: &[usize],
    out: &mut Sequence,
) -> Result<(), EvalError> {
    let sequence = gt.sequence.as_str();
    let ids = IdIndex::new(kept_tracker.iter().map(|&i| tracker.rows[i as usize].id));
    let sequence_data = out;
    sequence_data.name.clear();
    sequence_data.name.push_str(sequence);
    sequence_data.num_gt_ids = gt.num_ids;
    sequence_data.num_tracker_ids = ids.len();
    sequence_data.starts.clear();
    sequence_data.gt_ids.clear();
    sequence_data.gt_ids.extend_from_slice(&gt.kept_ids);
    sequence_data.tracker_ids.clear();
    sequence_data.tracker_ids.extend(kept_tracker.iter().map(|&i| ids.get(tracker.rows[i as usize].id)));
    sequence_data.source_rows.0.clear();
    sequence_data.source_rows.0.extend_from_slice(&gt.kept_rows);
    sequence_data.source_rows.1.clear();
    sequence_data.source_rows.1.extend_from_slice(kept_tracker);
    sequence_data.nonzero.clear();
    sequence_data.values.clear();
    let sequence_limit = work.sequence_pairs.unwrap_or(MAX_SEQUENCE_PAIRS);
    let sweep = &mut work.sweep;
    let pair_index = &mut work.pair_index;
    pair_index.clear();
    sequence_data.pair_slots.clear();
    // Room for every pair the sequence may store (its box pairs, at most the budget) from
    // the start: growing by doubling would copy, and first touch, each array again.
    // Capacity that is never written costs address space only. The arrays are empty, so a
    // small one is replaced, not grown (`reserve` would copy its whole old capacity).
    let most_pairs = (0..gt.num_frames())
        .map(|t| {
            let n = gt.kept_offsets[t + 1] - gt.kept_offsets[t];
            n.saturating_mul(kept_tracker_offsets[t + 1] - kept_tracker_offsets[t])
        })
        .fold(0usize, usize::saturating_add)
        .min(sequence_limit.saturating_add(1));
    fn room<T>(v: &mut Vec<T>, len: usize) {
        if v.capacity() < len {
            *v = Vec::with_capacity(len);
        }
    }
    room(&mut sequence_data.nonzero, most_pairs);
    room(&mut sequence_data.values, most_pairs);
    room(&mut sequence_data.pair_slots, most_pairs);
    room(&mut sequence_data.starts, gt.num_frames() + 1);
    for t in 0..gt.num_frames() {
        let gt_rows = &gt.kept_rows[gt.kept_offsets[t]..gt.kept_offsets[t + 1]];
        let tracker_rows = &kept_tracker[kept_tracker_offsets[t]..kept_tracker_offsets[t + 1]];
        sequence_data.starts.push([gt.kept_offsets[t], kept_tracker_offsets[t], sequence_data.nonzero.len()]);
        let m = tracker_rows.len();
        if (gt_rows.len() as u64) * (m as u64) > u32::MAX as u64 {
            return Err(InputError::file(
                tracker_path,
                format!(
                    "sequence {sequence}, frame {}: {} gt x {m} tracker boxes is more than the limit of {} box pairs in one frame",
                    t + 1,
                    gt_rows.len(),
                    u32::MAX
                ),
            )
            .into());
        }
        sweep.set_tracker(tracker_rows.iter().map(|&k| Corners::from(&tracker.rows[k as usize].tlwh)));
        let frame_start = sequence_data.nonzero.len();
        let gt_ids = &gt.kept_ids[gt.kept_offsets[t]..gt.kept_offsets[t + 1]];
        let tracker_ids = &sequence_data.tracker_ids[kept_tracker_offsets[t]..kept_tracker_offsets[t + 1]];
        for (i, &g) in gt_rows.iter().enumerate() {
            let row = sweep.row(&Corners::from(&gt.table.rows[g as usize].tlwh));
            sequence_data.nonzero.extend(row.iter().map(|e| (i * m) as u32 + e.0));
            sequence_data.values.extend(row.iter().map(|e| e.1));
            let gt_id = gt_ids[i];
            sequence_data.pair_slots.extend(row.iter().map(|e| pair_index.slot(gt_id, tracker_ids[e.0 as usize])));
            let too_large =
                |cause| EvalError::Sequence { path: tracker_path.to_path_buf(), sequence: sequence.to_string(), cause };
            if sequence_data.nonzero.len() - frame_start > MAX_FRAME_PAIRS {
                return Err(too_large(MatchError::FramePairs {
                    frame: t + 1,
                    gt: gt_rows.len(),
                    tracker: m,
                    limit: MAX_FRAME_PAIRS,
                }));
            }
            let (pairs, id_pairs) = (sequence_data.nonzero.len(), pair_index.pairs().len());
            if pairs + ID_PAIR_UNITS * id_pairs > sequence_limit {
                return Err(too_large(MatchError::SequencePairs {
                    frame: t + 1,
                    pairs,
                    id_pairs,
                    limit: sequence_limit,
                }));
            }
        }
    }
    sequence_data.finish_frames();
    sequence_data.id_pairs.clear();
    sequence_data.id_pairs.extend_from_slice(pair_index.pairs());
    Ok(())
}

/// Marks in `work.removed` the tracker boxes of one frame that the IoU >= 0.5 maximum-sum
/// assignment matches to a distractor gt row (all gt rows take part, every class and the
/// zero-marked ones).
///
/// Only the connected components (of the IoU >= 0.5 graph) that contain a distractor row
/// can remove anything, so only those are solved; when a component's optimum is not
/// provably unique, the full frame is solved as TrackEval does ([`Matcher`]).
fn remove_distractors(
    gt: &GroundTruth,
    gt_range: std::ops::Range<usize>,
    tracker: &[Row],
    work: &mut Scratch,
    matcher: &mut Matcher,
) -> Result<(), MatchError> {
    let n = gt_range.len();
    let gt_rows = &gt.table.rows[gt_range];
    work.relevant.clear();
    work.relevant.extend(gt_rows.iter().map(|r| gt.benchmark.is_distractor(r.class)));
    work.sweep.set_tracker(tracker.iter().map(|r| Corners::from(&r.tlwh)));
    work.removal.clear();
    let mut any_edge = false;
    for (i, a) in gt_rows.iter().enumerate() {
        let relevant = work.relevant[i];
        for &(j, iou) in work.sweep.row(&Corners::from(&a.tlwh)) {
            if iou >= 0.5 - EPS {
                work.removal.push((i as u32, j, iou));
                any_edge |= relevant;
            }
        }
    }
    if !any_edge {
        return Ok(());
    }
    let matched = matcher.decomposed_sparse(n, tracker.len(), &work.removal, Some(&work.relevant), &mut work.pairs)?;
    if !matched {
        matcher.full_sparse(n, tracker.len(), &work.removal, &mut work.pairs)?;
    }
    for &(i, j) in &work.pairs {
        if work.relevant[i as usize] {
            work.removed[j as usize] = true;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;

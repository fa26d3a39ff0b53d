//! HOTA (TrackEval `metrics/hota.py`, evaluation.md §4): a global id-alignment score from
//! a first pass over all frames, one maximum-score matching per frame weighted by it, then
//! detection and association accuracy at 19 localisation thresholds alpha = 0.05..0.95.
//!
//! Every sum is done in numpy's or Python's order (see [`mottrack_core::numeric`]) so that
//! the full-precision values equal TrackEval's.

use crate::error::MatchError;
use crate::matching::Matcher;
use crate::sequence::Sequence;
use mottrack_core::numeric::{EPS, numpy_mean, numpy_sum_sparse, numpy_sum_sparse_unbuffered};

/// Number of localisation thresholds.
pub const NUM_ALPHAS: usize = 19;

/// A value per alpha.
pub type PerAlpha = [f64; NUM_ALPHAS];

/// The order of TrackEval's long `np.sum`s (the G x T grids, long rows), which decides the
/// last bit of AssA, AssRe, AssPr and the values built on them: numpy < 2.3 reduces in
/// chunks of 8192 elements, numpy >= 2.3 in one pairwise tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NumpySums {
    /// numpy < 2.3, the official kit's (the default).
    #[default]
    Chunked,
    /// numpy >= 2.3.
    Whole,
}

impl NumpySums {
    /// `np.sum` of a `len`-element array that is zero except at `entries`.
    fn sum_sparse(self, len: usize, entries: &[(usize, f64)]) -> f64 {
        match self {
            Self::Chunked => numpy_sum_sparse(len, entries),
            Self::Whole => numpy_sum_sparse_unbuffered(len, entries),
        }
    }
}

/// `np.arange(0.05, 0.99, 0.05)`: `0.05 + i * 0.05`, bit for bit.
pub fn alphas() -> PerAlpha {
    std::array::from_fn(|i| 0.05 + i as f64 * 0.05)
}

/// The detailed-CSV labels of the alphas, `int(100 * alpha)`: 5, 10, ..., 95.
pub(crate) fn alpha_labels() -> [u32; NUM_ALPHAS] {
    std::array::from_fn(|i| 5 * (i as u32 + 1))
}

/// TrackEval's per-sequence HOTA result (also what [`HotaCounts::combine`] gives for
/// several sequences): counts and association and localisation accuracies per alpha.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HotaResult {
    /// HOTA_TP per alpha (floats, as in TrackEval).
    pub true_positives: PerAlpha,
    /// HOTA_FN.
    pub false_negatives: PerAlpha,
    /// HOTA_FP.
    pub false_positives: PerAlpha,
    /// AssA.
    pub ass_a: PerAlpha,
    /// AssRe.
    pub ass_re: PerAlpha,
    /// AssPr.
    pub ass_pr: PerAlpha,
    /// LocA.
    pub loc_a: PerAlpha,
    /// TrackEval took its early return (no gt or no tracker boxes); `HOTA(0)` and
    /// `HOTALocA(0)` are then the int 0.
    pub early_return: bool,
}

/// HOTA scores derived from a [`HotaResult`] (TrackEval's `_compute_final_fields`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HotaScores {
    /// HOTA = sqrt(DetA * AssA) per alpha.
    pub hota: PerAlpha,
    /// DetA = TP / (TP + FN + FP).
    pub det_a: PerAlpha,
    /// AssA.
    pub ass_a: PerAlpha,
    /// DetRe = TP / (TP + FN).
    pub det_re: PerAlpha,
    /// DetPr = TP / (TP + FP).
    pub det_pr: PerAlpha,
    /// AssRe.
    pub ass_re: PerAlpha,
    /// AssPr.
    pub ass_pr: PerAlpha,
    /// LocA.
    pub loc_a: PerAlpha,
    /// OWTA = sqrt(DetRe * AssA).
    pub owta: PerAlpha,
}

impl HotaScores {
    /// `HOTA(0)`: HOTA at the first alpha (0.05).
    pub(crate) fn hota_0(&self) -> f64 {
        self.hota[0]
    }

    /// `LocA(0)`.
    pub(crate) fn loc_a_0(&self) -> f64 {
        self.loc_a[0]
    }

    /// `HOTALocA(0)` = HOTA(0) * LocA(0).
    pub(crate) fn hota_loc_a_0(&self) -> f64 {
        self.hota[0] * self.loc_a[0]
    }
}

/// `np.mean` over the alphas (what TrackEval reports as HOTA, DetA, ...).
pub fn mean(values: &PerAlpha) -> f64 {
    numpy_mean(values)
}

fn map2(a: &PerAlpha, b: &PerAlpha, f: impl Fn(f64, f64) -> f64) -> PerAlpha {
    std::array::from_fn(|i| f(a[i], b[i]))
}

impl HotaResult {
    fn zero() -> Self {
        Self {
            true_positives: [0.0; NUM_ALPHAS],
            false_negatives: [0.0; NUM_ALPHAS],
            false_positives: [0.0; NUM_ALPHAS],
            ass_a: [0.0; NUM_ALPHAS],
            ass_re: [0.0; NUM_ALPHAS],
            ass_pr: [0.0; NUM_ALPHAS],
            loc_a: [0.0; NUM_ALPHAS],
            early_return: false,
        }
    }

    /// TrackEval's `_compute_final_fields`.
    pub fn finalize(&self) -> HotaScores {
        let tp = &self.true_positives;
        let det_re = map2(tp, &self.false_negatives, |tp, fn_| tp / (tp + fn_).max(1.0));
        let det_pr = map2(tp, &self.false_positives, |tp, fp| tp / (tp + fp).max(1.0));
        let det_a: PerAlpha =
            std::array::from_fn(|a| tp[a] / ((tp[a] + self.false_negatives[a]) + self.false_positives[a]).max(1.0));
        HotaScores {
            hota: map2(&det_a, &self.ass_a, |d, a| (d * a).sqrt()),
            owta: map2(&det_re, &self.ass_a, |d, a| (d * a).sqrt()),
            det_a,
            ass_a: self.ass_a,
            det_re,
            det_pr,
            ass_re: self.ass_re,
            ass_pr: self.ass_pr,
            loc_a: self.loc_a,
        }
    }
}

/// HOTA results of several sequences added together, in sequence order (TrackEval's
/// `combine_sequences`: counts summed, AssA/AssRe/AssPr/LocA weighted by HOTA_TP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HotaCounts {
    true_positives: PerAlpha,
    false_negatives: PerAlpha,
    false_positives: PerAlpha,
    ass_a_weighted: PerAlpha,
    ass_re_weighted: PerAlpha,
    ass_pr_weighted: PerAlpha,
    loc_a_weighted: PerAlpha,
}

impl Default for HotaCounts {
    fn default() -> Self {
        Self {
            true_positives: [0.0; NUM_ALPHAS],
            false_negatives: [0.0; NUM_ALPHAS],
            false_positives: [0.0; NUM_ALPHAS],
            ass_a_weighted: [0.0; NUM_ALPHAS],
            ass_re_weighted: [0.0; NUM_ALPHAS],
            ass_pr_weighted: [0.0; NUM_ALPHAS],
            loc_a_weighted: [0.0; NUM_ALPHAS],
        }
    }
}

impl From<&HotaResult> for HotaCounts {
    fn from(r: &HotaResult) -> Self {
        let tp = &r.true_positives;
        Self {
            true_positives: *tp,
            false_negatives: r.false_negatives,
            false_positives: r.false_positives,
            ass_a_weighted: map2(&r.ass_a, tp, |x, w| x * w),
            ass_re_weighted: map2(&r.ass_re, tp, |x, w| x * w),
            ass_pr_weighted: map2(&r.ass_pr, tp, |x, w| x * w),
            loc_a_weighted: map2(&r.loc_a, tp, |x, w| x * w),
        }
    }
}

impl std::ops::Add for HotaCounts {
    type Output = Self;

    fn add(self, o: Self) -> Self {
        let add = |a: &PerAlpha, b: &PerAlpha| map2(a, b, |x, y| x + y);
        Self {
            true_positives: add(&self.true_positives, &o.true_positives),
            false_negatives: add(&self.false_negatives, &o.false_negatives),
            false_positives: add(&self.false_positives, &o.false_positives),
            ass_a_weighted: add(&self.ass_a_weighted, &o.ass_a_weighted),
            ass_re_weighted: add(&self.ass_re_weighted, &o.ass_re_weighted),
            ass_pr_weighted: add(&self.ass_pr_weighted, &o.ass_pr_weighted),
            loc_a_weighted: add(&self.loc_a_weighted, &o.loc_a_weighted),
        }
    }
}

impl std::iter::Sum for HotaCounts {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| a + b)
    }
}

impl HotaCounts {
    /// The combined result (then [`HotaResult::finalize`] for the scores).
    pub(crate) fn combine(&self) -> HotaResult {
        let tp = &self.true_positives;
        let average = |weighted: &PerAlpha| map2(weighted, tp, |x, w| x / w.max(1.0));
        HotaResult {
            true_positives: *tp,
            false_negatives: self.false_negatives,
            false_positives: self.false_positives,
            ass_a: average(&self.ass_a_weighted),
            ass_re: average(&self.ass_re_weighted),
            ass_pr: average(&self.ass_pr_weighted),
            loc_a: map2(&self.loc_a_weighted, tp, |x, w| x.max(1e-10) / w.max(1e-10)),
            early_return: false,
        }
    }
}

/// Buffers [`evaluate_in`] reuses from one sequence to the next.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    pub(crate) sums: NumpySums,
    potential: Vec<f64>,
    gt_id_count: Vec<f64>,
    tracker_id_count: Vec<f64>,
    row_sums: Vec<f64>,
    column_sums: Vec<f64>,
    row_entries: Vec<(usize, f64)>,
    score: Vec<(u32, u32, f64)>,
    pairs: Vec<(u32, u32)>,
    passed: Vec<(f64, u8)>,
    matched_slot: Vec<u32>,
    pair_counts: Vec<(usize, [u32; NUM_ALPHAS + 1])>,
    entries: [Vec<(usize, f64)>; 3],
}

/// HOTA on one sequence.
pub fn evaluate(sequence: &Sequence, matcher: &mut Matcher) -> Result<HotaResult, MatchError> {
    evaluate_in(sequence, matcher, &mut Buffers::default())
}

/// [`evaluate`] with reused buffers.
#[allow(clippy::needless_range_loop)] // alphas index several arrays
pub(crate) fn evaluate_in(
    sequence: &Sequence,
    matcher: &mut Matcher,
    buffers: &mut Buffers,
) -> Result<HotaResult, MatchError> {
    let mut result = HotaResult::zero();
    let gt_dets = sequence.num_gt_dets() as f64;
    let tracker_dets = sequence.num_tracker_dets() as f64;
    if sequence.num_tracker_dets() == 0 || sequence.num_gt_dets() == 0 {
        result.false_negatives = [gt_dets * (sequence.num_tracker_dets() == 0) as u8 as f64; NUM_ALPHAS];
        if sequence.num_tracker_dets() != 0 {
            result.false_positives = [tracker_dets; NUM_ALPHAS];
        }
        result.loc_a = [1.0; NUM_ALPHAS];
        result.early_return = true;
        return Ok(result);
    }
    let (num_gt, num_tracker) = (sequence.num_gt_ids, sequence.num_tracker_ids);
    // Per co-occurring id pair (`Sequence::id_pairs`), not per cell of the G x T grid.
    let id_pairs = sequence.id_pairs();
    let sums = buffers.sums;
    let Buffers {
        sums: _,
        potential,
        gt_id_count,
        tracker_id_count,
        row_sums,
        column_sums,
        row_entries,
        score,
        pairs,
        passed,
        matched_slot,
        pair_counts,
        entries,
    } = buffers;
    let fill = |v: &mut Vec<f64>, n: usize| {
        v.clear();
        v.resize(n, 0.0);
    };
    fill(potential, id_pairs.len());
    fill(gt_id_count, num_gt);
    fill(tracker_id_count, num_tracker);

    // Pass 1: id-pair potential, each IoU normalised by the frame's row and column sums.
    for frame in sequence.frames() {
        let m = frame.tracker_ids.len();
        if m > 0 && !frame.gt_ids.is_empty() {
            // numpy's row sums of the dense rows; the zeros change no partial sum, only
            // where each non-zero entry falls in numpy's blocks, which the sparse sum keeps.
            row_sums.clear();
            row_sums.resize(frame.gt_ids.len(), 0.0);
            let mut k = 0;
            while k < frame.nonzero.len() {
                let i = frame.nonzero[k] as usize / m;
                let row_end = (i + 1) * m;
                // Rows hold a few entries: a linear scan beats a binary search.
                let mut end = k + 1;
                while end < frame.nonzero.len() && (frame.nonzero[end] as usize) < row_end {
                    end += 1;
                }
                row_sums[i] = match end - k {
                    // The other terms are +0.0, which leaves any non-zero partial sum
                    // exactly as it is: with one or two non-zero terms there is only one
                    // rounding, the same in every summation order (numpy's too).
                    1 => frame.values[k],
                    2 => frame.values[k] + frame.values[k + 1],
                    _ => {
                        row_entries.clear();
                        row_entries.extend((k..end).map(|q| (frame.nonzero[q] as usize - i * m, frame.values[q])));
                        sums.sum_sparse(m, row_entries)
                    }
                };
                k = end;
            }
            column_sums.clear();
            column_sums.resize(m, 0.0);
            // Column sums row by row; adding the zeros would change nothing.
            for (_, j, similarity, _) in frame.cells() {
                column_sums[j] += similarity;
            }
            for (i, j, similarity, slot) in frame.cells() {
                let denominator = (column_sums[j] + row_sums[i]) - similarity;
                if denominator > EPS {
                    potential[slot as usize] += similarity / denominator;
                }
            }
        }
        for &g in frame.gt_ids {
            gt_id_count[g as usize] += 1.0;
        }
        for &k in frame.tracker_ids {
            tracker_id_count[k as usize] += 1.0;
        }
    }

    // Pass 2: per frame one matching on alignment x IoU, then per alpha the pairs that pass.
    let alpha = alphas();
    // matches_count per id pair and alpha (see below), filled as the matches come.
    matched_slot.clear();
    matched_slot.resize(id_pairs.len(), u32::MAX);
    pair_counts.clear();
    let [tp, fn_, fp, loc_a] = [0, 1, 2, 3];
    let mut totals = [[0.0f64; NUM_ALPHAS]; 4];
    for frame in sequence.frames() {
        let (n, m) = (frame.gt_ids.len(), frame.tracker_ids.len());
        if n == 0 {
            for value in totals[fp].iter_mut() {
                *value += m as f64;
            }
            continue;
        }
        if m == 0 {
            for value in totals[fn_].iter_mut() {
                *value += n as f64;
            }
            continue;
        }
        // The alignment is finite (its denominator is at least 1), so a zero IoU gives a
        // zero score: only the non-zero IoUs are visited.
        score.clear();
        for (i, j, similarity, slot) in frame.cells() {
            let (g, k) = (frame.gt_ids[i] as usize, frame.tracker_ids[j] as usize);
            let p = potential[slot as usize];
            let alignment = p / ((gt_id_count[g] + tracker_id_count[k]) - p);
            score.push((i as u32, j as u32, alignment * similarity));
        }
        // Pairs with score 0 have IoU < 0.05 (see module docs of `matching`): never kept.
        matcher.matches_sparse(n, m, score, 0.0, pairs)?;
        passed.clear();
        // The pairs come by increasing position, as the entries do: one walk finds them
        // (a binary search if they ever do not).
        let (mut cursor, mut previous) = (0usize, 0u32);
        for &(i, j) in pairs.iter() {
            let position = (i as usize * m + j as usize) as u32;
            if position < previous {
                cursor = frame.nonzero.partition_point(|&p| p < position);
            }
            previous = position;
            while cursor < frame.nonzero.len() && frame.nonzero[cursor] < position {
                cursor += 1;
            }
            let (similarity, slot) = if frame.nonzero.get(cursor) == Some(&position) {
                (frame.values[cursor], frame.pair_slots[cursor])
            } else {
                (0.0, u32::MAX)
            };
            let count = alpha.iter().take_while(|&&a| similarity >= a - EPS).count();
            if count > 0 {
                // The match's pair: a histogram of how many alphas its matches pass.
                let index = &mut matched_slot[slot as usize];
                if *index == u32::MAX {
                    *index = pair_counts.len() as u32;
                    let (g, k) = id_pairs[slot as usize];
                    pair_counts.push((g as usize * num_tracker + k as usize, [0; NUM_ALPHAS + 1]));
                }
                pair_counts[*index as usize].1[count] += 1;
            }
            passed.push((similarity, count as u8));
        }
        // Per alpha, the IoUs of the pairs that pass it, added in pair order (pairs
        // outside, alphas inside: each alpha still sees its pairs in order).
        let mut kept_per_alpha = [0usize; NUM_ALPHAS];
        let mut subtotals = [0.0f64; NUM_ALPHAS];
        for &(similarity, count) in passed.iter() {
            for a in 0..count as usize {
                kept_per_alpha[a] += 1;
                subtotals[a] += similarity;
            }
        }
        for a in 0..NUM_ALPHAS {
            let (kept, subtotal) = (kept_per_alpha[a], subtotals[a]);
            totals[tp][a] += kept as f64;
            totals[fn_][a] += (n - kept) as f64;
            totals[fp][a] += (m - kept) as f64;
            if kept > 0 {
                totals[loc_a][a] += subtotal;
            }
        }
    }
    result.true_positives = totals[tp];
    result.false_negatives = totals[fn_];
    result.false_positives = totals[fp];

    // Association: matches_count per (gt id, tracker id) and alpha. Pass 2 counted, per id
    // pair, how many alphas each of its matches passed; the suffix sums below turn that
    // histogram into matches_count, and the sums further down run in numpy's row-major
    // pairwise order over the whole G x T grid (pairs in row-major cell order).
    pair_counts.sort_unstable_by_key(|p| p.0);
    for (_, histogram) in pair_counts.iter_mut() {
        // histogram[k] becomes the number of matches passing more than k - 1 alphas, i.e.
        // matches_count at alpha index k - 1.
        for k in (1..NUM_ALPHAS).rev() {
            histogram[k] += histogram[k + 1];
        }
    }
    let cells = num_gt * num_tracker;
    for a in 0..NUM_ALPHAS {
        for list in entries.iter_mut() {
            list.clear();
        }
        for &(cell, ref counts) in pair_counts.iter() {
            let count = counts[a + 1] as f64;
            if count > 0.0 {
                let gc = gt_id_count[cell / num_tracker];
                let tc = tracker_id_count[cell % num_tracker];
                entries[0].push((cell, count * (count / ((gc + tc) - count).max(1.0))));
                entries[1].push((cell, count * (count / gc.max(1.0))));
                entries[2].push((cell, count * (count / tc.max(1.0))));
            }
        }
        let weight = result.true_positives[a].max(1.0);
        result.ass_a[a] = sums.sum_sparse(cells, &entries[0]) / weight;
        result.ass_re[a] = sums.sum_sparse(cells, &entries[1]) / weight;
        result.ass_pr[a] = sums.sum_sparse(cells, &entries[2]) / weight;
    }
    result.loc_a = map2(&totals[loc_a], &result.true_positives, |sum, tp| sum.max(1e-10) / tp.max(1e-10));
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alphas_are_numpys() {
        let a = alphas();
        assert_eq!(a[0], 0.05);
        assert_eq!(a[2], 0.15000000000000002);
        assert_eq!(a[11], 0.6000000000000001);
        assert_eq!(alpha_labels()[18], 95);
    }

    #[test]
    fn perfect_single_track() {
        let frames: Vec<_> = (0..3).map(|_| (vec![0], vec![0], vec![1.0])).collect();
        let r = evaluate(&Sequence::from_frames("s", &frames), &mut Matcher::default()).unwrap();
        let s = r.finalize();
        assert_eq!(mean(&s.hota), 1.0);
        assert_eq!(r.true_positives, [3.0; NUM_ALPHAS]);
    }

    #[test]
    fn half_overlap_passes_half_the_alphas() {
        // One pair with IoU 0.5: passes alpha 0.05..0.5 (10 alphas); A = 1.
        let r =
            evaluate(&Sequence::from_frames("s", &[(vec![0], vec![0], vec![0.5])]), &mut Matcher::default()).unwrap();
        assert_eq!(r.true_positives.iter().filter(|&&tp| tp == 1.0).count(), 10);
        assert_eq!(r.loc_a[0], 0.5);
        assert_eq!(r.loc_a[18], 1.0);
        let s = r.finalize();
        assert_eq!(s.det_a[0], 1.0);
        assert_eq!(s.det_a[18], 0.0);
    }

    #[test]
    fn empty_tracker_early_return() {
        let r = evaluate(&Sequence::from_frames("s", &[(vec![0], vec![], vec![])]), &mut Matcher::default()).unwrap();
        assert!(r.early_return);
        assert_eq!(r.false_negatives, [1.0; NUM_ALPHAS]);
        assert_eq!(r.loc_a, [1.0; NUM_ALPHAS]);
        assert_eq!(mean(&r.finalize().hota), 0.0);
    }
}

//! CLEAR MOT metrics (TrackEval `metrics/clear.py`, evaluation.md §2): per frame a maximum
//! score matching where continuing the previous frame's pair is worth 1000, IoU >= 0.5;
//! then MOTA, MOTP, MT/PT/ML, IDSW, Frag.

use crate::error::MatchError;
use crate::matching::Matcher;
use crate::sequence::{Frame, Sequence};
use mottrack_core::numeric::{EPS, python_sum};

/// IoU threshold of a CLEAR match.
const THRESHOLD: f64 = 0.5;
/// Score bonus of a pair that was matched in the previous frame.
const CONTINUATION_BONUS: f64 = 1000.0;
/// A gt tracked in more than this fraction of its frames is mostly tracked.
const MOSTLY_TRACKED: f64 = 0.8;
/// A gt tracked in at least this fraction of its frames is partially tracked.
const PARTIALLY_TRACKED: f64 = 0.2;

/// CLEAR counts of one sequence or of several added together.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ClearCounts {
    /// CLR_TP.
    pub true_positives: u64,
    /// CLR_FN.
    pub false_negatives: u64,
    /// CLR_FP.
    pub false_positives: u64,
    /// IDSW.
    pub id_switches: u64,
    /// MT.
    pub mostly_tracked: u64,
    /// PT.
    pub partially_tracked: u64,
    /// ML.
    pub mostly_lost: u64,
    /// Frag.
    pub fragmentations: u64,
    /// CLR_Frames (0 for a sequence without gt or tracker boxes, as in TrackEval).
    pub frames: u64,
    /// MOTP_sum: the sum of matched IoUs (per-frame subtotals added in frame order).
    pub motp_sum: f64,
    /// How TrackEval types the values (for its output files only).
    pub python: PythonTypes,
}

/// What Python type TrackEval's values have, which shows in `str()` (`7` vs `7.0`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PythonTypes {
    /// The sequence took TrackEval's early return (no gt or no tracker boxes): every field is
    /// an int 0 except the counts and `MLR = 1.0`.
    pub early_return: bool,
    /// `MOTP_sum` is a float (some frame had a match); otherwise the int 0.
    pub motp_sum_is_float: bool,
    /// `Frag` is a float (numpy sum over a float array), otherwise an int.
    pub frag_is_float: bool,
}

impl std::ops::Add for ClearCounts {
    type Output = Self;

    /// TrackEval's `combine_sequences`: counts and MOTP_sum summed in sequence order.
    fn add(self, other: Self) -> Self {
        Self {
            true_positives: self.true_positives + other.true_positives,
            false_negatives: self.false_negatives + other.false_negatives,
            false_positives: self.false_positives + other.false_positives,
            id_switches: self.id_switches + other.id_switches,
            mostly_tracked: self.mostly_tracked + other.mostly_tracked,
            partially_tracked: self.partially_tracked + other.partially_tracked,
            mostly_lost: self.mostly_lost + other.mostly_lost,
            fragmentations: self.fragmentations + other.fragmentations,
            frames: self.frames + other.frames,
            motp_sum: self.motp_sum + other.motp_sum,
            python: PythonTypes {
                early_return: false,
                motp_sum_is_float: self.python.motp_sum_is_float || other.python.motp_sum_is_float,
                frag_is_float: self.python.frag_is_float || other.python.frag_is_float,
            },
        }
    }
}

impl std::iter::Sum for ClearCounts {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| a + b)
    }
}

/// CLEAR scores (fractions, as TrackEval stores them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearScores {
    /// MOTA = (TP - FP - IDSW) / (TP + FN).
    pub mota: f64,
    /// MOTP = MOTP_sum / TP (mean IoU of matches).
    pub motp: f64,
    /// MODA = (TP - FP) / (TP + FN).
    pub moda: f64,
    /// CLR_Re = TP / (TP + FN).
    pub recall: f64,
    /// CLR_Pr = TP / (TP + FP).
    pub precision: f64,
    /// MTR = MT / #gt ids.
    pub mostly_tracked_ratio: f64,
    /// PTR.
    pub partially_tracked_ratio: f64,
    /// MLR.
    pub mostly_lost_ratio: f64,
    /// sMOTA = (MOTP_sum - FP - IDSW) / (TP + FN).
    pub smota: f64,
    /// CLR_F1 = TP / (TP + FN/2 + FP/2).
    pub f1: f64,
    /// FP_per_frame.
    pub false_positives_per_frame: f64,
    /// MOTAL = (TP - FP - log10(IDSW)) / (TP + FN).
    pub motal: f64,
}

impl ClearCounts {
    /// TrackEval's `_compute_final_fields`, or for a sequence that took the early return,
    /// the values TrackEval leaves (all 0 but `MLR = 1`).
    pub fn finalize(&self) -> ClearScores {
        if self.python.early_return {
            return ClearScores {
                mota: 0.0,
                motp: 0.0,
                moda: 0.0,
                recall: 0.0,
                precision: 0.0,
                mostly_tracked_ratio: 0.0,
                partially_tracked_ratio: 0.0,
                mostly_lost_ratio: 1.0,
                smota: 0.0,
                f1: 0.0,
                false_positives_per_frame: 0.0,
                motal: 0.0,
            };
        }
        let tp = self.true_positives as f64;
        let fn_ = self.false_negatives as f64;
        let fp = self.false_positives as f64;
        let idsw = self.id_switches as f64;
        let ids = (self.mostly_tracked + self.mostly_lost + self.partially_tracked) as f64;
        let ids = ids.max(1.0);
        let gt_dets = (tp + fn_).max(1.0);
        // Integer differences are exact in Python; keep them exact here.
        let tp_minus_fp = self.true_positives as f64 - self.false_positives as f64;
        let log_idsw = if self.id_switches > 0 { idsw.log10() } else { 0.0 };
        ClearScores {
            mota: (self.true_positives as i64 - self.false_positives as i64 - self.id_switches as i64) as f64 / gt_dets,
            motp: self.motp_sum / tp.max(1.0),
            moda: tp_minus_fp / gt_dets,
            recall: tp / gt_dets,
            precision: tp / (tp + fp).max(1.0),
            mostly_tracked_ratio: self.mostly_tracked as f64 / ids,
            partially_tracked_ratio: self.partially_tracked as f64 / ids,
            mostly_lost_ratio: self.mostly_lost as f64 / ids,
            smota: ((self.motp_sum - fp) - idsw) / gt_dets,
            f1: tp / ((tp + 0.5 * fn_) + 0.5 * fp).max(1.0),
            false_positives_per_frame: fp / (self.frames as f64).max(1.0),
            motal: (tp_minus_fp - log_idsw) / gt_dets,
        }
    }
}

/// Reusable per-sequence state.
#[derive(Debug, Default)]
struct State {
    /// The frame's non-zero scores `(row, col, score)`, row-major.
    score: Vec<(u32, u32, f64)>,
    pairs: Vec<(u32, u32)>,
}

/// No tracker id (numpy's NaN in TrackEval).
const NONE: u32 = u32::MAX;

/// What the CLEAR pass decides, frame by frame, for whoever wants the individual events
/// (the `events` module): the counts are sums of exactly these decisions.
///
/// Per frame the calls come in this order: [`ClearSink::id_switch`] for each switch,
/// [`ClearSink::run_start`] for each gt that starts a tracked run, then [`ClearSink::frame`]
/// with the frame's matching. `t` is the 0-based frame index; `i`, `j` are rows of
/// [`Frame::gt_ids`] and [`Frame::tracker_ids`]; ids are the relabelled ones.
pub(crate) trait ClearSink {
    /// Whether the sink wants calls at all (`false` lets CLEAR skip them).
    const ACTIVE: bool = true;
    /// Gt row `i` is matched to tracker row `j`, and the gt's last match was `previous`.
    fn id_switch(&mut self, t: usize, frame: &Frame<'_>, i: u32, j: u32, previous: u32) {
        let _ = (t, frame, i, j, previous);
    }
    /// Gt `gt` (relabelled) is matched at `t` and was not matched in the previous frame
    /// CLEAR looked at: a new tracked run (every run after its first is one Frag).
    fn run_start(&mut self, t: usize, gt: u32) {
        let _ = (t, gt);
    }
    /// Every frame, with its matched pairs `(i, j)` (empty when CLEAR matched nothing:
    /// no gt, no tracker box, or the sequence took TrackEval's early return).
    fn frame(&mut self, t: usize, frame: &Frame<'_>, pairs: &[(u32, u32)]) {
        let _ = (t, frame, pairs);
    }
}

/// No sink: plain [`evaluate`].
impl ClearSink for () {
    const ACTIVE: bool = false;
}

/// CLEAR on one sequence.
pub fn evaluate(sequence: &Sequence, matcher: &mut Matcher) -> Result<ClearCounts, MatchError> {
    evaluate_with(sequence, matcher, &mut ())
}

/// CLEAR on one sequence, telling `sink` every decision it makes.
pub(crate) fn evaluate_with<S: ClearSink>(
    sequence: &Sequence,
    matcher: &mut Matcher,
    sink: &mut S,
) -> Result<ClearCounts, MatchError> {
    let mut counts = ClearCounts::default();
    let gt_dets = sequence.num_gt_dets() as u64;
    let tracker_dets = sequence.num_tracker_dets() as u64;
    if S::ACTIVE && (tracker_dets == 0 || gt_dets == 0) {
        for (t, frame) in sequence.frames().enumerate() {
            sink.frame(t, &frame, &[]);
        }
    }
    if tracker_dets == 0 {
        counts.false_negatives = gt_dets;
        counts.mostly_lost = sequence.num_gt_ids as u64;
        counts.python.early_return = true;
        return Ok(counts);
    }
    if gt_dets == 0 {
        counts.false_positives = tracker_dets;
        counts.python.early_return = true;
        return Ok(counts);
    }
    let num_gt = sequence.num_gt_ids;
    let mut gt_id_count = vec![0u32; num_gt];
    let mut gt_matched_count = vec![0u32; num_gt];
    let mut gt_frag_count = vec![0u32; num_gt];
    // The last tracker id ever matched to each gt (for IDSW).
    let mut prev_tracker_id = vec![NONE; num_gt];
    // The tracker id matched to each gt in the previous non-empty frame (for the bonus).
    let mut prev_timestep_tracker_id = vec![NONE; num_gt];
    let mut previously_matched: Vec<u32> = Vec::new();
    let mut state = State::default();

    for (t, frame) in sequence.frames().enumerate() {
        let (n, m) = (frame.gt_ids.len(), frame.tracker_ids.len());
        if S::ACTIVE && (n == 0 || m == 0) {
            sink.frame(t, &frame, &[]);
        }
        if n == 0 {
            counts.false_positives += m as u64;
            continue;
        }
        if m == 0 {
            counts.false_negatives += n as u64;
            for &g in frame.gt_ids {
                gt_id_count[g as usize] += 1;
            }
            continue;
        }
        // Zero IoUs stay zero scores; only the non-zero ones are given to the matcher.
        state.score.clear();
        for (position, similarity) in frame.entries() {
            if similarity >= THRESHOLD - EPS {
                let (i, j) = (position / m, position % m);
                let previous = prev_timestep_tracker_id[frame.gt_ids[i] as usize];
                let score = if frame.tracker_ids[j] == previous { CONTINUATION_BONUS + similarity } else { similarity };
                state.score.push((i as u32, j as u32, score));
            }
        }
        matcher.matches_sparse(n, m, &state.score, EPS, &mut state.pairs)?;

        for &(i, j) in &state.pairs {
            let g = frame.gt_ids[i as usize] as usize;
            let k = frame.tracker_ids[j as usize];
            if prev_tracker_id[g] != NONE && prev_tracker_id[g] != k {
                counts.id_switches += 1;
                if S::ACTIVE {
                    sink.id_switch(t, &frame, i, j, prev_tracker_id[g]);
                }
            }
        }
        for &g in frame.gt_ids {
            gt_id_count[g as usize] += 1;
        }
        // not_previously_tracked is taken before the update; only gts matched now can
        // start a new tracked run.
        for &(i, j) in &state.pairs {
            let g = frame.gt_ids[i as usize] as usize;
            let k = frame.tracker_ids[j as usize];
            gt_matched_count[g] += 1;
            prev_tracker_id[g] = k;
        }
        let starts: Vec<usize> = state
            .pairs
            .iter()
            .map(|&(i, _)| frame.gt_ids[i as usize] as usize)
            .filter(|&g| prev_timestep_tracker_id[g] == NONE)
            .collect();
        for &g in &previously_matched {
            prev_timestep_tracker_id[g as usize] = NONE;
        }
        previously_matched.clear();
        for &(i, j) in &state.pairs {
            let g = frame.gt_ids[i as usize];
            prev_timestep_tracker_id[g as usize] = frame.tracker_ids[j as usize];
            previously_matched.push(g);
        }
        for g in starts {
            gt_frag_count[g] += 1;
            if S::ACTIVE {
                sink.run_start(t, g as u32);
            }
        }
        if S::ACTIVE {
            sink.frame(t, &frame, &state.pairs);
        }

        let matches = state.pairs.len() as u64;
        counts.true_positives += matches;
        counts.false_negatives += n as u64 - matches;
        counts.false_positives += m as u64 - matches;
        if matches > 0 {
            counts.motp_sum += python_sum(state.pairs.iter().map(|&(i, j)| frame.similarity(i as usize, j as usize)));
            counts.python.motp_sum_is_float = true;
        }
    }

    for g in 0..num_gt {
        if gt_id_count[g] == 0 {
            continue;
        }
        let ratio = gt_matched_count[g] as f64 / gt_id_count[g] as f64;
        if ratio > MOSTLY_TRACKED {
            counts.mostly_tracked += 1;
        } else if ratio >= PARTIALLY_TRACKED {
            counts.partially_tracked += 1;
        }
        if gt_frag_count[g] > 0 {
            counts.fragmentations += (gt_frag_count[g] - 1) as u64;
        }
    }
    counts.mostly_lost = num_gt as u64 - counts.mostly_tracked - counts.partially_tracked;
    counts.frames = sequence.num_timesteps() as u64;
    counts.python.frag_is_float = true;
    Ok(counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(gt ids, tracker ids, similarity)` per frame.
    type Frames = Vec<(Vec<u32>, Vec<u32>, Vec<f64>)>;

    fn run(frames: Frames) -> ClearCounts {
        evaluate(&Sequence::from_frames("probe", &frames), &mut Matcher::default()).unwrap()
    }

    /// TrackEval's `[TP, IDSW, FP, FN, Frag, MT, PT, ML]`.
    fn summary(c: &ClearCounts) -> [u64; 8] {
        [
            c.true_positives,
            c.id_switches,
            c.false_positives,
            c.false_negatives,
            c.fragmentations,
            c.mostly_tracked,
            c.partially_tracked,
            c.mostly_lost,
        ]
    }

    fn f(gt: &[u32], tracker: &[u32], similarity: &[f64]) -> (Vec<u32>, Vec<u32>, Vec<f64>) {
        (gt.to_vec(), tracker.to_vec(), similarity.to_vec())
    }

    #[test]
    fn continuation_beats_a_higher_iou() {
        // cont-vs-iou: gt 0 matched to tracker 0, then tracker 1 overlaps it more.
        let c = run(vec![f(&[0], &[0], &[0.6]), f(&[0], &[0, 1], &[0.6, 0.9])]);
        assert_eq!(summary(&c), [2, 0, 1, 0, 0, 1, 0, 0]);
    }

    #[test]
    fn two_gts_keep_their_tracks() {
        // cont-2gt: the swap would sum more IoU, the continuations win.
        let c = run(vec![f(&[0, 1], &[0, 1], &[0.9, 0.0, 0.0, 0.9]), f(&[0, 1], &[0, 1], &[0.55, 0.95, 0.95, 0.55])]);
        assert_eq!(summary(&c), [4, 0, 0, 0, 0, 2, 0, 0]);
    }

    #[test]
    fn bonus_survives_an_empty_tracker_frame() {
        // across-empty-tr: frame 2 has no tracker box; in frame 3 tracker 0 continues.
        let c = run(vec![f(&[0], &[0], &[0.8]), f(&[0], &[], &[]), f(&[0], &[0, 1], &[0.6, 0.9])]);
        assert_eq!(summary(&c), [2, 0, 1, 1, 0, 0, 1, 0]);
    }

    #[test]
    fn no_bonus_after_the_gt_was_absent_from_a_non_empty_frame() {
        // gt-absent-1f: gt 0 missing in frame 2 (gt 1 tracked there), then tracker 1 wins
        // on IoU: an IDSW and a new fragment.
        let c = run(vec![
            f(&[0, 1], &[0, 2], &[0.8, 0.0, 0.0, 0.8]),
            f(&[1], &[2], &[0.8]),
            f(&[0, 1], &[0, 1, 2], &[0.6, 0.9, 0.0, 0.0, 0.0, 0.8]),
        ]);
        assert_eq!(summary(&c), [5, 1, 1, 0, 1, 2, 0, 0]);
    }

    #[test]
    fn switch_counts_the_last_match_at_any_time_ago() {
        // idsw-long-gap: gt 0 tracked by 0, then no tracker box at all, then tracker 1.
        let c = run(vec![f(&[0], &[0], &[0.9]), f(&[0], &[], &[]), f(&[0], &[1], &[0.9])]);
        assert_eq!(summary(&c), [2, 1, 0, 1, 0, 0, 1, 0]);
    }

    #[test]
    fn continuation_beats_a_better_iou_of_another_gt() {
        // cont-vs-card: in frame 2 tracker 0 continues gt 0 (0.7 + 1000) rather than take
        // gt 1 (0.95).
        let c = run(vec![f(&[0, 1], &[0], &[0.9, 0.0]), f(&[0, 1], &[0], &[0.7, 0.95])]);
        assert_eq!(summary(&c), [2, 0, 0, 2, 0, 1, 0, 1]);
        let c = run(vec![f(&[0, 1], &[0, 1], &[0.9, 0.0, 0.0, 0.9]), f(&[0, 1], &[0], &[0.7, 0.95])]);
        assert_eq!(summary(&c), [3, 0, 0, 1, 0, 1, 1, 0]);
    }

    #[test]
    fn fragmentation_counts_restarts() {
        // frag-absent: a frame without any gt in between keeps the run going.
        let c = run(vec![f(&[0], &[0], &[0.9]), f(&[], &[0], &[]), f(&[0], &[0], &[0.9])]);
        assert_eq!(summary(&c), [2, 0, 1, 0, 0, 1, 0, 0]);
        // frag-miss: gt 0 unmatched in frame 3 while gt 1 is tracked, so its run restarts.
        let tracked = || f(&[0], &[0], &[0.9]);
        let c = run(vec![tracked(), tracked(), f(&[0, 1], &[1], &[0.0, 0.9]), tracked(), tracked()]);
        assert_eq!(summary(&c), [5, 0, 0, 1, 1, 1, 1, 0]);
    }

    #[test]
    fn four_of_five_is_only_partially_tracked() {
        let tracked = || f(&[0], &[0], &[0.9]);
        let c = run(vec![tracked(), tracked(), tracked(), tracked(), f(&[0], &[], &[])]);
        assert_eq!(summary(&c), [4, 0, 0, 1, 0, 0, 1, 0]);
    }

    #[test]
    fn iou_of_exactly_one_half_matches() {
        let c = run(vec![f(&[0], &[0], &[0.5])]);
        assert_eq!(summary(&c), [1, 0, 0, 0, 0, 1, 0, 0]);
        let c = run(vec![f(&[0], &[0], &[0.5 - 2.0 * EPS])]);
        assert_eq!(c.true_positives, 0);
    }

    #[test]
    fn cardinality_probe_takes_two_matches() {
        let c = run(vec![f(&[0, 1, 2], &[0, 1, 2], &[0.99, 0.5, 0.0, 0.0, 0.99, 0.5, 0.5, 0.0, 0.0])]);
        assert_eq!(c.true_positives, 2);
        assert_eq!(c.motp_sum, 0.99 + 0.99);
    }

    #[test]
    fn final_fields_follow_trackeval() {
        // TUD-Campus: TP 209 FN 150 FP 13 IDSW 7 MT 1 PT 6 ML 1, 71 frames.
        let c = ClearCounts {
            true_positives: 209,
            false_negatives: 150,
            false_positives: 13,
            id_switches: 7,
            mostly_tracked: 1,
            partially_tracked: 6,
            mostly_lost: 1,
            fragmentations: 7,
            frames: 71,
            motp_sum: 151.06497331035254,
            python: PythonTypes::default(),
        };
        let s = c.finalize();
        assert_eq!(s.mota, 0.5264623955431755);
        assert_eq!(s.moda, 0.5459610027855153);
        assert_eq!(s.motp, 0.7227989153605385);
        assert_eq!(s.smota, 0.3650834911151881);
        assert_eq!(s.f1, 0.7194492254733219);
        assert_eq!(s.false_positives_per_frame, 0.18309859154929578);
        assert_eq!(s.motal, 0.5436069692478712);
        assert_eq!(s.mostly_tracked_ratio, 0.125);
    }

    #[test]
    fn empty_tracker_takes_the_early_return() {
        let c = run(vec![f(&[0, 1], &[], &[]), f(&[0], &[], &[])]);
        assert_eq!((c.false_negatives, c.mostly_lost, c.frames), (3, 2, 0));
        assert_eq!(c.finalize().mostly_lost_ratio, 1.0);
        assert_eq!(c.finalize().mota, 0.0);
    }
}

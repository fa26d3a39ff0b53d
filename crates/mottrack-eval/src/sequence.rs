//! The normalised record of one (tracker, sequence) pair that every metric reads: per frame
//! the relabelled gt and tracker ids and the sparse gt x tracker IoU matrix, and the
//! co-occurring id pairs numbered by first occurrence. `prepare` builds it from the files;
//! [`Sequence::from_frames`] builds one directly (tests, TrackEval's dense test cases).

#[cfg(test)]
use crate::id_pairs::PairIndex;

/// One frame of a [`Sequence`]: relabelled ids and the non-zero entries of the gt x tracker
/// IoU matrix (stored sparsely: in a crowd almost every pair has IoU 0).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame<'a> {
    /// Relabelled gt ids (`0..num_gt_ids`), in file order.
    pub(crate) gt_ids: &'a [u32],
    /// Relabelled tracker ids (`0..num_tracker_ids`), in file order.
    pub(crate) tracker_ids: &'a [u32],
    /// Row-major positions (`i * tracker_ids.len() + j`) of the non-zero IoUs, increasing.
    pub(crate) nonzero: &'a [u32],
    /// The non-zero IoUs: `values[k]` is the IoU at `nonzero[k]`.
    pub(crate) values: &'a [f64],
    /// Per non-zero entry, the slot of its (gt id, tracker id) pair in
    /// [`Sequence::id_pairs`].
    pub(crate) pair_slots: &'a [u32],
}

impl Frame<'_> {
    /// IoU of gt row `i` and tracker row `j` (0 where no entry is stored).
    #[inline]
    pub(crate) fn similarity(&self, i: usize, j: usize) -> f64 {
        let position = (i * self.tracker_ids.len() + j) as u32;
        match self.nonzero.binary_search(&position) {
            Ok(k) => self.values[k],
            Err(_) => 0.0,
        }
    }

    /// `(row-major position, IoU)` of every non-zero entry, by increasing position.
    #[inline]
    pub(crate) fn entries(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.nonzero.iter().zip(self.values).map(|(&p, &v)| (p as usize, v))
    }

    /// `(gt row, tracker row, IoU, pair slot)` of every non-zero entry, by increasing
    /// position (row and column by a multiply-shift per entry, no division).
    #[inline]
    pub(crate) fn cells(&self) -> impl Iterator<Item = (usize, usize, f64, u32)> + '_ {
        let divide = Divisor::new(self.tracker_ids.len().max(1) as u32);
        self.nonzero.iter().zip(self.values).zip(self.pair_slots).map(move |((&position, &value), &slot)| {
            let (row, column) = divide.div_rem(position);
            (row as usize, column as usize, value, slot)
        })
    }

    /// The dense row-major IoU matrix (for tests and small frames).
    #[cfg(test)]
    pub(crate) fn dense_similarity(&self) -> Vec<f64> {
        let mut dense = vec![0.0; self.gt_ids.len() * self.tracker_ids.len()];
        for (position, value) in self.entries() {
            dense[position] = value;
        }
        dense
    }
}

/// Division of `u32`s by a fixed divisor without a division instruction or a branch (a row
/// changes after a few entries, unpredictably): `n / d = (M * n) >> 64` with
/// `M = floor((2^64 - 1) / d) + 1`, exact for every 32-bit `n` and `d >= 2` (Lemire, Kaser
/// and Kurz, "Faster remainder by direct computation", 2019).
#[derive(Debug, Clone, Copy)]
struct Divisor {
    d: u32,
    magic: u64,
}

impl Divisor {
    fn new(d: u32) -> Self {
        Self { d, magic: if d > 1 { u64::MAX / d as u64 + 1 } else { 0 } }
    }

    /// `(n / d, n % d)`.
    #[inline]
    fn div_rem(&self, n: u32) -> (u32, u32) {
        let quotient = if self.d > 1 { ((self.magic as u128 * n as u128) >> 64) as u32 } else { n };
        (quotient, n - quotient * self.d)
    }
}

/// The normalised record of one tracker on one sequence: what TrackEval's
/// `get_preprocessed_seq_data` returns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sequence {
    pub(crate) name: String,
    /// Number of distinct gt ids (after preprocessing).
    pub(crate) num_gt_ids: usize,
    /// Number of distinct tracker ids (after preprocessing).
    pub(crate) num_tracker_ids: usize,
    /// Per frame, the start of its gt ids, tracker ids and non-zero entries; one extra
    /// entry at the end.
    pub(crate) starts: Vec<[usize; 3]>,
    pub(crate) gt_ids: Vec<u32>,
    pub(crate) tracker_ids: Vec<u32>,
    pub(crate) nonzero: Vec<u32>,
    pub(crate) values: Vec<f64>,
    pub(crate) pair_slots: Vec<u32>,
    /// The (gt id, tracker id) pairs with a non-zero IoU in some frame, by first occurrence.
    pub(crate) id_pairs: Vec<(u32, u32)>,
    /// Per gt entry, its row in the gt file's table; per tracker entry, its row in the
    /// tracker file's table (empty for [`Sequence::from_frames`]).
    pub(crate) source_rows: (Vec<u32>, Vec<u32>),
}

impl Sequence {
    /// The rows, in the gt table (`GroundTruth::table`) and in the tracker table, of the
    /// entries of frame `t` (parallel to [`Frame::gt_ids`] and [`Frame::tracker_ids`]);
    /// `None` for a sequence built by [`Sequence::from_frames`].
    pub(crate) fn source_rows(&self, t: usize) -> Option<(&[u32], &[u32])> {
        let (gt, tracker) = &self.source_rows;
        if gt.len() != self.gt_ids.len() || tracker.len() != self.tracker_ids.len() {
            return None;
        }
        let [g0, k0, ..] = self.starts[t];
        let [g1, k1, ..] = self.starts[t + 1];
        Some((&gt[g0..g1], &tracker[k0..k1]))
    }

    /// A sequence from its frames `(gt ids, tracker ids, row-major similarity)`; ids must be
    /// relabelled already (`0..num_gt_ids`, `0..num_tracker_ids`, each used at least once).
    #[cfg(test)]
    pub(crate) fn from_frames(name: &str, frames: &[(Vec<u32>, Vec<u32>, Vec<f64>)]) -> Self {
        let mut sequence = Self { name: name.to_string(), ..Self::default() };
        for (gt_ids, tracker_ids, similarity) in frames {
            assert_eq!(similarity.len(), gt_ids.len() * tracker_ids.len(), "similarity has the wrong size");
            sequence.push_frame(gt_ids, tracker_ids, similarity);
        }
        sequence.finish_frames();
        sequence.num_gt_ids = sequence.gt_ids.iter().map(|&g| g as usize + 1).max().unwrap_or(0);
        sequence.num_tracker_ids = sequence.tracker_ids.iter().map(|&t| t as usize + 1).max().unwrap_or(0);
        sequence.index_pairs(&mut PairIndex::default());
        sequence
    }

    /// Numbers the co-occurring id pairs ([`Sequence::id_pairs`], [`Frame::pair_slots`]).
    #[cfg(test)]
    fn index_pairs(&mut self, index: &mut PairIndex) {
        index.clear();
        self.pair_slots.clear();
        for t in 0..self.num_timesteps() {
            let [g0, k0, n0] = self.starts[t];
            let [g1, k1, n1] = self.starts[t + 1];
            let m = k1 - k0;
            let (gt_ids, tracker_ids) = (&self.gt_ids[g0..g1], &self.tracker_ids[k0..k1]);
            for &position in &self.nonzero[n0..n1] {
                let (i, j) = (position as usize / m, position as usize % m);
                self.pair_slots.push(index.slot(gt_ids[i], tracker_ids[j]));
            }
        }
        self.id_pairs.clear();
        self.id_pairs.extend_from_slice(index.pairs());
    }

    /// The (gt id, tracker id) pairs with a non-zero IoU in some frame, in order of first
    /// occurrence; [`Frame::pair_slots`] index it.
    pub(crate) fn id_pairs(&self) -> &[(u32, u32)] {
        &self.id_pairs
    }

    #[cfg(test)]
    fn push_frame(&mut self, gt_ids: &[u32], tracker_ids: &[u32], similarity: &[f64]) {
        self.start_frame();
        self.gt_ids.extend_from_slice(gt_ids);
        self.tracker_ids.extend_from_slice(tracker_ids);
        for (k, &value) in similarity.iter().enumerate().filter(|(_, s)| **s != 0.0) {
            self.nonzero.push(k as u32);
            self.values.push(value);
        }
    }

    fn start_frame(&mut self) {
        self.starts.push([self.gt_ids.len(), self.tracker_ids.len(), self.nonzero.len()]);
    }

    pub(crate) fn finish_frames(&mut self) {
        self.start_frame();
    }

    /// Number of frames (`seqLength`).
    pub(crate) fn num_timesteps(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// Number of scored gt boxes.
    pub(crate) fn num_gt_dets(&self) -> usize {
        self.gt_ids.len()
    }

    /// Number of tracker boxes after preprocessing.
    pub(crate) fn num_tracker_dets(&self) -> usize {
        self.tracker_ids.len()
    }

    /// Frame index `t` (0-based).
    pub(crate) fn frame(&self, t: usize) -> Frame<'_> {
        let [g0, k0, n0] = self.starts[t];
        let [g1, k1, n1] = self.starts[t + 1];
        Frame {
            gt_ids: &self.gt_ids[g0..g1],
            tracker_ids: &self.tracker_ids[k0..k1],
            nonzero: &self.nonzero[n0..n1],
            values: &self.values[n0..n1],
            pair_slots: &self.pair_slots[n0..n1],
        }
    }

    /// All frames in order.
    pub(crate) fn frames(&self) -> impl Iterator<Item = Frame<'_>> {
        (0..self.num_timesteps()).map(|t| self.frame(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divisor_divides_exactly() {
        let mut seed = 7u64;
        let mut numbers = vec![0u32, 1, 2, 3, u32::MAX, u32::MAX - 1, 1 << 31, (1 << 31) - 1];
        let mut divisors = vec![1u32, 2, 3, 7, 200, 1 << 16, u32::MAX, u32::MAX - 1, (1 << 31) + 1];
        for _ in 0..2000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            numbers.push((seed >> 32) as u32 >> (seed % 32));
            divisors.push(((seed >> 16) as u32 >> (seed % 31)).max(1));
        }
        for &d in &divisors {
            let divisor = Divisor::new(d);
            for &n in &numbers {
                assert_eq!(divisor.div_rem(n), (n / d, n % d), "{n} / {d}");
            }
        }
    }
}

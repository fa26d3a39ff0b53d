//! The dataset layer (evaluation.md §1.2-1.5): checks the parsed files, removes tracker
//! boxes matched to distractors, keeps the scored gt rows, relabels ids to `0..G` / `0..T`
//! in sorted order and computes the IoU matrices, into one normalised [`Sequence`] per
//! (tracker, sequence). Metrics only ever see a [`Sequence`].

use mottrack_core::error::InputError;
use crate::EvalError;
use crate::benchmark::{Benchmark, PEDESTRIAN, VALID_CLASSES};
use crate::id_pairs::PairIndex;
use crate::iou::{Corners, Sweep};
use crate::matching::{MatchError, Matcher};
use crate::parse::{self, FileKind, FrameTable, Row};
use mottrack_core::numeric::EPS;
use std::path::{Path, PathBuf};

/// One frame of a [`Sequence`]: relabelled ids and the non-zero entries of the gt x tracker
/// IoU matrix (stored sparsely: in a crowd almost every pair has IoU 0).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Relabelled gt ids (`0..num_gt_ids`), in file order.
    pub gt_ids: &'a [u32],
    /// Relabelled tracker ids (`0..num_tracker_ids`), in file order.
    pub tracker_ids: &'a [u32],
    /// Row-major positions (`i * tracker_ids.len() + j`) of the non-zero IoUs, increasing.
    pub nonzero: &'a [u32],
    /// The non-zero IoUs: `values[k]` is the IoU at `nonzero[k]`.
    pub values: &'a [f64],
    /// Per non-zero entry, the slot of its (gt id, tracker id) pair in
    /// [`Sequence::id_pairs`].
    pub pair_slots: &'a [u32],
}

impl Frame<'_> {
    /// IoU of gt row `i` and tracker row `j` (0 where no entry is stored).
    #[inline]
    pub fn similarity(&self, i: usize, j: usize) -> f64 {
        let position = (i * self.tracker_ids.len() + j) as u32;
        match self.nonzero.binary_search(&position) {
            Ok(k) => self.values[k],
            Err(_) => 0.0,
        }
    }

    /// `(row-major position, IoU)` of every non-zero entry, by increasing position.
    #[inline]
    pub fn entries(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.nonzero.iter().zip(self.values).map(|(&p, &v)| (p as usize, v))
    }

    /// `(gt row, tracker row, IoU, pair slot)` of every non-zero entry, by increasing
    /// position (row and column by a multiply-shift per entry, no division).
    #[inline]
    pub fn cells(&self) -> impl Iterator<Item = (usize, usize, f64, u32)> + '_ {
        let divide = Divisor::new(self.tracker_ids.len().max(1) as u32);
        self.nonzero.iter().zip(self.values).zip(self.pair_slots).map(move |((&position, &value), &slot)| {
            let (row, column) = divide.div_rem(position);
            (row as usize, column as usize, value, slot)
        })
    }

    /// The dense row-major IoU matrix (for tests and small frames).
    pub fn dense_similarity(&self) -> Vec<f64> {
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
    /// Sequence name.
    pub name: String,
    /// Number of distinct gt ids (after preprocessing).
    pub num_gt_ids: usize,
    /// Number of distinct tracker ids (after preprocessing).
    pub num_tracker_ids: usize,
    /// Per frame, the start of its gt ids, tracker ids and non-zero entries; one extra
    /// entry at the end.
    starts: Vec<[usize; 3]>,
    gt_ids: Vec<u32>,
    tracker_ids: Vec<u32>,
    nonzero: Vec<u32>,
    values: Vec<f64>,
    pair_slots: Vec<u32>,
    /// The (gt id, tracker id) pairs with a non-zero IoU in some frame, by first occurrence.
    id_pairs: Vec<(u32, u32)>,
    /// Per gt entry, its row in the gt file's table; per tracker entry, its row in the
    /// tracker file's table (empty for [`Sequence::from_frames`]).
    source_rows: (Vec<u32>, Vec<u32>),
}

impl Sequence {
    /// The rows, in the gt table ([`GroundTruth::table`]) and in the tracker table, of the
    /// entries of frame `t` (parallel to [`Frame::gt_ids`] and [`Frame::tracker_ids`]);
    /// `None` for a sequence built by [`Sequence::from_frames`].
    pub fn source_rows(&self, t: usize) -> Option<(&[u32], &[u32])> {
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
    pub fn from_frames(name: &str, frames: &[(Vec<u32>, Vec<u32>, Vec<f64>)]) -> Self {
        let mut sequence = Self { name: name.to_string(), ..Self::default() };
        for (gt_ids, tracker_ids, similarity) in frames {
            assert_eq!(similarity.len(), gt_ids.len() * tracker_ids.len(), "similarity has the wrong size");
            sequence.push_frame(gt_ids, tracker_ids, similarity);
        }
        sequence.finish_frames();
        sequence.num_gt_ids = sequence.gt_ids.iter().map(|&g| g as usize + 1).max().unwrap_or(0);
        sequence.num_tracker_ids = sequence.tracker_ids.iter().map(|&t| t as usize + 1).max().unwrap_or(0);
        sequence.index_pairs(&mut PairIndex::new());
        sequence
    }

    /// Numbers the co-occurring id pairs ([`Sequence::id_pairs`], [`Frame::pair_slots`]).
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
    pub fn id_pairs(&self) -> &[(u32, u32)] {
        &self.id_pairs
    }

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

    fn finish_frames(&mut self) {
        self.start_frame();
    }

    /// Number of frames (`seqLength`).
    pub fn num_timesteps(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// Number of scored gt boxes.
    pub fn num_gt_dets(&self) -> usize {
        self.gt_ids.len()
    }

    /// Number of tracker boxes after preprocessing.
    pub fn num_tracker_dets(&self) -> usize {
        self.tracker_ids.len()
    }

    /// Frame index `t` (0-based).
    pub fn frame(&self, t: usize) -> Frame<'_> {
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
    pub fn frames(&self) -> impl Iterator<Item = Frame<'_>> {
        (0..self.num_timesteps()).map(|t| self.frame(t))
    }
}

/// The first frame (0-based) where an id appears twice, with the repeated ids (sorted) and
/// the line of the first repetition.
#[derive(Debug, Clone, PartialEq)]
struct Duplicate {
    frame: usize,
    ids: Vec<i64>,
    line: u32,
}

/// Maps ids (any i64) to dense indices: a table over `min..=max` when the range is small,
/// else binary search in the sorted distinct ids.
#[derive(Debug, Clone)]
struct IdIndex {
    min: i64,
    table: Vec<u32>,
    sorted: Vec<i64>,
}

const NO_INDEX: u32 = u32::MAX;
const MAX_TABLE: i64 = 1 << 22;

impl IdIndex {
    /// The sorted distinct values of `ids` get indices `0..n` in ascending order.
    fn new(ids: impl Iterator<Item = i64> + Clone) -> Self {
        let (min, max) = ids.clone().fold((i64::MAX, i64::MIN), |(lo, hi), id| (lo.min(id), hi.max(id)));
        if min > max {
            return Self { min: 0, table: Vec::new(), sorted: Vec::new() };
        }
        if max - min < MAX_TABLE {
            let mut table = vec![NO_INDEX; (max - min + 1) as usize];
            for id in ids {
                table[(id - min) as usize] = 0;
            }
            let mut next = 0;
            for slot in table.iter_mut() {
                if *slot == 0 {
                    *slot = next;
                    next += 1;
                }
            }
            Self { min, table, sorted: Vec::new() }
        } else {
            let mut sorted: Vec<i64> = ids.collect();
            sorted.sort_unstable();
            sorted.dedup();
            Self { min, table: Vec::new(), sorted }
        }
    }

    fn len(&self) -> usize {
        if self.table.is_empty() { self.sorted.len() } else { self.table.iter().filter(|&&v| v != NO_INDEX).count() }
    }

    /// The index of an id that was given to [`IdIndex::new`].
    #[inline]
    fn get(&self, id: i64) -> u32 {
        if self.table.is_empty() {
            self.sorted.binary_search(&id).map(|i| i as u32).unwrap_or(NO_INDEX)
        } else {
            self.table[(id - self.min) as usize]
        }
    }
}

/// The first frame of `table` in which some id appears twice.
fn first_duplicate(table: &FrameTable) -> Option<Duplicate> {
    let index = IdIndex::new(table.rows.iter().map(|r| r.id));
    let mut stamp = vec![0u32; index.len()];
    for t in 0..table.num_frames() {
        let rows = table.frame(t);
        let mut first_line = None;
        for row in rows {
            let slot = &mut stamp[index.get(row.id) as usize];
            if *slot == t as u32 + 1 {
                first_line.get_or_insert(row.line);
            }
            *slot = t as u32 + 1;
        }
        if let Some(line) = first_line {
            let mut ids: Vec<i64> = rows.iter().map(|r| r.id).collect();
            ids.sort_unstable();
            let mut repeated: Vec<i64> = ids.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect();
            repeated.dedup();
            return Some(Duplicate { frame: t, ids: repeated, line });
        }
    }
    None
}

fn join_ids<T: ToString>(ids: &[T]) -> String {
    ids.iter().map(|id| id.to_string()).collect::<Vec<_>>().join(" ")
}

/// The ground truth of one sequence, parsed and checked once and shared by every tracker.
#[derive(Debug, Clone)]
pub struct GroundTruth {
    /// Sequence name.
    pub sequence: String,
    /// The gt file.
    pub path: PathBuf,
    /// The rules.
    pub benchmark: Benchmark,
    table: FrameTable,
    /// Per frame: some row has a distractor class.
    has_distractor: Vec<bool>,
    /// Per frame: the first row (index into the table) with a class outside 1..=13.
    invalid_class: Vec<Option<usize>>,
    duplicate: Option<Duplicate>,
    /// Scored rows (indices into `table.rows`), grouped by frame.
    kept_rows: Vec<u32>,
    kept_offsets: Vec<usize>,
    /// Relabelled ids of `kept_rows`.
    kept_ids: Vec<u32>,
    num_ids: usize,
}

impl GroundTruth {
    /// Reads `path` (the gt of `sequence`, `length` frames) under `benchmark`'s rules.
    pub fn read(path: &Path, sequence: &str, length: u32, benchmark: Benchmark) -> Result<Self, InputError> {
        Self::read_with(path, sequence, length, benchmark, &mut Vec::new(), &mut Vec::new())
    }

    /// [`GroundTruth::read`], reading the file into `buffer` and parsing into `scratch`
    /// (both reused between files).
    pub fn read_with(
        path: &Path,
        sequence: &str,
        length: u32,
        benchmark: Benchmark,
        buffer: &mut Vec<u8>,
        scratch: &mut Vec<Row>,
    ) -> Result<Self, InputError> {
        let mut table = FrameTable::default();
        parse::read_into(path, FileKind::GroundTruth, sequence, length, buffer, &mut table, scratch)?;
        Ok(Self::new(path, sequence, table, benchmark))
    }

    /// Prepares a parsed gt table.
    pub fn new(path: &Path, sequence: &str, table: FrameTable, benchmark: Benchmark) -> Self {
        let frames = table.num_frames();
        let mut has_distractor = vec![false; frames];
        let mut invalid_class = vec![None; frames];
        let mut kept_rows = Vec::with_capacity(table.rows.len());
        let mut kept_offsets = Vec::with_capacity(frames + 1);
        kept_offsets.push(0);
        for t in 0..frames {
            for index in table.range(t) {
                let row = &table.rows[index];
                has_distractor[t] |= benchmark.is_distractor(row.class);
                if invalid_class[t].is_none() && !VALID_CLASSES.contains(&row.class) {
                    invalid_class[t] = Some(index);
                }
                let scored = row.is_considered() && (!benchmark.preprocesses() || row.class == PEDESTRIAN);
                if scored {
                    kept_rows.push(index as u32);
                }
            }
            kept_offsets.push(kept_rows.len());
        }
        let ids = IdIndex::new(kept_rows.iter().map(|&i| table.rows[i as usize].id));
        let kept_ids = kept_rows.iter().map(|&i| ids.get(table.rows[i as usize].id)).collect();
        let duplicate = first_duplicate(&table);
        Self {
            sequence: sequence.to_string(),
            path: path.to_path_buf(),
            benchmark,
            has_distractor,
            invalid_class,
            duplicate,
            kept_rows,
            kept_offsets,
            kept_ids,
            num_ids: ids.len(),
            table,
        }
    }

    /// Number of frames.
    pub fn num_frames(&self) -> usize {
        self.table.num_frames()
    }

    /// The parsed gt file (rows of every class; [`Sequence::source_rows`] index it).
    pub fn table(&self) -> &FrameTable {
        &self.table
    }
}

/// Most overlapping (gt, tracker) box pairs stored for one frame (16 bytes each); a frame
/// with more fails its sequence with a message instead of exhausting memory. A frame of
/// 1400 boxes that all overlap each other stays under it (real frames hold far fewer
/// pairs); it is below [`MAX_SEQUENCE_PAIRS`] even when every pair is a new id pair.
pub const MAX_FRAME_PAIRS: usize = 1 << 21;

/// The memory budget of one sequence, in units of about 32 bytes: each stored overlapping
/// box pair costs 1 and each distinct (gt id, tracker id) pair [`ID_PAIR_UNITS`] (the
/// metrics keep several counts per id pair). 2^24 units keep one (tracker, sequence) pair
/// under about 1 GiB of address space (each worker thread evaluates one pair at a time); a sequence over budget fails (alone) with
/// [`MatchError::SequencePairs`] as soon as it is reached, before more is allocated.
/// Measured: 64 frames of 160 000 pairs (10.2 M pairs, 160 000 id pairs) use 329 MB; one
/// frame of 7.84 M pairs that are all distinct id pairs used 1.19 GB.
pub const MAX_SEQUENCE_PAIRS: usize = 1 << 24;

/// What one distinct id pair counts against [`MAX_SEQUENCE_PAIRS`].
pub const ID_PAIR_UNITS: usize = 4;

/// Longest sequence (frames) whose per-frame buffers a [`Workspace`] keeps for the next one.
pub const MAX_RECYCLED_FRAMES: usize = 1 << 16;

/// Reusable buffers for [`prepare`].
#[derive(Debug, Default)]
pub struct Workspace {
    matcher: Matcher,
    pairs: Vec<(u32, u32)>,
    removed: Vec<bool>,
    sweep: Sweep,
    removal: Vec<(u32, u32, f64)>,
    relevant: Vec<bool>,
    pair_index: PairIndex,
    kept_tracker: Vec<u32>,
    kept_tracker_offsets: Vec<usize>,
    hota: crate::hota::Buffers,
    identity: Vec<u32>,
    /// Recycled per-job buffers of [`crate`]'s workers.
    pub(crate) spare_sequence: Sequence,
    pub(crate) spare_bytes: Vec<u8>,
    pub(crate) spare_table: FrameTable,
    pub(crate) spare_rows: Vec<Row>,
    /// The per-sequence budget; `None`: [`MAX_SEQUENCE_PAIRS`] (tests use a small one).
    pub(crate) sequence_pairs: Option<usize>,
}

impl Workspace {
    /// Empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Drops the recycled buffers that hold one entry per frame after a sequence of more
    /// than [`MAX_RECYCLED_FRAMES`] frames, so that a long sequence's memory is released
    /// with it instead of being kept for the rest of the run.
    pub(crate) fn trim(&mut self) {
        if self.spare_sequence.starts.capacity() > MAX_RECYCLED_FRAMES + 1 {
            self.spare_sequence = Sequence::default();
        }
        if self.spare_table.num_frames() > MAX_RECYCLED_FRAMES {
            self.spare_table = FrameTable::default();
        }
        if self.kept_tracker_offsets.capacity() > MAX_RECYCLED_FRAMES + 1 {
            self.kept_tracker_offsets = Vec::new();
        }
    }

    /// Buffers whose matcher never takes a shortcut (see [`Matcher::without_shortcuts`]).
    pub fn without_shortcuts() -> Self {
        Self { matcher: Matcher::without_shortcuts(), ..Self::default() }
    }

    /// HOTA on `sequence` with this workspace's buffers.
    pub fn hota(&mut self, sequence: &Sequence) -> Result<crate::hota::HotaResult, MatchError> {
        crate::hota::evaluate_in(sequence, &mut self.matcher, &mut self.hota)
    }

    /// Identity on `sequence` with this workspace's buffers.
    pub fn identity(&mut self, sequence: &Sequence) -> Result<crate::identity::IdentityCounts, MatchError> {
        crate::identity::evaluate_in(sequence, self.matcher.solver(), &mut self.identity)
    }

    /// The matcher, for the metrics.
    pub fn matcher(&mut self) -> &mut Matcher {
        &mut self.matcher
    }
}

/// Checks a tracker's rows against the gt and builds the normalised [`Sequence`]
/// (evaluation.md §1.3): duplicate ids (tracker before gt in each frame), then frame by
/// frame the tracker class check, the gt class check and distractor removal.
pub fn prepare(
    gt: &GroundTruth,
    tracker: &FrameTable,
    tracker_path: &Path,
    work: &mut Workspace,
) -> Result<Sequence, EvalError> {
    let mut sequence = Sequence::default();
    prepare_into(gt, tracker, tracker_path, work, &mut sequence)?;
    Ok(sequence)
}

/// [`prepare`] into `out`, reusing its allocations.
pub fn prepare_into(
    gt: &GroundTruth,
    tracker: &FrameTable,
    tracker_path: &Path,
    work: &mut Workspace,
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
    let result = check_and_remove(gt, tracker, tracker_path, work, &mut kept_tracker, &mut kept_tracker_offsets)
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
    work: &mut Workspace,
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
                remove_distractors(gt, gt_range, tracker_rows, work).map_err(|e| {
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
    work: &mut Workspace,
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
    work: &mut Workspace,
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
    let matched =
        work.matcher.decomposed_sparse(n, tracker.len(), &work.removal, Some(&work.relevant), &mut work.pairs)?;
    if !matched {
        work.matcher.full_sparse(n, tracker.len(), &work.removal, &mut work.pairs)?;
    }
    for &(i, j) in &work.pairs {
        if work.relevant[i as usize] {
            work.removed[j as usize] = true;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iou::{SHORT_ROW, box_iou};
    use mottrack_core::geometry::Tlwh;

    fn gt(text: &str, length: u32, benchmark: Benchmark) -> GroundTruth {
        let table = parse::parse(Path::new("gt.txt"), text.as_bytes(), FileKind::GroundTruth, "S", length).unwrap();
        GroundTruth::new(Path::new("gt.txt"), "S", table, benchmark)
    }

    fn tracker(text: &str, length: u32) -> FrameTable {
        parse::parse(Path::new("t.txt"), text.as_bytes(), FileKind::Tracker, "S", length).unwrap()
    }

    proptest::proptest! {
        /// The sparse IoU matrix (with the sweep's skips) equals every pair's `box_iou`. With
        /// a small `spread` the boxes pile up, and rows outgrow SHORT_ROW.
        #[test]
        fn the_sparse_iou_matrix_holds_every_non_zero_pair(
            spread in proptest::prop_oneof![proptest::strategy::Just(1.0f64), proptest::strategy::Just(0.04)],
            gt_boxes in proptest::collection::vec((-50.0f64..500.0, 0.0f64..300.0, -5.0f64..120.0, 1.0f64..200.0), 1..40),
            tracker_boxes in proptest::collection::vec((-50.0f64..500.0, 0.0f64..300.0, -5.0f64..120.0, 1.0f64..200.0), 1..40),
        ) {
            let pile = |boxes: Vec<(f64, f64, f64, f64)>| -> Vec<(f64, f64, f64, f64)> {
                boxes.into_iter().map(|(x, y, w, h)| (x * spread, y * spread, w, h)).collect()
            };
            let (gt_boxes, tracker_boxes) = (pile(gt_boxes), pile(tracker_boxes));
            let text = |boxes: &[(f64, f64, f64, f64)], gt: bool| -> String {
                boxes.iter().enumerate().map(|(i, (x, y, w, h))| {
                    if gt { format!("1,{},{x},{y},{w},{h},1,1,1\n", i + 1) } else { format!("1,{},{x},{y},{w},{h},1,-1,-1,-1\n", i + 1) }
                }).collect()
            };
            let truth = gt(&text(&gt_boxes, true), 1, Benchmark::Mot15);
            let table = tracker(&text(&tracker_boxes, false), 1);
            let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Workspace::new()).unwrap();
            let frame = sequence.frame(0);
            let dense = frame.dense_similarity();
            let m = tracker_boxes.len();
            let cells: Vec<(usize, f64, u32)> = frame.cells().map(|(i, j, v, slot)| (i * m + j, v, slot)).collect();
            let entries: Vec<(usize, f64, u32)> =
                frame.entries().zip(frame.pair_slots).map(|((p, v), &slot)| (p, v, slot)).collect();
            proptest::prop_assert_eq!(cells, entries);
            for (i, g) in gt_boxes.iter().enumerate() {
                for (j, k) in tracker_boxes.iter().enumerate() {
                    let a = Corners::from(&Tlwh::new(g.0, g.1, g.2, g.3));
                    let b = Corners::from(&Tlwh::new(k.0, k.1, k.2, k.3));
                    proptest::prop_assert_eq!(dense[i * m + j].to_bits(), box_iou(&a, &b).to_bits());
                    proptest::prop_assert_eq!(frame.similarity(i, j).to_bits(), box_iou(&a, &b).to_bits());
                }
            }
        }
    }

    #[test]
    fn a_flat_box_starting_far_left_still_meets_the_gt_box() {
        // A case proptest once saved for the sparse-IoU property test (kept as a plain test
        // since that test's inputs changed): a flat tracker box that starts far left of the gt
        // box it overlaps, so the sweep has to reach back to it.
        let (g, t) =
            ((113.28785932771996, 0.0, 48.88716990550877, 55.520666697568394), (0.0, 0.0, 116.31205881593256, 1.0));
        let truth = gt(&format!("1,1,{},{},{},{},1,1,1\n", g.0, g.1, g.2, g.3), 1, Benchmark::Mot15);
        let table = tracker(&format!("1,1,{},{},{},{},1,-1,-1,-1\n", t.0, t.1, t.2, t.3), 1);
        let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Workspace::new()).unwrap();
        let expected =
            box_iou(&Corners::from(&Tlwh::new(g.0, g.1, g.2, g.3)), &Corners::from(&Tlwh::new(t.0, t.1, t.2, t.3)));
        assert!(expected > 0.0);
        assert_eq!(sequence.frame(0).similarity(0, 0).to_bits(), expected.to_bits());
    }

    #[test]
    fn long_rows_of_piled_boxes_are_sorted_by_index() {
        // 40 gt and 40 tracker boxes that all overlap, the tracker ones numbered against
        // their left edges: every row is longer than SHORT_ROW and its entries arrive in
        // reverse index order.
        let n = 40;
        let gt_text: String = (0..n).map(|i| format!("1,{},{},10,50,120,1,1,1\n", i + 1, 100 + i)).collect();
        let tracker_text: String = (0..n).map(|i| format!("1,{},{},12,50,120,1,-1,-1,-1\n", i + 1, 140 - i)).collect();
        let truth = gt(&gt_text, 1, Benchmark::Mot15);
        let table = tracker(&tracker_text, 1);
        let sequence = prepare(&truth, &table, Path::new("t.txt"), &mut Workspace::new()).unwrap();
        let frame = sequence.frame(0);
        let cells: Vec<(usize, usize)> = frame.cells().map(|(i, j, _, _)| (i, j)).collect();
        let every: Vec<(usize, usize)> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect();
        assert!(n > SHORT_ROW);
        assert_eq!(cells, every);
        for (i, j, value, _) in frame.cells() {
            let a = Corners::from(&Tlwh::new((100 + i) as f64, 10.0, 50.0, 120.0));
            let b = Corners::from(&Tlwh::new((140 - j) as f64, 12.0, 50.0, 120.0));
            assert_eq!(value.to_bits(), box_iou(&a, &b).to_bits(), "({i}, {j})");
        }
    }

    #[test]
    fn a_sequence_over_its_pair_budget_fails_with_its_size_and_the_limit() {
        // 3 frames of 20 identical gt and 20 identical tracker boxes: 400 pairs each.
        let rows =
            |gt: bool| -> String {
                (1..=3)
                    .flat_map(|f| (1..=20).map(move |i| (f, i)))
                    .map(|(f, i)| {
                        if gt {
                            format!("{f},{i},0,0,10,10,1,1,1\n")
                        } else {
                            format!("{f},{i},0,0,10,10,1,-1,-1,-1\n")
                        }
                    })
                    .collect()
            };
        let truth = gt(&rows(true), 3, Benchmark::Mot17);
        let table = tracker(&rows(false), 3);
        // Ids 1..=20 in every frame: 400 id pairs, 4 units each, from frame 1 on.
        let mut work = Workspace { sequence_pairs: Some(2700), ..Workspace::default() };
        let error = prepare(&truth, &table, Path::new("t.txt"), &mut work).unwrap_err();
        assert_eq!(
            error.to_string(),
            "t.txt: sequence S: too large to evaluate: more than 2700 units of overlapping box pairs and id pairs in the sequence (frame 3: 1120 box pairs + 4 x 400 id pairs)"
        );
        work.sequence_pairs = Some(2800);
        assert_eq!(prepare(&truth, &table, Path::new("t.txt"), &mut work).unwrap().frame(2).entries().count(), 400);
    }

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

    #[test]
    fn distractor_matches_are_removed_and_only_pedestrians_scored() {
        // frame 1: pedestrian (id 5) and a static person (id 9, class 7); the tracker boxes
        // on each. Frame 2: a zero-marked pedestrian and a car, tracker boxes on both.
        let gt_text = "1,5,0,0,10,10,1,1,1\n1,9,100,0,10,10,1,7,1\n2,5,0,0,10,10,0,1,1\n2,6,100,0,10,10,1,3,1\n";
        let trk_text = "1,1,0,0,10,10,1,-1,-1,-1\n1,2,100,0,10,10,1,-1,-1,-1\n2,1,0,0,10,10,1,-1,-1,-1\n2,3,100,0,10,10,1,-1,-1,-1\n";
        let gt = gt(gt_text, 2, Benchmark::Mot17);
        let sequence = prepare(&gt, &tracker(trk_text, 2), Path::new("t.txt"), &mut Workspace::new()).unwrap();
        assert_eq!((sequence.num_gt_dets(), sequence.num_gt_ids), (1, 1));
        // the box on the static person is removed; the one on the car stays (an FP).
        assert_eq!((sequence.num_tracker_dets(), sequence.num_tracker_ids), (3, 2));
        assert_eq!(sequence.frame(0).tracker_ids, &[0]);
        assert_eq!(sequence.frame(1).tracker_ids, &[0, 1]);
        assert_eq!(sequence.frame(1).gt_ids, &[] as &[u32]);
        assert_eq!(sequence.frame(0).dense_similarity(), [1.0]);
    }

    #[test]
    fn mot15_keeps_every_considered_row() {
        let gt = gt("1,5,0,0,10,10,1,-1,-1,-1\n1,9,100,0,10,10,1,7,1,1\n", 1, Benchmark::Mot15);
        let sequence =
            prepare(&gt, &tracker("1,4,100,0,10,10,1,-1,-1,-1\n", 1), Path::new("t.txt"), &mut Workspace::new())
                .unwrap();
        assert_eq!((sequence.num_gt_dets(), sequence.num_tracker_dets()), (2, 1));
        assert_eq!(sequence.frame(0).dense_similarity(), [0.0, 1.0]);
    }

    #[test]
    fn ids_are_relabelled_in_sorted_order() {
        let gt = gt("1,30,0,0,10,10,1,1,1\n1,4,50,0,10,10,1,1,1\n2,7,0,0,10,10,1,1,1\n", 2, Benchmark::Mot17);
        let sequence = prepare(
            &gt,
            &tracker("2,1000000000000,0,0,1,1,1\n1,3,0,0,1,1,1\n", 2),
            Path::new("t.txt"),
            &mut Workspace::new(),
        )
        .unwrap();
        assert_eq!(sequence.frame(0).gt_ids, &[2, 0]);
        assert_eq!(sequence.frame(1).gt_ids, &[1]);
        assert_eq!(sequence.frame(0).tracker_ids, &[0]);
        assert_eq!(sequence.frame(1).tracker_ids, &[1]);
    }

    #[test]
    fn checks_report_trackeval_errors_with_file_and_line() {
        let work = &mut Workspace::new();
        let g = gt("1,1,0,0,10,10,1,1,1\n2,1,0,0,10,10,1,1,1\n2,1,5,0,10,10,1,1,1\n", 3, Benchmark::Mot17);
        let dup_tracker = tracker("1,4,0,0,1,1,1\n1,4,0,0,1,1,1\n", 3);
        let error = prepare(&g, &dup_tracker, Path::new("t.txt"), work).unwrap_err();
        assert_eq!(
            error.to_string(),
            "t.txt:2: sequence S, frame 1: tracker predicts the same id more than once in a single timestep (ids: 4)"
        );
        let error = prepare(&g, &tracker("", 3), Path::new("t.txt"), work).unwrap_err();
        assert_eq!(
            error.to_string(),
            "gt.txt:3: sequence S, frame 2: ground-truth has the same id more than once in a single timestep (ids: 1)"
        );

        let g = gt("1,1,0,0,10,10,1,1,1\n2,1,0,0,10,10,1,14,1\n", 2, Benchmark::Mot17);
        let error = prepare(&g, &tracker("2,4,0,0,1,1,1,4.48,0,0\n", 2), Path::new("t.txt"), work).unwrap_err();
        assert!(
            error.to_string().starts_with(
                "t.txt:1: sequence S, frame 2: evaluation is only valid for the pedestrian class, found class 4"
            ),
            "{error}"
        );
        let error = prepare(&g, &tracker("2,4,0,0,1,1,1,-1,-1,-1\n", 2), Path::new("t.txt"), work).unwrap_err();
        assert!(
            error.to_string().starts_with("gt.txt:2: sequence S, frame 2: invalid ground-truth class 14"),
            "{error}"
        );
        // no tracker box in that frame: TrackEval does not look at the gt classes.
        assert!(prepare(&g, &tracker("1,4,0,0,1,1,1,-1,-1,-1\n", 2), Path::new("t.txt"), work).is_ok());
    }
}

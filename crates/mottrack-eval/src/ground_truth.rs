//! The ground truth of one sequence, parsed, checked and preprocessed once (evaluation.md
//! §1.2-1.3: scored rows, relabelled ids, per-frame distractor and class flags) and shared
//! by every tracker evaluated on it; and the duplicate-id check both files go through.

use mottrack_core::error::InputError;
use mottrack_data::mot::benchmark::{Benchmark, FrameWindow, PEDESTRIAN, VALID_CLASSES};
use mottrack_data::mot::parse::{self, FileKind, FrameTable, Row};
use std::path::{Path, PathBuf};

/// The first frame (0-based) where an id appears twice, with the repeated ids (sorted) and
/// the line of the first repetition.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Duplicate {
    pub(crate) frame: usize,
    pub(crate) ids: Vec<i64>,
    pub(crate) line: u32,
}

/// Maps ids (any i64) to dense indices: a table over `min..=max` when the range is small,
/// else binary search in the sorted distinct ids.
#[derive(Debug, Clone)]
pub(crate) struct IdIndex {
    min: i64,
    table: Vec<u32>,
    sorted: Vec<i64>,
}

const NO_INDEX: u32 = u32::MAX;
const MAX_TABLE: i64 = 1 << 22;

impl IdIndex {
    /// The sorted distinct values of `ids` get indices `0..n` in ascending order.
    pub(crate) fn new(ids: impl Iterator<Item = i64> + Clone) -> Self {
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

    pub(crate) fn len(&self) -> usize {
        if self.table.is_empty() { self.sorted.len() } else { self.table.iter().filter(|&&v| v != NO_INDEX).count() }
    }

    /// The index of an id that was given to [`IdIndex::new`].
    #[inline]
    pub(crate) fn get(&self, id: i64) -> u32 {
        if self.table.is_empty() {
            self.sorted.binary_search(&id).map(|i| i as u32).unwrap_or(NO_INDEX)
        } else {
            self.table[(id - self.min) as usize]
        }
    }
}

/// The first frame of `table` in which some id appears twice.
pub(crate) fn first_duplicate(table: &FrameTable) -> Option<Duplicate> {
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

pub(crate) fn join_ids<T: ToString>(ids: &[T]) -> String {
    ids.iter().map(|id| id.to_string()).collect::<Vec<_>>().join(" ")
}

/// The ground truth of one sequence, parsed and checked once and shared by every tracker.
#[derive(Debug, Clone)]
pub struct GroundTruth {
    pub sequence: String,
    /// The gt file.
    pub path: PathBuf,
    pub benchmark: Benchmark,
    pub(crate) table: FrameTable,
    /// Per frame: some row has a distractor class.
    pub(crate) has_distractor: Vec<bool>,
    /// Per frame: the first row (index into the table) with a class outside 1..=13.
    pub(crate) invalid_class: Vec<Option<usize>>,
    pub(crate) duplicate: Option<Duplicate>,
    /// Scored rows (indices into `table.rows`), grouped by frame.
    pub(crate) kept_rows: Vec<u32>,
    pub(crate) kept_offsets: Vec<usize>,
    /// Relabelled ids of `kept_rows`.
    pub(crate) kept_ids: Vec<u32>,
    pub(crate) num_ids: usize,
}

impl GroundTruth {
    /// Reads `path` (the gt of `sequence`, `length` frames) under `benchmark`'s rules.
    pub fn read(path: &Path, sequence: &str, length: u32, benchmark: Benchmark) -> Result<Self, InputError> {
        Self::read_with(path, sequence, FrameWindow::all(length), benchmark, &mut Vec::new(), &mut Vec::new())
    }

    /// [`GroundTruth::read`] of the frames of `window` only (renumbered from 1) of a
    /// sequence of `length` frames.
    pub fn read_frames(
        path: &Path,
        sequence: &str,
        length: u32,
        window: FrameWindow,
        benchmark: Benchmark,
    ) -> Result<Self, InputError> {
        let window = FrameWindow { last: window.last.min(length), ..window };
        Self::read_with(path, sequence, window, benchmark, &mut Vec::new(), &mut Vec::new())
    }

    /// [`GroundTruth::read`] of the frames `window` (of `window.last` frames in all),
    /// reading the file into `buffer` and parsing into `scratch` (both reused between files).
    pub(crate) fn read_with(
        path: &Path,
        sequence: &str,
        window: FrameWindow,
        benchmark: Benchmark,
        buffer: &mut Vec<u8>,
        scratch: &mut Vec<Row>,
    ) -> Result<Self, InputError> {
        let mut table = FrameTable::default();
        parse::read_into(path, FileKind::GroundTruth, sequence, window.last, buffer, &mut table, scratch)?;
        table.keep(window);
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

    pub fn num_frames(&self) -> usize {
        self.table.num_frames()
    }

    /// The parsed gt file (rows of every class; [`Sequence::source_rows`](crate::Sequence::source_rows) index it).
    pub(crate) fn table(&self) -> &FrameTable {
        &self.table
    }
}

//! Evaluating one (tracker, sequence) pair: the tracker file (or text) is read into recycled
//! buffers, checked and normalised against the [`GroundTruth`] ([`prepare`]), and the
//! outputs asked for are computed on the normalised [`Sequence`]: the metric families
//! ([`evaluate_sequence`]), the CLEAR events, or both from one CLEAR pass. Every path that
//! evaluates a pair (the driver's files, `evaluate_text`) goes through
//! [`evaluate_table`], with one [`Workspace`] per worker.

use crate::clear::{self, ClearCounts};
use crate::count::Counts;
use crate::error::{EvalError, MatchError};
use crate::evaluation::{MetricSet, Metrics};
use crate::events::{self, SequenceEvents};
use crate::ground_truth::GroundTruth;
use crate::hota::{self, NumpySums};
use crate::identity;
use crate::matching::Matcher;
use crate::prepare::{self as preparing, prepare_into};
use crate::sequence::Sequence;
use mottrack_data::mot::benchmark::FrameWindow;
use mottrack_data::mot::parse::{self, FileKind, FrameTable, Row};
use std::path::Path;

/// Longest sequence (frames) whose per-frame buffers a [`Workspace`] keeps for the next one.
pub(crate) const MAX_RECYCLED_FRAMES: usize = 1 << 16;

/// The buffers one worker reuses from one (tracker, sequence) pair to the next: the
/// matcher, the preprocessing and metric scratch, and the file, table and sequence buffers.
#[derive(Debug, Default)]
pub struct Workspace {
    matcher: Matcher,
    pub(crate) prepare: preparing::Scratch,
    hota: hota::Buffers,
    identity: Vec<u32>,
    pub(crate) spare_sequence: Sequence,
    pub(crate) spare_bytes: Vec<u8>,
    pub(crate) spare_table: FrameTable,
    pub(crate) spare_rows: Vec<Row>,
}

impl Workspace {
    pub fn new() -> Self {
        Self::default()
    }

    /// Buffers whose matcher never takes a shortcut: the solver always runs on the full
    /// matrix, exactly as TrackEval does (slower; the shortcuts are tested against it).
    pub fn without_shortcuts() -> Self {
        Self { matcher: Matcher::without_shortcuts(), ..Self::default() }
    }

    /// Buffers whose HOTA sums follow `sums` (default: [`NumpySums::Chunked`]).
    pub fn with_numpy_sums(sums: NumpySums) -> Self {
        let mut work = Self::default();
        work.hota.sums = sums;
        work
    }

    /// The matcher, for the metrics ([`crate::hota::evaluate`], [`crate::clear::evaluate`]).
    pub fn matcher(&mut self) -> &mut Matcher {
        &mut self.matcher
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
        self.prepare.trim(MAX_RECYCLED_FRAMES);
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
    prepare_into(gt, tracker, tracker_path, &mut work.prepare, &mut work.matcher, &mut sequence)?;
    Ok(sequence)
}

/// Runs the metric families on one normalised sequence.
///
/// Fails with [`MatchError::TooLarge`] when a frame or the Identity assignment cannot be
/// split into parts below the size limit.
pub fn evaluate_sequence(sequence: &Sequence, metrics: MetricSet, work: &mut Workspace) -> Result<Metrics, MatchError> {
    metrics_with(sequence, metrics, work, |matcher| clear::evaluate(sequence, matcher))
}

/// The metric families of `set` in TrackEval's order (HOTA, CLEAR, Identity), CLEAR's
/// counts from `clear`.
fn metrics_with(
    sequence: &Sequence,
    set: MetricSet,
    work: &mut Workspace,
    clear: impl FnOnce(&mut Matcher) -> Result<ClearCounts, MatchError>,
) -> Result<Metrics, MatchError> {
    Ok(Metrics {
        hota: if set.hota { Some(hota::evaluate_in(sequence, &mut work.matcher, &mut work.hota)?) } else { None },
        clear: if set.clear { Some(clear(&mut work.matcher)?) } else { None },
        identity: if set.identity {
            Some(identity::evaluate_in(sequence, work.matcher.solver(), &mut work.identity)?)
        } else {
            None
        },
        count: Counts::of(sequence),
    })
}

/// What is computed for each pair once its sequence is prepared: [`MetricSet`] (the
/// metrics), [`Events`] or [`MetricsAndEvents`].
pub(crate) trait Output: Sync {
    type Value: Send;

    /// The outputs of `sequence`, prepared from `gt` and `tracker`.
    fn compute(
        &self,
        sequence: &Sequence,
        gt: &GroundTruth,
        tracker: &FrameTable,
        work: &mut Workspace,
    ) -> Result<Self::Value, MatchError>;
}

impl Output for MetricSet {
    type Value = Metrics;

    fn compute(
        &self,
        sequence: &Sequence,
        _: &GroundTruth,
        _: &FrameTable,
        work: &mut Workspace,
    ) -> Result<Metrics, MatchError> {
        evaluate_sequence(sequence, *self, work)
    }
}

/// The CLEAR events (`mottrack explain`).
pub(crate) struct Events;

impl Output for Events {
    type Value = SequenceEvents;

    fn compute(
        &self,
        sequence: &Sequence,
        gt: &GroundTruth,
        tracker: &FrameTable,
        work: &mut Workspace,
    ) -> Result<SequenceEvents, MatchError> {
        events::sequence_events(sequence, gt, tracker, &mut work.matcher)
    }
}

/// The metrics and the events of one pass: when CLEAR is among the metrics, its counts are
/// those of the events' CLEAR pass (the same decisions, so the same counts).
pub(crate) struct MetricsAndEvents(pub(crate) MetricSet);

impl Output for MetricsAndEvents {
    type Value = (Metrics, SequenceEvents);

    fn compute(
        &self,
        sequence: &Sequence,
        gt: &GroundTruth,
        tracker: &FrameTable,
        work: &mut Workspace,
    ) -> Result<(Metrics, SequenceEvents), MatchError> {
        let mut events = None;
        let metrics = metrics_with(sequence, self.0, work, |matcher| {
            let found = events::sequence_events(sequence, gt, tracker, matcher)?;
            let counts = found.clear;
            events = Some(found);
            Ok(counts)
        })?;
        let events = match events {
            Some(events) => events,
            None => events::sequence_events(sequence, gt, tracker, &mut work.matcher)?,
        };
        Ok((metrics, events))
    }
}

/// Checks and normalises the parsed tracker `table` against `gt` and computes `output` on
/// it; `origin` (the file) names the pair in errors.
pub(crate) fn evaluate_table<O: Output>(
    gt: &GroundTruth,
    table: &FrameTable,
    origin: &Path,
    output: &O,
    work: &mut Workspace,
) -> Result<O::Value, EvalError> {
    let mut sequence = std::mem::take(&mut work.spare_sequence);
    let result = prepare_into(gt, table, origin, &mut work.prepare, &mut work.matcher, &mut sequence).and_then(|()| {
        output.compute(&sequence, gt, table, work).map_err(|cause| EvalError::Sequence {
            path: origin.to_path_buf(),
            sequence: gt.sequence.clone(),
            cause,
        })
    });
    work.spare_sequence = sequence;
    result
}

/// Parses one tracker file, checks and normalises it against the gt, and computes `output`.
pub(crate) fn evaluate_file<O: Output>(
    gt: &GroundTruth,
    tracker_path: &Path,
    window: FrameWindow,
    output: &O,
    work: &mut Workspace,
) -> Result<O::Value, EvalError> {
    let mut bytes = std::mem::take(&mut work.spare_bytes);
    let mut table = std::mem::take(&mut work.spare_table);
    let mut rows = std::mem::take(&mut work.spare_rows);
    if let Ok(metadata) = std::fs::metadata(tracker_path) {
        size_buffers(metadata.len() as usize, &mut bytes, &mut rows, &mut table.rows);
    }
    let read =
        parse::read_into(tracker_path, FileKind::Tracker, &gt.sequence, window.last, &mut bytes, &mut table, &mut rows);
    (work.spare_bytes, work.spare_rows) = (bytes, rows);
    table.keep(window);
    let result = read.map_err(EvalError::from).and_then(|()| evaluate_table(gt, &table, tracker_path, output, work));
    work.spare_table = table;
    work.trim();
    result
}

/// Gives the file buffer and the parser's row buffer room for a file of `len` bytes (plus a
/// quarter, for the next file) before reading: a buffer that is too small is replaced, not
/// grown, since growing copies (and first touches) its whole old allocation. The parser
/// fills `rows` (its scratch) when it has capacity, so the larger of `rows` and
/// `table_rows` is kept there.
fn size_buffers(len: usize, bytes: &mut Vec<u8>, rows: &mut Vec<Row>, table_rows: &mut Vec<Row>) {
    size_file_buffer(len, bytes);
    if table_rows.capacity() > rows.capacity() {
        std::mem::swap(rows, table_rows);
    }
    *table_rows = Vec::new();
    // `parse` reserves one row per 16 bytes.
    let needed = len / 16 + 16;
    if rows.capacity() < needed {
        *rows = Vec::with_capacity(needed + needed / 4);
    }
}

/// Gives the file buffer room for a file of `len` bytes (plus a quarter), replacing it if
/// it is too small (see [`size_buffers`]).
pub(crate) fn size_file_buffer(len: usize, bytes: &mut Vec<u8>) {
    if bytes.capacity() < len + 1 {
        *bytes = Vec::with_capacity(len + len / 4 + 1);
    }
}

#[cfg(test)]
mod tests;

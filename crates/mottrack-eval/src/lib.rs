//! The TrackEval-exact MOTChallenge evaluator (`mottrack eval`, specs/evaluation.md).
//!
//! [`evaluate`] finds the sequences and trackers ([`layout`]), parses and checks the files
//! ([`parse`]), normalises each (tracker, sequence) pair into a [`data::Sequence`]
//! ([`data`]: distractor removal, id relabelling, the IoU matrices of [`iou`]), runs the
//! metric families on it ([`hota`], [`clear`], [`identity`], [`count`]) in parallel, and
//! combines the sequences in sorted order as TrackEval does. [`render`] formats the result
//! ([`report`]); [`trackeval_files`] writes TrackEval's own `pedestrian_summary.txt` and
//! `pedestrian_detailed.csv`, byte for byte.
//!
//! ```no_run
//! use mottrack_eval::{EvalConfig, Format, evaluate, render};
//! let config = EvalConfig::new("MOT16/train", "results");
//! let evaluation = evaluate(&config)?;
//! print!("{}", render(&evaluation, Format::Table));
//! # Ok::<(), mottrack_eval::EvalError>(())
//! ```

pub mod clear;
pub mod count;
pub mod data;
pub mod error;
pub mod events;
pub mod forced;
pub mod hota;
pub mod id_pairs;
pub mod identity;
pub mod in_memory;
pub mod iou;
pub mod layout;
pub mod matching;
pub use mottrack_core::numeric;
pub mod pyformat;
pub mod report;
pub mod trackeval_files;

pub use mottrack_data::mot::benchmark::{self, Benchmark};
pub use mottrack_data::mot::parse;
pub use report::{Format, render};

use clear::ClearCounts;
use count::Counts;
use data::{GroundTruth, Workspace};
pub use error::EvalError;
use hota::{HotaCounts, HotaResult};
use identity::IdentityCounts;
use layout::{SequenceInput, TrackerInput};
use mottrack_core::progress::ProgressHook;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The metric families to compute (TrackEval's Count is always computed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricSet {
    /// HOTA (19 alphas).
    pub hota: bool,
    /// CLEAR MOT (MOTA, MOTP, IDSW, MT/ML, Frag).
    pub clear: bool,
    /// Identity (IDF1).
    pub identity: bool,
}

impl MetricSet {
    /// HOTA, CLEAR and Identity: TrackEval's default.
    pub const ALL: Self = Self { hota: true, clear: true, identity: true };
}

impl Default for MetricSet {
    fn default() -> Self {
        Self::ALL
    }
}

/// What to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalConfig {
    /// Split folder of sequence folders (`SEQ/seqinfo.ini`, `SEQ/gt/gt.txt`).
    pub mot_dir: PathBuf,
    /// A folder of `<SEQ>.txt`, or of tracker folders holding them (see [`layout`]).
    pub results: PathBuf,
    /// Benchmark rules; `None` infers them from the sequence names.
    pub benchmark: Option<Benchmark>,
    /// Sequences to evaluate; empty = every sequence folder with gt.
    pub sequences: Vec<String>,
    /// Trackers (subfolders of `results`) to evaluate; empty = every one found.
    pub trackers: Vec<String>,
    /// Metric families.
    pub metrics: MetricSet,
    /// Where progress is reported (pairs evaluated).
    pub progress: ProgressHook,
}

impl EvalConfig {
    /// Every sequence of `mot_dir`, every tracker of `results`, all metrics, inferred
    /// benchmark, all cores, no progress reported.
    pub fn new(mot_dir: impl Into<PathBuf>, results: impl Into<PathBuf>) -> Self {
        Self {
            mot_dir: mot_dir.into(),
            results: results.into(),
            benchmark: None,
            sequences: Vec::new(),
            trackers: Vec::new(),
            metrics: MetricSet::ALL,
            progress: ProgressHook::default(),
        }
    }
}

/// How the benchmark rules were chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchmarkSource {
    /// `--benchmark`.
    Given,
    /// From the sequence names.
    Inferred,
    /// The names match no benchmark: MOT17 rules.
    Default,
}

/// The results of one sequence, or of several combined.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// HOTA, if computed.
    pub hota: Option<HotaResult>,
    /// CLEAR counts, if computed.
    pub clear: Option<ClearCounts>,
    /// Identity counts, if computed.
    pub identity: Option<IdentityCounts>,
    /// Box and id counts.
    pub count: Counts,
}

impl Metrics {
    /// TrackEval's `combine_sequences` over `parts`, summed in the given order.
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a Metrics> + Clone) -> Metrics {
        let hota_parts: Option<Vec<&HotaResult>> = parts.clone().into_iter().map(|m| m.hota.as_ref()).collect();
        let clear_parts: Option<Vec<ClearCounts>> = parts.clone().into_iter().map(|m| m.clear).collect();
        let identity_parts: Option<Vec<IdentityCounts>> = parts.clone().into_iter().map(|m| m.identity).collect();
        Metrics {
            hota: hota_parts.map(|p| p.into_iter().map(HotaCounts::from).sum::<HotaCounts>().combine()),
            clear: clear_parts.map(|p| p.into_iter().sum()),
            identity: identity_parts.map(|p| p.into_iter().sum()),
            count: parts.into_iter().map(|m| m.count).sum(),
        }
    }
}

/// One sequence's results.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceResult {
    /// Sequence name.
    pub name: String,
    /// Its metrics.
    pub metrics: Metrics,
}

/// One tracker's results: per sequence (sorted by name) and combined.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerResult {
    /// Tracker name.
    pub name: String,
    /// Per sequence evaluated, sorted by name.
    pub sequences: Vec<SequenceResult>,
    /// The sequences evaluated combined: all of them unless [`TrackerResult::failed`] names
    /// some, and then not a COMBINED result (the reports leave it out).
    pub combined: Metrics,
    /// The sequences that could not be evaluated for this tracker (too large: see
    /// [`Evaluation::failures`]), sorted by name.
    pub failed: Vec<String>,
}

impl TrackerResult {
    /// Whether every sequence was evaluated, so that [`TrackerResult::combined`] is the
    /// COMBINED result.
    pub fn is_complete(&self) -> bool {
        self.failed.is_empty()
    }
}

/// The result of [`evaluate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The rules used.
    pub benchmark: Benchmark,
    /// How they were chosen.
    pub benchmark_source: BenchmarkSource,
    /// The metric families computed.
    pub metrics: MetricSet,
    /// Per tracker, sorted by name.
    pub trackers: Vec<TrackerResult>,
    /// The (tracker, sequence) pairs that could not be evaluated (too large, or the solver
    /// failed), in tracker then sequence order. Only [`evaluate_partial`] returns an
    /// evaluation with failures.
    pub failures: Vec<PairFailure>,
}

/// A (tracker, sequence) pair that could not be evaluated: [`EvalError::Sequence`]'s parts.
#[derive(Debug, Clone, PartialEq)]
pub struct PairFailure {
    /// The tracker file.
    pub path: PathBuf,
    /// The sequence.
    pub sequence: String,
    /// What failed.
    pub cause: crate::matching::MatchError,
}

impl From<PairFailure> for EvalError {
    fn from(f: PairFailure) -> Self {
        EvalError::Sequence { path: f.path, sequence: f.sequence, cause: f.cause }
    }
}

impl PairFailure {
    /// The failures as one error (one `error:` line each).
    pub fn error(failures: Vec<PairFailure>) -> EvalError {
        EvalError::all(failures.into_iter().map(EvalError::from).collect())
    }
}

/// Runs the metric families on one normalised sequence.
///
/// Fails with [`matching::MatchError::TooLarge`] when a frame or the Identity assignment
/// cannot be split into parts below the size limit.
pub fn evaluate_sequence(
    sequence: &data::Sequence,
    metrics: MetricSet,
    work: &mut Workspace,
) -> Result<Metrics, crate::matching::MatchError> {
    Ok(Metrics {
        hota: if metrics.hota { Some(work.hota(sequence)?) } else { None },
        clear: if metrics.clear { Some(clear::evaluate(sequence, work.matcher())?) } else { None },
        identity: if metrics.identity { Some(work.identity(sequence)?) } else { None },
        count: Counts::of(sequence),
    })
}

/// Parses one tracker file, checks and normalises it against the gt, and evaluates it.
fn evaluate_pair(
    gt: &GroundTruth,
    tracker_path: &Path,
    length: u32,
    metrics: MetricSet,
    work: &mut Workspace,
) -> Result<Metrics, EvalError> {
    let mut bytes = std::mem::take(&mut work.spare_bytes);
    let mut table = std::mem::take(&mut work.spare_table);
    let mut sequence = std::mem::take(&mut work.spare_sequence);
    let mut rows = std::mem::take(&mut work.spare_rows);
    if let Ok(metadata) = std::fs::metadata(tracker_path) {
        size_buffers(metadata.len() as usize, &mut bytes, &mut rows, &mut table.rows);
    }
    parse::read_into(tracker_path, parse::FileKind::Tracker, &gt.sequence, length, &mut bytes, &mut table, &mut rows)?;
    work.spare_rows = rows;
    data::prepare_into(gt, &table, tracker_path, work, &mut sequence)?;
    let result = evaluate_sequence(&sequence, metrics, work);
    (work.spare_bytes, work.spare_table, work.spare_sequence) = (bytes, table, sequence);
    work.trim();
    result.map_err(|cause| EvalError::Sequence {
        path: tracker_path.to_path_buf(),
        sequence: gt.sequence.clone(),
        cause,
    })
}

/// Gives the file buffer and the parser's row buffer room for a file of `len` bytes (plus a
/// quarter, for the next file) before reading: a buffer that is too small is replaced, not
/// grown, since growing copies (and first touches) its whole old allocation. The parser
/// fills `rows` (its scratch) when it has capacity, so the larger of `rows` and
/// `table_rows` is kept there.
fn size_buffers(len: usize, bytes: &mut Vec<u8>, rows: &mut Vec<parse::Row>, table_rows: &mut Vec<parse::Row>) {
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
fn size_file_buffer(len: usize, bytes: &mut Vec<u8>) {
    if bytes.capacity() < len + 1 {
        *bytes = Vec::with_capacity(len + len / 4 + 1);
    }
}

/// Chooses the benchmark rules for `sequences`.
fn choose_benchmark(
    given: Option<Benchmark>,
    sequences: &[SequenceInput],
) -> Result<(Benchmark, BenchmarkSource), EvalError> {
    if let Some(benchmark) = given {
        return Ok((benchmark, BenchmarkSource::Given));
    }
    match Benchmark::infer(sequences.iter().map(|s| s.name.as_str())).map_err(EvalError::Benchmark)? {
        Some(benchmark) => Ok((benchmark, BenchmarkSource::Inferred)),
        None => Ok((Benchmark::Mot17, BenchmarkSource::Default)),
    }
}

/// The sequences, trackers and rules an [`EvalConfig`] selects, with the missing-file
/// checks done.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// Sequences, sorted by name.
    pub sequences: Vec<SequenceInput>,
    /// Trackers, sorted by name.
    pub trackers: Vec<TrackerInput>,
    /// The rules.
    pub benchmark: Benchmark,
    /// How they were chosen.
    pub benchmark_source: BenchmarkSource,
}

impl Inputs {
    /// Finds the inputs of `config`, failing on a missing tracker, sequence or file.
    pub fn find(config: &EvalConfig) -> Result<Self, EvalError> {
        let sequences = layout::find_sequences(&config.mot_dir, &config.sequences).map_err(EvalError::Layout)?;
        let (benchmark, benchmark_source) = choose_benchmark(config.benchmark, &sequences)?;
        let trackers = layout::find_trackers(&config.results, &sequences).map_err(EvalError::Layout)?;
        let trackers =
            layout::select_trackers(trackers, &config.trackers, &config.results).map_err(EvalError::Layout)?;
        layout::check_tracker_files(&trackers, &sequences).map_err(EvalError::Layout)?;
        Ok(Self { sequences, trackers, benchmark, benchmark_source })
    }
}

/// Evaluates every tracker of `config.results` on the sequences of `config.mot_dir`.
///
/// Fails, with one line per problem naming the sequence, the file and the line, if any
/// file is missing or invalid (TrackEval's checks), or if a (tracker, sequence) pair is too
/// large to evaluate (the other pairs are still evaluated, and every failure is reported);
/// no partial result is returned ([`evaluate_partial`] returns one).
/// It runs on the caller's rayon pool (`pool.install(|| evaluate(..))`); results are
/// identical for any number of threads.
///
/// Memory: the sequences are evaluated one ground truth at a time per thread (each gt is
/// read when its first tracker file is evaluated and released after its last), and the
/// buffers recycled between files are trimmed after a long sequence.
pub fn evaluate(config: &EvalConfig) -> Result<Evaluation, EvalError> {
    let mut evaluation = evaluate_partial(config)?;
    if evaluation.failures.is_empty() {
        Ok(evaluation)
    } else {
        Err(PairFailure::error(std::mem::take(&mut evaluation.failures)))
    }
}

/// [`evaluate`], except that a (tracker, sequence) pair that cannot be evaluated (too
/// large, [`EvalError::Sequence`]) fails alone: it is listed in
/// [`Evaluation::failures`] and in its tracker's [`TrackerResult::failed`], and every
/// other pair is evaluated. Missing or invalid files still fail the whole evaluation.
pub fn evaluate_partial(config: &EvalConfig) -> Result<Evaluation, EvalError> {
    let Inputs { sequences, trackers, benchmark, benchmark_source } = Inputs::find(config)?;
    run(&sequences, &trackers, benchmark, config).map(|(trackers, failures)| Evaluation {
        benchmark,
        benchmark_source,
        metrics: config.metrics,
        trackers,
        failures,
    })
}

/// Workspaces shared by the jobs of one evaluation: each job takes one and gives it back,
/// so that buffers are recycled from one file to the next whatever rayon's splitting.
#[derive(Default)]
struct Pool(std::sync::Mutex<Vec<Workspace>>);

impl Pool {
    fn with<T>(&self, f: impl FnOnce(&mut Workspace) -> T) -> T {
        let taken = self.0.lock().map(|mut free| free.pop()).unwrap_or(None);
        let mut work = taken.unwrap_or_default();
        let result = f(&mut work);
        if let Ok(mut free) = self.0.lock() {
            free.push(work);
        }
        result
    }
}

fn run(
    sequences: &[SequenceInput],
    trackers: &[TrackerInput],
    benchmark: Benchmark,
    config: &EvalConfig,
) -> Result<(Vec<TrackerResult>, Vec<PairFailure>), EvalError> {
    let bar = &config.progress;
    bar.start((trackers.len() * sequences.len()) as u64, "sequences");
    let pool = Pool::default();
    // Sequence by sequence (in parallel), its trackers in parallel: a gt lives only while
    // its sequence is evaluated.
    let per_sequence: Vec<Result<Vec<Result<Metrics, EvalError>>, EvalError>> = sequences
        .par_iter()
        .map(|s| {
            let gt = pool.with(|work| {
                // One file buffer for the gt and every tracker file of the sequence.
                let largest = std::iter::once(s.gt_path.clone())
                    .chain(trackers.iter().map(|tracker| tracker.file(&s.name)))
                    .filter_map(|path| std::fs::metadata(path).ok())
                    .map(|metadata| metadata.len() as usize)
                    .max()
                    .unwrap_or(0);
                size_file_buffer(largest, &mut work.spare_bytes);
                GroundTruth::read_with(
                    &s.gt_path,
                    &s.name,
                    s.length,
                    benchmark,
                    &mut work.spare_bytes,
                    &mut work.spare_rows,
                )
            })?;
            let results = trackers
                .par_iter()
                .map(|tracker| {
                    let path = tracker.file(&s.name);
                    let result = pool.with(|work| evaluate_pair(&gt, &path, s.length, config.metrics, work));
                    bar.advance(1);
                    result
                })
                .collect();
            Ok(results)
        })
        .collect();
    bar.finish();

    // A bad gt is reported alone (its trackers' errors would repeat it).
    let mut gt_errors = Vec::new();
    let mut per_sequence_results = Vec::with_capacity(sequences.len());
    for result in per_sequence {
        match result {
            Ok(results) => per_sequence_results.push(results),
            Err(e) => gt_errors.push(e),
        }
    }
    if !gt_errors.is_empty() {
        return Err(EvalError::all(gt_errors));
    }
    // Tracker-major, each tracker's sequences in sorted order.
    let mut columns: Vec<std::vec::IntoIter<Result<Metrics, EvalError>>> =
        per_sequence_results.into_iter().map(|r| r.into_iter()).collect();
    let (mut errors, mut failures) = (Vec::new(), Vec::new());
    let mut output = Vec::with_capacity(trackers.len());
    for tracker in trackers {
        let (mut per_sequence, mut failed) = (Vec::with_capacity(sequences.len()), Vec::new());
        for (s, column) in sequences.iter().zip(columns.iter_mut()) {
            // Every column holds one result per tracker, in tracker order.
            match column.next() {
                Some(Ok(metrics)) => per_sequence.push(SequenceResult { name: s.name.clone(), metrics }),
                Some(Err(EvalError::Sequence { path, sequence, cause })) => {
                    failed.push(s.name.clone());
                    failures.push(PairFailure { path, sequence, cause });
                }
                Some(Err(e)) => errors.push(e),
                None => {}
            }
        }
        let combined = Metrics::combine(per_sequence.iter().map(|s| &s.metrics));
        output.push(TrackerResult { name: tracker.name.clone(), sequences: per_sequence, combined, failed });
    }
    if !errors.is_empty() {
        // Bad input fails the whole evaluation; the pairs too large are reported with it.
        errors.extend(failures.into_iter().map(EvalError::from));
        return Err(EvalError::all(errors));
    }
    Ok((output, failures))
}

#[cfg(test)]
mod tests {
    use super::*;
    use data::Sequence;

    #[test]
    fn per_frame_buffers_are_released_after_a_long_sequence_and_kept_after_a_short_one() {
        let dir = tempfile::tempdir().unwrap();
        let (gt_path, tracker_path) = (dir.path().join("gt.txt"), dir.path().join("t.txt"));
        std::fs::write(&gt_path, "1,1,10,10,20,40,1,1,1\n").unwrap();
        std::fs::write(&tracker_path, "1,1,10,10,20,40,1,-1,-1,-1\n").unwrap();
        let mut work = Workspace::new();
        for (frames, released) in [(10u32, false), (data::MAX_RECYCLED_FRAMES as u32 + 1, true)] {
            let gt = GroundTruth::read(&gt_path, "S", frames, Benchmark::Mot17).unwrap();
            let metrics = evaluate_pair(&gt, &tracker_path, frames, MetricSet::ALL, &mut work).unwrap();
            assert_eq!(metrics.clear.unwrap().true_positives, 1);
            assert_eq!(work.spare_sequence.num_timesteps() == 0, released, "{frames} frames");
            assert_eq!(work.spare_table.num_frames() == 0, released, "{frames} frames");
        }
    }

    /// TrackEval's `tests/test_metrics.py::_from_dense`: presence masks and a dense
    /// `[t][gt][tracker]` similarity.
    fn from_dense(gt_present: &[Vec<u8>], tracker_present: &[Vec<u8>], similarity: &[Vec<Vec<f64>>]) -> Sequence {
        let frames: Vec<(Vec<u32>, Vec<u32>, Vec<f64>)> = (0..gt_present.len())
            .map(|t| {
                let gt: Vec<u32> =
                    (0..gt_present[t].len()).filter(|&g| gt_present[t][g] == 1).map(|g| g as u32).collect();
                let tracker: Vec<u32> =
                    (0..tracker_present[t].len()).filter(|&k| tracker_present[t][k] == 1).map(|k| k as u32).collect();
                let sim = gt
                    .iter()
                    .flat_map(|&g| tracker.iter().map(move |&k| similarity[t][g as usize][k as usize]))
                    .collect();
                (gt, tracker, sim)
            })
            .collect();
        Sequence::from_frames("dense", &frames)
    }

    /// `[t][gt][tracker]` from per-pair series over 5 frames.
    fn dense(gt: usize, tracker: usize, series: &[((usize, usize), [f64; 5])]) -> Vec<Vec<Vec<f64>>> {
        let mut s = vec![vec![vec![0.0; tracker]; gt]; 5];
        for &((g, k), values) in series {
            for t in 0..5 {
                s[t][g][k] = values[t];
            }
        }
        s
    }

    /// Per-id presence series `[id][t]` to `[t][id]`.
    fn presence(series: &[[u8; 5]]) -> Vec<Vec<u8>> {
        (0..5).map(|t| series.iter().map(|s| s[t]).collect()).collect()
    }

    fn check(sequence: &Sequence, clear: [u64; 4], identity: [u64; 3], mota: f64, idf1: f64) {
        let m = evaluate_sequence(sequence, MetricSet::ALL, &mut Workspace::new()).unwrap();
        let c = m.clear.unwrap();
        assert_eq!([c.true_positives, c.false_negatives, c.false_positives, c.id_switches], clear);
        let i = m.identity.unwrap();
        assert_eq!([i.true_positives, i.false_negatives, i.false_positives], identity);
        assert!((c.finalize().mota - mota).abs() < 1e-12);
        assert!((i.finalize().idf1 - idf1).abs() < 1e-12);
    }

    #[test]
    fn trackeval_dense_case_no_confusion() {
        let sim = dense(2, 2, &[((0, 1), [0., 0., 0., 1., 1.]), ((1, 0), [1., 1., 0., 0., 0.])]);
        let s = from_dense(
            &presence(&[[1, 1, 1, 1, 1], [1, 1, 1, 0, 0]]),
            &presence(&[[1, 1, 1, 1, 0], [1, 1, 1, 1, 1]]),
            &sim,
        );
        check(&s, [4, 4, 5, 0], [4, 4, 5], 1.0 - 9.0 / 8.0, 2.0 * 4.0 / 17.0);
    }

    #[test]
    fn trackeval_dense_case_with_confusion() {
        let sim = dense(
            2,
            2,
            &[
                ((0, 1), [0., 0., 0., 1., 1.]),
                ((1, 0), [1., 1., 0., 0., 0.]),
                ((0, 0), [0., 0., 1., 0., 0.]),
                ((1, 1), [0., 1., 0., 0., 0.]),
            ],
        );
        let s = from_dense(
            &presence(&[[1, 1, 1, 1, 1], [1, 1, 1, 0, 0]]),
            &presence(&[[1, 1, 1, 1, 0], [1, 1, 1, 1, 1]]),
            &sim,
        );
        check(&s, [5, 3, 4, 1], [4, 4, 5], 1.0 - 8.0 / 8.0, 2.0 * 4.0 / 17.0);
    }

    #[test]
    fn trackeval_dense_case_split_tracks() {
        let sim = dense(
            2,
            5,
            &[
                ((0, 0), [1., 1., 0., 0., 0.]),
                ((0, 3), [0., 0., 0., 1., 1.]),
                ((1, 1), [0., 0., 1., 1., 0.]),
                ((1, 2), [0., 0., 0., 0., 1.]),
                ((1, 4), [1., 1., 0., 0., 0.]),
            ],
        );
        let gt = presence(&[[1, 1, 0, 1, 1], [1, 1, 1, 1, 1]]);
        let tracker = presence(&[[1, 1, 0, 0, 0], [0, 0, 1, 1, 1], [0, 0, 0, 0, 1], [0, 0, 1, 1, 1], [1, 1, 0, 0, 0]]);
        check(&from_dense(&gt, &tracker, &sim), [9, 0, 2, 3], [4, 5, 7], 1.0 - 5.0 / 9.0, 2.0 * 4.0 / 20.0);
    }

    #[test]
    fn combining_sums_counts_in_order() {
        let a = Sequence::from_frames("a", &[(vec![0], vec![0], vec![0.9])]);
        let b = Sequence::from_frames("b", &[(vec![0], vec![], vec![]), (vec![0], vec![0], vec![0.3])]);
        let work = &mut Workspace::new();
        let ma = evaluate_sequence(&a, MetricSet::ALL, work).unwrap();
        let mb = evaluate_sequence(&b, MetricSet::ALL, work).unwrap();
        let combined = Metrics::combine([&ma, &mb]);
        let c = combined.clear.unwrap();
        assert_eq!((c.true_positives, c.false_negatives, c.false_positives), (1, 2, 1));
        assert_eq!(combined.count.gt_dets, 3);
        let h = combined.hota.unwrap();
        assert_eq!(h.true_positives[0], 2.0);
    }
}

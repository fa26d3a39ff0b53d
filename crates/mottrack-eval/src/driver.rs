//! The one evaluation driver: finds the inputs ([`Inputs`]), then evaluates every
//! (tracker, sequence) pair in parallel (each ground truth read once, when its sequence
//! starts, and released after its last tracker), computing per pair the outputs asked for:
//! the metrics ([`evaluate`], [`evaluate_partial`]), the CLEAR events ([`explain`]) or both
//! from one read of each file ([`evaluate_and_explain`]). One memory budget (per pair, see
//! `limits`) and one rule for failures hold for all: missing or invalid input fails the
//! whole run (with every problem listed, a bad gt alone); a pair too large to evaluate fails
//! alone, and only [`evaluate_partial`] returns the other pairs' results then.

use crate::error::EvalError;
use crate::evaluation::{
    BenchmarkSource, Coverage, Evaluation, MetricSet, Metrics, PairFailure, SequenceResult, TrackerResult,
};
use crate::events::{Explanation, TrackerEvents};
use crate::ground_truth::GroundTruth;
use crate::hota::NumpySums;
use crate::layout::{self, TrackerInput};
use crate::pair::{Events, MetricsAndEvents, Output, Workspace, evaluate_file, size_file_buffer};
use mottrack_core::progress::ProgressHook;
use mottrack_data::mot::benchmark::{Benchmark, Split};
use mottrack_data::mot::catalog::Sequence;
use rayon::prelude::*;
use std::path::PathBuf;

/// What to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalConfig {
    /// Split folder of sequence folders (`SEQ/seqinfo.ini`, `SEQ/gt/gt.txt`).
    pub mot_dir: PathBuf,
    /// A folder of `<SEQ>.txt`, or of tracker folders holding them (see [`crate::layout`]).
    pub results: PathBuf,
    /// Benchmark rules; `None` infers them from the sequence names.
    pub benchmark: Option<Benchmark>,
    /// Sequences to evaluate; empty = every sequence folder with gt.
    pub sequences: Vec<String>,
    /// Evaluate what the results hold: of `sequences` (or of every sequence with gt), those
    /// that some tracker has a result file for (a tracker lacking one of them is an error),
    /// and say in [`Evaluation::coverage`] how much of the split that is. False (TrackEval's
    /// rule): every tracker must have a file for every sequence.
    pub what_is_there: bool,
    /// The split, when it is not the folder's name: `val-half` evaluates the second half
    /// of each sequence (gt and results cut to its frames).
    pub split: Option<Split>,
    /// The subfolder of each tracker folder that holds its files (TrackEval's
    /// `TRACKER_SUB_FOLDER`); `None`: `data/` or the tracker folder itself.
    pub tracker_sub_folder: Option<String>,
    /// Trackers (subfolders of `results`) to evaluate; empty = every one found.
    pub trackers: Vec<String>,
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
            what_is_there: false,
            split: None,
            tracker_sub_folder: None,
            trackers: Vec::new(),
            metrics: MetricSet::ALL,
            progress: ProgressHook::default(),
        }
    }
}

/// Chooses the benchmark rules for `sequences`.
fn choose_benchmark(
    given: Option<Benchmark>,
    sequences: &[Sequence],
) -> Result<(Benchmark, BenchmarkSource), EvalError> {
    if let Some(benchmark) = given {
        return Ok((benchmark, BenchmarkSource::Given));
    }
    match Benchmark::infer(sequences.iter().map(|s| s.name.as_str()))? {
        Some(benchmark) => Ok((benchmark, BenchmarkSource::Inferred)),
        None => Ok((Benchmark::Mot17, BenchmarkSource::Default)),
    }
}

/// The sequences, trackers and rules an [`EvalConfig`] selects, with the missing-file
/// checks done.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// Sequences, sorted by name.
    pub sequences: Vec<Sequence>,
    /// Trackers, sorted by name.
    pub trackers: Vec<TrackerInput>,
    pub benchmark: Benchmark,
    pub benchmark_source: BenchmarkSource,
    /// How many sequences of the split these are, when not named one by one.
    pub coverage: Option<Coverage>,
}

impl Inputs {
    /// Finds the inputs of `config`, failing on a missing tracker, sequence or file.
    ///
    /// With [`EvalConfig::what_is_there`], the sequences are those the trackers' result files
    /// cover: a tracker that lacks one another tracker has is an error.
    pub fn find(config: &EvalConfig) -> Result<Self, EvalError> {
        let named = !config.what_is_there;
        let split = config.split;
        let sequences = mottrack_data::mot::sequences::with_gt(&config.mot_dir, &config.sequences, split)
            .map_err(layout::LayoutError::from)?;
        let sub_folder = config.tracker_sub_folder.as_deref();
        let trackers = layout::find_trackers(&config.results, &sequences, sub_folder)?;
        let trackers = layout::select_trackers(trackers, &config.trackers, &config.results)?;
        let (sequences, coverage) = if named {
            (sequences, None)
        } else {
            let total = sequences.len();
            let held = layout::held_sequences(&trackers, sequences)?;
            let coverage = Coverage::of(&held, total, config.benchmark);
            (held, coverage)
        };
        let (benchmark, benchmark_source) = choose_benchmark(config.benchmark, &sequences)?;
        layout::check_tracker_files(&trackers, &sequences)?;
        Ok(Self { sequences, trackers, benchmark, benchmark_source, coverage })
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
    evaluate_with(config, NumpySums::default())
}

/// [`evaluate`], except that a (tracker, sequence) pair that cannot be evaluated (too
/// large, [`EvalError::Sequence`]) fails alone: it is listed in
/// [`Evaluation::failures`] and in its tracker's [`TrackerResult::failed`], and every
/// other pair is evaluated. Missing or invalid files still fail the whole evaluation.
pub fn evaluate_partial(config: &EvalConfig) -> Result<Evaluation, EvalError> {
    evaluate_partial_with(config, NumpySums::default())
}

/// [`evaluate`] with HOTA's long sums in the order of `sums`' numpy (TrackEval's last bits
/// on that numpy); [`evaluate`] is `NumpySums::Chunked`, the official kit's.
pub fn evaluate_with(config: &EvalConfig, sums: NumpySums) -> Result<Evaluation, EvalError> {
    let mut evaluation = evaluate_partial_with(config, sums)?;
    if evaluation.failures.is_empty() {
        Ok(evaluation)
    } else {
        Err(PairFailure::error(std::mem::take(&mut evaluation.failures)))
    }
}

fn evaluate_partial_with(config: &EvalConfig, sums: NumpySums) -> Result<Evaluation, EvalError> {
    let inputs = Inputs::find(config)?;
    let run = run(&inputs, config, &config.metrics, sums)?;
    Ok(evaluation(&inputs, config.metrics, run.trackers, run.failures))
}

/// The events of every tracker and sequence that `config` selects (its `metrics` are
/// ignored: events need CLEAR only), on the caller's rayon pool. Fails like [`evaluate`].
pub fn explain(config: &EvalConfig) -> Result<Explanation, EvalError> {
    let inputs = Inputs::find(config)?;
    let run = run(&inputs, config, &Events, NumpySums::default())?.complete()?;
    Ok(explanation(&inputs, run))
}

/// [`evaluate`] and [`explain`] together, reading each file once (`mottrack compare` and
/// `report`): the metrics' CLEAR counts are those of the events' pass. Fails like
/// [`evaluate`].
pub fn evaluate_and_explain(config: &EvalConfig) -> Result<(Evaluation, Explanation), EvalError> {
    let inputs = Inputs::find(config)?;
    let run = run(&inputs, config, &MetricsAndEvents(config.metrics), NumpySums::default())?.complete()?;
    let (metrics, events): (Vec<TrackerRun<Metrics>>, Vec<TrackerRun<_>>) = run
        .into_iter()
        .map(|tracker| {
            let (metrics, events) =
                tracker.sequences.into_iter().map(|(name, (m, e))| ((name.clone(), m), (name, e))).unzip();
            (
                TrackerRun { sequences: metrics, failed: Vec::new() },
                TrackerRun { sequences: events, failed: Vec::new() },
            )
        })
        .unzip();
    Ok((evaluation(&inputs, config.metrics, metrics, Vec::new()), explanation(&inputs, events)))
}

/// The [`Evaluation`] of a run's metrics.
fn evaluation(
    inputs: &Inputs,
    metrics: MetricSet,
    trackers: Vec<TrackerRun<Metrics>>,
    failures: Vec<PairFailure>,
) -> Evaluation {
    let trackers = inputs
        .trackers
        .iter()
        .zip(trackers)
        .map(|(tracker, run)| {
            let sequences: Vec<SequenceResult> =
                run.sequences.into_iter().map(|(name, metrics)| SequenceResult { name, metrics }).collect();
            let combined = Metrics::combine(sequences.iter().map(|s| &s.metrics));
            TrackerResult { name: tracker.name.clone(), sequences, combined, failed: run.failed }
        })
        .collect();
    Evaluation {
        benchmark: inputs.benchmark,
        benchmark_source: inputs.benchmark_source,
        coverage: inputs.coverage.clone().filter(|c| !c.is_complete()),
        metrics,
        trackers,
        failures,
    }
}

/// The [`Explanation`] of a complete run's events.
fn explanation(inputs: &Inputs, trackers: Vec<TrackerRun<crate::events::SequenceEvents>>) -> Explanation {
    let trackers = inputs
        .trackers
        .iter()
        .zip(trackers)
        .map(|(tracker, run)| TrackerEvents {
            name: tracker.name.clone(),
            sequences: run.sequences.into_iter().map(|(_, events)| events).collect(),
        })
        .collect();
    Explanation { benchmark: inputs.benchmark, benchmark_source: inputs.benchmark_source, trackers }
}

/// Workspaces shared by the jobs of one evaluation: each job takes one and gives it back,
/// so that buffers are recycled from one file to the next whatever rayon's splitting.
struct Pool(std::sync::Mutex<Vec<Workspace>>, NumpySums);

impl Pool {
    fn with<T>(&self, f: impl FnOnce(&mut Workspace) -> T) -> T {
        let taken = self.0.lock().map(|mut free| free.pop()).unwrap_or(None);
        let mut work = taken.unwrap_or_else(|| Workspace::with_numpy_sums(self.1));
        let result = f(&mut work);
        if let Ok(mut free) = self.0.lock() {
            free.push(work);
        }
        result
    }
}

/// One tracker's outputs: per sequence evaluated (sorted by name), and the sequences that
/// could not be (too large), sorted by name.
struct TrackerRun<V> {
    sequences: Vec<(String, V)>,
    failed: Vec<String>,
}

/// The outputs of every tracker (in tracker order) and the pairs that failed alone.
struct Run<V> {
    trackers: Vec<TrackerRun<V>>,
    failures: Vec<PairFailure>,
}

impl<V> Run<V> {
    /// The trackers' outputs, or every pair that failed as one error.
    fn complete(self) -> Result<Vec<TrackerRun<V>>, EvalError> {
        if self.failures.is_empty() { Ok(self.trackers) } else { Err(PairFailure::error(self.failures)) }
    }
}

/// One sequence's outcome: its gt failed, or each tracker's pair result.
type SequenceOutcome<V> = Result<Vec<Result<V, EvalError>>, EvalError>;

/// Computes `output` for every (tracker, sequence) pair of `inputs`.
fn run<O: Output>(
    inputs: &Inputs,
    config: &EvalConfig,
    output: &O,
    sums: NumpySums,
) -> Result<Run<O::Value>, EvalError> {
    let Inputs { sequences, trackers, benchmark, .. } = inputs;
    let benchmark = *benchmark;
    let bar = &config.progress;
    bar.start((trackers.len() * sequences.len()) as u64, "sequences");
    let pool = Pool(std::sync::Mutex::default(), sums);
    // Sequence by sequence (in parallel), its trackers in parallel: a gt lives only while
    // its sequence is evaluated.
    let per_sequence: Vec<SequenceOutcome<O::Value>> = sequences
        .par_iter()
        .map(|s| {
            let gt = pool.with(|work| {
                // One file buffer for the gt and every tracker file of the sequence.
                let largest = std::iter::once(s.gt_path())
                    .chain(trackers.iter().map(|tracker| tracker.file(&s.name)))
                    .filter_map(|path| std::fs::metadata(path).ok())
                    .map(|metadata| metadata.len() as usize)
                    .max()
                    .unwrap_or(0);
                size_file_buffer(largest, &mut work.spare_bytes);
                GroundTruth::read_with(
                    &s.gt_path(),
                    &s.name,
                    s.frames(),
                    benchmark,
                    &mut work.spare_bytes,
                    &mut work.spare_rows,
                )
            })?;
            let results = trackers
                .par_iter()
                .map(|tracker| {
                    let path = tracker.file(&s.name);
                    let result = pool.with(|work| evaluate_file(&gt, &path, s.frames(), output, work));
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
    let mut columns: Vec<std::vec::IntoIter<Result<O::Value, EvalError>>> =
        per_sequence_results.into_iter().map(|r| r.into_iter()).collect();
    let (mut errors, mut failures) = (Vec::new(), Vec::new());
    let mut outputs = Vec::with_capacity(trackers.len());
    for _ in trackers {
        let (mut per_sequence, mut failed) = (Vec::with_capacity(sequences.len()), Vec::new());
        for (s, column) in sequences.iter().zip(columns.iter_mut()) {
            // Every column holds one result per tracker, in tracker order.
            match column.next() {
                Some(Ok(value)) => per_sequence.push((s.name.clone(), value)),
                Some(Err(EvalError::Sequence { path, sequence, cause })) => {
                    failed.push(s.name.clone());
                    failures.push(PairFailure { path, sequence, cause });
                }
                Some(Err(e)) => errors.push(e),
                None => {}
            }
        }
        outputs.push(TrackerRun { sequences: per_sequence, failed });
    }
    if !errors.is_empty() {
        // Bad input fails the whole evaluation; the pairs too large are reported with it.
        errors.extend(failures.into_iter().map(EvalError::from));
        return Err(EvalError::all(errors));
    }
    Ok(Run { trackers: outputs, failures })
}

//! What an evaluation computes and returns: the [`MetricSet`] asked for, the [`Metrics`] of
//! one sequence or several combined (TrackEval's `combine_sequences`), per tracker and for
//! the whole [`Evaluation`], and the pairs that could not be evaluated ([`PairFailure`]).

use crate::clear::ClearCounts;
use crate::count::Counts;
use crate::error::{EvalError, MatchError};
use crate::hota::{HotaCounts, HotaResult};
use crate::identity::IdentityCounts;
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::catalog::Sequence;
use std::path::PathBuf;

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
    pub name: String,
    pub metrics: Metrics,
}

/// One tracker's results: per sequence (sorted by name) and combined.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerResult {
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
    pub(crate) fn is_complete(&self) -> bool {
        self.failed.is_empty()
    }
}

/// The result of [`evaluate`](crate::evaluate).
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub benchmark: Benchmark,
    pub benchmark_source: BenchmarkSource,
    /// How many of the split's sequences were evaluated, when fewer than all and not named
    /// one by one.
    pub coverage: Option<Coverage>,
    /// The metric families computed.
    pub metrics: MetricSet,
    /// Per tracker, sorted by name.
    pub trackers: Vec<TrackerResult>,
    /// The (tracker, sequence) pairs that could not be evaluated (too large, or the solver
    /// failed), in tracker then sequence order. Only
    /// [`evaluate_partial`](crate::evaluate_partial) returns an evaluation with failures.
    pub failures: Vec<PairFailure>,
}

/// A (tracker, sequence) pair that could not be evaluated: [`EvalError::Sequence`]'s parts.
#[derive(Debug, Clone, PartialEq)]
pub struct PairFailure {
    /// The tracker file.
    pub path: PathBuf,
    pub sequence: String,
    pub cause: MatchError,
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

/// How many of a split's sequences an evaluation covers ("3 of 21 MOT17 train sequences"),
/// known when the sequences were found rather than named.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coverage {
    /// Sequences evaluated.
    pub evaluated: usize,
    /// Sequences of the split: the benchmark's list for MOT15-MOT20, else the split
    /// folder's sequences with gt.
    pub total: usize,
    /// `MOT17 train`, or the folder's name when it tells no benchmark and split.
    pub split: String,
}

impl Coverage {
    pub(crate) fn of(sequences: &[Sequence], folder_total: usize, given: Option<Benchmark>) -> Option<Self> {
        let first = sequences.first()?;
        let folder = first.benchmark_folder.clone();
        let official = given.or_else(|| first.benchmark());
        let split = first.split;
        let (total, label) = match (official, split) {
            (Some(benchmark), Some(split)) if !benchmark.sequences(split).is_empty() => {
                (benchmark.sequences(split).len(), format!("{benchmark} {split}"))
            }
            (_, Some(split)) => (folder_total, format!("{} {split}", folder.unwrap_or_default()).trim().to_string()),
            _ => (folder_total, first.dir.parent().map(|p| p.shown()).unwrap_or_default()),
        };
        Some(Self { evaluated: sequences.len(), total: total.max(sequences.len()), split: label })
    }

    /// Whether every sequence of the split is evaluated.
    pub fn is_complete(&self) -> bool {
        self.evaluated >= self.total
    }
}

impl std::fmt::Display for Coverage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} of {} {} sequences", self.evaluated, self.total, self.split)
    }
}

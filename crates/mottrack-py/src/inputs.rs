//! `mottrack.evaluate` on arrays: the ground truth `{seq: (N, 9)}` with the sequence
//! lengths, or a split folder, and the results `{tracker: {seq: (N, >= 6)}}`. Each array
//! is written as the text its file would hold (shortest round-trip floats, so the same
//! values) and goes through the file path's parser, checks and metrics
//! ([`mottrack_eval::evaluate_text`]): the numbers are `mottrack eval`'s on those files.

use crate::errors::{ArgumentError, InputError, MottrackError, eval_error};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse::{self, FileKind};
use mottrack_eval::hota::NumpySums;
use mottrack_eval::{
    BenchmarkSource, EvalError, Evaluation, GroundTruth, MetricSet, Metrics, SequenceResult, TrackerResult, Workspace,
    evaluate_text,
};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One sequence's ground truth: its file, or the text of its array.
enum GtSource {
    File(PathBuf),
    Rows(Rows),
}

struct SequenceData {
    name: String,
    length: u32,
    gt: GtSource,
    /// The origin named in errors (`gt["SEQ"]` or the gt file).
    origin: PathBuf,
}

/// Everything the evaluation needs, owned (it runs without the GIL).
pub struct ArrayInputs {
    sequences: Vec<SequenceData>,
    /// Per tracker (sorted): per sequence (in `sequences` order), the result text.
    trackers: Vec<(String, Vec<Rows>)>,
    benchmark: Benchmark,
    benchmark_source: BenchmarkSource,
}

/// An (N, D) float64 array copied out of numpy, written as text (comma-separated, one row a
/// line) only when evaluated, without the GIL.
struct Rows {
    values: Vec<f64>,
    columns: usize,
    /// Appended to every row (a missing confidence column).
    pad: &'static str,
}

impl Rows {
    /// `value` as float64 (N, `min`+) rows; with `pad`, rows of `min - 1` columns get `pad`.
    fn read(value: &Bound<'_, PyAny>, what: &str, min: usize, pad: Option<&'static str>) -> PyResult<Self> {
        let array: PyReadonlyArray2<'_, f64> = crate::tracker::float64(value, what)?;
        let view = array.as_array();
        let columns = view.ncols();
        let short = pad.is_some() && columns + 1 == min;
        if view.nrows() > 0 && columns < min && !short {
            let need = if pad.is_some() { min - 1 } else { min };
            return Err(InputError::new_err(format!(
                "{what}: expected shape (N, >= {need}), found {:?}",
                array.shape()
            )));
        }
        let values = view.iter().copied().collect();
        Ok(Self { values, columns, pad: if short { pad.unwrap_or_default() } else { "" } })
    }

    /// The text of a file holding these rows (shortest round-trip floats: the same values).
    fn text(&self) -> Vec<u8> {
        let mut text = String::with_capacity(self.values.len() * 8);
        for row in self.values.chunks(self.columns.max(1)) {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    text.push(',');
                }
                let _ = write!(text, "{v}");
            }
            text.push_str(self.pad);
            text.push('\n');
        }
        text.into_bytes()
    }
}

fn dict<'a, 'py>(value: &'a Bound<'py, PyAny>) -> Option<&'a Bound<'py, PyDict>> {
    value.cast::<PyDict>().ok()
}

impl ArrayInputs {
    /// Reads `gt` (a dict or a split folder) and the results dict.
    pub fn read(
        gt: &Bound<'_, PyAny>,
        results: &Bound<'_, PyDict>,
        lengths: Option<&Bound<'_, PyDict>>,
        benchmark: Option<Benchmark>,
        selected: &[String],
    ) -> PyResult<Self> {
        let mut sequences = Vec::new();
        if let Some(gt) = dict(gt) {
            let lengths = lengths.ok_or_else(|| {
                ArgumentError::new_err("evaluate: a gt dict needs lengths={sequence: number of frames}")
            })?;
            let mut names: Vec<String> = gt.keys().extract()?;
            names.sort();
            for wanted in selected {
                if !names.contains(wanted) {
                    return Err(InputError::new_err(format!("evaluate: sequence {wanted:?} is not in the gt dict")));
                }
            }
            for name in names.into_iter().filter(|n| selected.is_empty() || selected.contains(n)) {
                let length: u32 = match lengths.get_item(&name)? {
                    Some(value) => value.extract().map_err(|_| {
                        ArgumentError::new_err(format!("lengths[{name:?}]: expected a number of frames (int >= 0)"))
                    })?,
                    None => return Err(ArgumentError::new_err(format!("lengths has no entry for sequence {name:?}"))),
                };
                let what = format!("gt[{name:?}]");
                let array = gt.get_item(&name)?.expect("a key of the dict");
                let rows = Rows::read(&array, &what, 8, None)?;
                sequences.push(SequenceData { origin: PathBuf::from(&what), name, length, gt: GtSource::Rows(rows) });
            }
        } else {
            let folder: PathBuf = gt.extract().map_err(|_| {
                ArgumentError::new_err("evaluate: gt must be a split folder or a dict {sequence: (N, 9) array}")
            })?;
            let found = mottrack_data::mot::sequences::with_gt(&folder, selected, None)
                .map_err(|e| eval_error(EvalError::Layout(e.into())))?;
            for s in found {
                sequences.push(SequenceData {
                    origin: s.gt_path(),
                    name: s.name.clone(),
                    length: s.info.length,
                    gt: GtSource::File(s.gt_path()),
                });
            }
        }
        let (benchmark, benchmark_source) = match benchmark {
            Some(b) => (b, BenchmarkSource::Given),
            None => match Benchmark::infer(sequences.iter().map(|s| s.name.as_str())) {
                Ok(Some(b)) => (b, BenchmarkSource::Inferred),
                Ok(None) => (Benchmark::Mot17, BenchmarkSource::Default),
                Err(error) => return Err(InputError::new_err(error.to_string())),
            },
        };
        let mut trackers = Vec::new();
        for (tracker, per_sequence) in results.iter() {
            let tracker: String = tracker
                .extract()
                .map_err(|_| ArgumentError::new_err("evaluate: results must be {tracker name: {sequence: array}}"))?;
            let per_sequence = dict(&per_sequence).ok_or_else(|| {
                ArgumentError::new_err(format!("results[{tracker:?}]: expected a dict {{sequence: (N, >= 6) array}}"))
            })?;
            let mut texts = Vec::with_capacity(sequences.len());
            for s in &sequences {
                let array = per_sequence.get_item(&s.name)?.ok_or_else(|| {
                    InputError::new_err(format!("results[{tracker:?}] has no rows for sequence {:?}", s.name))
                })?;
                let what = format!("results[{tracker:?}][{:?}]", s.name);
                texts.push(Rows::read(&array, &what, 7, Some(",1"))?);
            }
            trackers.push((tracker, texts));
        }
        trackers.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(Self { sequences, trackers, benchmark, benchmark_source })
    }

    /// Evaluates every (tracker, sequence) pair, in parallel on the current rayon pool.
    pub fn evaluate(&self, metrics: MetricSet, sums: NumpySums) -> Result<Evaluation, EvalError> {
        let per_sequence: Vec<Result<Vec<Metrics>, EvalError>> = self
            .sequences
            .par_iter()
            .enumerate()
            .map(|(index, s)| {
                let gt = match &s.gt {
                    GtSource::File(path) => GroundTruth::read(path, &s.name, s.length, self.benchmark)?,
                    GtSource::Rows(rows) => {
                        let table = parse::parse(&s.origin, &rows.text(), FileKind::GroundTruth, &s.name, s.length)?;
                        GroundTruth::new(&s.origin, &s.name, table, self.benchmark)
                    }
                };
                self.trackers
                    .par_iter()
                    .map(|(tracker, texts)| {
                        let origin = PathBuf::from(format!("results[{tracker:?}][{:?}]", s.name));
                        let mut work = Workspace::with_numpy_sums(sums);
                        evaluate_text(&gt, &texts[index].text(), &origin, metrics, &mut work)
                    })
                    .collect()
            })
            .collect();
        let mut columns = Vec::with_capacity(per_sequence.len());
        let mut errors = Vec::new();
        for result in per_sequence {
            match result {
                Ok(column) => columns.push(column),
                Err(e) => errors.push(e),
            }
        }
        if !errors.is_empty() {
            return Err(if errors.len() == 1 { errors.remove(0) } else { EvalError::Several(errors) });
        }
        let trackers = self
            .trackers
            .iter()
            .enumerate()
            .map(|(t, (name, _))| {
                let sequences: Vec<SequenceResult> = self
                    .sequences
                    .iter()
                    .zip(&columns)
                    .map(|(s, column)| SequenceResult { name: s.name.clone(), metrics: column[t].clone() })
                    .collect();
                let combined = Metrics::combine(sequences.iter().map(|s| &s.metrics));
                TrackerResult { name: name.clone(), sequences, combined, failed: Vec::new() }
            })
            .collect();
        Ok(Evaluation {
            benchmark: self.benchmark,
            benchmark_source: self.benchmark_source,
            coverage: None,
            metrics,
            trackers,
            failures: Vec::new(),
        })
    }
}

/// The metric families `names` selects ("HOTA", "CLEAR", "Identity"; "Count" is always on).
pub fn metric_set(names: Option<Vec<String>>) -> PyResult<MetricSet> {
    let Some(names) = names else { return Ok(MetricSet::ALL) };
    let mut set = MetricSet { hota: false, clear: false, identity: false };
    for name in names {
        match name.as_str() {
            "HOTA" => set.hota = true,
            "CLEAR" => set.clear = true,
            "Identity" => set.identity = true,
            "Count" => {}
            other => {
                return Err(ArgumentError::new_err(format!(
                    "unknown metric {other:?}; expected HOTA, CLEAR, Identity (Count is always computed)"
                )));
            }
        }
    }
    Ok(set)
}

/// `numpy_sums`: `"1"` (numpy < 2.3's chunked sums), `"2"` (numpy >= 2.3).
pub fn numpy_sums(value: Option<&str>) -> PyResult<NumpySums> {
    match value {
        None | Some("1") => Ok(NumpySums::Chunked),
        Some("2") => Ok(NumpySums::Whole),
        Some(other) => Err(MottrackError::new_err(format!("numpy_sums: expected \"1\" or \"2\", found {other:?}"))),
    }
}

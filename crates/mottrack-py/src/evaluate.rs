//! `mottrack.evaluate` and its `Report`.

use crate::errors::{ArgumentError, MottrackError, eval_error};
use crate::inputs::{ArrayInputs, metric_set, numpy_sums as parse_numpy_sums};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_eval::report::{FieldValue, fields};
use mottrack_eval::trackeval_files::{self, TrackEvalValue};
use mottrack_eval::{EvalConfig, Evaluation, Metrics};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::path::PathBuf;

/// The result of :func:`evaluate`: per tracker, per sequence and COMBINED, every scalar
/// field TrackEval writes (its names; fractions as fractions, counts as ints).
#[pyclass(module = "mottrack", frozen)]
pub struct Report {
    evaluation: Evaluation,
}

fn metrics_dict<'py>(py: Python<'py>, metrics: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, value) in fields(metrics) {
        match value {
            FieldValue::Float(x) => dict.set_item(name, x)?,
            FieldValue::Integer(i) => dict.set_item(name, i)?,
        }
    }
    Ok(dict)
}

/// `{metric: {field: value}}` of TrackEval's result dicts: ints, numpy float64 scalars and
/// float64 arrays over the alphas.
fn trackeval_dict<'py>(py: Python<'py>, metrics: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let float64 = py.import("numpy")?.getattr("float64")?;
    let out = PyDict::new(py);
    for (metric, values) in trackeval_files::results(metrics) {
        let dict = PyDict::new(py);
        for (name, value) in values {
            match value {
                TrackEvalValue::Int(i) => dict.set_item(name, i)?,
                TrackEvalValue::Float(x) => dict.set_item(name, float64.call1((x,))?)?,
                TrackEvalValue::Alphas(a) => dict.set_item(name, PyArray1::from_slice(py, &a))?,
            }
        }
        out.set_item(metric, dict)?;
    }
    Ok(out)
}

#[pymethods]
impl Report {
    /// Tracker names, sorted.
    #[getter]
    fn trackers(&self) -> Vec<String> {
        self.evaluation.trackers.iter().map(|t| t.name.clone()).collect()
    }

    /// Sequence names evaluated, sorted (the same for every tracker).
    #[getter]
    fn sequences(&self) -> Vec<String> {
        self.evaluation
            .trackers
            .first()
            .map(|t| t.sequences.iter().map(|s| s.name.clone()).collect())
            .unwrap_or_default()
    }

    /// The benchmark whose rules were applied (`MOT15`, `MOT16`, `MOT17`, `MOT20`).
    #[getter]
    fn benchmark(&self) -> &'static str {
        self.evaluation.benchmark.name()
    }

    /// `{tracker: {sequence or "COMBINED": {field: value}}}`: HOTA, DetA, AssA, DetRe,
    /// DetPr, AssRe, AssPr, LocA, OWTA (means over the alphas, TrackEval's `___AUC`),
    /// HOTA(0), LocA(0), HOTALocA(0), MOTA ... CLR_Frames, IDF1 ... IDFP, Dets, GT_Dets,
    /// IDs, GT_IDs.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for tracker in &self.evaluation.trackers {
            let per = PyDict::new(py);
            for sequence in &tracker.sequences {
                per.set_item(&sequence.name, metrics_dict(py, &sequence.metrics)?)?;
            }
            per.set_item("COMBINED", metrics_dict(py, &tracker.combined)?)?;
            out.set_item(&tracker.name, per)?;
        }
        Ok(out)
    }

    /// `to_dict()` as a pandas DataFrame: one row per (tracker, sequence or COMBINED), a
    /// column per field. Needs pandas.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        let (rows, index) = (PyList::empty(py), PyList::empty(py));
        for tracker in &self.evaluation.trackers {
            let named = tracker.sequences.iter().map(|s| (s.name.as_str(), &s.metrics));
            for (name, metrics) in named.chain(std::iter::once(("COMBINED", &tracker.combined))) {
                rows.append(metrics_dict(py, metrics)?)?;
                index.append(PyTuple::new(py, [tracker.name.as_str(), name])?)?;
            }
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("names", ["tracker", "sequence"])?;
        let index = pandas.getattr("MultiIndex")?.call_method("from_tuples", (index,), Some(&kwargs))?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("index", index)?;
        pandas.getattr("DataFrame")?.call((rows,), Some(&kwargs))
    }

    /// TrackEval's result dicts: `{tracker: {sequence or "COMBINED_SEQ": {metric: {field:
    /// value}}}}` for the metrics HOTA, CLEAR, Identity (those computed) and Count, HOTA's
    /// per-alpha fields as float64 arrays of the 19 alphas.
    fn trackeval_results<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for tracker in &self.evaluation.trackers {
            let per = PyDict::new(py);
            for sequence in &tracker.sequences {
                per.set_item(&sequence.name, trackeval_dict(py, &sequence.metrics)?)?;
            }
            per.set_item("COMBINED_SEQ", trackeval_dict(py, &tracker.combined)?)?;
            out.set_item(&tracker.name, per)?;
        }
        Ok(out)
    }

    /// Writes TrackEval's `pedestrian_summary.txt` and `pedestrian_detailed.csv` of every
    /// tracker to `folder/<tracker>/`, as `mottrack eval --trackeval-dir folder` does.
    fn write_trackeval(&self, py: Python<'_>, folder: PathBuf) -> PyResult<()> {
        py.detach(|| trackeval_files::write(&folder, &self.evaluation)).map_err(eval_error)
    }

    fn __repr__(&self) -> String {
        format!(
            "<mottrack.Report {}: {} tracker(s) x {} sequence(s)>",
            self.evaluation.benchmark.name(),
            self.evaluation.trackers.len(),
            self.sequences().len()
        )
    }
}

fn thread_pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None | Some(0) => Ok(None),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| MottrackError::new_err(format!("cannot start {n} threads: {e}"))),
    }
}

/// Evaluates `results` against the ground truth `gt`, as `mottrack eval --mot-dir GT
/// --results RESULTS` does (TrackEval's numbers exactly).
///
/// gt: a split folder of sequence folders (`SEQ/seqinfo.ini`, `SEQ/gt/gt.txt`), or a dict
/// `{sequence: (N, 9) array}` (gt.txt's columns) with `lengths={sequence: frames}`.
/// results: one tracker's `<SEQ>.txt` files, a folder of tracker folders, or a dict
/// `{tracker: {sequence: (N, >= 6) array}}` (a result file's columns).
/// benchmark: `"MOT15"`, `"MOT16"`, `"MOT17"` or `"MOT20"` rules; default: inferred from
/// the sequence names. sequences: the sequences to evaluate; default: every one with gt.
/// metrics: among "HOTA", "CLEAR", "Identity" (default: all three).
/// threads: worker threads (default or 0: one per core). The GIL is released meanwhile.
/// Raises InputError (naming the file and line) or MottrackError.
#[pyfunction]
#[pyo3(signature = (gt, results, *, lengths=None, benchmark=None, sequences=None, metrics=None, threads=None, numpy_sums=None))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
pub fn evaluate(
    py: Python<'_>,
    gt: &Bound<'_, PyAny>,
    results: &Bound<'_, PyAny>,
    lengths: Option<&Bound<'_, PyDict>>,
    benchmark: Option<&str>,
    sequences: Option<&Bound<'_, PyAny>>,
    metrics: Option<Vec<String>>,
    threads: Option<usize>,
    numpy_sums: Option<&str>,
) -> PyResult<Report> {
    let benchmark = match benchmark {
        None => None,
        Some(name) => Some(Benchmark::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = Benchmark::ALL.iter().map(|b| b.name()).collect();
            ArgumentError::new_err(format!("unknown benchmark {name:?}; expected one of {}", names.join(", ")))
        })?),
    };
    let sequences = match sequences {
        None => Vec::new(),
        Some(one) if one.is_instance_of::<PyString>() => vec![one.extract::<String>()?],
        Some(many) => many.extract::<Vec<String>>()?,
    };
    let metrics = metric_set(metrics)?;
    let sums = parse_numpy_sums(numpy_sums)?;
    let pool = thread_pool(threads)?;
    let install = |f: &(dyn Fn() -> Result<Evaluation, mottrack_eval::EvalError> + Sync)| match &pool {
        Some(pool) => pool.install(f),
        None => f(),
    };
    let evaluation = if let Ok(results) = results.cast::<PyDict>() {
        let inputs = ArrayInputs::read(gt, results, lengths, benchmark, &sequences)?;
        py.detach(|| install(&|| inputs.evaluate(metrics, sums)))
    } else {
        if gt.is_instance_of::<PyDict>() {
            return Err(ArgumentError::new_err(
                "evaluate: a gt dict needs results as a dict {tracker: {sequence: array}}",
            ));
        }
        let gt: PathBuf = gt.extract()?;
        let results: PathBuf = results.extract()?;
        let mut config = EvalConfig::new(gt, results);
        config.benchmark = benchmark;
        config.sequences = sequences;
        config.metrics = metrics;
        py.detach(|| install(&|| mottrack_eval::evaluate_with(&config, sums)))
    };
    Ok(Report { evaluation: evaluation.map_err(eval_error)? })
}

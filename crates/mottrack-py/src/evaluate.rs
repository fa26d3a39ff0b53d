//! `mottrack.evaluate` and its `Report`.

use crate::errors::{ArgumentError, MottrackError, eval_error};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_eval::report::{FieldValue, fields};
use mottrack_eval::{EvalConfig, Evaluation, Metrics};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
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

    fn __repr__(&self) -> String {
        format!(
            "<mottrack.Report {}: {} tracker(s) x {} sequence(s)>",
            self.evaluation.benchmark.name(),
            self.evaluation.trackers.len(),
            self.sequences().len()
        )
    }
}

/// Evaluates `results` against the ground truth of the split folder `gt`, as `mottrack eval
/// --mot-dir GT --results RESULTS` does (TrackEval's numbers exactly).
///
/// gt: a split folder of sequence folders (`SEQ/seqinfo.ini`, `SEQ/gt/gt.txt`).
/// results: one tracker's `<SEQ>.txt` files, or a folder of tracker folders.
/// benchmark: `"MOT15"`, `"MOT16"`, `"MOT17"` or `"MOT20"` rules; default: inferred from
/// the sequence names. sequences: the sequences to evaluate; default: every one with gt.
/// threads: worker threads (default or 0: one per core). The GIL is released meanwhile.
/// Raises InputError (naming the file and line) or MottrackError.
#[pyfunction]
#[pyo3(signature = (gt, results, *, benchmark=None, sequences=None, threads=None))]
pub fn evaluate(
    py: Python<'_>,
    gt: PathBuf,
    results: PathBuf,
    benchmark: Option<&str>,
    sequences: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Report> {
    let mut config = EvalConfig::new(gt, results);
    if let Some(name) = benchmark {
        let names: Vec<&str> = Benchmark::ALL.iter().map(|b| b.name()).collect();
        config.benchmark = Some(Benchmark::from_name(name).ok_or_else(|| {
            ArgumentError::new_err(format!("unknown benchmark {name:?}; expected one of {}", names.join(", ")))
        })?);
    }
    if let Some(sequences) = sequences {
        config.sequences = if let Ok(one) = sequences.cast::<PyString>() {
            vec![one.extract::<String>()?]
        } else {
            sequences.extract::<Vec<String>>()?
        };
    }
    let pool = match threads {
        None | Some(0) => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| MottrackError::new_err(format!("cannot start {n} threads: {e}")))?,
        ),
    };
    let evaluation = py.detach(|| match &pool {
        Some(pool) => pool.install(|| mottrack_eval::evaluate(&config)),
        None => mottrack_eval::evaluate(&config),
    });
    Ok(Report { evaluation: evaluation.map_err(eval_error)? })
}

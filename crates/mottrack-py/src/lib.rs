//! The native module `mottrack._native` of the Python package `mottrack` (docs/python.md):
//!
//! - [`evaluate`]: `mottrack eval` in process (the GIL released while it runs), returning a
//!   [`Report`] whose `to_dict()` holds every field under TrackEval's name, with the values
//!   `mottrack eval` writes to TrackEval's files;
//! - [`Tracker`]: one sequence's tracker fed one frame at a time through
//!   [`mottrack_track::OnlineTracker`], the code path `mottrack run` takes per frame;
//! - the exceptions: `MottrackError` and its subclasses, carrying the Rust error's message
//!   (which names the file and line where one applies).

use mottrack_data::io::detections::{DetectionRow, Frame, MAX_COORDINATE};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::rows::ResultRow;
use mottrack_eval::report::{FieldValue, fields};
use mottrack_eval::{EvalConfig, EvalError, Evaluation, Metrics};
use mottrack_track::OnlineTracker;
use mottrack_track::config::{ConfigError as TrackConfigError, VariantConfig, built_in_names};
use mottrack_track::postprocess::result_text;
use mottrack_track::variants::{self, Assignment};
use mottrack_core::geometry::Tlwh;
use mottrack_core::numeric::normalize_in_place;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use std::path::PathBuf;
use std::sync::Mutex;

create_exception!(
    mottrack,
    MottrackError,
    PyException,
    "Any error of mottrack; the message is the Rust error's (file and line where one applies)."
);
create_exception!(
    mottrack,
    InputError,
    MottrackError,
    "A missing, misplaced or invalid input: a folder or file (the message names the file and line) or an array given to Tracker.update."
);
create_exception!(
    mottrack,
    ConfigError,
    MottrackError,
    "An unknown tracker, an invalid config file (file:line:column) or an invalid `set` change."
);
create_exception!(
    mottrack,
    ArgumentError,
    MottrackError,
    "An argument mottrack cannot use (an unknown benchmark, frames out of order, a finished tracker)."
);
create_exception!(mottrack, TrackingError, MottrackError, "A tracker's assignment solver failed on a frame.");

fn eval_error(error: EvalError) -> PyErr {
    let message = error.to_string();
    match error {
        EvalError::Input(_) | EvalError::Layout(_) | EvalError::Benchmark(_) => InputError::new_err(message),
        _ => MottrackError::new_err(message),
    }
}

fn config_error(error: TrackConfigError) -> PyErr {
    let message = error.to_string();
    match error {
        TrackConfigError::Read(_) => InputError::new_err(message),
        _ => ConfigError::new_err(message),
    }
}

// ---------------------------------------------------------------------------------------
// evaluate

/// The result of :func:`evaluate`: per tracker, per sequence and COMBINED, every scalar
/// field TrackEval writes (its names; fractions as fractions, counts as ints).
#[pyclass(module = "mottrack", frozen)]
struct Report {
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
fn evaluate(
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

/// The names of the built-in trackers (configs/*.toml), as `mottrack run --variant` takes them.
#[pyfunction]
fn built_in_trackers() -> Vec<&'static str> {
    built_in_names()
}

// ---------------------------------------------------------------------------------------
// Tracker

/// A Python value as the TOML value `--set KEY=VALUE` would give, and its text for the
/// variant name.
fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<(toml::Value, String)> {
    let value = if value.is_none() {
        toml::Value::String("off".to_string())
    } else if let Ok(b) = value.cast::<PyBool>() {
        toml::Value::Boolean(b.is_true())
    } else if value.is_instance_of::<PyInt>() {
        toml::Value::Integer(value.extract::<i64>()?)
    } else if value.is_instance_of::<PyFloat>() {
        toml::Value::Float(value.extract::<f64>()?)
    } else if let Ok(s) = value.cast::<PyString>() {
        toml::Value::String(s.extract::<String>()?)
    } else {
        return Err(ConfigError::new_err(format!(
            "set[{key:?}]: expected a bool, int, float, str or None (\"off\"), found {}",
            value.get_type().name()?
        )));
    };
    let raw = match &value {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    Ok((value, raw))
}

/// The config `name_or_path` names: a built-in tracker, else a config file.
fn load_config(name_or_path: &Bound<'_, PyAny>) -> PyResult<VariantConfig> {
    let path: PathBuf = name_or_path.extract().map_err(|_| {
        ArgumentError::new_err(format!(
            "expected a built-in tracker name or a config file path, found {}",
            name_or_path.get_type().name().map(|n| n.to_string()).unwrap_or_default()
        ))
    })?;
    if let Some(name) = path.to_str()
        && built_in_names().contains(&name)
    {
        return VariantConfig::built_in(name).map_err(config_error);
    }
    if path.exists() {
        return VariantConfig::read(&path).map_err(config_error);
    }
    let name = path.display().to_string();
    match variants::built_in(std::slice::from_ref(&name)) {
        Err(error) => Err(ConfigError::new_err(format!("{error}, and there is no config file {name:?}"))),
        Ok(_) => unreachable!("a built-in name is handled above"),
    }
}

/// A float64 view of `value`: the array itself when it is a float64 array, else
/// `numpy.asarray(value, dtype="float64")`.
fn float64<'py, A>(value: &Bound<'py, PyAny>, what: &str) -> PyResult<A>
where
    A: for<'a> FromPyObject<'a, 'py>,
{
    if let Ok(array) = value.extract::<A>() {
        return Ok(array);
    }
    let numpy = value.py().import("numpy")?;
    let converted = numpy
        .call_method1("asarray", (value, "float64"))
        .map_err(|e| InputError::new_err(format!("{what}: not convertible to a float64 array: {e}")))?;
    converted.extract::<A>().map_err(|_| {
        let ndim = converted.getattr("ndim").and_then(|n| n.extract::<usize>()).unwrap_or(0);
        InputError::new_err(format!("{what}: expected a {}-D array, found {ndim}-D", if what == "scores" { 1 } else { 2 }))
    })
}

/// The rows and features of one frame, owned (so that the tracker can run without the GIL).
#[derive(Default)]
struct FrameInput {
    rows: Vec<DetectionRow>,
    features: Vec<f32>,
    features64: Vec<f64>,
    dimension: usize,
}

/// One sequence's tracker, fed frame by frame: `Tracker(name_or_config_path, set=None,
/// frame_rate=None)`.
///
/// name_or_config_path: a built-in tracker (`mottrack.built_in_trackers()`) or a config
/// file (TOML, as `mottrack run --config`). set: `{dotted key: value}` changes, as
/// `mottrack run --set key=value` (None is "off"). frame_rate: the sequence's frame rate,
/// recorded only: like `mottrack run`, no config reads it (ByteTrack's `max_time_lost` is
/// set for 30 fps in its config).
///
/// Call `update` for every frame 1, 2, ... of the sequence, empty frames included, to get
/// what `mottrack run` writes; `finish()` gives the result file text, post-processing
/// (interpolation) included.
#[pyclass(module = "mottrack")]
struct Tracker {
    /// In a mutex because a pyclass is shared between threads (the stages are `Send` only);
    /// never contended: `&mut self` methods hold the object's borrow.
    online: Mutex<OnlineTracker>,
    variant: VariantConfig,
    frame_rate: Option<f64>,
    last_frame: u32,
    /// The feature dimension of the first frame with detections.
    dimension: Option<usize>,
    rows: Vec<ResultRow>,
    /// Every row so far (for `finish`).
    all_rows: Vec<ResultRow>,
    finished: bool,
    input: FrameInput,
}

impl Tracker {
    fn read_input(
        &mut self,
        frame: u32,
        boxes: &Bound<'_, PyAny>,
        scores: &Bound<'_, PyAny>,
        features: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let at = |message: String| InputError::new_err(format!("Tracker.update: frame {frame}: {message}"));
        let boxes: PyReadonlyArray2<'_, f64> = float64(boxes, "boxes").map_err(|e| at(e.to_string()))?;
        let scores: PyReadonlyArray1<'_, f64> = float64(scores, "scores").map_err(|e| at(e.to_string()))?;
        let (boxes, scores) = (boxes.as_array(), scores.as_array());
        let n = boxes.nrows();
        if boxes.ncols() != 4 && n > 0 {
            return Err(at(format!("boxes: expected shape (N, 4) (x, y, w, h), found {:?}", boxes.shape())));
        }
        if scores.len() != n {
            return Err(at(format!("scores: expected {n} values (one per box), found {}", scores.len())));
        }
        let input = &mut self.input;
        input.rows.clear();
        input.features.clear();
        input.features64.clear();
        input.dimension = 0;
        for i in 0..n {
            let row = |message: String| at(format!("row {i}: {message}"));
            let (x, y, w, h, score) = (boxes[(i, 0)], boxes[(i, 1)], boxes[(i, 2)], boxes[(i, 3)], scores[i]);
            if let Some(v) = [x, y, w, h, score].into_iter().find(|v| !v.is_finite()) {
                return Err(row(format!("non-finite value {v}")));
            }
            if !(w > 0.0 && h > 0.0 && (w * h).is_normal()) {
                return Err(row(format!("box width and height must be positive, found w={w} h={h}")));
            }
            if let Some((name, v)) = [("x", x), ("y", y), ("w", w), ("h", h)].into_iter().find(|(_, v)| v.abs() > MAX_COORDINATE) {
                return Err(row(format!("box {name} = {v:e} lies beyond {MAX_COORDINATE:e} pixels")));
            }
            input.rows.push(DetectionRow { tlwh: Tlwh::new(x, y, w, h), confidence: score, feature_index: i });
        }
        let needs = self.variant.config.needs_features();
        let needs64 = self.variant.config.needs_float64_features();
        let Some(features) = features.filter(|f| !f.is_none()) else {
            if needs && n > 0 {
                return Err(at(format!(
                    "tracker {} compares appearance: features (N, D) are required",
                    self.variant.name()
                )));
            }
            return Ok(());
        };
        if !needs {
            // As `mottrack run`: a tracker without appearance reads no features.
            return Ok(());
        }
        // Features as the .npy reader makes them: float32 values L2-normalised in float32
        // (from float64 values cast to float32) and, for float64 appearance, the values
        // as given (float32 ones widened) normalised in float64.
        let (d, check_dimension) = if let Ok(f32s) = features.extract::<PyReadonlyArray2<'_, f32>>() {
            let array = f32s.as_array();
            if array.nrows() != n {
                return Err(at(format!("features: expected {n} rows (one per box), found {}", array.nrows())));
            }
            let d = array.ncols();
            for row in array.rows() {
                input.features.extend(row.iter().copied());
                if needs64 {
                    input.features64.extend(row.iter().map(|&v| f64::from(v)));
                }
            }
            (d, true)
        } else {
            let f64s: PyReadonlyArray2<'_, f64> = float64(features, "features").map_err(|e| at(e.to_string()))?;
            let array = f64s.as_array();
            if array.nrows() != n {
                return Err(at(format!("features: expected {n} rows (one per box), found {}", array.nrows())));
            }
            let d = array.ncols();
            for row in array.rows() {
                input.features.extend(row.iter().map(|&v| v as f32));
                if needs64 {
                    input.features64.extend(row.iter().copied());
                }
            }
            (d, true)
        };
        if n == 0 {
            return Ok(());
        }
        if d == 0 {
            return Err(at("features: expected (N, D) with D > 0, found D = 0".to_string()));
        }
        if check_dimension {
            match self.dimension {
                Some(expected) if expected != d => {
                    return Err(at(format!("features: {d} values per row, earlier frames had {expected}")));
                }
                _ => self.dimension = Some(d),
            }
        }
        for i in 0..n {
            let feature = &mut input.features[i * d..(i + 1) * d];
            if feature.iter().any(|v| !v.is_finite()) {
                return Err(at(format!("row {i}: non-finite feature value (as float32)")));
            }
            normalize_in_place(feature);
            if feature.iter().any(|v| !v.is_finite()) {
                return Err(at(format!("row {i}: the appearance feature is all zeros")));
            }
            if needs64 {
                normalize_in_place(&mut input.features64[i * d..(i + 1) * d]);
            }
        }
        input.dimension = d;
        Ok(())
    }
}

#[pymethods]
impl Tracker {
    #[new]
    #[pyo3(signature = (name_or_config_path, set=None, frame_rate=None))]
    fn new(
        name_or_config_path: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
        frame_rate: Option<f64>,
    ) -> PyResult<Self> {
        let mut variant = load_config(name_or_config_path)?;
        if let Some(set) = set {
            let mut assignments = Vec::new();
            for (key, value) in set.iter() {
                let key: String = key
                    .extract()
                    .map_err(|_| ConfigError::new_err("set: keys must be dotted config keys (str)".to_string()))?;
                if key.is_empty() || key.split('.').any(str::is_empty) {
                    return Err(ConfigError::new_err(format!(
                        "set: {key:?} is not a dotted config key, e.g. \"stages.memory.max_age\""
                    )));
                }
                let (value, raw) = toml_value(&key, &value)?;
                assignments.push(Assignment {
                    text: format!("{key}={raw}"),
                    key: key.split('.').map(str::to_string).collect(),
                    raw,
                    value,
                });
            }
            variant = variants::apply(&variant, &assignments).map_err(|e| ConfigError::new_err(e.to_string()))?;
        }
        if let Some(rate) = frame_rate
            && !(rate.is_finite() && rate > 0.0)
        {
            return Err(ArgumentError::new_err(format!("frame_rate must be a positive number, found {rate}")));
        }
        Ok(Self {
            online: Mutex::new(OnlineTracker::new(variant.config.clone())),
            variant,
            frame_rate,
            last_frame: 0,
            dimension: None,
            rows: Vec::new(),
            all_rows: Vec::new(),
            finished: false,
            input: FrameInput::default(),
        })
    }

    /// The tracker's name (`mottrack run`'s variant name: `<name>+<key>=<value>` with `set`).
    #[getter]
    fn name(&self) -> &str {
        self.variant.name()
    }

    /// The config's TOML text (what `mottrack run` copies to `config.toml`).
    #[getter]
    fn config_text(&self) -> &str {
        self.variant.text()
    }

    /// Whether `update` needs `features`.
    #[getter]
    fn needs_features(&self) -> bool {
        self.variant.needs_features()
    }

    #[getter]
    fn frame_rate(&self) -> Option<f64> {
        self.frame_rate
    }

    /// Tracks one frame: `boxes` (N, 4) `x, y, w, h` in pixels, `scores` (N,), `features`
    /// (N, D) float32 or float64 (required by appearance trackers, ignored by the others),
    /// in detection-file order. Frames must increase; `mottrack run` steps through every
    /// frame 1..=length, empty ones (N = 0) included.
    ///
    /// Returns an (M, 7) float64 array `[frame, id, x, y, w, h, det_index]`: the rows
    /// `mottrack run` writes for the frame, in its order, unrounded and before any
    /// post-processing; `det_index` is the input row the track was updated with (or started
    /// from) in this frame, -1 for a box written from the track's prediction.
    #[pyo3(signature = (frame, boxes, scores, features=None))]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        frame: i64,
        boxes: &Bound<'py, PyAny>,
        scores: &Bound<'py, PyAny>,
        features: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if self.finished {
            return Err(ArgumentError::new_err("Tracker.update: the tracker is finished (finish() was called)"));
        }
        let frame = u32::try_from(frame)
            .ok()
            .filter(|&f| f >= 1)
            .ok_or_else(|| ArgumentError::new_err(format!("Tracker.update: frame {frame}: frames are 1-based")))?;
        if frame <= self.last_frame {
            return Err(ArgumentError::new_err(format!(
                "Tracker.update: frame {frame} after frame {}: frames must increase",
                self.last_frame
            )));
        }
        self.read_input(frame, boxes, scores, features)?;
        self.last_frame = frame;
        let online = self.online.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner());
        let (input, rows) = (&self.input, &mut self.rows);
        let stepped = py.detach(|| {
            let view = Frame::new(&input.rows, &input.features, &input.features64, input.dimension);
            online.step(frame, &view, rows)
        });
        if let Err(error) = stepped {
            self.finished = true;
            return Err(TrackingError::new_err(format!(
                "Tracker.update: frame {frame}: {error} (the tracker cannot continue)"
            )));
        }
        self.all_rows.extend_from_slice(&self.rows);
        let mut out = Vec::with_capacity(self.rows.len() * 7);
        let online = self.online.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner());
        for (row, detection) in self.rows.iter().zip(online.matched_detections()) {
            let b = row.tlwh;
            out.extend([
                f64::from(row.frame),
                row.id as f64,
                b.x,
                b.y,
                b.w,
                b.h,
                detection.map_or(-1.0, |d| d as f64),
            ]);
        }
        let m = self.rows.len();
        PyArray1::from_vec(py, out).reshape([m, 7])
    }

    /// Ends the sequence and returns its result file text, byte for byte what `mottrack
    /// run` writes (`frame,id,x,y,w,h,1,-1,-1,-1`, `%.2f` boxes), after the config's
    /// `[postprocess]` (interpolation). No `update` may follow.
    fn finish(&mut self) -> String {
        self.finished = true;
        result_text(&self.all_rows, &self.variant.config).0
    }

    fn __repr__(&self) -> String {
        format!("<mottrack.Tracker {} at frame {}>", self.variant.name(), self.last_frame)
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MottrackError", py.get_type::<MottrackError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("ArgumentError", py.get_type::<ArgumentError>())?;
    m.add("TrackingError", py.get_type::<TrackingError>())?;
    m.add_class::<Report>()?;
    m.add_class::<Tracker>()?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(built_in_trackers, m)?)?;
    Ok(())
}

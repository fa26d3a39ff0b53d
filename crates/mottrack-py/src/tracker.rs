//! `mottrack.Tracker`: one sequence's tracker fed frame by frame through
//! [`mottrack_track::OnlineTracker`].

use crate::errors::{ArgumentError, ConfigError, InputError, TrackingError, config_error, input_error};
use mottrack_core::geometry::Tlwh;
use mottrack_core::numeric::normalize_in_place;
use mottrack_data::io::detections::{DetectionRow, Frame, MAX_COORDINATE};
use mottrack_data::mot::rows::ResultRow;
use mottrack_track::OnlineTracker;
use mottrack_track::camera::Warp;
use mottrack_track::config::{CameraMotionSource, VariantConfig, built_in_names};
use mottrack_track::postprocess::result_text;
use mottrack_track::variants::{self, Assignment};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// The names of the built-in trackers (configs/*.toml), as `mottrack run --variant` takes them.
#[pyfunction]
pub fn built_in_trackers() -> Vec<&'static str> {
    built_in_names()
}

/// A sequence's `det/det.txt` read as `mottrack run` reads it (for trackers without
/// appearance features), as an (N, 7) float64 array `[frame, -1, x, y, w, h, score]` in
/// frame order, file order within a frame.
#[pyfunction]
pub fn read_det_txt<'py>(py: Python<'py>, path: PathBuf, length: u32) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let file = py.detach(|| mottrack_data::mot::det_txt::read(&path, length)).map_err(input_error)?;
    let mut out = Vec::with_capacity(file.len() * 7);
    for (index, rows) in file.frames.iter().enumerate() {
        for row in rows {
            let b = row.tlwh;
            out.extend([(index + 1) as f64, -1.0, b.x, b.y, b.w, b.h, row.confidence]);
        }
    }
    let n = out.len() / 7;
    PyArray1::from_vec(py, out).reshape([n, 7])
}

/// The camera-motion file name of a sequence, `GMC-<VIDEO>.txt` (the name without its
/// `-DPM`/`-FRCNN`/`-SDP` suffix), as `mottrack run` looks it up in `<data>/cmc`.
#[pyfunction]
pub fn camera_file_name(sequence: &str) -> String {
    mottrack_data::mot::cmc::file_name(sequence)
}

/// A Python value as the TOML value `--set KEY=VALUE` would give, and its text for the
/// variant name.
pub(crate) fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<(toml::Value, String)> {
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

/// `variant` with the `{dotted key: value}` changes of `set`, as `mottrack run --set`.
pub(crate) fn apply_set(variant: &VariantConfig, set: &Bound<'_, PyDict>) -> PyResult<VariantConfig> {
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
    variants::apply(variant, &assignments).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// The config `name_or_path` names: a built-in tracker, else a config file.
pub(crate) fn load_config(name_or_path: &Bound<'_, PyAny>) -> PyResult<VariantConfig> {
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
pub(crate) fn float64<'py, A>(value: &Bound<'py, PyAny>, what: &str) -> PyResult<A>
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
        InputError::new_err(format!(
            "{what}: expected a {}-D array, found {ndim}-D",
            if what == "scores" { 1 } else { 2 }
        ))
    })
}

/// A frame's camera warp: a 2x3 array-like (or 6 values), finite.
fn read_warp(frame: u32, camera: &Bound<'_, PyAny>) -> PyResult<Warp> {
    let at = |message: String| InputError::new_err(format!("Tracker.update: frame {frame}: camera: {message}"));
    let numpy = camera.py().import("numpy")?;
    let array = numpy
        .call_method1("asarray", (camera, "float64"))
        .map_err(|e| at(format!("not convertible to a float64 array: {e}")))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape != [2, 3] && shape != [6] {
        return Err(at(format!("expected a 2x3 warp [[a, b, tx], [c, d, ty]] (or 6 values), found shape {shape:?}")));
    }
    let values: Vec<f64> = array.call_method0("ravel")?.call_method0("tolist")?.extract()?;
    let mut warp = [0.0; 6];
    warp.copy_from_slice(&values);
    if let Some(v) = warp.iter().find(|v| !v.is_finite()) {
        return Err(at(format!("non-finite value {v}")));
    }
    Ok(warp)
}

/// `numpy.size(value)`.
fn size(value: &Bound<'_, PyAny>) -> PyResult<usize> {
    value.py().import("numpy")?.call_method1("size", (value,))?.extract()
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
/// frame_rate=None, camera=None)`.
///
/// name_or_config_path: a built-in tracker (`mottrack.built_in_trackers()`) or a config
/// file (TOML, as `mottrack run --config`). set: `{dotted key: value}` changes, as
/// `mottrack run --set key=value` (None is "off"). frame_rate: the sequence's frame rate,
/// recorded only: like `mottrack run`, no config reads it (ByteTrack's `max_time_lost` is
/// set for 30 fps in its config). camera: a camera-motion file (BoT-SORT's
/// `GMC-<VIDEO>.txt`, one warp per frame) for trackers with `motion.cmc = "file"`
/// (`botsort`, `botsort-reid`); or give each frame's warp to `update(camera=...)`.
///
/// Call `update` for every frame 1, 2, ... of the sequence, empty frames included, to get
/// what `mottrack run` writes; `finish()` gives the result file text, post-processing
/// (interpolation) included.
#[pyclass(module = "mottrack")]
pub struct Tracker {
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
    /// A camera-motion file was given (`Tracker(camera=...)`).
    camera_file: bool,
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
        // An empty frame may come as any empty array (`[]`, `np.empty(0)`): a (0, 4) one.
        let boxes: PyReadonlyArray2<'_, f64> = match float64(boxes, "boxes") {
            Ok(array) => array,
            Err(_) if size(boxes)? == 0 => numpy::PyArray2::<f64>::zeros(boxes.py(), [0, 4], false).readonly(),
            Err(e) => return Err(at(e.to_string())),
        };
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
            if let Some((name, v)) =
                [("x", x), ("y", y), ("w", w), ("h", h)].into_iter().find(|(_, v)| v.abs() > MAX_COORDINATE)
            {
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
        let d = if let Ok(f32s) = features.extract::<PyReadonlyArray2<'_, f32>>() {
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
            d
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
            d
        };
        if n == 0 {
            return Ok(());
        }
        if d == 0 {
            return Err(at("features: expected (N, D) with D > 0, found D = 0".to_string()));
        }
        match self.dimension {
            Some(expected) if expected != d => {
                return Err(at(format!("features: {d} values per row, earlier frames had {expected}")));
            }
            _ => self.dimension = Some(d),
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
    #[pyo3(signature = (name_or_config_path, set=None, frame_rate=None, camera=None))]
    fn new(
        name_or_config_path: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
        frame_rate: Option<f64>,
        camera: Option<PathBuf>,
    ) -> PyResult<Self> {
        let mut variant = load_config(name_or_config_path)?;
        if let Some(set) = set {
            variant = apply_set(&variant, set)?;
        }
        if let Some(rate) = frame_rate
            && !(rate.is_finite() && rate > 0.0)
        {
            return Err(ArgumentError::new_err(format!("frame_rate must be a positive number, found {rate}")));
        }
        let camera = match camera {
            Some(path) => Some(Arc::new(mottrack_data::mot::cmc::read(&path).map_err(input_error)?)),
            None => None,
        };
        let camera_file = camera.is_some();
        Ok(Self {
            online: Mutex::new(OnlineTracker::with_camera(variant.config.clone(), camera)),
            variant,
            frame_rate,
            last_frame: 0,
            dimension: None,
            rows: Vec::new(),
            all_rows: Vec::new(),
            finished: false,
            input: FrameInput::default(),
            camera_file,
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

    /// Whether the config compensates camera motion (`motion.cmc = "file"`): then every
    /// frame needs a warp, from `Tracker(camera=FILE)` or `update(camera=WARP)`.
    #[getter]
    fn needs_camera(&self) -> bool {
        self.variant.config.motion.cmc() == CameraMotionSource::File
    }

    #[getter]
    fn frame_rate(&self) -> Option<f64> {
        self.frame_rate
    }

    /// Tracks one frame: `boxes` (N, 4) `x, y, w, h` in pixels, `scores` (N,), `features`
    /// (N, D) float32 or float64 (required by appearance trackers, ignored by the others),
    /// in detection-file order. Frames must increase; `mottrack run` steps through every
    /// frame 1..=length, empty ones (N = 0) included. `camera`: the camera's warp from the
    /// previous frame to this one, 2x3 `[[a, b, tx], [c, d, ty]]` (a line of BoT-SORT's GMC
    /// file), for trackers that compensate camera motion; it replaces the file's line for this
    /// step (`Tracker(camera=...)`). A frame the tracker skips (empty, under
    /// `skip_empty_frames`) is no step: its warp is dropped, as the file has a line per step.
    ///
    /// Returns an (M, 7) float64 array `[frame, id, x, y, w, h, det_index]`: the rows
    /// `mottrack run` writes for the frame, in its order, unrounded and before any
    /// post-processing; `det_index` is the input row the track was updated with (or started
    /// from) in this frame, -1 for a box written from the track's prediction.
    #[pyo3(signature = (frame, boxes, scores, features=None, camera=None))]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        frame: i64,
        boxes: &Bound<'py, PyAny>,
        scores: &Bound<'py, PyAny>,
        features: Option<&Bound<'py, PyAny>>,
        camera: Option<&Bound<'py, PyAny>>,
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
        let warp = match camera.filter(|c| !c.is_none()) {
            Some(camera) => Some(read_warp(frame, camera)?),
            None => None,
        };
        if warp.is_none() && !self.camera_file && self.needs_camera() {
            return Err(ArgumentError::new_err(format!(
                "Tracker.update: frame {frame}: {} compensates camera motion: pass the frame's warp as \
                 update(..., camera=[[a, b, tx], [c, d, ty]]) or a camera-motion file as Tracker(..., camera=PATH), \
                 or set motion.cmc = \"none\"",
                self.variant.name()
            )));
        }
        self.last_frame = frame;
        let online = self.online.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(warp) = warp {
            online.set_next_warp(warp);
        }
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
            out.extend([f64::from(row.frame), row.id as f64, b.x, b.y, b.w, b.h, detection.map_or(-1.0, |d| d as f64)]);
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

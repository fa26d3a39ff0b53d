//! `mottrack.Objective`: the sequences of a search loaded once (detections and gt, as
//! `mottrack tune` loads them), then one score per parameter dict, computed as a `tune`
//! trial is (track in memory, score the rows `mottrack run` would write), for Optuna and
//! other search engines. Also `space_params`, the parameters of a `configs/tune` space.

use crate::errors::{ArgumentError, ConfigError, InputError, MottrackError};
use crate::tracker::{apply_set, load_config, toml_value};
use mottrack_data::mot::cmc::{self, CMC_FOLDER};
use mottrack_track::config::CameraMotionSource;
use mottrack_track::config::{TrackerConfig, VariantConfig};
use mottrack_tune::data::{self, TuneSequence};
use mottrack_tune::journal::{Fields, Scores};
use mottrack_tune::objective::parse_objectives;
use mottrack_tune::search::score_config;
use mottrack_tune::space::{self, ParamKind, Space};
use mottrack_tune::{TuneError, trial};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::{Path, PathBuf};

fn tune_error(error: TuneError) -> PyErr {
    let message = error.to_string();
    match error {
        TuneError::Space(_) => ConfigError::new_err(message),
        TuneError::Data(_) | TuneError::Sequences(_) | TuneError::Benchmark(_) => InputError::new_err(message),
        _ => MottrackError::new_err(message),
    }
}

/// The largest file [`read_space`] reads to tell a search space from a tracker config.
const SPACE_MAX_BYTES: u64 = 1 << 20;

/// A search space file (`configs/tune/*.toml`: `base = ...` and ranges) or not.
fn read_space(base: &Bound<'_, PyAny>) -> PyResult<Option<Space>> {
    let Ok(path) = base.extract::<PathBuf>() else { return Ok(None) };
    if path.extension().is_none_or(|e| e != "toml") || !path.is_file() {
        return Ok(None);
    }
    // Opened as every input file is (a path swapped for a FIFO is refused, never waited on).
    let text = mottrack_data::mot::text::read_small_string(&path, SPACE_MAX_BYTES, |e| e.to_string())
        .map_err(|e| InputError::new_err(e.to_string()))?;
    // A space names its `base`; a tracker config has no such key.
    let is_space = text.parse::<toml::Table>().is_ok_and(|t| t.contains_key("base"));
    if !is_space {
        return Ok(None);
    }
    Space::read(&path).map(Some).map_err(tune_error)
}

fn json_to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        serde_json::Value::Number(n) if n.is_i64() || n.is_u64() => n.as_i64().into_pyobject(py)?.into_any(),
        serde_json::Value::Number(n) => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        // TrackEval's NaN is stored as null.
        _ => f64::NAN.into_pyobject(py)?.into_any(),
    })
}

fn fields_dict<'py>(py: Python<'py>, fields: &Fields) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, value) in fields {
        dict.set_item(name, json_to_py(py, value)?)?;
    }
    Ok(dict)
}

/// The objective of a parameter search: `Objective(base, mot_dir, detections, *,
/// sequences=None, objective="HOTA", val_sequences=None, feature_dim=128)`.
///
/// base: a search space file (`configs/tune/*.toml`; the parameters are its keys), a
/// built-in tracker or a config file (the parameters are any dotted config keys, as
/// `Tracker(set=...)`). mot_dir, detections: the split folder and the folder of
/// `<SEQ>.npy` files. sequences, val_sequences: the sequences scored by `__call__` and
/// those of `report(params, split="val")`; loaded once, here. objective: a COMBINED field
/// (`HOTA`, `IDF1`, `MOTA`, ...), minimised with a leading `-` (`-IDSW`).
#[pyclass(module = "mottrack", frozen)]
pub struct Objective {
    base: VariantConfig,
    space: Option<Space>,
    tune: Vec<TuneSequence>,
    val: Vec<TuneSequence>,
    field: String,
    minimise: bool,
}

impl Objective {
    /// The config `params` gives.
    fn config(&self, params: &Bound<'_, PyDict>) -> PyResult<TrackerConfig> {
        let Some(space) = &self.space else {
            return Ok(apply_set(&self.base, params)?.config);
        };
        for key in params.keys() {
            let key: String = key.extract()?;
            if !space.params.iter().any(|p| p.path == key) {
                let known: Vec<&str> = space.params.iter().map(|p| p.path.as_str()).collect();
                return Err(ConfigError::new_err(format!(
                    "{key:?} is not a parameter of {} (its parameters: {})",
                    space.origin,
                    known.join(", ")
                )));
            }
        }
        let mut values = Vec::with_capacity(space.params.len());
        for param in &space.params {
            let value = params.get_item(&param.path)?.ok_or_else(|| {
                ConfigError::new_err(format!("params has no value for {:?} of {}", param.path, space.origin))
            })?;
            values.push(toml_value(&param.path, &value)?.0);
        }
        space.apply(&values, &space.base_name).map_err(tune_error)
    }

    fn split(&self, split: &str) -> PyResult<&[TuneSequence]> {
        match split {
            "tune" => Ok(&self.tune),
            "val" if !self.val.is_empty() => Ok(&self.val),
            "val" => Err(ArgumentError::new_err("report: no val_sequences were given")),
            other => Err(ArgumentError::new_err(format!("split must be \"tune\" or \"val\", found {other:?}"))),
        }
    }

    fn scores(&self, py: Python<'_>, params: &Bound<'_, PyDict>, split: &str) -> PyResult<Scores> {
        let config = self.config(params)?;
        let data = self.split(split)?;
        py.detach(|| score_config(&config, data).map_err(Box::new)).map_err(|e| tune_error(*e))
    }
}

fn load(
    mot_dir: &Path,
    detections: &Path,
    names: Vec<String>,
    variant: &VariantConfig,
    feature_dim: usize,
    cmc: Option<&Path>,
) -> PyResult<Vec<TuneSequence>> {
    let sequences = mottrack_data::mot::sequences::with_gt(mot_dir, &names, None)
        .map_err(|e| tune_error(mottrack_tune::TuneError::Sequences(Box::new(e))))?;
    let npy = |s: &mottrack_data::mot::catalog::Sequence| detections.join(format!("{}.npy", s.name));
    let camera = cmc.map(|dir| move |s: &mottrack_data::mot::catalog::Sequence| dir.join(cmc::file_name(&s.name)));
    let camera = camera.as_ref().map(|f| f as &(dyn Fn(&mottrack_data::mot::catalog::Sequence) -> PathBuf + Sync));
    data::load(&sequences, &npy, feature_dim, variant.features(), camera, None).map_err(tune_error)
}

fn names(value: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    match value {
        None => Ok(Vec::new()),
        Some(one) if one.is_instance_of::<PyString>() => Ok(vec![one.extract()?]),
        Some(many) => many.extract(),
    }
}

#[pymethods]
impl Objective {
    #[new]
    #[pyo3(signature = (base, mot_dir, detections, *, sequences=None, objective="HOTA", val_sequences=None, feature_dim=128, cmc=None))]
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments
    fn new(
        py: Python<'_>,
        base: &Bound<'_, PyAny>,
        mot_dir: PathBuf,
        detections: PathBuf,
        sequences: Option<&Bound<'_, PyAny>>,
        objective: &str,
        val_sequences: Option<&Bound<'_, PyAny>>,
        feature_dim: usize,
        cmc: Option<PathBuf>,
    ) -> PyResult<Self> {
        let space = read_space(base)?;
        let variant = match &space {
            Some(space) => VariantConfig::from_toml(&space.base_text, &space.base)
                .map_err(|e| ConfigError::new_err(e.to_string()))?,
            None => load_config(base)?,
        };
        // Every field name (those of an empty combination).
        let empty = mottrack_eval::Metrics::combine(std::iter::empty());
        let known: Vec<String> = mottrack_eval::report::fields(&empty).iter().map(|(n, _)| n.to_string()).collect();
        let parsed = parse_objectives(objective, &known).map_err(tune_error)?;
        let [one] = parsed.as_slice() else {
            return Err(ArgumentError::new_err(format!("objective: one field, found {objective:?}")));
        };
        let (tune_names, val_names) = (names(sequences)?, names(val_sequences)?);
        // Camera motion as `mottrack tune` finds it: `cmc`, else the data root's `cmc/`
        // (the split folder's grandparent), for a base that compensates it.
        let needs_camera = variant.config.motion.cmc() == CameraMotionSource::File
            || space.as_ref().is_some_and(Space::may_use_camera_motion);
        let cmc = cmc.or_else(|| {
            needs_camera.then(|| mot_dir.parent().and_then(Path::parent).unwrap_or(Path::new(".")).join(CMC_FOLDER))
        });
        let cmc = cmc.as_deref();
        let (tune, val) = py.detach(|| {
            let tune = load(&mot_dir, &detections, tune_names, &variant, feature_dim, cmc);
            let val = if !val_names.is_empty() {
                load(&mot_dir, &detections, val_names, &variant, feature_dim, cmc)
            } else {
                Ok(Vec::new())
            };
            (tune, val)
        });
        Ok(Self { base: variant, space, tune: tune?, val: val?, field: one.field.clone(), minimise: one.minimise })
    }

    /// The objective's value for `params` (`{parameter: value}`) on the tuning sequences:
    /// the COMBINED field (NaN when TrackEval's is).
    fn __call__(&self, py: Python<'_>, params: &Bound<'_, PyDict>) -> PyResult<f64> {
        let scores = self.scores(py, params, "tune")?;
        Ok(trial::value(&scores.combined, &self.field))
    }

    /// Every field for `params`: `{sequence or "COMBINED": {field: value}}` on the tuning
    /// sequences (`split="tune"`) or on `val_sequences` (`split="val"`).
    #[pyo3(signature = (params, split="tune"))]
    fn report<'py>(&self, py: Python<'py>, params: &Bound<'py, PyDict>, split: &str) -> PyResult<Bound<'py, PyDict>> {
        let scores = self.scores(py, params, split)?;
        let out = PyDict::new(py);
        for (name, fields) in &scores.sequences {
            out.set_item(name, fields_dict(py, fields)?)?;
        }
        out.set_item("COMBINED", fields_dict(py, &scores.combined)?)?;
        Ok(out)
    }

    /// The TOML config `params` gives (`mottrack run --config FILE` runs it).
    fn config_text(&self, params: &Bound<'_, PyDict>) -> PyResult<String> {
        space::config_text(&self.config(params)?).map_err(tune_error)
    }

    /// "maximize" or "minimize" (Optuna's direction of the objective).
    #[getter]
    fn direction(&self) -> &'static str {
        if self.minimise { "minimize" } else { "maximize" }
    }

    #[getter]
    fn sequences(&self) -> Vec<String> {
        self.tune.iter().map(|s| s.name.clone()).collect()
    }

    #[getter]
    fn val_sequences(&self) -> Vec<String> {
        self.val.iter().map(|s| s.name.clone()).collect()
    }
}

/// The parameters of the search space file `path`: `[(key, kind, spec)]` in its order,
/// kind `"int"` (spec `{low, high, step, log}`), `"float"` (`{low, high, log}`) or
/// `"choice"` (`{choices}`).
#[pyfunction]
pub fn space_params<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    let space = Space::read(&path).map_err(tune_error)?;
    let out = PyList::empty(py);
    for param in &space.params {
        let spec = PyDict::new(py);
        let kind = match &param.kind {
            ParamKind::Int { low, high, step, log, .. } => {
                spec.set_item("low", low)?;
                spec.set_item("high", high)?;
                spec.set_item("step", step)?;
                spec.set_item("log", log)?;
                "int"
            }
            ParamKind::Float { low, high, log } => {
                spec.set_item("low", low)?;
                spec.set_item("high", high)?;
                spec.set_item("log", log)?;
                "float"
            }
            ParamKind::Choice(values) => {
                let choices = PyList::empty(py);
                for value in values {
                    choices.append(toml_to_py(py, value)?)?;
                }
                spec.set_item("choices", choices)?;
                "choice"
            }
        };
        out.append((param.path.as_str(), kind, spec))?;
    }
    Ok(out)
}

fn toml_to_py<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        other => {
            return Err(ConfigError::new_err(format!(
                "a choice Optuna cannot take: {other} (bool, int, float or str)"
            )));
        }
    })
}

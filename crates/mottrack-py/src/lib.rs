//! The native module `mottrack._native` of the Python package `mottrack` (docs/python.md):
//!
//! - [`evaluate::evaluate`]: `mottrack eval` in process (the GIL released while it runs), returning a
//!   [`evaluate::Report`] whose `to_dict()` holds every field under TrackEval's name, with the values
//!   `mottrack eval` writes to TrackEval's files;
//! - [`tracker::Tracker`]: one sequence's tracker fed one frame at a time through
//!   [`mottrack_track::OnlineTracker`], the code path `mottrack run` takes per frame;
//! - the exceptions: `MottrackError` and its subclasses, carrying the Rust error's message
//!   (which names the file and line where one applies) ([`errors`]).

mod errors;
mod evaluate;
mod inputs;
mod objective;
mod tracker;

use errors::{ArgumentError, ConfigError, InputError, MottrackError, TrackingError};
use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MottrackError", py.get_type::<MottrackError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("ArgumentError", py.get_type::<ArgumentError>())?;
    m.add("TrackingError", py.get_type::<TrackingError>())?;
    m.add_class::<evaluate::Report>()?;
    m.add_class::<tracker::Tracker>()?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_class::<objective::Objective>()?;
    m.add_function(wrap_pyfunction!(tracker::built_in_trackers, m)?)?;
    m.add_function(wrap_pyfunction!(tracker::camera_file_name, m)?)?;
    m.add_function(wrap_pyfunction!(tracker::read_det_txt, m)?)?;
    m.add_function(wrap_pyfunction!(objective::space_params, m)?)?;
    Ok(())
}

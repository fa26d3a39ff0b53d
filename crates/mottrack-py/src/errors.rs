//! The exception classes (`mottrack.MottrackError` and its subclasses) and how Rust
//! errors map to them; the message is always the Rust error's own.

use mottrack_eval::EvalError;
use mottrack_track::config::ConfigError as TrackConfigError;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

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

pub fn eval_error(error: EvalError) -> PyErr {
    let message = error.to_string();
    match error {
        EvalError::Input(_) | EvalError::Layout(_) | EvalError::Benchmark(_) => InputError::new_err(message),
        _ => MottrackError::new_err(message),
    }
}

pub fn config_error(error: TrackConfigError) -> PyErr {
    let message = error.to_string();
    match error {
        TrackConfigError::Read(_) => InputError::new_err(message),
        _ => ConfigError::new_err(message),
    }
}

pub fn input_error(error: mottrack_core::error::InputError) -> PyErr {
    InputError::new_err(error.to_string())
}

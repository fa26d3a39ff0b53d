//! Readers and writers of benchmark files. Readers normalise input (validated, typed,
//! ordered) before any algorithm sees it; every error names the file and line or row.

pub mod atomic;
pub mod detections;
pub mod entry;
pub mod import;
pub mod lock;
pub mod map;
mod npy;

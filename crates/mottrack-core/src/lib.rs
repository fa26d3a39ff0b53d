//! The shared base of mottrack's crates: box geometry, numpy-exact arithmetic, the
//! scipy-exact assignment solvers, input errors that name file and line, text tables and
//! the progress hook.

pub mod assignment;
pub mod error;
pub mod geometry;
pub mod named;
pub mod names;
pub mod numeric;
pub mod progress;
pub mod random;
pub mod table;
mod visible;

//! mottrack: run Deep SORT and its Dice / occlusion-memory variants on MOTChallenge
//! sequences, evaluate results exactly as TrackEval does, and build submission zips.
//!
//! Layout: [`io`] reads and validates input files, [`track`] is the tracker, [`eval`] the
//! evaluator, [`assignment`] the scipy-exact solver both share, [`cli`] the subcommands.
#![deny(missing_docs)]

pub mod assignment;
pub mod cli;
pub mod error;
pub mod eval;
pub mod geometry;
pub mod io;
pub mod mot;
pub mod numeric;
pub mod postprocess;
pub mod progress;
pub mod report;
pub mod runner;
pub mod submit;
pub mod synth;
pub mod table;
pub mod track;
pub mod tune;
pub mod variants;

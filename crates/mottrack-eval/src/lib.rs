//! The TrackEval-exact MOTChallenge evaluator (`mottrack eval`, specs/evaluation.md).
//!
//! [`evaluate`] finds the sequences and trackers ([`layout`]), reads and checks each
//! sequence's ground truth once ([`GroundTruth`]), normalises each (tracker, sequence) pair
//! into a [`Sequence`] ([`prepare`]: distractor removal, id relabelling, the sparse IoU
//! matrices), runs the metric families on it ([`hota`], [`clear`], [`identity`], [`count`])
//! in parallel, and combines the sequences in sorted order as TrackEval does. The same
//! driver gives the CLEAR events ([`explain`], [`events`]) or both at once
//! ([`evaluate_and_explain`]); [`evaluate_text`] scores one pair held in memory.
//! [`report::render`] formats the result; [`trackeval_files`] writes TrackEval's own
//! `pedestrian_summary.txt` and `pedestrian_detailed.csv`, byte for byte.
//!
//! ```no_run
//! use mottrack_eval::report::{Format, render};
//! use mottrack_eval::{EvalConfig, evaluate};
//! let config = EvalConfig::new("MOT16/train", "results");
//! let evaluation = evaluate(&config)?;
//! print!("{}", render(&evaluation, Format::Table));
//! # Ok::<(), mottrack_eval::EvalError>(())
//! ```

pub mod clear;
pub mod count;
mod driver;
mod error;
mod evaluation;
pub mod events;
mod forced;
mod ground_truth;
pub mod hota;
mod id_pairs;
pub mod identity;
mod in_memory;
mod iou;
pub mod layout;
mod limits;
mod matching;
mod pair;
mod prepare;
pub mod pyformat;
pub mod report;
mod sequence;
pub mod trackeval_files;

pub use driver::{EvalConfig, Inputs, evaluate, evaluate_and_explain, evaluate_partial, evaluate_with, explain};
pub use error::{EvalError, MatchError};
pub use evaluation::{
    BenchmarkSource, Coverage, Evaluation, MetricSet, Metrics, PairFailure, SequenceResult, TrackerResult,
};
pub use ground_truth::GroundTruth;
pub use in_memory::{evaluate_rows, evaluate_text};
pub use matching::Matcher;
pub use pair::{Workspace, evaluate_sequence, prepare};
pub use sequence::Sequence;

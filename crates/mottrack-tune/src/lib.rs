//! `mottrack tune`: parameter search over sequences.
//!
//! A [`space::Space`] names a base config and ranges for some of its keys; a sampler
//! ([`sampler`]: grid, random, or TPE) decides each trial's parameters; every trial tracks
//! every tuning sequence ([`data`], read once) and scores it in memory with the TrackEval-exact
//! evaluator ([`trial`]); [`search`] decides trials lazily as the rayon pool's workers pull
//! their (trial, sequence) jobs, stops starting them at a deadline, and appends each finished
//! trial to the [`journal`] (locked while written), which makes searches resumable,
//! shardable (`--shard I/N`) and mergeable. [`objective`]s are fields of the COMBINED result; several
//! give a Pareto front. [`leaderboard`] ranks and prints; [`outputs`] writes `best.toml`
//! (or the front's configs) and `trials.csv`. Every failure is a [`TuneError`].

mod choice;
pub mod data;
mod error;
pub mod journal;
mod journal_decode;
mod journal_format;
mod journal_lines;
mod journal_records;
pub mod leaderboard;
pub mod objective;
pub mod outputs;
mod pareto;
pub mod sampler;
pub mod search;
pub mod space;
mod tpe;
pub mod trial;

pub use error::TuneError;

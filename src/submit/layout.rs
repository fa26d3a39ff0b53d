//! Which result files a MOTChallenge submission holds: the benchmark's test (and, for MOT17,
//! train) sequences from [`crate::mot::Benchmark`], and the zip entry name of each
//! (`<SEQ>.txt` at the zip root).

pub use crate::mot::benchmark::Benchmark;

/// The file name of a sequence's results, in a results folder and in the zip.
pub fn entry_name(sequence: &str) -> String {
    format!("{sequence}.txt")
}

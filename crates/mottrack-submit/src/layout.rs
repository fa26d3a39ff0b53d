//! Which result files a MOTChallenge submission holds: the benchmark's test (and, for MOT17,
//! train) sequences from [`mottrack_data::mot::Benchmark`], and the zip entry name of each
//! (`<SEQ>.txt` at the zip root).

pub use mottrack_data::mot::benchmark::Benchmark;

/// The file name of a sequence's results, in a results folder and in the zip.
pub fn entry_name(sequence: &str) -> String {
    format!("{sequence}.txt")
}

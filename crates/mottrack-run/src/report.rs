//! The report of a run: one [`JobReport`] per (variant, sequence) job.

use mottrack_data::io::atomic::WriteError;
use mottrack_track::TrackError;
use std::fmt;
use std::path::PathBuf;

/// The outcome of one (variant, sequence) job.
#[derive(Debug)]
pub struct JobReport {
    pub variant: String,
    pub sequence: String,
    /// Frames tracked.
    pub frames: u32,
    /// Rows written.
    pub rows: usize,
    /// Distinct ids written.
    pub ids_written: usize,
    /// Ids created by the tracker (including tentative tracks that died).
    pub ids_created: u64,
    /// Memory re-identifications (0 without memory).
    pub reidentifications: u64,
    /// Of those, tracks restored after Deep SORT deleted them.
    pub restored: u64,
    /// Seconds spent tracking and writing the result (the inputs were checked before).
    pub seconds: f64,
    /// The result file, or the error that stopped this job.
    pub outcome: Result<PathBuf, JobError>,
}

/// Why a job wrote no result file.
#[derive(Debug)]
pub enum JobError {
    /// Tracking failed (a detection file changed after it was checked, a solver failed).
    Track(TrackError),
    /// The result file could not be written.
    Write(WriteError),
}

impl fmt::Display for JobError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The alternate form of the cause, as a job's error has always been printed.
        match self {
            Self::Track(error) => write!(f, "{error:#}"),
            Self::Write(error) => write!(f, "{error:#}"),
        }
    }
}

impl std::error::Error for JobError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Track(error) => Some(error),
            Self::Write(error) => Some(error),
        }
    }
}

//! The error type of the report side (`compare`, `plot`, `report`): by kind, so that callers
//! can tell a wrong name from a failed drawing. `cli` formats it.

/// What stopped a comparison, a plot or a page.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A tracker named as the baseline (or `--delta`) is not among the evaluated ones.
    #[error("{flag} {name} is not among the trackers ({})", .known.join(", "))]
    UnknownTracker {
        /// How the name was given: `--delta` or `baseline`.
        flag: &'static str,
        name: String,
        /// The trackers that were evaluated.
        known: Vec<String>,
    },
    /// A sequence to plot is not in a tracker's results.
    #[error("sequence {sequence} is not in the results of {tracker}")]
    UnknownSequence { sequence: String, tracker: String },
    /// A metric a plot needs was not computed for a tracker.
    #[error("{metric} of {tracker} was not computed")]
    NotComputed { metric: &'static str, tracker: String },
    /// A timeline was asked of a sequence without scored gt ids.
    #[error("sequence {sequence} has no scored gt ids to draw")]
    NothingToDraw { sequence: String },
    /// The plotting backend failed.
    #[error("cannot draw the plot: {0}")]
    Plot(Box<dyn std::error::Error + Send + Sync>),
}

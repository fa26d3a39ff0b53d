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
        /// The name given.
        name: String,
        /// The trackers that were evaluated.
        known: Vec<String>,
    },
    /// The results hold nothing to draw or compare for what was asked.
    #[error("{0}")]
    Missing(String),
    /// The plotting backend failed.
    #[error("cannot draw the plot: {0}")]
    Plot(String),
}

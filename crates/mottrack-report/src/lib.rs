//! What a researcher reads after a run: the error events behind the CLEAR counts
//! ([`explain`]), trackers compared against a baseline with identity switches fixed and
//! introduced ([`compare`]), SVG plots drawn with `plotters` ([`plot`]), and one
//! self-contained HTML page holding all of them ([`html`]). Failures are [`ReportError`].
//!
//! The numbers all come from [`mottrack_eval`]: [`mottrack_eval::evaluate`] for the metrics and
//! [`mottrack_eval::explain`] for the events, which are the CLEAR pass's own decisions.

pub mod compare;
mod error;
pub mod explain;
pub mod html;
pub mod plot;

pub use error::ReportError;

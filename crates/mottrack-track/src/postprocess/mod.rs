//! Post-processing of a finished sequence's result rows (before they are written).
//!
//! - [`interpolate`]: linear gap interpolation, equal to ByteTrack's `dti` (also used by
//!   OC-SORT), and a writer that keeps interpolated boxes at full precision.

pub mod interpolate;

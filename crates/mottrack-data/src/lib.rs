//! The MOTChallenge data layer: sequence folders and `seqinfo.ini` ([`mot`]), Deep SORT's
//! `.npy` detections, atomic writes and folder locks ([`io`]). Readers normalise and
//! validate here, before any algorithm sees the data.

pub mod io;
pub mod mot;

//! The peer trackers SORT, OC-SORT and ByteTrack, built from the motion models of
//! [`crate::track::motion`] and the stages of [`crate::track::stages`].

pub mod bytetrack;
pub mod config;
pub mod run;
pub mod sort_family;

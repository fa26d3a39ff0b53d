//! Finding sequence folders under a split folder.

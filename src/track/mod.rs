//! The Deep SORT tracker and its variants.

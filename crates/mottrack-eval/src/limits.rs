//! The size limits that keep one (tracker, sequence) pair within its memory budget. A pair
//! that reaches one fails alone, with a message that names the limit, before the memory is
//! allocated; the other pairs are still evaluated.

/// Most overlapping (gt, tracker) box pairs stored for one frame (16 bytes each); a frame
/// with more fails its sequence with a message instead of exhausting memory. A frame of
/// 1400 boxes that all overlap each other stays under it (real frames hold far fewer
/// pairs); it is below [`MAX_SEQUENCE_PAIRS`] even when every pair is a new id pair.
pub(crate) const MAX_FRAME_PAIRS: usize = 1 << 21;

/// The memory budget of one sequence, in units of about 32 bytes: each stored overlapping
/// box pair costs 1 and each distinct (gt id, tracker id) pair [`ID_PAIR_UNITS`] (the
/// metrics keep several counts per id pair). 2^24 units keep one (tracker, sequence) pair
/// under about 1 GiB of address space (each worker thread evaluates one pair at a time); a
/// sequence over budget fails (alone) as soon as it is reached, before more is allocated.
/// Measured: 64 frames of 160 000 pairs (10.2 M pairs, 160 000 id pairs) use 329 MB; one
/// frame of 7.84 M pairs that are all distinct id pairs used 1.19 GB.
pub(crate) const MAX_SEQUENCE_PAIRS: usize = 1 << 24;

/// What one distinct id pair counts against [`MAX_SEQUENCE_PAIRS`].
pub(crate) const ID_PAIR_UNITS: usize = 4;

/// Largest problem (rows x cols) the per-frame matching runs the solver on as a dense
/// matrix (about 130 MB of costs); a larger one that the shortcuts cannot split fails
/// instead of exhausting memory.
pub(crate) const MAX_FULL_CELLS: usize = 1 << 24;

/// Largest component (gt ids x tracker ids) of Identity's id assignment solved: 2^26 cells,
/// a 512 MiB dense cost matrix (the tracker's own limit). Components of a long sequence can
/// be larger than any frame's matching problem, so this is above [`MAX_FULL_CELLS`].
pub(crate) const MAX_IDENTITY_CELLS: usize = 1 << 26;

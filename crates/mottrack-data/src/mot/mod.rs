//! The MOTChallenge data layer: every format that a subcommand reads or writes, in one place.
//!
//! - [`benchmark`]: the one [`benchmark::Benchmark`] type (rules, class sets, train/test
//!   sequence lists) and [`benchmark::Split`];
//! - [`seqinfo`]: the `seqinfo.ini` reader;
//! - [`parse`]: the TrackEval-exact reader of gt and result files (`eval` and `submit` use it);
//! - [`rows`]: the result row type and the result writer;
//! - [`det_txt`]: a sequence's own public detections `det/det.txt`, read into the same
//!   structure as the Deep SORT `.npy` files (without features);
//! - [`catalog`]: the one way to find sequences: a data root holding the MOTChallenge
//!   downloads (`<data>/MOT16/train/MOT16-02/`) and Deep SORT's detection folders
//!   (`<data>/detections/MOT16_train/MOT16-02.npy`), or an explicit split folder;
//! - [`cmc`]: precomputed camera motion, BoT-SORT's `GMC-<VIDEO>.txt` files;
//! - [`sequences`]: the sequences with ground truth of a split folder (eval's inputs), seqmap
//!   files and `splits_txt/` lists;
//! - [`suggest`]: the nearest names, for errors that stop at an unknown name;
//! - [`text`]: the limits of every text reader (no NUL bytes, lines up to 1 MiB, short quotes).

pub mod benchmark;
pub mod catalog;
pub mod cmc;
pub mod det_txt;
pub mod parse;
pub mod rows;
pub mod seqinfo;
pub mod sequences;
pub mod suggest;
pub mod text;

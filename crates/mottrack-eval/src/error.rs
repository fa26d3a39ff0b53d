//! Why an evaluation failed: [`EvalError`], returned by every fallible public function of
//! [`crate`] (the command line formats it: `error: ` and one line per problem), and
//! [`MatchError`], why one (tracker, sequence) pair could not be evaluated.

use crate::layout::LayoutError;
use crate::limits::ID_PAIR_UNITS;
use mottrack_core::assignment::AssignmentError;
use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use std::fmt;
use std::path::PathBuf;

/// Why an evaluation (or a part of one) failed.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A problem in an input file (names the file and, where it applies, the line).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A missing or misplaced folder or file: a sequence, tracker or result file that is
    /// not there, or a results folder that is neither layout.
    #[error(transparent)]
    Layout(#[from] LayoutError),
    /// The sequence names belong to different benchmarks.
    #[error(transparent)]
    Benchmark(#[from] mottrack_data::mot::benchmark::InferError),
    /// One (tracker, sequence) pair could not be evaluated: an assignment larger than the
    /// limit ([`MatchError::TooLarge`]) or one the solver rejected. The other pairs are
    /// still evaluated, and all failures are reported together ([`EvalError::Several`]).
    #[error("{}: sequence {sequence}: {}", path.shown(), Reason(cause))]
    Sequence {
        /// The tracker file.
        path: PathBuf,
        sequence: String,
        /// What failed (not a `source`: the line already says it).
        cause: MatchError,
    },
    /// An output file could not be written.
    #[error(transparent)]
    Write(#[from] mottrack_data::io::atomic::WriteError),
    /// Several problems, in sequence order (each printed on its own `error:` line).
    #[error("{}", Lines(.0))]
    Several(Vec<EvalError>),
}

impl EvalError {
    /// One error from several: the only one, or [`EvalError::Several`].
    pub(crate) fn all(mut errors: Vec<EvalError>) -> Self {
        if errors.len() == 1 { errors.remove(0) } else { Self::Several(errors) }
    }
}

/// Why a matching could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum MatchError {
    /// The solver failed.
    #[error(transparent)]
    Assignment(#[from] AssignmentError),
    /// The problem has to be solved densely and is larger than
    /// [`MAX_FULL_CELLS`](crate::limits::MAX_FULL_CELLS).
    #[error(
        "a {rows} x {cols} assignment that cannot be split into independent parts is larger than the limit of {limit} cells"
    )]
    TooLarge {
        /// Rows of the problem.
        rows: usize,
        /// Columns of the problem.
        cols: usize,
        /// The limit on `rows * cols`.
        limit: usize,
    },
    /// A frame has more overlapping (gt, tracker) box pairs than
    /// [`MAX_FRAME_PAIRS`](crate::limits::MAX_FRAME_PAIRS).
    #[error("frame {frame}: more than {limit} overlapping box pairs ({gt} gt x {tracker} tracker boxes)")]
    FramePairs {
        /// The 1-based frame.
        frame: usize,
        /// Its gt boxes.
        gt: usize,
        /// Its tracker boxes.
        tracker: usize,
        /// The limit on its overlapping pairs.
        limit: usize,
    },
    /// A sequence's overlapping box pairs and distinct id pairs, over all its frames, are
    /// over the budget [`MAX_SEQUENCE_PAIRS`](crate::limits::MAX_SEQUENCE_PAIRS).
    #[error(
        "more than {limit} units of overlapping box pairs and id pairs in the sequence (frame {frame}: {pairs} box pairs + {} x {id_pairs} id pairs)",
        ID_PAIR_UNITS
    )]
    SequencePairs {
        /// The 1-based frame at which the budget ran out.
        frame: usize,
        /// The box pairs stored until then.
        pairs: usize,
        /// The distinct (gt id, tracker id) pairs until then.
        id_pairs: usize,
        /// The budget.
        limit: usize,
    },
    /// A connected component of Identity's co-occurring id pairs is larger than
    /// [`MAX_IDENTITY_CELLS`](crate::limits::MAX_IDENTITY_CELLS) (its dense cost matrix
    /// would not fit).
    #[error(
        "Identity needs a {rows} x {cols} assignment of co-occurring ids that cannot be split into independent parts, more than the limit of {limit} cells ({} MiB); leave Identity out with --metrics clear,hota",
        (limit * 8) >> 20
    )]
    IdentityTooLarge {
        /// Gt ids of the component.
        rows: usize,
        /// Tracker ids of the component.
        cols: usize,
        /// The limit on `rows * cols`.
        limit: usize,
    },
}

/// A [`MatchError`] as the tail of a sequence's error line.
struct Reason<'a>(&'a MatchError);

impl fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            MatchError::Assignment(e) => write!(f, "matching failed: {e}"),
            _ => write!(f, "too large to evaluate: {}", self.0),
        }
    }
}

/// Errors joined by `\nerror: ` (the first `error: ` is the caller's).
struct Lines<'a>(&'a [EvalError]);

impl fmt::Display for Lines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, e) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("\nerror: ")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    impl EvalError {
        /// The individual problems (one for every variant but [`EvalError::Several`]).
        fn problems(&self) -> Vec<&EvalError> {
            match self {
                Self::Several(errors) => errors.iter().flat_map(|e| e.problems()).collect(),
                other => vec![other],
            }
        }
    }

    #[test]
    fn several_errors_are_one_line_each_and_name_file_and_sequence() {
        let too_large = EvalError::Sequence {
            path: PathBuf::from("r/S.txt"),
            sequence: "S".into(),
            cause: MatchError::TooLarge { rows: 5000, cols: 4000, limit: 1 << 24 },
        };
        let input = EvalError::from(InputError::line(Path::new("gt.txt"), 3, "bad"));
        let all = EvalError::all(vec![input, too_large]);
        assert_eq!(
            all.to_string(),
            "gt.txt:3: bad\nerror: r/S.txt: sequence S: too large to evaluate: a 5000 x 4000 assignment that cannot be split into independent parts is larger than the limit of 16777216 cells"
        );
        assert_eq!(all.problems().len(), 2);
    }
}

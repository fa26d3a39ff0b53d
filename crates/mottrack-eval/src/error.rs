//! Why an evaluation failed: [`EvalError`], returned by every fallible public function of
//! [`crate`]; the command line formats it (`error: ` and one line per problem).

use mottrack_core::error::InputError;
use crate::matching::MatchError;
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
    Layout(#[from] crate::layout::LayoutError),
    /// The sequence names belong to different benchmarks.
    #[error("{0}")]
    Benchmark(String),
    /// One (tracker, sequence) pair could not be evaluated: an assignment larger than the
    /// limit ([`MatchError::TooLarge`]) or one the solver rejected. The other pairs are
    /// still evaluated, and all failures are reported together ([`EvalError::Several`]).
    #[error("{}: sequence {sequence}: {}", path.display(), Reason(cause))]
    Sequence {
        /// The tracker file.
        path: PathBuf,
        /// The sequence.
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
    pub fn all(mut errors: Vec<EvalError>) -> Self {
        if errors.len() == 1 { errors.remove(0) } else { Self::Several(errors) }
    }

    /// The individual problems (one for every variant but [`EvalError::Several`]).
    pub fn problems(&self) -> Vec<&EvalError> {
        match self {
            Self::Several(errors) => errors.iter().flat_map(|e| e.problems()).collect(),
            other => vec![other],
        }
    }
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

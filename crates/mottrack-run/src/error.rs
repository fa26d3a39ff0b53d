//! Why a run did not start, or left variants out: [`RunError`], [`Skip`] and what they hold.

use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_data::io::atomic::WriteError;
use mottrack_data::io::lock::LockError;
use mottrack_data::mot::benchmark::Split;
use mottrack_data::mot::catalog::{CatalogError, DATA_DOC_SECTION, NameError};
use std::fmt;
use std::path::PathBuf;

/// Variants not run on a sequence because they need appearance features (or camera motion)
/// and no feature (camera-motion) file was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Skip {
    pub sequence: String,
    /// The variants skipped on it.
    pub variants: Vec<String>,
    /// The files looked for, preferred first.
    pub looked_for: Vec<PathBuf>,
    /// What is missing.
    pub missing: Missing,
}

/// The input a [`Skip`] lacks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Missing {
    /// A feature `.npy`.
    Features,
    /// A camera-motion file `GMC-<VIDEO>.txt`.
    CameraMotion,
}

impl fmt::Display for Skip {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let first = self.looked_for.first().map(|p| p.shown()).unwrap_or_default();
        let others: Vec<String> = self.looked_for.iter().skip(1).map(|p| p.shown()).collect();
        write!(
            f,
            "skipped {} on {}: {} {}, and {first} does not exist",
            self.variants.join(", "),
            self.sequence,
            if self.variants.len() == 1 { "it needs" } else { "they need" },
            match self.missing {
                Missing::Features => "appearance features",
                Missing::CameraMotion => "camera motion (motion.cmc = \"file\")",
            }
        )?;
        if !others.is_empty() {
            write!(f, " (nor {})", others.join(", "))?;
        }
        match self.missing {
            Missing::Features => write!(f, "; {DATA_DOC_SECTION} says how to get it"),
            Missing::CameraMotion => write!(f, "; {CAMERA_MOTION_DOC_SECTION} says where the files come from"),
        }
    }
}

/// Where the documentation tells about the camera-motion files.
pub const CAMERA_MOTION_DOC_SECTION: &str = "docs/trackers.md, \"Camera motion\"";

/// A missing or invalid input of a run (one line of [`RunError::Inputs`], or of
/// [`crate::Plan::dropped`] with `skip_missing`).
#[derive(Debug, thiserror::Error)]
pub enum InputProblem {
    /// A problem found while choosing the sequences ([`crate::RunRequest::problems`]).
    #[error(transparent)]
    Chosen(ChoiceProblem),
    /// A detection file that is missing or invalid.
    #[error(transparent)]
    Invalid(#[from] InputError),
}

/// A problem found while choosing a run's sequences.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ChoiceProblem {
    /// A sequence or benchmark that is not where it was looked for.
    #[error(transparent)]
    Catalog(CatalogError),
    /// A sequence found, but outside the benchmark or split chosen.
    #[error(
        "sequence {name} is not in the chosen {}{} of {}",
        benchmark.as_deref().map(|b| format!("benchmark {b} ")).unwrap_or_default(),
        split.map(|s| format!("{s} split")).unwrap_or_else(|| "split".into()),
        root.shown()
    )]
    OutsideChoice { name: String, benchmark: Option<String>, split: Option<Split>, root: PathBuf },
    /// Nothing chosen and the bundled benchmark is not in the data root.
    #[error(
        "no sequences chosen and the bundled benchmark is not there ({reason}); pass --seq NAME, \
         --benchmark NAME or --mot-dir DIR (data root: {}, holding {})",
        root.shown(),
        if benchmarks.is_empty() { "no benchmark folder".to_string() } else { benchmarks.join(", ") }
    )]
    NoBundled { reason: CatalogError, root: PathBuf, benchmarks: Vec<String> },
}

/// Why no job is left to run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NoJobs {
    /// Every chosen variant needs appearance features (or camera motion) and these
    /// sequences have no feature (camera-motion) file.
    #[error(
        "every chosen variant needs appearance features or camera motion, and no such file was found for {} \
         (see the skip lines above)",
        .sequences.join(", ")
    )]
    NoFeatures {
        /// The sequences skipped.
        sequences: Vec<String>,
    },
    /// Every job's input was dropped (`skip_missing`).
    #[error("every job's input is missing or invalid (the notes above)")]
    InputsInvalid,
    /// No sequence or no variant.
    #[error("no sequence or variant chosen")]
    NoneChosen,
}

/// Why a run did not start. Nothing was written.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Two configs share a name (their results folder).
    #[error("two configs share the name {0:?}; each variant needs its own name (its results folder)")]
    SharedName(String),
    /// Missing or invalid inputs, all of them; `others`: other jobs would run without them
    /// (so `--skip-missing` is worth suggesting).
    #[error("{}", inputs_message(problems, *others))]
    Inputs {
        /// Every problem.
        problems: Vec<InputProblem>,
        /// Whether some jobs have valid inputs.
        others: bool,
    },
    /// Every job was skipped or dropped.
    #[error("nothing to run: {reason}")]
    NothingToRun {
        /// Why.
        reason: NoJobs,
        /// The skips that left nothing (for the caller to show first).
        skipped: Vec<Skip>,
        /// The inputs dropped by `skip_missing` (for the caller to show first).
        dropped: Vec<InputProblem>,
    },
    /// A sequence name that is not a plain folder name (its result file would lie outside
    /// the results folder).
    #[error("sequence {name:?}: {reason}")]
    BadSequenceName {
        name: String,
        /// Why it is refused.
        reason: NameError,
    },
    /// `--out` is inside, or holds, an input folder of the run.
    #[error(
        "--out {}: {relation} the {what} {} of this run; choose an --out outside the input folders",
        out.shown(),
        folder.shown()
    )]
    OutOverlapsInputs {
        /// The `--out` given.
        out: PathBuf,
        /// "is inside" or "holds".
        relation: &'static str,
        /// "split folder" or "sequence folder".
        what: &'static str,
        /// The input folder.
        folder: PathBuf,
    },
    /// `mottrack postprocess` with a config whose `[postprocess]` steps are both off.
    #[error(
        "config {0:?} has no [postprocess] step on (interpolate_max_gap = 0 and smoothing = \"none\"): \
         turn one on, e.g. --set postprocess.smoothing=gsi or --set postprocess.interpolate_max_gap=18"
    )]
    NoPostprocessing(String),
    /// Two input files of one sequence.
    #[error("two input files for sequence {0}; give one result file per sequence")]
    SharedSequence(String),
    /// The folder `mottrack postprocess` would write is the folder of an input file.
    #[error(
        "{} is the folder of the input {}: the results would replace their own input; choose another --out \
         or another config name",
        folder.shown(),
        input.shown()
    )]
    OutIsInput {
        /// The output folder `<out>/<config name>`.
        folder: PathBuf,
        /// The input file.
        input: PathBuf,
    },
    /// A results folder holds results of another config.
    #[error(
        "{} holds results of a different config (its config.toml differs): pass --force to replace them, or choose another --out",
        .0.shown()
    )]
    MixedResults(PathBuf),
    /// `--force` would leave result files of sequences this run does not know beside the new
    /// `config.toml`, which would then describe them wrongly.
    #[error(
        "{}: --force replaces only the results of this run's sequences, and {} {} results of other sequences \
         (another split or a renamed sequence) that the new config.toml would not describe: move them away, or \
         choose another --out",
        .dir.shown(),
        .files.iter().map(|f| f.file_name().unwrap_or_default().to_string_lossy().into_owned()).collect::<Vec<_>>().join(", "),
        if .files.len() == 1 { "holds" } else { "hold" }
    )]
    ForeignResults {
        /// The variant folder.
        dir: PathBuf,
        /// The files that look like results.
        files: Vec<PathBuf>,
    },
    /// Another run holds the results folder, or its lock could not be taken.
    #[error(transparent)]
    Locked(#[from] LockError),
    /// A file or folder could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The config copy of a variant could not be written.
    #[error("cannot write the config copy for {variant}: {reason}")]
    ConfigCopy {
        variant: String,
        /// Why.
        reason: WriteError,
    },
    /// A result file of another config could not be removed (`--force`).
    #[error("cannot remove {}: {reason}", path.shown())]
    Remove {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: std::io::Error,
    },
}

fn inputs_message(problems: &[InputProblem], others: bool) -> String {
    match (problems, others) {
        ([one], true) => format!("{one} (nothing was run; --skip-missing runs the rest)"),
        ([one], false) => one.to_string(),
        (_, others) => format!(
            "{} missing or invalid inputs, nothing was run{}:\n  {}",
            problems.len(),
            if others { " (pass --skip-missing to run the rest)" } else { "" },
            problems.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  ")
        ),
    }
}

//! The batch runner of `mottrack run`, in two steps:
//!
//! 1. [`plan`] checks every job before any work starts: it refuses an `--out` inside or
//!    around the input folders, locks the results folder ([`mottrack_data::io::lock`]; a second run
//!    on it fails at once, naming this one, before any input is read), picks each sequence's input
//!    (the Deep SORT `.npy` for variants that need appearance features; for variants that
//!    need none, its boxes and scores when it exists, else the sequence's own `det/det.txt`),
//!    skips appearance variants whose feature
//!    file is absent from the data root (one [`Skip`] per sequence), reads and validates every
//!    input (a `.npy` whole, keeping only where each frame's rows are: [`DetectionIndex`]),
//!    refuses results folders holding another config's results (unless `force`), and
//!    lists every missing or invalid input in one [`RunError::Inputs`], then, every check
//!    passed, removes the temporary files killed runs left there. No result is written; a
//!    refused run leaves no lock file or folder it created.
//! 2. [`run`] runs every (variant, sequence) job in a rayon pool; a job reads its `.npy` one
//!    frame at a time and writes each frame's rows as they are tracked, so its memory follows
//!    the people in a frame, not the length of the sequence. Result files are written
//!    atomically, each variant's `config.toml` after its first one; reports come in a fixed
//!    order, so output never depends on the thread count.
//!
//! [`postprocess`] applies a config's `[postprocess]` stage to result files already written,
//! into a results folder under the same rules.
//!
//! The modules follow those steps: `request` (what to run), `plan` (the checks; `error` says
//! why a run is refused, `detections` holds the checked inputs), `jobs` (running them),
//! `results` (the results folder and its files) and `report` (one [`JobReport`] per job).
//!
//! [`DetectionIndex`]: mottrack_data::io::detections::DetectionIndex

mod detections;
mod error;
mod gates;
mod jobs;
mod plan;
mod postprocess;
mod report;
mod request;
mod results;

pub use detections::Detections;
pub use error::{CAMERA_MOTION_DOC_SECTION, ChoiceProblem, InputProblem, Missing, NoJobs, RunError, Skip};
pub use jobs::run;
pub use plan::{Plan, Warning, plan};
pub use postprocess::{PostprocessReport, PostprocessRequest, Postprocessed, postprocess};
pub use report::{JobError, JobReport};
pub use request::{CameraMotionFiles, FeatureSource, Input, RunRequest};

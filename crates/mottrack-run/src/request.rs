//! What a run is asked to do: the sequences, the configs, where the feature files are and
//! where the results go.

use crate::ChoiceProblem;
use mottrack_core::progress::ProgressHook;
use mottrack_data::mot::catalog::{DataRoot, Sequence};
use mottrack_track::config::VariantConfig;
use std::path::PathBuf;

/// Where the Deep SORT feature files are.
#[derive(Debug, Clone)]
pub enum FeatureSource {
    /// `--detections DIR`: `<DIR>/<SEQ>.npy`; a missing file is a missing input of the
    /// variants that need features (the others then read det/det.txt).
    Folder(PathBuf),
    /// The data root's detection folders ([`DataRoot::feature_candidates`]); a missing file
    /// skips the variants that need features.
    DataRoot(DataRoot),
}

impl FeatureSource {
    /// The feature file of `sequence` (for a data root, the first candidate that exists; for a
    /// folder, `<DIR>/<SEQ>.npy` whether or not it exists) and the files looked for.
    pub fn feature_file(&self, sequence: &Sequence) -> (Option<PathBuf>, Vec<PathBuf>) {
        match self {
            FeatureSource::Folder(dir) => {
                let path = dir.join(format!("{}.npy", sequence.name));
                (Some(path.clone()), vec![path])
            }
            FeatureSource::DataRoot(root) => {
                let candidates = root.feature_candidates(sequence);
                (candidates.iter().find(|p| p.is_file()).cloned(), candidates)
            }
        }
    }
}

/// Where the camera-motion files `GMC-<VIDEO>.txt` are (for configs with
/// `motion.cmc = "file"`); a missing file skips those configs on the sequence.
#[derive(Debug, Clone)]
pub enum CameraMotionFiles {
    /// `--cmc DIR`: `<DIR>/GMC-<VIDEO>.txt`.
    Folder(PathBuf),
    /// The data root's `cmc/` folder ([`DataRoot::cmc_candidates`]).
    DataRoot(DataRoot),
}

impl CameraMotionFiles {
    /// The camera-motion file of `sequence` (the first candidate that exists, a file or not) and the files
    /// looked for.
    pub fn file(&self, sequence: &Sequence) -> (Option<PathBuf>, Vec<PathBuf>) {
        let candidates = match self {
            CameraMotionFiles::Folder(dir) => vec![dir.join(mottrack_data::mot::cmc::file_name(&sequence.name))],
            CameraMotionFiles::DataRoot(root) => root.cmc_candidates(sequence),
        };
        // Whatever is there (a folder too): reading it says what it is, not "does not exist".
        (candidates.iter().find(|p| p.exists()).cloned(), candidates)
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// The sequences, in report order.
    pub sequences: Vec<Sequence>,
    /// The variants, in report order.
    pub configs: Vec<VariantConfig>,
    /// Where the feature files are.
    pub features: FeatureSource,
    /// Where the camera-motion files are.
    pub camera_motion: CameraMotionFiles,
    /// Results go to `<out_dir>/<variant>/<SEQ>.txt`.
    pub out_dir: PathBuf,
    /// Feature dimension D of the `.npy` files.
    pub feature_dim: usize,
    /// Run what can run instead of refusing when inputs are missing or invalid.
    pub skip_missing: bool,
    /// Replace results folders that hold results of another config.
    pub force: bool,
    /// Where progress is reported (frames tracked).
    pub progress: ProgressHook,
    /// Problems found while choosing the sequences (unknown names, missing `seqinfo.ini`),
    /// listed with the missing inputs.
    pub problems: Vec<ChoiceProblem>,
}

/// The input of a job.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Input {
    /// A Deep SORT `.npy` with appearance features.
    Features(PathBuf),
    /// A sequence's `det/det.txt`, no features.
    DetTxt(PathBuf),
}

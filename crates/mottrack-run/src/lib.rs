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

use mottrack_data::io::atomic::{AtomicFile, WriteError, remove_stale_temporaries, write_atomic};
use mottrack_data::io::detections::{
    DetectionFile, DetectionIndex, DetectionRow, DetectionStream, Features, FrameSource, Layout,
};
use mottrack_data::io::lock::{FolderLock, LockError, lock_folder};
use mottrack_data::mot::catalog::{DataRoot, README_DATA_SECTION, Sequence};
use mottrack_data::mot::det_txt;
use mottrack_track::output::{format_output, result_text};
use mottrack_track::preprocess::passes;
use mottrack_track::sequence::{TrackError, track_frames, track_sequence};
use mottrack_track::stages::TrackerStats;
use mottrack_track::variant::VariantConfig;
use mottrack_core::progress::ProgressHook;
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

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

    /// Whether `sequence`'s feature file exists.
    pub fn has_features(&self, sequence: &Sequence) -> bool {
        self.feature_file(sequence).0.is_some_and(|p| p.is_file())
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
    pub problems: Vec<String>,
}

/// The input of a job.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Input {
    /// A Deep SORT `.npy` with appearance features.
    Features(PathBuf),
    /// A sequence's `det/det.txt`, no features.
    DetTxt(PathBuf),
}

impl Input {
    /// The file.
    pub fn path(&self) -> &Path {
        match self {
            Self::Features(path) | Self::DetTxt(path) => path,
        }
    }
}

/// Variants not run on a sequence because they need appearance features and no feature file
/// was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Skip {
    /// The sequence.
    pub sequence: String,
    /// The variants skipped on it.
    pub variants: Vec<String>,
    /// The feature files looked for, preferred first.
    pub looked_for: Vec<PathBuf>,
}

impl fmt::Display for Skip {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let first = self.looked_for.first().map(|p| p.display().to_string()).unwrap_or_default();
        let others: Vec<String> = self.looked_for.iter().skip(1).map(|p| p.display().to_string()).collect();
        write!(
            f,
            "skipped {} on {}: {} appearance features, and {first} does not exist",
            self.variants.join(", "),
            self.sequence,
            if self.variants.len() == 1 { "it needs" } else { "they need" }
        )?;
        if !others.is_empty() {
            write!(f, " (nor {})", others.join(", "))?;
        }
        write!(f, "; {README_DATA_SECTION} says how to get it")
    }
}

/// A warning found while planning (the run goes on).
#[derive(Debug, Clone, PartialEq)]
pub struct Warning(pub String);

/// Why a run did not start. Nothing was written.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Two configs share a name (their results folder).
    #[error("two configs share the name {0:?}; each variant needs its own name (its results folder)")]
    SharedName(String),
    /// Missing or invalid inputs, all of them.
    #[error("{}", inputs_message(.0))]
    Inputs(Vec<String>),
    /// Every job was skipped or dropped.
    #[error("nothing to run: {reason}")]
    NothingToRun {
        /// Why.
        reason: String,
        /// The skips that left nothing (for the caller to show first).
        skipped: Vec<Skip>,
    },
    /// A sequence name that is not a plain folder name (its result file would lie outside
    /// the results folder).
    #[error("sequence {name:?}: {reason}")]
    BadSequenceName {
        /// The name.
        name: String,
        /// Why it is refused.
        reason: String,
    },
    /// `--out` is inside, or holds, an input folder of the run.
    #[error(
        "--out {}: {relation} the {what} {} of this run; choose an --out outside the input folders",
        out.display(),
        folder.display()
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
    /// A results folder holds results of another config.
    #[error(
        "{} holds results of a different config (its config.toml differs): pass --force to replace them, or choose another --out",
        .0.display()
    )]
    MixedResults(PathBuf),
    /// `--force` would leave result files of sequences this run does not know beside the new
    /// `config.toml`, which would then describe them wrongly.
    #[error(
        "{}: --force replaces only the results of this run's sequences, and {} {} results of other sequences \
         (another split or a renamed sequence) that the new config.toml would not describe: move them away, or \
         choose another --out",
        .dir.display(),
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
        /// The variant.
        variant: String,
        /// Why.
        reason: WriteError,
    },
    /// A result file of another config could not be removed (`--force`).
    #[error("cannot remove {}: {reason}", path.display())]
    Remove {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: std::io::Error,
    },
    /// The worker threads could not be started.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// How many were asked for.
        threads: usize,
        /// Why they could not.
        message: String,
    },
}

fn inputs_message(problems: &[String]) -> String {
    match problems {
        [one] => format!("{one} (nothing was run; --skip-missing runs the rest)"),
        _ => format!(
            "{} missing or invalid inputs, nothing was run (pass --skip-missing to run the rest):\n  {}",
            problems.len(),
            problems.join("\n  ")
        ),
    }
}

/// A variant's results folder when the run was planned.
#[derive(Debug, Clone, Copy)]
pub struct Folder {
    /// The folder existed (a run that writes nothing into a folder it created removes it).
    pub existed: bool,
    /// It held the `config.toml` of a run, so its `<SEQ>.txt` files are this tool's: a
    /// failed job removes its stale one.
    pub written_by_a_run: bool,
}

/// A job's detections, checked by [`plan`].
#[derive(Debug)]
pub enum Detections {
    /// A Deep SORT `.npy`: checked whole, then read frame by frame by each job, so a job holds
    /// one frame's detections at a time.
    Npy(DetectionIndex),
    /// A sequence's `det/det.txt` (text, no features), held in memory.
    Text(DetectionFile),
}

impl Detections {
    /// Number of detections.
    pub fn len(&self) -> usize {
        match self {
            Self::Npy(index) => index.len(),
            Self::Text(file) => file.len(),
        }
    }

    /// True without detections.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The frames of the sequence.
    pub fn length(&self) -> u32 {
        match self {
            Self::Npy(index) => index.length,
            Self::Text(file) => file.frames.len() as u32,
        }
    }

    /// The column layout.
    pub fn layout(&self) -> Layout {
        match self {
            Self::Npy(index) => index.layout,
            Self::Text(file) => file.layout,
        }
    }

    /// The highest detection confidence (`None` without detections).
    pub fn max_confidence(&self) -> Option<f64> {
        match self {
            Self::Npy(index) => index.max_confidence,
            Self::Text(file) => file.max_confidence(),
        }
    }
}

/// A checked run: jobs, their loaded inputs, and what was skipped.
#[derive(Debug)]
pub struct Plan {
    /// The request.
    pub request: RunRequest,
    /// (config index, sequence index, loaded input index) per job, in report order.
    pub jobs: Vec<(usize, usize, usize)>,
    /// The checked inputs.
    pub inputs: Vec<(Input, Arc<Detections>)>,
    /// Variants skipped for lack of features, one entry per sequence.
    pub skipped: Vec<Skip>,
    /// Inputs dropped by `skip_missing`, one line each.
    pub dropped: Vec<String>,
    /// Warnings (a config that keeps no detection).
    pub warnings: Vec<Warning>,
    /// Temporary files of killed runs removed from the results folders, with the PID of
    /// the process that left each.
    pub removed_temporaries: Vec<(PathBuf, u32)>,
    /// The lock on the results folder, held from the check of its folders to the end of
    /// [`run`] (dropping the plan releases it).
    pub lock: FolderLock,
    /// Each config's results folder as the plan found it.
    pub folders: Vec<Folder>,
}

impl Plan {
    /// The sequences that have at least one job, in order.
    pub fn sequences_run(&self) -> Vec<&Sequence> {
        let used: BTreeSet<usize> = self.jobs.iter().map(|&(_, s, _)| s).collect();
        used.into_iter().map(|s| &self.request.sequences[s]).collect()
    }

    /// The configs that have at least one job, in order.
    pub fn configs_run(&self) -> Vec<&VariantConfig> {
        let used: BTreeSet<usize> = self.jobs.iter().map(|&(c, _, _)| c).collect();
        used.into_iter().map(|c| &self.request.configs[c]).collect()
    }
}

/// Checks every job of `request` (see the module documentation); nothing is written except
/// the results folder's lock file (taken before the inputs are read, held by the plan;
/// removed with the folders it created when the plan is refused), and, once every check has
/// passed, the clearing of results folders of other configs (with `force`: their
/// `<SEQ>.txt` files and config.toml only) and the removal of temporary files that killed
/// runs left in the variant folders.
pub fn plan(request: RunRequest) -> Result<Plan, RunError> {
    let mut names = BTreeSet::new();
    for loaded in &request.configs {
        if !names.insert(loaded.name()) {
            return Err(RunError::SharedName(loaded.name().to_string()));
        }
    }
    let mut problems: Vec<String> = request.problems.clone();
    // Every result path must stay inside the results folder.
    for sequence in &request.sequences {
        if let Err(reason) = mottrack_data::mot::catalog::sequence_name(&sequence.name) {
            return Err(RunError::BadSequenceName { name: sequence.name.clone(), reason });
        }
    }
    refuse_overlap(&request)?;
    // The results folder is this run's alone from here on (another run on it fails at once,
    // naming this one, before reading anything), so its config.toml always describes every
    // file beside it. A refusal below removes the lock file and folders the lock created.
    let mut lock = UnusedOnError(Some(lock_folder(&request.out_dir, "mottrack run")?));
    let mut skipped = Vec::new();
    // (config, sequence, input) before loading.
    let mut wanted: Vec<(usize, usize, Input)> = Vec::new();
    for (s, sequence) in request.sequences.iter().enumerate() {
        let (feature_file, looked_for) = request.features.feature_file(sequence);
        let mut skipped_here = Vec::new();
        for (c, loaded) in request.configs.iter().enumerate() {
            if loaded.needs_features() {
                match &feature_file {
                    Some(path) => wanted.push((c, s, Input::Features(path.clone()))),
                    None => skipped_here.push(loaded.name().to_string()),
                }
            } else {
                // Boxes and scores from the `.npy` when there is one, else the sequence's own
                // det/det.txt.
                let input = match &feature_file {
                    Some(path) if path.is_file() => Input::Features(path.clone()),
                    _ => Input::DetTxt(det_txt::path(&sequence.dir)),
                };
                wanted.push((c, s, input));
            }
        }
        if !skipped_here.is_empty() {
            skipped.push(Skip { sequence: sequence.name.clone(), variants: skipped_here, looked_for });
        }
    }

    // Every distinct input is read once, in parallel.
    let mut distinct: Vec<(Input, usize)> = Vec::new();
    for (_, s, input) in &wanted {
        if !distinct.iter().any(|(i, _)| i == input) {
            distinct.push((input.clone(), *s));
        }
    }
    // What each `.npy` must validate: the features of the configs using it (float64 ones if
    // one needs them, float32 ones if one needs features, else boxes and scores only).
    // Which configs keep at least one detection of each input (their `detections.*` filters;
    // NMS keeps the best of any frame that has one), seen while the input is checked.
    let loaded: Vec<Result<(Detections, BTreeSet<usize>), String>> = distinct
        .par_iter()
        .map(|(input, s)| {
            let length = request.sequences[*s].info.length;
            let using: BTreeSet<usize> = wanted.iter().filter(|(_, _, i)| i == input).map(|&(c, _, _)| c).collect();
            let mut keeping = BTreeSet::new();
            let mut visit = |row: &DetectionRow| {
                for &c in &using {
                    if !keeping.contains(&c) && passes(row, &request.configs[c].config.detections) {
                        keeping.insert(c);
                    }
                }
            };
            let checked = match input {
                Input::Features(path) => {
                    let features = using.iter().map(|&c| request.configs[c].features()).max().unwrap_or(Features::None);
                    DetectionIndex::check(path, length, request.feature_dim, features, &mut visit).map(Detections::Npy)
                }
                Input::DetTxt(path) => det_txt::read(path, length).map(|file| {
                    file.frames.iter().flatten().for_each(&mut visit);
                    Detections::Text(file)
                }),
            };
            checked.map(|detections| (detections, keeping)).map_err(|e| e.to_string())
        })
        .collect();
    let mut inputs = Vec::new();
    let mut keeping = Vec::new();
    let mut index_of: BTreeMap<Input, usize> = BTreeMap::new();
    for ((input, _), result) in distinct.into_iter().zip(loaded) {
        match result {
            Ok((file, kept)) => {
                index_of.insert(input.clone(), inputs.len());
                inputs.push((input, Arc::new(file)));
                keeping.push(kept);
            }
            Err(message) => problems.push(message),
        }
    }
    let mut jobs: Vec<(usize, usize, usize)> =
        wanted.iter().filter_map(|(c, s, input)| index_of.get(input).map(|&i| (*c, *s, i))).collect();
    jobs.sort();

    let mut dropped = Vec::new();
    if !problems.is_empty() {
        if !request.skip_missing {
            return Err(RunError::Inputs(problems));
        }
        dropped = problems;
    }
    if jobs.is_empty() {
        let reason = if !skipped.is_empty() && dropped.is_empty() {
            let sequences: Vec<&str> = skipped.iter().map(|s| s.sequence.as_str()).collect();
            format!(
                "every chosen variant needs appearance features, and no feature file was found for {} \
                 (see the skip line above)",
                sequences.join(", ")
            )
        } else if !dropped.is_empty() {
            "every job's input is missing or invalid (see the notes above)".to_string()
        } else {
            "no sequence or variant chosen".to_string()
        };
        return Err(RunError::NothingToRun { reason, skipped });
    }

    let warnings = keeps_nothing(&request, &jobs, &inputs, &keeping);

    let names = result_names(&request);
    let configs_run: BTreeSet<usize> = jobs.iter().map(|&(c, _, _)| c).collect();
    let mut to_clear = Vec::new();
    for &c in &configs_run {
        let loaded = &request.configs[c];
        let dir = request.out_dir.join(loaded.name());
        if holds_other_results(&dir, loaded.text(), &names) {
            if !request.force {
                return Err(RunError::MixedResults(dir));
            }
            to_clear.push(dir);
        }
    }
    for dir in &to_clear {
        let foreign = foreign_results(dir, &names);
        if !foreign.is_empty() {
            return Err(RunError::ForeignResults { dir: dir.clone(), files: foreign });
        }
    }
    for dir in to_clear {
        clear_results(&dir, &names)?;
    }
    // Every check has passed: the temporary files killed runs left (of this tool's names
    // only) go just before the jobs run.
    let mut targets: Vec<&str> = names.iter().map(String::as_str).collect();
    targets.push(CONFIG_FILE);
    let mut removed_temporaries = Vec::new();
    for &c in &configs_run {
        removed_temporaries
            .extend(remove_stale_temporaries(&request.out_dir.join(request.configs[c].name()), &targets));
    }
    // Fixed before any job runs (jobs write config.toml copies as they go): which variant
    // folders exist, and which hold a run's config.toml (their stale results are this tool's).
    let folders = request
        .configs
        .iter()
        .map(|loaded| {
            let dir = request.out_dir.join(loaded.name());
            let config = std::fs::symlink_metadata(dir.join(CONFIG_FILE)).is_ok_and(|m| m.file_type().is_file());
            Folder { existed: std::fs::symlink_metadata(&dir).is_ok(), written_by_a_run: config }
        })
        .collect();
    let lock = lock.0.take().expect("the lock is held until here");
    Ok(Plan { request, jobs, inputs, skipped, dropped, warnings, removed_temporaries, lock, folders })
}

/// The name of each variant's config copy beside its result files.
const CONFIG_FILE: &str = "config.toml";

/// The lock of a plan being checked: a refusal removes the lock file and the folders it
/// created ([`FolderLock::remove_if_unused`]) before releasing it.
struct UnusedOnError(Option<FolderLock>);

impl Drop for UnusedOnError {
    fn drop(&mut self) {
        if let Some(lock) = self.0.take() {
            lock.remove_if_unused();
        }
    }
}

/// The canonical form of `path`: its longest existing ancestor canonicalized, the rest
/// appended (an `--out` that does not exist yet).
fn canonical_or_planned(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map(|cwd| cwd.join(path)).unwrap_or_else(|_| path.to_path_buf())
    };
    let mut rest: Vec<std::ffi::OsString> = Vec::new();
    let mut current = absolute.as_path();
    loop {
        if let Ok(mut canonical) = current.canonicalize() {
            for part in rest.iter().rev() {
                canonical.push(part);
            }
            return canonical;
        }
        match (current.parent(), current.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                current = parent;
            }
            _ => return absolute,
        }
    }
}

/// Refuses an `--out` inside, or holding, the split folder or a sequence folder of the run:
/// its result files would lie among the inputs (and `--force` would clear inputs).
fn refuse_overlap(request: &RunRequest) -> Result<(), RunError> {
    let out = canonical_or_planned(&request.out_dir);
    let mut folders: Vec<(&'static str, &Path)> = Vec::new();
    for sequence in &request.sequences {
        if let Some(split) = sequence.dir.parent().filter(|p| !p.as_os_str().is_empty()) {
            folders.push(("split folder", split));
        }
        folders.push(("sequence folder", &sequence.dir));
    }
    for (what, folder) in folders {
        let Ok(canonical) = folder.canonicalize() else { continue };
        let relation = if out.starts_with(&canonical) {
            "is inside"
        } else if canonical.starts_with(&out) {
            "holds"
        } else {
            continue;
        };
        return Err(RunError::OutOverlapsInputs {
            out: request.out_dir.clone(),
            relation,
            what,
            folder: folder.to_path_buf(),
        });
    }
    Ok(())
}

/// The names `<SEQ>.txt` a run may write: the run's sequences and every sequence folder of
/// their split folders. `--force` clears only these (and config.toml).
fn result_names(request: &RunRequest) -> BTreeSet<String> {
    let mut names: BTreeSet<String> = request.sequences.iter().map(|s| format!("{}.txt", s.name)).collect();
    let splits: BTreeSet<&Path> = request.sequences.iter().filter_map(|s| s.dir.parent()).collect();
    for split in splits {
        for (name, _) in mottrack_data::mot::catalog::subfolders(split) {
            if mottrack_data::mot::catalog::sequence_name(&name).is_ok_and(|valid| valid == name) {
                names.insert(format!("{name}.txt"));
            }
        }
    }
    names
}

/// The rule by which a config keeps a detection, in the words of its config keys.
enum Keeps<'a> {
    /// An engine config: `[detections]` (height, confidence, NMS).
    Engine(&'a mottrack_track::config::DetectionConfig),
}

impl Keeps<'_> {
    fn of(variant: &VariantConfig) -> Keeps<'_> {
        Keeps::Engine(&variant.config.detections)
    }

    fn describe(&self) -> String {
        match self {
            Keeps::Engine(c) => {
                let mut rule = format!(
                    "detections.min_confidence = {}, detections.min_height = {}",
                    c.min_confidence, c.min_height
                );
                if let Some(above) = c.score_above.0 {
                    rule.push_str(&format!(", detections.score_above = {above}"));
                }
                rule
            }
        }
    }
}

/// One warning per config that keeps no detection of any sequence it runs on (read from the
/// config's own `detections.*` rule).
fn keeps_nothing(
    request: &RunRequest,
    jobs: &[(usize, usize, usize)],
    inputs: &[(Input, Arc<Detections>)],
    keeping: &[BTreeSet<usize>],
) -> Vec<Warning> {
    let mut warnings = Vec::new();
    for (c, variant) in request.configs.iter().enumerate() {
        let mine: Vec<&(usize, usize, usize)> = jobs.iter().filter(|j| j.0 == c).collect();
        if mine.is_empty() {
            continue;
        }
        let keeps = Keeps::of(variant);
        if !mine.iter().any(|&&(_, _, i)| keeping[i].contains(&c)) {
            let highest = mine.iter().filter_map(|&&(_, _, i)| inputs[i].1.max_confidence()).reduce(f64::max);
            warnings.push(Warning(format!(
                "{} keeps no detection ({}; the highest confidence in its inputs is {}): its result files will be empty",
                variant.name(),
                keeps.describe(),
                highest.map_or_else(|| "none".to_string(), |v| format!("{v}"))
            )));
        }
    }
    warnings
}

/// The outcome of one (variant, sequence) job.
#[derive(Debug, Clone)]
pub struct JobReport {
    /// Variant name.
    pub variant: String,
    /// Sequence name.
    pub sequence: String,
    /// Frames tracked.
    pub frames: u32,
    /// Detections in the file.
    pub detections: usize,
    /// Rows written.
    pub rows: usize,
    /// Distinct ids written.
    pub ids_written: usize,
    /// Ids created by the tracker (including tentative tracks that died).
    pub ids_created: u64,
    /// Memory re-identifications (0 without memory).
    pub reidentifications: u64,
    /// Of those, tracks restored after Deep SORT deleted them.
    pub restored: u64,
    /// Seconds spent tracking and writing the result (the inputs were checked before).
    pub seconds: f64,
    /// The result file, or the error that stopped this job.
    pub outcome: Result<PathBuf, String>,
}

/// Runs the jobs of `plan` on the current rayon pool; returns one report per job in plan
/// order (variants, then sequences). Each variant's `config.toml` is written right after
/// its first result file is in place, and only if one is.
///
/// Each result file is written to its temporary file by its job, then flushed to disk and
/// renamed by a short-lived I/O thread while the jobs go on: flushes that overlap share the
/// file system's journal commits, which would otherwise cost each job a disk wait.
pub fn run(plan: &Plan) -> Result<Vec<JobReport>, RunError> {
    // Each variant's config.toml copy, written by the I/O thread of its first committed
    // result file (so a variant none of whose results was written gets none).
    let copies: Vec<std::sync::OnceLock<Result<(), WriteError>>> =
        plan.request.configs.iter().map(|_| std::sync::OnceLock::new()).collect();
    let reports = std::thread::scope(|io| run_jobs(plan, &copies, io));
    for (loaded, copy) in plan.request.configs.iter().zip(copies) {
        if let Some(Err(reason)) = copy.into_inner() {
            return Err(RunError::ConfigCopy { variant: loaded.name().to_string(), reason });
        }
    }
    Ok(reports)
}

fn run_jobs<'scope>(
    plan: &'scope Plan,
    copies: &'scope [std::sync::OnceLock<Result<(), WriteError>>],
    io: &'scope std::thread::Scope<'scope, '_>,
) -> Vec<JobReport> {
    let request = &plan.request;
    let total_frames: u64 = plan.jobs.iter().map(|&(_, s, _)| u64::from(request.sequences[s].info.length)).sum();
    let bar = &request.progress;
    bar.start(total_frames, "frames");
    // Longest jobs (most detections) first, each worker taking the next job when it is
    // free, so that one long job does not end the run alone; reports keep plan order.
    let mut order: Vec<usize> = (0..plan.jobs.len()).collect();
    order.sort_by_key(|&j| std::cmp::Reverse(plan.inputs[plan.jobs[j].2].1.len()));
    let jobs: Vec<(JobReport, Option<Commit<'scope>>)> = in_order_of(&order, &plan.jobs, |&(c, s, i)| {
        let variant = &request.configs[c];
        let name = variant.name();
        let sequence = &request.sequences[s];
        let file = &plan.inputs[i].1;
        bar.message(|| format!("{} / {}", name, sequence.name));
        let mut report = JobReport {
            variant: name.to_string(),
            sequence: sequence.name.clone(),
            frames: sequence.info.length,
            detections: file.len(),
            rows: 0,
            ids_written: 0,
            ids_created: 0,
            reidentifications: 0,
            restored: 0,
            seconds: 0.0,
            outcome: Err(String::new()),
        };
        let start = Instant::now();
        let mut last = 0;
        let on_frame = |frame: u32| {
            if frame - last >= 64 || frame == sequence.info.length {
                bar.advance(u64::from(frame - last));
                last = frame;
            }
        };
        let path = result_path(&request.out_dir, name, &sequence.name);
        let tracked = match &**file {
            Detections::Npy(index) => {
                index.open().map_err(|e| JobFailure::Track(e.into())).and_then(|source| {
                    let stream = DetectionStream::new(index, &source, variant.features());
                    track_into(stream, variant, &path, on_frame)
                })
            }
            Detections::Text(file) => track_into(file, variant, &path, on_frame),
        };
        report.seconds = start.elapsed().as_secs_f64();
        let mut commit = None;
        match tracked {
            Ok(written) => {
                report.ids_created = written.stats.ids_created;
                report.reidentifications = written.stats.reidentifications;
                report.restored = written.stats.restored;
                report.rows = written.rows;
                report.ids_written = written.ids;
                report.outcome = Ok(path);
                let (file, copy) = (written.file, &copies[c]);
                let finish = move || {
                    file.commit()?;
                    // The variant's config.toml, once its first result file is in place.
                    let config = request.out_dir.join(name).join(CONFIG_FILE);
                    copy.get_or_init(|| write_atomic(&config, variant.text().as_bytes()));
                    Ok(())
                };
                commit = Some(Commit::start(io, finish));
            }
            Err(failure) => {
                report.outcome = Err(match failure {
                    JobFailure::Track(error) => format!("{error:#}"),
                    JobFailure::Write(error) => format!("{error:#}"),
                });
            }
        }
        (report, commit)
    });
    let reports: Vec<JobReport> = jobs
        .into_iter()
        .zip(&plan.jobs)
        .map(|((mut report, commit), &(c, _, _))| {
            if let Some(Err(error)) = commit.map(Commit::join) {
                report.outcome = Err(format!("{error:#}"));
            }
            if report.outcome.is_err() && plan.folders[c].written_by_a_run {
                // A stale file from an earlier run must not pass for this run's result.
                remove_stale_result(&result_path(&request.out_dir, &report.variant, &report.sequence));
            }
            report
        })
        .collect();
    bar.finish();
    // A variant folder this run created and wrote nothing into (every job of it failed)
    // is removed; then, with nothing written at all, the lock file and folders it created.
    for (loaded, folder) in request.configs.iter().zip(&plan.folders) {
        if !folder.existed && !reports.iter().any(|r| r.variant == loaded.name() && r.outcome.is_ok()) {
            let _ = std::fs::remove_dir(request.out_dir.join(loaded.name()));
        }
    }
    if !reports.iter().any(|r| r.outcome.is_ok()) {
        plan.lock.remove_if_unused();
    }
    reports
}

/// What one job wrote: its result, written to the temporary file of `file`, to be committed.
struct Written {
    stats: TrackerStats,
    rows: usize,
    ids: usize,
    file: AtomicFile,
}

/// A result file being flushed and renamed: on an I/O thread, or done already where no
/// thread could be started.
enum Commit<'scope> {
    Thread(std::thread::ScopedJoinHandle<'scope, Result<(), WriteError>>),
    Done(Result<(), WriteError>),
}

impl<'scope> Commit<'scope> {
    /// Runs `finish` on a new I/O thread of `io`, or here when the system refuses a thread.
    fn start(
        io: &'scope std::thread::Scope<'scope, '_>,
        finish: impl FnOnce() -> Result<(), WriteError> + Send + 'scope,
    ) -> Self {
        // A failed spawn drops the closure it was given, so the closure is shared: the thread
        // takes it, or, when no thread could be created, this caller does.
        let finish = std::sync::Mutex::new(Some(finish));
        let finish = std::sync::Arc::new(finish);
        let shared = std::sync::Arc::clone(&finish);
        let spawned = std::thread::Builder::new().spawn_scoped(io, move || {
            let take = shared.lock().unwrap_or_else(|e| e.into_inner()).take();
            take.map_or(Ok(()), |finish| finish())
        });
        match spawned {
            Ok(handle) => Commit::Thread(handle),
            Err(_) => {
                let take = finish.lock().unwrap_or_else(|e| e.into_inner()).take();
                Commit::Done(take.map_or(Ok(()), |finish| finish()))
            }
        }
    }

    /// The outcome (an I/O thread that panicked re-raises its panic here).
    fn join(self) -> Result<(), WriteError> {
        match self {
            Commit::Thread(handle) => handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            Commit::Done(result) => result,
        }
    }
}

/// Why a job wrote nothing.
enum JobFailure {
    Track(TrackError),
    Write(WriteError),
}

/// Tracks `source` with `variant` and writes the result file `path` into its temporary file
/// (the caller commits it). Without
/// post-processing each frame's rows go to the file as soon as they are tracked, so a job's
/// memory does not grow with the sequence; interpolation needs every row first.
fn track_into(
    source: impl FrameSource,
    variant: &VariantConfig,
    path: &Path,
    on_frame: impl FnMut(u32),
) -> Result<Written, JobFailure> {
    let config = &variant.config;
    if config.postprocess.interpolate_max_gap > 0 {
        let output = track_sequence(source, config, on_frame).map_err(JobFailure::Track)?;
        let ids = output.rows.iter().map(|r| r.id).collect::<BTreeSet<_>>().len();
        let (text, rows) = result_text(&output.rows, config);
        let mut file = AtomicFile::create(path).map_err(JobFailure::Write)?;
        file.write_all(text.as_bytes()).map_err(JobFailure::Write)?;
        return Ok(Written { stats: output.stats, rows, ids, file });
    }
    let mut out = AtomicFile::create(path).map_err(JobFailure::Write)?;
    let mut failed: Option<WriteError> = None;
    let (mut rows, mut ids) = (0, BTreeSet::new());
    let stats = track_frames(source, config, on_frame, |frame| {
        rows += frame.len();
        ids.extend(frame.iter().map(|r| r.id));
        if !frame.is_empty() {
            failed = out.write_all(format_output(frame, config.output.format).as_bytes()).err();
        }
        // A failed write (a full disk) ends the job: the rest would not be written either.
        failed.is_none()
    })
    .map_err(JobFailure::Track)?;
    if let Some(error) = failed {
        return Err(JobFailure::Write(error));
    }
    Ok(Written { stats, rows, ids: ids.len(), file: out })
}

/// `work(item)` for every item on the current rayon pool, started in `order` (a permutation
/// of the indices) by whichever worker is free; the results come back in item order.
fn in_order_of<T: Sync, R: Send>(order: &[usize], items: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads().min(items.len()) {
            scope.spawn(|_| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = order.get(k) else { break };
                    let result = work(&items[index]);
                    *results[index].lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
                }
            });
        }
    });
    results.into_iter().filter_map(|slot| slot.into_inner().unwrap_or_else(|e| e.into_inner())).collect()
}

/// Whether `dir` holds result files (of `names`, or other files that look like results:
/// [`foreign_results`]) and a `config.toml` that differs from `text`.
fn holds_other_results(dir: &Path, text: &str, names: &BTreeSet<String>) -> bool {
    let Ok(existing) = std::fs::read_to_string(dir.join(CONFIG_FILE)) else { return false };
    existing != text && (result_files(dir, names).next().is_some() || !foreign_results(dir, names).is_empty())
}

/// The regular, visible `*.txt` files of `dir` other than those of `names` whose first line
/// reads as a MOTChallenge row (at least six comma-separated numbers): results of sequences
/// this run does not know (another split, a renamed sequence), which a new `config.toml`
/// would wrongly describe. A user's `notes.txt` is not one.
fn foreign_results(dir: &Path, names: &BTreeSet<String>) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut found: Vec<PathBuf> = entries
        .flatten()
        .filter(|entry| {
            let name = entry.file_name().to_string_lossy().into_owned();
            name.ends_with(".txt")
                && !name.starts_with('.')
                && !names.contains(&name)
                && entry.file_type().is_ok_and(|t| t.is_file())
                && looks_like_results(&entry.path())
        })
        .map(|entry| entry.path())
        .collect();
    found.sort();
    found
}

/// Whether the first line of `path` (read from its first 4 KiB) is at least six
/// comma-separated numbers.
fn looks_like_results(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0_u8; 4096];
    let Ok(mut file) = std::fs::File::open(path) else { return false };
    let Ok(n) = file.read(&mut head) else { return false };
    let text = String::from_utf8_lossy(&head[..n]);
    let first = text.lines().next().unwrap_or("");
    let fields: Vec<&str> = first.split(',').map(str::trim).collect();
    fields.len() >= 6 && fields.iter().all(|f| f.parse::<f64>().is_ok())
}

/// The files of `names` in `dir` that are regular files (links are not followed).
fn result_files<'a>(dir: &'a Path, names: &'a BTreeSet<String>) -> impl Iterator<Item = PathBuf> + 'a {
    names
        .iter()
        .map(|name| dir.join(name))
        .filter(|path| std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()))
}

/// Removes the result files (of `names`, regular files only) and the `config.toml` of a
/// results folder (`--force`); every other file stays.
fn clear_results(dir: &Path, names: &BTreeSet<String>) -> Result<(), RunError> {
    let config = std::iter::once(dir.join(CONFIG_FILE))
        .filter(|path| std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()));
    let paths: Vec<PathBuf> = result_files(dir, names).chain(config).collect();
    for path in paths {
        std::fs::remove_file(&path).map_err(|reason| RunError::Remove { path: path.clone(), reason })?;
    }
    Ok(())
}

/// Removes `path`, a result file inside the results folder (the sequence and variant names
/// are plain folder names) of a variant folder that held a run's `config.toml` when the run
/// was planned ([`Folder::written_by_a_run`]): a regular file only (a link is never
/// followed, a folder or special file of that name is left alone).
fn remove_stale_result(path: &Path) {
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()) {
        let _ = std::fs::remove_file(path);
    }
}

/// A rayon pool with `threads` workers (0 = one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RunError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Threads { threads, message: e.to_string() })
}

/// `<out>/<variant>/<SEQ>.txt`.
pub fn result_path(out_dir: &Path, variant: &str, sequence: &str) -> PathBuf {
    out_dir.join(variant).join(format!("{sequence}.txt"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stale_result_is_removed_only_as_a_regular_file() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path().join("out/v");
        std::fs::create_dir_all(&dir).unwrap();
        let outside = temp.path().join("outside.txt");
        std::fs::write(&outside, "keep").unwrap();
        std::fs::write(dir.join("S.txt"), "stale").unwrap();
        std::os::unix::fs::symlink(&outside, dir.join("L.txt")).unwrap();
        std::fs::create_dir(dir.join("F.txt")).unwrap();
        remove_stale_result(&dir.join("L.txt"));
        remove_stale_result(&dir.join("F.txt"));
        assert!(outside.exists() && dir.join("L.txt").exists(), "a link is neither followed nor removed");
        assert!(dir.join("F.txt").is_dir(), "a folder of that name stays");
        remove_stale_result(&dir.join("S.txt"));
        assert!(!dir.join("S.txt").exists());
    }
}

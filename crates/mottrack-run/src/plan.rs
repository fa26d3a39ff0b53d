//! Planning a run ([`plan`]): which jobs run, on which checked inputs, what is skipped or
//! missing, and the checks of the results folder, all before anything is written.

use crate::detections::Detections;
use crate::error::{InputProblem, Missing, NoJobs, RunError, Skip};
use crate::gates::{Gate, GateCount};
use crate::request::{Input, RunRequest};
use crate::results::{
    CONFIG_FILE, FoundConfig, clear_results, foreign_results, found_config, holds_other_results, result_names,
};
use mottrack_core::error::InputError;
use mottrack_data::io::atomic::remove_stale_temporaries_of;
use mottrack_data::io::detections::{DetectionIndex, DetectionRow, Features};
use mottrack_data::io::lock::{FolderLock, lock_folder};
use mottrack_data::mot::cmc::{self, CameraMotion};
use mottrack_data::mot::det_txt;
use mottrack_track::config::VariantConfig;
use mottrack_track::passes;
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A warning found while planning (the run goes on).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Warning {
    /// A config keeps no detection of any sequence it runs on.
    #[error(
        "{variant} keeps no detection ({rule}; the highest confidence in its inputs is {}): its result files will be empty",
        .highest.map_or_else(|| "none".to_string(), |v| format!("{v}"))
    )]
    KeepsNothing {
        variant: String,
        /// Its rule, in the words of its config keys (`detections.min_confidence = 0.3, ...`).
        rule: String,
        /// The highest detection confidence in its inputs (`None` without detections).
        highest: Option<f64>,
    },
    /// A config's confidence gate keeps less than half of a sequence's detections, or the
    /// scores lie outside [0, 1] (detections of another detector than the config was made for).
    #[error(
        "{variant} on {sequence}: {key} = {threshold} keeps {kept} of {total} detections ({:.1} %){}; change {key} for these detections (--set {key}=VALUE; docs/data.md, \"Detection scores\")",
        100.0 * *kept as f64 / *total as f64,
        if *lowest < 0.0 || *highest > 1.0 { format!("; its scores run from {lowest} to {highest}, outside [0, 1]") } else { String::new() }
    )]
    ScoreGate {
        variant: String,
        sequence: String,
        /// The config key of the gate.
        key: String,
        threshold: f64,
        /// Detections the gate keeps.
        kept: usize,
        /// Detections of the sequence.
        total: usize,
        /// The lowest score.
        lowest: f64,
        /// The highest score.
        highest: f64,
    },
}

/// The most bytes of checked rows kept from one `.npy` file, and from all of a run's: a file
/// none of whose configs reads features is kept (its rows' leading columns, 56 bytes a row of
/// float64) when that fits, and read once; any other is read again, a window at a time, by
/// each job (keeping whole rows would cost more in fresh memory than the second read saves),
/// so that memory follows the detections of a frame, not the length of a sequence.
const HELD_FILE_BYTES: u64 = 4 << 20;
const HELD_BYTES: u64 = 16 << 20;

/// A checked input: its detections, the configs that keep one of them, and each gated
/// config's score count.
type Checked = (Detections, BTreeSet<usize>, Vec<(usize, GateCount)>);

/// A variant's results folder when the run was planned.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Folder {
    /// The folder existed (a run that writes nothing into a folder it created removes it).
    pub(crate) existed: bool,
    /// It held the `config.toml` of a run, so its `<SEQ>.txt` files are this tool's: a
    /// failed job removes its stale one.
    pub(crate) written_by_a_run: bool,
    /// That `config.toml` is a regular file holding this run's config text already: it is
    /// flushed to disk in place instead of written again.
    pub(crate) config_current: bool,
}

/// A checked run: jobs, their loaded inputs, and what was skipped.
#[derive(Debug)]
pub struct Plan {
    pub request: RunRequest,
    /// (config index, sequence index, loaded input index) per job, in report order.
    pub jobs: Vec<(usize, usize, usize)>,
    /// The checked inputs.
    pub inputs: Vec<(Input, Arc<Detections>)>,
    /// The checked camera motion of each sequence (by index) that a job with
    /// `motion.cmc = "file"` runs on.
    pub camera_motion: BTreeMap<usize, Arc<CameraMotion>>,
    /// Variants skipped for lack of features, one entry per sequence.
    pub skipped: Vec<Skip>,
    /// Inputs dropped by `skip_missing`, one line each.
    pub dropped: Vec<InputProblem>,
    /// Warnings (a config that keeps no detection).
    pub warnings: Vec<Warning>,
    /// Temporary files of killed runs removed from the results folders, with the PID of
    /// the process that left each.
    pub removed_temporaries: Vec<(PathBuf, u32)>,
    /// The lock on the results folder, held from the check of its folders to the end of
    /// [`run`](crate::run) (dropping the plan releases it).
    pub(crate) lock: FolderLock,
    /// Each config's results folder as the plan found it.
    pub(crate) folders: Vec<Folder>,
}

impl Plan {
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
    let mut problems: Vec<InputProblem> = request.problems.iter().cloned().map(InputProblem::Chosen).collect();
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
    // (sequence, camera-motion file) for the sequences a config with camera motion runs on.
    let mut camera_files: Vec<(usize, PathBuf)> = Vec::new();
    for (s, sequence) in request.sequences.iter().enumerate() {
        let (feature_file, looked_for) = request.features.feature_file(sequence);
        let (camera_file, camera_looked_for) = request.camera_motion.file(sequence);
        let mut skipped_here = Vec::new();
        let mut no_camera = Vec::new();
        for (c, loaded) in request.configs.iter().enumerate() {
            if loaded.config.motion.cmc() == mottrack_track::config::CameraMotionSource::File {
                match &camera_file {
                    Some(path) => {
                        if !camera_files.iter().any(|(k, _)| *k == s) {
                            camera_files.push((s, path.clone()));
                        }
                    }
                    None => {
                        no_camera.push(loaded.name().to_string());
                        continue;
                    }
                }
            }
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
        if !no_camera.is_empty() {
            skipped.push(Skip {
                sequence: sequence.name.clone(),
                variants: no_camera,
                looked_for: camera_looked_for,
                missing: Missing::CameraMotion,
            });
        }
        if !skipped_here.is_empty() {
            skipped.push(Skip {
                sequence: sequence.name.clone(),
                variants: skipped_here,
                looked_for,
                missing: Missing::Features,
            });
        }
    }
    // Every camera-motion file is read and checked against its sequence's length.
    let mut camera_motion = BTreeMap::new();
    let mut bad_camera = BTreeSet::new();
    for (s, path) in camera_files {
        let length = request.sequences[s].info.length;
        match cmc::read(&path).and_then(|camera| camera.check_covers(length).map(|()| camera)) {
            Ok(camera) => {
                camera_motion.insert(s, Arc::new(camera));
            }
            Err(error) => {
                problems.push(InputProblem::Invalid(error));
                bad_camera.insert(s);
            }
        }
    }
    if !bad_camera.is_empty() {
        wanted.retain(|(c, s, _)| {
            !(bad_camera.contains(s)
                && request.configs[*c].config.motion.cmc() == mottrack_track::config::CameraMotionSource::File)
        });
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
    // Small `.npy` files are kept from their check, within a budget (first come, first
    // kept: which ones does not change what the jobs decode).
    let held_left = std::sync::atomic::AtomicU64::new(HELD_BYTES);
    let hold = |size: u64| {
        size <= HELD_FILE_BYTES
            && held_left
                .fetch_update(std::sync::atomic::Ordering::Relaxed, std::sync::atomic::Ordering::Relaxed, |left| {
                    left.checked_sub(size)
                })
                .is_ok()
    };
    let loaded: Vec<Result<Checked, InputError>> = distinct
        .par_iter()
        .map(|(input, s)| {
            let length = request.sequences[*s].info.length;
            let using: BTreeSet<usize> = wanted.iter().filter(|(_, _, i)| i == input).map(|&(c, _, _)| c).collect();
            let mut keeping = BTreeSet::new();
            let gates: Vec<(usize, Gate)> =
                using.iter().filter_map(|&c| Gate::of(&request.configs[c].config).map(|g| (c, g))).collect();
            let mut counts: Vec<(usize, GateCount)> = gates.iter().map(|&(c, _)| (c, GateCount::new())).collect();
            let mut visit = |row: &DetectionRow| {
                for &c in &using {
                    if !keeping.contains(&c) && passes(row, &request.configs[c].config.detections) {
                        keeping.insert(c);
                    }
                }
                for ((_, gate), (_, count)) in gates.iter().zip(counts.iter_mut()) {
                    count.add(gate, row);
                }
            };
            let checked = match input {
                Input::Features(path) => {
                    let features = using.iter().map(|&c| request.configs[c].features()).max().unwrap_or(Features::None);
                    let hold = |size| features == Features::None && hold(size);
                    DetectionIndex::check_holding(path, length, request.feature_dim, features, hold, &mut visit)
                        .map(Detections::Npy)
                }
                Input::DetTxt(path) => det_txt::read(path, length).map(|file| {
                    file.frames.iter().flatten().for_each(&mut visit);
                    Detections::Text(file)
                }),
            };
            checked.map(|detections| (detections, keeping, counts))
        })
        .collect();
    let mut inputs = Vec::new();
    let mut keeping = Vec::new();
    let mut gate_counts = Vec::new();
    let mut index_of: BTreeMap<Input, usize> = BTreeMap::new();
    for ((input, _), result) in distinct.into_iter().zip(loaded) {
        match result {
            Ok((file, kept, counts)) => {
                index_of.insert(input.clone(), inputs.len());
                inputs.push((input, Arc::new(file)));
                keeping.push(kept);
                gate_counts.push(counts);
            }
            Err(error) => problems.push(InputProblem::Invalid(error)),
        }
    }
    let mut jobs: Vec<(usize, usize, usize)> =
        wanted.iter().filter_map(|(c, s, input)| index_of.get(input).map(|&i| (*c, *s, i))).collect();
    jobs.sort();

    let mut dropped = Vec::new();
    if !problems.is_empty() {
        if !request.skip_missing {
            return Err(RunError::Inputs { problems, others: !jobs.is_empty() });
        }
        dropped = problems;
    }
    if jobs.is_empty() {
        let reason = if !skipped.is_empty() && dropped.is_empty() {
            NoJobs::NoFeatures { sequences: skipped.iter().map(|s| s.sequence.clone()).collect() }
        } else if !dropped.is_empty() {
            NoJobs::InputsInvalid
        } else {
            NoJobs::NoneChosen
        };
        return Err(RunError::NothingToRun { reason, skipped, dropped });
    }

    let mut warnings = keeps_nothing(&request, &jobs, &inputs, &keeping);
    warnings.extend(score_gates(&request, &jobs, &gate_counts, &warnings));

    // The result names list the split folders: only when a results folder holds files
    // that they tell apart.
    let names = std::cell::OnceCell::new();
    let names = || names.get_or_init(|| result_names(&request));
    let configs_run: BTreeSet<usize> = jobs.iter().map(|&(c, _, _)| c).collect();
    let mut to_clear = Vec::new();
    // Each run config's config.toml, read once.
    let mut configs_found: BTreeMap<usize, Option<FoundConfig>> = BTreeMap::new();
    for &c in &configs_run {
        let loaded = &request.configs[c];
        let dir = request.out_dir.join(loaded.name());
        let found = found_config(&dir, loaded.text());
        configs_found.insert(c, found);
        if holds_other_results(found, &dir, names()) {
            if !request.force {
                return Err(RunError::MixedResults(dir));
            }
            to_clear.push((c, dir));
        }
    }
    for (_, dir) in &to_clear {
        let foreign = foreign_results(dir, names());
        if !foreign.is_empty() {
            return Err(RunError::ForeignResults { dir: dir.clone(), files: foreign });
        }
    }
    for (c, dir) in to_clear {
        clear_results(&dir, names())?;
        configs_found.remove(&c);
    }
    // Every check has passed: the temporary files killed runs left (of this tool's names
    // only) go just before the jobs run.
    let mut removed_temporaries = Vec::new();
    for &c in &configs_run {
        let dir = request.out_dir.join(request.configs[c].name());
        let ours = |target: &str| target == CONFIG_FILE || names().contains(target);
        removed_temporaries.extend(remove_stale_temporaries_of(&dir, ours));
    }
    // Fixed before any job runs (jobs write config.toml copies as they go): which variant
    // folders exist, and which hold a run's config.toml (their stale results are this tool's).
    let folders = request
        .configs
        .iter()
        .enumerate()
        .map(|(c, loaded)| {
            let dir = request.out_dir.join(loaded.name());
            let found = configs_found.get(&c).copied().unwrap_or_else(|| found_config(&dir, loaded.text()));
            let (config, current) = found.map_or((false, false), |found| (found.is_file, found.is_file && found.holds));
            Folder {
                existed: std::fs::symlink_metadata(&dir).is_ok(),
                written_by_a_run: config,
                config_current: current,
            }
        })
        .collect();
    let lock = lock.0.take().expect("the lock is held until here");
    Ok(Plan { request, jobs, inputs, camera_motion, skipped, dropped, warnings, removed_temporaries, lock, folders })
}

/// The lock of a plan being checked: a refusal removes the lock file and the folders it
/// created ([`FolderLock::remove_if_unused`]) before releasing it.
pub(crate) struct UnusedOnError(pub(crate) Option<FolderLock>);

impl Drop for UnusedOnError {
    fn drop(&mut self) {
        if let Some(lock) = self.0.take() {
            lock.remove_if_unused();
        }
    }
}

/// The canonical form of `path`: its longest existing ancestor canonicalized, the rest
/// appended (an `--out` that does not exist yet).
pub(crate) fn canonical_or_planned(path: &Path) -> PathBuf {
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
            warnings.push(Warning::KeepsNothing {
                variant: variant.name().to_string(),
                rule: keeps.describe(),
                highest,
            });
        }
    }
    warnings
}

/// One warning per (config, sequence) job whose confidence gate misfits the scores (see
/// [`GateCount::misfits`]), in job order; none for a config that keeps nothing at all.
fn score_gates(
    request: &RunRequest,
    jobs: &[(usize, usize, usize)],
    counts: &[Vec<(usize, GateCount)>],
    keeps_nothing: &[Warning],
) -> Vec<Warning> {
    let mut warnings = Vec::new();
    for &(c, s, i) in jobs {
        let variant = request.configs[c].name();
        if keeps_nothing.iter().any(|w| matches!(w, Warning::KeepsNothing { variant: v, .. } if v == variant)) {
            continue;
        }
        let Some((_, count)) = counts[i].iter().find(|(config, _)| *config == c) else { continue };
        let built_in = request.configs[c].is_built_in();
        let Some(gate) = Gate::of(&request.configs[c].config).filter(|_| count.misfits(built_in)) else { continue };
        warnings.push(Warning::ScoreGate {
            variant: variant.to_string(),
            sequence: request.sequences[s].name.clone(),
            key: gate.key,
            threshold: gate.threshold,
            kept: count.kept,
            total: count.total,
            lowest: count.lowest,
            highest: count.highest,
        });
    }
    warnings
}

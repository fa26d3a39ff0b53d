//! The input options of every subcommand that reads results against ground truth (`eval`,
//! `explain`, `compare`, `plot`, `report`): [`InputArgs`], how they find the split folder in
//! the data root ([`split_dir`]), and the output rule they share ([`emit`]: an output that is
//! one of the inputs is refused); and [`CameraMotionArgs`], the `--cmc` option of the
//! subcommands that track (`run`, `tune`), resolved here once.

use crate::cli::Common;
use anyhow::{Result, bail};
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::{Benchmark, Split};
use mottrack_data::mot::catalog::{BUNDLED, DataRoot};
use mottrack_eval::{EvalConfig, MetricSet};
use std::path::{Path, PathBuf};

// Which results to read against which ground truth: the options of `eval`, `explain`,
// `compare`, `plot` and `report`, with one meaning everywhere (no doc comment: see `cli::Command`).
#[derive(Debug, Clone, Args)]
pub struct InputArgs {
    /// Results of one or more trackers
    ///
    /// A folder of `<SEQ>.txt` files (one tracker), or a folder of tracker or variant
    /// folders each holding `<SEQ>.txt` (what `mottrack run` writes; TrackEval's
    /// `<tracker>/data/<SEQ>.txt` also works). Every tracker found is read. Non-.txt and
    /// hidden files are ignored.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,

    /// Override: the split folder (e.g. MOT17/train)
    ///
    /// The split folder with one folder per sequence, each holding `seqinfo.ini` and
    /// `gt/gt.txt` (e.g. MOT17/train). Default: found in the data root (--data) as
    /// `mottrack eval` finds it: the split of --benchmark/--split or of the --seq names, or the
    /// bundled benchmark's train split.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,

    /// Benchmark whose split and rules to use
    ///
    /// Any case. Gives its split folder in the data root (without --mot-dir) and its rules.
    /// MOT15: no preprocessing; MOT16/MOT17: tracker boxes on distractors removed,
    /// only pedestrians scored; MOT20: also non-MOT vehicles as distractors. Default rules:
    /// inferred from the sequence names (MOT17 rules when no name tells).
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,

    /// Split of --benchmark: train, val, test, val-half
    ///
    /// Default: train. `val` is DanceTrack's and SportsMOT's validation folder; `val-half`
    /// is the second half of every train sequence (frames seqLength/2+2 on, ByteTrack's and
    /// BoT-SORT's ablation split), gt and results cut to it. A benchmark folder's
    /// `splits_txt/<split>.txt`, when present, lists the split's sequences.
    #[arg(long, value_parser = crate::cli::named::<Split>(), ignore_case = true, hide_possible_values = true)]
    pub split: Option<Split>,

    /// Only the sequences of a seqmap file
    ///
    /// TrackEval's format: a header line, then one sequence name first on each line.
    #[arg(long, value_name = "FILE", conflicts_with = "sequences")]
    pub seqmap: Option<PathBuf>,

    /// Tracker files in <tracker>/NAME/
    ///
    /// The subfolder of each tracker folder that holds its files: TrackEval's TRACKER_SUB_FOLDER. Default: `data/` when there, else the tracker folder
    /// itself.
    #[arg(long = "sub-folder", value_name = "NAME")]
    pub tracker_sub_folder: Option<String>,

    /// Only this sequence (repeatable, comma-separated)
    ///
    /// Repeat the option, or separate the names with commas. Default: every sequence with
    /// gt/gt.txt.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = mottrack_data::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,

    /// Only this tracker (repeatable, comma-separated)
    ///
    /// A subfolder of --results. Repeat the option, or separate the names with commas.
    /// Default: every tracker found.
    #[arg(long = "tracker", value_name = "NAME", value_delimiter = ',')]
    pub trackers: Vec<String>,

    /// Worker threads (0: one per core)
    ///
    /// Sequences are evaluated in parallel (0 = one per core). The output does not depend
    /// on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
}

impl InputArgs {
    /// The settings these arguments give: the split folder found in the data root of
    /// `common` unless --mot-dir, all metric families, no progress bar.
    pub fn resolve(&self, common: &Common) -> Result<Input> {
        if self.results.is_file() {
            bail!("{}", mottrack_eval::layout::LayoutError::ResultsIsFile(self.results.clone()));
        }
        let (mot_dir, benchmark, mut sequences) = split_dir(
            self.mot_dir.as_deref(),
            self.benchmark.as_deref(),
            self.split,
            &self.sequences,
            &self.results,
            common,
        )?;
        // Without names, what the results hold is evaluated.
        let what_is_there = self.sequences.is_empty() && self.seqmap.is_none();
        if let Some(seqmap) = &self.seqmap {
            sequences = mottrack_data::mot::sequences::read_seqmap(seqmap)?;
        } else if let (Some(split), true) = (self.split, self.sequences.is_empty())
            && let Some(names) = mot_dir
                .parent()
                .map(|benchmark_dir| mottrack_data::mot::catalog::split_list(benchmark_dir, split))
                .transpose()?
                .flatten()
        {
            sequences = names;
        }
        let config = EvalConfig {
            mot_dir,
            results: self.results.clone(),
            benchmark,
            sequences,
            what_is_there,
            split: self.split,
            tracker_sub_folder: self.tracker_sub_folder.clone(),
            trackers: self.trackers.clone(),
            metrics: MetricSet::ALL,
            progress: Default::default(),
        };
        Ok(Input { config, threads: self.threads })
    }
}

// Where the camera-motion files are: the `--cmc` option of `run` and `tune`, with one
// meaning everywhere (no doc comment: see `cli::Command`).
#[derive(Debug, Clone, Args)]
pub struct CameraMotionArgs {
    /// Override: the folder of camera-motion files
    ///
    /// The folder of precomputed camera-motion files (BoT-SORT's GMC-<VIDEO>.txt, VIDEO =
    /// the sequence name without -DPM/-FRCNN/-SDP), instead of the data root's cmc/. Used by
    /// configs with motion.cmc = "file" (botsort, botsort-reid); a sequence without its file
    /// skips them with one line.
    #[arg(long = "cmc", value_name = "DIR")]
    pub cmc: Option<PathBuf>,
}

impl CameraMotionArgs {
    /// The camera-motion files these arguments give, for the data root of `common`.
    pub fn resolve(&self, common: &Common) -> mottrack_run::CameraMotionFiles {
        match &self.cmc {
            Some(dir) => mottrack_run::CameraMotionFiles::Folder(dir.clone()),
            None => mottrack_run::CameraMotionFiles::DataRoot(DataRoot::new(&common.data)),
        }
    }
}

/// What [`InputArgs`] resolve to, once per command: what to evaluate, and on how many
/// threads. `run --report` builds one from its own settings.
#[derive(Debug, Clone)]
pub struct Input {
    pub config: EvalConfig,
    pub threads: usize,
}

impl Input {
    /// A rayon pool of `threads` workers, for the evaluation to run on.
    pub fn pool(&self) -> Result<rayon::ThreadPool> {
        crate::cli::thread_pool(self.threads)
    }
}

/// Writes `text` to `output` ([`mottrack_data::io::atomic::write_output`]: `-` is standard output,
/// a FIFO or device is written through), or to standard output; an output that is one of
/// the inputs of `config` is refused.
pub fn emit(text: &str, output: Option<&Path>, config: &EvalConfig) -> Result<()> {
    match output {
        Some(path) => {
            refuse_inputs(path, config)?;
            Ok(mottrack_data::io::atomic::write_output(path, text.as_bytes())?)
        }
        None => Ok(crate::cli::print_out(text)?),
    }
}

/// The split folder to evaluate on, the rules `benchmark` names and the sequence names:
/// `mot_dir` when given (then `benchmark` names the rules only), else the data root's split
/// of `benchmark`, or the split the `sequences` names lie in, or the split of the result
/// files in `results`, or the bundled benchmark's. Shared by `eval`, `explain`, `compare`,
/// `plot` and `report`.
pub fn split_dir(
    mot_dir: Option<&std::path::Path>,
    benchmark: Option<&str>,
    split: Option<Split>,
    sequences: &[String],
    results: &Path,
    common: &Common,
) -> Result<(PathBuf, Option<Benchmark>, Vec<String>)> {
    let rules = benchmark.and_then(Benchmark::from_name);
    if let Some(dir) = mot_dir {
        if let (Some(name), None) = (benchmark, rules) {
            bail!("--benchmark {name}: with --mot-dir it names the rules, one of MOT15, MOT16, MOT17, MOT20");
        }
        return Ok((dir.to_path_buf(), rules, sequences.to_vec()));
    }
    let root = DataRoot::new(&common.data);
    let chosen = split.unwrap_or(Split::Train);
    if let Some(name) = benchmark {
        let folder = root.benchmark(name)?;
        return Ok((root.dir.join(folder).join(chosen.folder()), rules, sequences.to_vec()));
    }
    if sequences.is_empty() {
        // The split folder of the first result file's sequence that the data root has.
        for name in result_names(results) {
            if let Some(sequence) = root
                .find(&name)
                .ok()
                .into_iter()
                .flatten()
                .find(|s| s.name == name && split.is_none_or(|x| s.split == Some(x)))
                && let Some(dir) = sequence.dir.parent()
            {
                return Ok((dir.to_path_buf(), None, Vec::new()));
            }
        }
        let folder = root.benchmark(BUNDLED).map_err(|e| {
            anyhow::anyhow!("{e}; choose the sequences with --benchmark NAME, --seq NAME or --mot-dir DIR")
        })?;
        return Ok((root.dir.join(folder).join(chosen.folder()), None, Vec::new()));
    }
    // The split folder the --seq names are in; they must share one.
    let mut dirs = std::collections::BTreeSet::new();
    let mut names = Vec::new();
    for name in sequences {
        for sequence in root.find(name)? {
            if split.is_none_or(|s| sequence.split == Some(s)) {
                dirs.insert(sequence.dir.parent().map(PathBuf::from).unwrap_or_default());
                names.push(sequence.name);
            }
        }
    }
    match dirs.len() {
        1 => Ok((dirs.into_iter().next().unwrap_or_default(), None, names)),
        0 => bail!("no sequence {} in the {chosen} split of {}", sequences.join(", "), root.dir.shown()),
        _ => bail!(
            "the sequences {} lie in different split folders ({}); evaluate one split at a time",
            sequences.join(", "),
            dirs.iter().map(|d| d.shown()).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Refuses an `--output` that is one of the files an evaluation of `config` reads: a
/// `gt.txt`, a `seqinfo.ini` or a tracker's result file (the same file, by device and inode).
pub fn refuse_inputs(output: &std::path::Path, config: &EvalConfig) -> Result<()> {
    let Ok(sequences) = sequences_of(config) else { return Ok(()) };
    let trackers = trackers_of(config, &sequences);
    let mut inputs: Vec<(PathBuf, String)> = Vec::new();
    for sequence in &sequences {
        inputs.push((sequence.gt_path(), format!("the gt file of {}", sequence.name)));
        inputs.push((sequence.dir.join("seqinfo.ini"), format!("the seqinfo.ini of {}", sequence.name)));
        for tracker in &trackers {
            inputs.push((
                tracker.file(&sequence.name),
                format!("the result file of {} on {}", tracker.name, sequence.name),
            ));
        }
    }
    mottrack_data::io::atomic::refuse_input(output, inputs.iter().map(|(p, w)| (p.as_path(), w.clone())))?;
    Ok(())
}

/// The hidden files (temporary files of interrupted writers among them) in the tracker
/// folders of `config`: never read, listed with `-v`.
pub fn hidden_files(config: &EvalConfig) -> Vec<PathBuf> {
    let Ok(sequences) = sequences_of(config) else { return Vec::new() };
    let mut found = Vec::new();
    for tracker in trackers_of(config, &sequences) {
        for entry in std::fs::read_dir(&tracker.data_dir).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if mottrack_data::io::entry::is_hidden(&name) && name != mottrack_data::io::lock::LOCK_FILE {
                found.push(entry.path());
            }
        }
    }
    found.sort();
    found
}

/// The sequences with gt that `config` can select (its names, or every one).
fn sequences_of(config: &EvalConfig) -> Result<Vec<mottrack_data::mot::catalog::Sequence>> {
    Ok(mottrack_data::mot::sequences::with_gt(&config.mot_dir, &config.sequences, config.split)?)
}

/// The trackers of `config.results` with files of `sequences` (none when there are none).
fn trackers_of(
    config: &EvalConfig,
    sequences: &[mottrack_data::mot::catalog::Sequence],
) -> Vec<mottrack_eval::layout::TrackerInput> {
    mottrack_eval::layout::find_trackers(&config.results, sequences, config.tracker_sub_folder.as_deref())
        .unwrap_or_default()
}

/// The sequence names of the `<SEQ>.txt` files in `results` and its tracker folders (and
/// their `data/`), sorted.
fn result_names(results: &Path) -> Vec<String> {
    let mut dirs = vec![results.to_path_buf(), results.join("data")];
    for (_, tracker) in mottrack_data::mot::catalog::subfolders(results) {
        dirs.push(tracker.join("data"));
        dirs.push(tracker);
    }
    let mut names: Vec<String> = dirs
        .iter()
        .flat_map(|dir| std::fs::read_dir(dir).into_iter().flatten().flatten())
        .filter_map(|entry| entry.file_name().to_str().and_then(|n| n.strip_suffix(".txt")).map(str::to_string))
        .filter(|name| mottrack_data::mot::catalog::sequence_name(name).is_ok_and(|valid| &valid == name))
        .collect();
    names.sort();
    names.dedup();
    names
}

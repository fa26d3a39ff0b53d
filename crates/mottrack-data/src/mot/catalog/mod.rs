//! The one way to find sequences and their detection files.
//!
//! A data root (`--data DIR`, default `data/`, or `MOTTRACK_DATA`) holds the layout that the
//! MOTChallenge downloads unpack to, and Deep SORT's detection folders:
//!
//! ```text
//! <data>/MOT16/train/MOT16-02/{seqinfo.ini,gt/gt.txt,det/det.txt}   (also MOT15, MOT17, MOT20)
//! <data>/MOT16/test/MOT16-01/...
//! <data>/detections/MOT16_train/MOT16-02.npy                        (or MOT16_POI_train)
//! <data>/synth/train/SYNTH-01/...  and  <data>/synth/detections/SYNTH-01.npy   (bundled)
//! ```
//!
//! Every folder of the data root with a `train/` or `test/` subfolder is a benchmark folder
//! (matched case-insensitively); a sequence name alone finds its benchmark and split, and a
//! name that is the start of others (`MOT17-09`) means all of them (`MOT17-09-DPM`, `-FRCNN`,
//! `-SDP`). An explicit split folder (`--mot-dir`) is the other way in ([`split_folder`]).

use crate::mot::benchmark::{Benchmark, Split};
use crate::mot::seqinfo::SeqInfo;
use crate::mot::suggest::{did_you_mean, nearest};
use mottrack_core::error::{InputError, ShowPath as _, excerpt, quote_str};
use std::fmt;
use std::path::{Path, PathBuf};

/// The name of the data root's folder of Deep SORT detection folders.
const DETECTIONS_FOLDER: &str = "detections";
/// The benchmark folder run when nothing is chosen: the bundled synthetic benchmark.
pub const BUNDLED: &str = "synth";
/// The docs section that says how to get MOTChallenge data and feature files.
pub const DATA_DOC_SECTION: &str = "docs/data.md, \"Getting MOT16/MOT17 and the Deep SORT detection files\"";

/// A sequence folder and its `seqinfo.ini`: the one sequence type of every layer (found by
/// [`DataRoot::find`], [`DataRoot::split`] or [`split_folder`]).
#[derive(Debug, Clone)]
pub struct Sequence {
    /// The folder name (used for file names such as `<SEQ>.txt` and `<SEQ>.npy`).
    pub name: String,
    /// The sequence folder.
    pub dir: PathBuf,
    /// Its `seqinfo.ini`.
    pub info: SeqInfo,
    /// The benchmark folder it was found in (`MOT16`, `synth`), when known.
    pub benchmark_folder: Option<String>,
    /// Its split, when known.
    pub split: Option<Split>,
}

impl Sequence {
    /// Its ground truth `<dir>/gt/gt.txt`, whether or not it exists.
    pub fn gt_path(&self) -> PathBuf {
        self.dir.join("gt").join("gt.txt")
    }

    /// The frames its split uses (`val-half`: the second half), of `seqLength`.
    pub fn frames(&self) -> crate::mot::benchmark::FrameWindow {
        self.split.map_or(crate::mot::benchmark::FrameWindow::all(self.info.length), |s| s.frames(self.info.length))
    }

    /// Whether the sequence has ground truth ([`Sequence::gt_path`] exists; one that is no
    /// file, e.g. a FIFO, is refused by its reader, not taken for missing).
    pub fn has_gt(&self) -> bool {
        self.gt_path().exists()
    }

    /// The official benchmark of the sequence: from its folder, else from its name.
    pub fn benchmark(&self) -> Option<Benchmark> {
        self.benchmark_folder.as_deref().and_then(Benchmark::from_name).or_else(|| Benchmark::of_sequence(&self.name))
    }
}

/// Why a sequence or benchmark was not found. Each names the path it stopped at and, where
/// it can, the fix.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CatalogError {
    /// A sequence name that is not a plain folder name.
    #[error("sequence {}: {reason}", quote_str(.0), reason = sequence_name(.0).err().map(|e| e.to_string()).unwrap_or_default())]
    BadName(String),
    /// The data root does not exist.
    #[error(
        "the data root {} does not exist: pass --data DIR (or set MOTTRACK_DATA), or --mot-dir for a split folder",
        .0.shown()
    )]
    NoDataRoot(PathBuf),
    /// No benchmark folder of that name.
    #[error("no benchmark {} in the data root {}: expected {}{}", excerpt(name), root.shown(), root.join(name).join("train").shown(), found_list(found, root))]
    UnknownBenchmark {
        /// The name asked for.
        name: String,
        /// The data root.
        root: PathBuf,
        /// The benchmark folders that exist.
        found: Vec<String>,
    },
    /// The benchmark has no folder for that split.
    #[error("{} does not exist (the {benchmark} download unpacks to {benchmark}/train and {benchmark}/test)", dir.shown())]
    NoSplit {
        /// The benchmark folder name.
        benchmark: String,
        /// The missing split folder.
        dir: PathBuf,
    },
    /// A sequence name found nowhere.
    #[error("sequence {} not found in {}{}{}", excerpt(name), looked_in.shown(), official_note(name, looked_in), did_you_mean(suggestions))]
    UnknownSequence {
        /// The name asked for.
        name: String,
        /// The folder (split folder or data root) searched.
        looked_in: PathBuf,
        /// Nearest existing names.
        suggestions: Vec<String>,
    },
    /// A folder that holds no sequence folders.
    #[error("{} holds no sequence folders (with a seqinfo.ini){}", dir.shown(), one_level_down(below))]
    NoSequences {
        /// The folder.
        dir: PathBuf,
        /// Split folders one level down (`MOT16/train`) when the parent was given.
        below: Vec<PathBuf>,
    },
    /// A sequence folder without a `seqinfo.ini`.
    #[error("{}: missing (every sequence folder needs its seqinfo.ini)", .0.shown())]
    NoSeqInfo(PathBuf),
    /// An unreadable or invalid `seqinfo.ini`.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A sequence folder found by listing whose name cannot name a sequence.
    #[error(transparent)]
    Folder(BadFolder),
}

/// A sequence folder found by listing a split folder whose name cannot name a sequence:
/// refused (not skipped) by every command that lists one, naming the folder escaped.
#[derive(Debug, Clone, thiserror::Error)]
pub enum BadFolder {
    /// The name holds a control character.
    #[error("sequence folder {}: its name holds a control character (NUL, newline, escape, ...); rename the folder", quote_str(&.0.to_string_lossy()))]
    Control(PathBuf),
    /// The name is `COMBINED` (any case), the name of the combined rows.
    #[error("sequence folder {}: COMBINED names the rows that combine all sequences; rename the folder", quote_str(&.0.to_string_lossy()))]
    Combined(PathBuf),
}

impl BadFolder {
    /// Why the folder `path`, named `name`, cannot name a sequence, if it cannot.
    pub fn of(name: &str, path: &Path) -> Option<Self> {
        if mottrack_core::names::has_control(name) {
            Some(Self::Control(path.to_path_buf()))
        } else if name.eq_ignore_ascii_case(COMBINED) {
            Some(Self::Combined(path.to_path_buf()))
        } else {
            None
        }
    }
}

fn found_list(found: &[String], root: &Path) -> String {
    if let Some(parent) = benchmark_folder_given(root) {
        return format!("; {} is a benchmark folder itself: pass its parent, --data {}", root.shown(), parent.shown());
    }
    if found.is_empty() {
        " (the data root holds no benchmark folder)".into()
    } else {
        format!("; it holds {}", found.join(", "))
    }
}

/// The parent of `root` when `root` is a benchmark folder (it holds `train/`, `val/` or
/// `test/`): the data root the user meant.
fn benchmark_folder_given(root: &Path) -> Option<PathBuf> {
    Split::ALL.iter().any(|s| root.join(s.folder()).is_dir()).then(|| {
        root.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
    })
}

fn official_note(name: &str, looked_in: &Path) -> String {
    if let Some(parent) = benchmark_folder_given(looked_in) {
        return format!(
            " ({} is a benchmark folder, not a data root: pass --data {})",
            looked_in.shown(),
            parent.shown()
        );
    }
    match Benchmark::of_sequence(name).and_then(|b| b.split_of(name).map(|s| (b, s))) {
        Some((benchmark, split)) => {
            format!(" ({name} is a {benchmark} {split} sequence: unpack the {benchmark} download there)")
        }
        None => String::new(),
    }
}

fn one_level_down(below: &[PathBuf]) -> String {
    if below.is_empty() {
        return String::new();
    }
    let names: Vec<String> = below.iter().map(|p| p.shown()).collect();
    format!("; did you mean {}?", names.join(" or "))
}

/// The longest sequence name accepted (a folder name on every common file system).
pub const MAX_NAME_BYTES: usize = 230;

/// What every refusal of a sequence name starts with.
const PLAIN: &str = "a sequence is a plain folder name found under the split folder";

/// The name of the rows that combine every sequence (TrackEval's `COMBINED_SEQ`).
const COMBINED: &str = "COMBINED";

/// Why [`sequence_name`] refuses a name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    /// `/abs/S`.
    #[error("{}, not an absolute path", PLAIN)]
    Absolute,
    /// Nothing left once `./` and trailing `/` are dropped.
    #[error("{}; this one is empty", PLAIN)]
    Empty,
    /// A control character (NUL, newline, ...).
    #[error("{}; this one holds a control character (NUL, newline, ...)", PLAIN)]
    Control,
    /// `a/b`, `a\b`, `.` or `..`.
    #[error("{}, not a path", PLAIN)]
    Path,
    /// `.S`, which listings skip.
    #[error("{}; names starting with '.' are hidden and skipped", PLAIN)]
    Hidden,
    /// `COMBINED` (any case), the name of the combined rows of every report.
    #[error("{}; COMBINED names the rows that combine all sequences, so no sequence may take it", PLAIN)]
    Combined,
    /// Longer than [`MAX_NAME_BYTES`].
    #[error("{}; this one has {bytes} bytes (at most {MAX_NAME_BYTES})", PLAIN)]
    TooLong {
        /// The name's length in bytes.
        bytes: usize,
    },
}

/// A sequence name as given (`--seq`), checked to be a plain folder name under the split
/// folder: `./S` and `S/` mean `S`; empty names, `.`, `..`, paths (`a/b`, `/abs/S`,
/// `../e/S`), hidden names (`.S`, which listings skip), control characters (NUL, newline)
/// and names over [`MAX_NAME_BYTES`] bytes are refused with the reason. The clap value parser
/// of every `--seq`.
pub fn sequence_name(text: &str) -> Result<String, NameError> {
    if text.starts_with('/') {
        return Err(NameError::Absolute);
    }
    let mut name = text.trim_end_matches('/');
    while let Some(rest) = name.strip_prefix("./") {
        name = rest.trim_start_matches('/');
    }
    if name.is_empty() {
        return Err(NameError::Empty);
    }
    if name.chars().any(char::is_control) {
        return Err(NameError::Control);
    }
    if name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(NameError::Path);
    }
    if name.starts_with('.') {
        return Err(NameError::Hidden);
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(NameError::TooLong { bytes: name.len() });
    }
    if name.eq_ignore_ascii_case(COMBINED) {
        return Err(NameError::Combined);
    }
    Ok(name.to_string())
}

#[derive(Debug, Clone)]
pub struct DataRoot {
    pub dir: PathBuf,
}

impl DataRoot {
    /// The data root at `dir`.
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// Its benchmark folders (folders with a `train/` or `test/` subfolder), sorted.
    pub fn benchmarks(&self) -> Vec<String> {
        let mut names: Vec<String> = subfolders(&self.dir)
            .into_iter()
            .filter(|(name, path)| {
                name != DETECTIONS_FOLDER && Split::ALL.iter().any(|s| path.join(s.folder()).is_dir())
            })
            .map(|(name, _)| name)
            .collect();
        names.sort();
        names
    }

    /// The folder name of benchmark `name` as spelled on disk (case-insensitive match).
    pub fn benchmark(&self, name: &str) -> Result<String, CatalogError> {
        if !self.dir.is_dir() {
            return Err(CatalogError::NoDataRoot(self.dir.clone()));
        }
        let found = self.benchmarks();
        found.iter().find(|f| f.eq_ignore_ascii_case(name)).cloned().ok_or_else(|| CatalogError::UnknownBenchmark {
            name: Benchmark::from_name(name).map_or_else(|| name.to_string(), |b| b.name().to_string()),
            root: self.dir.clone(),
            found,
        })
    }

    /// Every sequence of a benchmark's split: those its `splits_txt/<split>.txt` lists when
    /// it has one, else every sequence folder of the split's folder.
    pub fn split(&self, benchmark: &str, split: Split) -> Result<Vec<Sequence>, CatalogError> {
        let folder = self.benchmark(benchmark)?;
        let dir = self.dir.join(&folder).join(split.folder());
        if !dir.is_dir() {
            return Err(CatalogError::NoSplit { benchmark: folder, dir });
        }
        let listed = split_list(&self.dir.join(&folder), split)?.unwrap_or_default();
        let (sequences, problems) = split_folder(&dir, &listed);
        if let Some(problem) = problems.into_iter().next() {
            return Err(problem);
        }
        Ok(sequences
            .into_iter()
            .map(|s| Sequence { benchmark_folder: Some(folder.clone()), split: Some(split), ..s })
            .collect())
    }

    /// The sequences a name means: the folder of that name in any benchmark split, or, when
    /// there is none, every sequence whose name starts with `name-` (`MOT17-09`).
    pub fn find(&self, name: &str) -> Result<Vec<Sequence>, CatalogError> {
        let name = &sequence_name(name).map_err(|_| CatalogError::BadName(name.to_string()))?;
        if !self.dir.is_dir() {
            return Err(CatalogError::NoDataRoot(self.dir.clone()));
        }
        // A folder of that name in some split is found without listing the split folders (in
        // the listing's order); only a prefix or a miss lists them.
        let splits: Vec<(String, Split)> =
            self.benchmarks().into_iter().flat_map(|b| Split::ALL.map(|s| (b.clone(), s))).collect();
        let folder = |(benchmark, split): &(String, Split)| self.dir.join(benchmark).join(split.folder());
        let mut all: Vec<(String, Split, String, PathBuf)> = splits
            .iter()
            .map(|s| (s, folder(s).join(name)))
            .filter(|(_, path)| path.is_dir())
            .map(|((benchmark, split), path)| (benchmark.clone(), *split, name.clone(), path))
            .collect();
        if all.is_empty() {
            let listed = |s| subfolders(&folder(s)).into_iter().map(move |(n, p)| (s.0.clone(), s.1, n, p));
            all = splits.iter().flat_map(listed).collect();
        }
        let exact: Vec<_> = all.iter().filter(|(_, _, s, _)| s == name).collect();
        let chosen: Vec<_> = if exact.is_empty() {
            let prefix = format!("{name}-");
            all.iter().filter(|(_, _, s, _)| s.starts_with(&prefix)).collect()
        } else {
            exact
        };
        if chosen.is_empty() {
            return Err(CatalogError::UnknownSequence {
                name: name.to_string(),
                looked_in: self.dir.clone(),
                suggestions: nearest(name, all.iter().map(|(_, _, s, _)| s.as_str())),
            });
        }
        chosen
            .into_iter()
            .map(|(benchmark, split, sequence, path)| {
                Ok(Sequence {
                    name: sequence.clone(),
                    dir: path.clone(),
                    info: read_info(path)?,
                    benchmark_folder: Some(benchmark.clone()),
                    split: Some(*split),
                })
            })
            .collect()
    }

    /// Where the Deep SORT feature file of `sequence` may be, preferred first:
    /// `<data>/detections/<BENCH>_<split>/<SEQ>.npy` (and `<BENCH>_POI_<split>` for MOT16/17;
    /// for a sequence found through `--mot-dir`, also under the data root that folder lies
    /// in), then the benchmark folder's own `detections/<SEQ>.npy` (the bundled layout).
    pub fn feature_candidates(&self, sequence: &Sequence) -> Vec<PathBuf> {
        let file = format!("{}.npy", sequence.name);
        let mut candidates = Vec::new();
        let benchmark_dir = sequence.dir.parent().and_then(Path::parent);
        let mut roots = vec![self.dir.clone()];
        if let Some(implied) = benchmark_dir.and_then(Path::parent)
            && sequence.split.is_some()
            && !same_folder(implied, &self.dir)
        {
            roots.push(implied.to_path_buf());
        }
        let benchmark =
            sequence.benchmark_folder.clone().or_else(|| sequence.benchmark().map(|b| b.name().to_string()));
        if let (Some(folder), Some(split)) = (&benchmark, sequence.split) {
            let folders = match Benchmark::from_name(folder) {
                Some(official) => official.detection_folders(split),
                None => vec![format!("{folder}_{split}")],
            };
            for root in &roots {
                for name in &folders {
                    candidates.push(root.join(DETECTIONS_FOLDER).join(name).join(&file));
                }
            }
        }
        if let Some(benchmark_dir) = benchmark_dir {
            candidates.push(benchmark_dir.join(DETECTIONS_FOLDER).join(&file));
        }
        candidates.dedup();
        candidates
    }

    /// Where the camera-motion file of `sequence` may be, preferred first:
    /// `<data>/cmc/GMC-<VIDEO>.txt` ([`crate::mot::cmc::file_name`]), then the same under
    /// the data root a `--mot-dir` split folder lies in.
    pub fn cmc_candidates(&self, sequence: &Sequence) -> Vec<PathBuf> {
        let file = crate::mot::cmc::file_name(&sequence.name);
        let mut candidates = vec![self.dir.join(crate::mot::cmc::CMC_FOLDER).join(&file)];
        let implied = sequence.dir.parent().and_then(Path::parent).and_then(Path::parent);
        if let Some(implied) = implied
            && sequence.split.is_some()
            && !same_folder(implied, &self.dir)
        {
            candidates.push(implied.join(crate::mot::cmc::CMC_FOLDER).join(&file));
        }
        candidates
    }
}

/// The sequences of a split folder: those in `names` (in that order, duplicates dropped) or,
/// when `names` is empty, every subfolder with a `seqinfo.ini` in name order. Every problem
/// is returned (unknown names with the nearest existing ones, missing or invalid
/// `seqinfo.ini`), not just the first. The split and benchmark are taken from the folder
/// names when they tell (`.../MOT16/train`).
pub fn split_folder(dir: &Path, names: &[String]) -> (Vec<Sequence>, Vec<CatalogError>) {
    let mut problems = Vec::new();
    let split = dir.file_name().and_then(|n| n.to_str()).and_then(|n| n.parse::<Split>().ok());
    let benchmark_folder =
        split.and(dir.parent()).and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned());
    let existing = subfolders(dir);
    if !dir.is_dir() {
        let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let siblings = subfolders(parent);
        let wanted = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        return (
            Vec::new(),
            vec![CatalogError::UnknownSequence {
                name: format!("folder {wanted}"),
                looked_in: parent.to_path_buf(),
                suggestions: nearest(&wanted, siblings.iter().map(|(n, _)| n.as_str()))
                    .into_iter()
                    .map(|n| parent.join(n).shown())
                    .collect(),
            }],
        );
    }
    let chosen: Vec<(String, PathBuf)> = if names.is_empty() {
        // A folder named with a control character or COMBINED is refused ([`BadFolder`]);
        // another whose name is not a valid sequence name (see [`odd_folders`]) is skipped.
        let listed = existing.iter().filter(|(_, p)| p.join("seqinfo.ini").exists());
        if let Some(bad) = listed.clone().find_map(|(name, path)| BadFolder::of(name, path)) {
            return (Vec::new(), vec![CatalogError::Folder(bad)]);
        }
        let with_info: Vec<(String, PathBuf)> =
            listed.filter(|(name, _)| sequence_name(name).is_ok_and(|n| n == *name)).cloned().collect();
        if with_info.is_empty() {
            let below = Split::ALL.iter().map(|s| dir.join(s.folder())).filter(|p| p.is_dir()).collect();
            return (Vec::new(), vec![CatalogError::NoSequences { dir: dir.to_path_buf(), below }]);
        }
        with_info
    } else {
        let mut chosen: Vec<(String, PathBuf)> = Vec::new();
        for given in names {
            let Ok(name) = &sequence_name(given) else {
                problems.push(CatalogError::BadName(given.clone()));
                continue;
            };
            if chosen.iter().any(|(n, _)| n == name) {
                continue;
            }
            let path = dir.join(name);
            if path.is_dir() {
                chosen.push((name.clone(), path));
                continue;
            }
            let prefix = format!("{name}-");
            let expanded: Vec<&(String, PathBuf)> = existing
                .iter()
                .filter(|(n, _)| n.starts_with(&prefix) && sequence_name(n).is_ok_and(|valid| valid == *n))
                .collect();
            if expanded.is_empty() {
                problems.push(CatalogError::UnknownSequence {
                    name: name.clone(),
                    looked_in: dir.to_path_buf(),
                    suggestions: nearest(name, existing.iter().map(|(n, _)| n.as_str())),
                });
            }
            for found in expanded {
                if !chosen.iter().any(|(n, _)| n == &found.0) {
                    chosen.push(found.clone());
                }
            }
        }
        chosen
    };
    let mut sequences = Vec::new();
    for (name, path) in chosen {
        match read_info(&path) {
            Ok(info) => {
                sequences.push(Sequence { name, dir: path, info, benchmark_folder: benchmark_folder.clone(), split })
            }
            Err(problem) => problems.push(problem),
        }
    }
    (sequences, problems)
}

/// The name of a benchmark folder's lists of the sequences of each split:
/// `<BENCH>/splits_txt/<split>.txt` (SportsMOT's layout).
pub const SPLIT_LISTS: &str = "splits_txt";

/// The sequence names a benchmark folder lists for `split` in `splits_txt/<split>.txt`
/// (one name a line), if that file exists.
pub fn split_list(benchmark_dir: &Path, split: Split) -> Result<Option<Vec<String>>, InputError> {
    let path = benchmark_dir.join(SPLIT_LISTS).join(format!("{}.txt", split.folder()));
    if !path.exists() {
        return Ok(None);
    }
    let text = crate::mot::text::read_string(&path, |e| format!("cannot read the split list: {e}"))?;
    let mut names = Vec::new();
    for (index, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let name = line.trim();
        let valid = sequence_name(name).map_err(|reason| {
            InputError::line(&path, index + 1, format!("sequence {}: {reason}", mottrack_core::error::quote_str(name)))
        })?;
        names.push(valid);
    }
    Ok(Some(names))
}

fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

fn read_info(dir: &Path) -> Result<SeqInfo, CatalogError> {
    let path = dir.join("seqinfo.ini");
    if !path.exists() {
        return Err(CatalogError::NoSeqInfo(path));
    }
    Ok(SeqInfo::read(dir)?)
}

/// The folders of the split folder `dir` that hold a `seqinfo.ini` but whose names are not
/// valid sequence names ([`sequence_name`]), with the reason: listing a split skips them.
pub fn odd_folders(dir: &Path) -> Vec<(String, String)> {
    subfolders(dir)
        .into_iter()
        .filter(|(_, path)| path.join("seqinfo.ini").exists())
        .filter_map(|(name, _)| match sequence_name(&name) {
            Ok(valid) if valid == name => None,
            Ok(_) => Some((name, "not a plain folder name".to_string())),
            Err(reason) => Some((name, reason.to_string())),
        })
        .collect()
}

/// Sorted (name, path) of the subfolders of `dir` (hidden ones skipped; none if unreadable).
pub fn subfolders(dir: &Path) -> Vec<(String, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    // The entry's type from the listing; a link (or an unknown type) is followed.
    let is_dir = |e: &std::fs::DirEntry| match e.file_type() {
        Ok(t) if t.is_dir() => true,
        Ok(t) if !t.is_symlink() => false,
        _ => e.path().is_dir(),
    };
    let mut found: Vec<(String, PathBuf)> = entries
        .filter_map(|e| e.ok())
        .filter(is_dir)
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .filter(|(name, _)| !name.starts_with('.'))
        .collect();
    found.sort();
    found
}

impl fmt::Display for Sequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.benchmark_folder, self.split) {
            (Some(benchmark), Some(split)) => write!(f, "{benchmark}/{split}/{}", self.name),
            _ => f.write_str(&self.name),
        }
    }
}

#[cfg(test)]
mod tests;

//! The sequences and detection files of `mottrack tune`, found as `mottrack run` finds them:
//! `--mot-dir`, `--benchmark/--split`, the data-root split of the `--seq`/`--val-seq` names,
//! or the bundled benchmark; each sequence's Deep SORT `.npy` from the data root (or
//! `--detections`), else, for a base config without appearance features, its `det/det.txt`.

use crate::cli::Common;
use anyhow::{Result, bail};
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::{Benchmark, Split};
use mottrack_data::mot::catalog::{BUNDLED, DataRoot, Sequence};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The options of `tune` that choose its data (as `run`'s do).
pub struct Selection {
    pub mot_dir: Option<PathBuf>,
    pub detections: Option<PathBuf>,
    pub benchmark: Option<String>,
    pub split: Option<Split>,
    pub sequences: Vec<String>,
    pub val_sequences: Vec<String>,
}

/// What a tuning run reads.
pub struct TuneInputs {
    /// The tuning sequences, sorted by name.
    pub tuning: Vec<Sequence>,
    /// The validation sequences (`--val-seq`), sorted by name.
    pub validation: Vec<Sequence>,
    /// Each sequence's detection file: a `.npy`, or a `det/det.txt`.
    pub detections: BTreeMap<String, PathBuf>,
    /// The evaluation rules `--benchmark` names (else they follow the sequence names).
    pub rules: Option<Benchmark>,
}

/// Finds the inputs of `args`; `needs_features`: the base config reads appearance features
/// (no det.txt fallback then).
pub fn find(args: &Selection, common: &Common, needs_features: bool) -> Result<TuneInputs> {
    if let Some(name) = args.sequences.iter().find(|s| args.val_sequences.contains(s)) {
        bail!("{name} is given as both --seq and --val-seq");
    }
    if args.split == Some(Split::ValHalf) {
        bail!("--split val-half: tune tracks whole sequences; tune on --split train");
    }
    // As `eval`: with --mot-dir, --benchmark names the rules only.
    let rules = args.benchmark.as_deref().and_then(Benchmark::from_name);
    if let (Some(_), Some(name), None) = (&args.mot_dir, &args.benchmark, rules) {
        bail!("--benchmark {name}: with --mot-dir it names the rules, one of MOT15, MOT16, MOT17, MOT20");
    }
    let root = DataRoot::new(&common.data);
    let all = candidates(args, &root)?;
    let pick = |names: &[String]| -> Result<Vec<Sequence>> {
        let mut chosen = Vec::new();
        for name in names {
            let found: Vec<&Sequence> = all.iter().filter(|s| &s.name == name).collect();
            if found.is_empty() {
                let known = all.iter().map(|s| s.name.as_str());
                let hint =
                    mottrack_data::mot::suggest::did_you_mean(&mottrack_data::mot::suggest::nearest(name, known));
                bail!("sequence {name} is not one of the sequences with gt/gt.txt chosen{hint}");
            }
            chosen.extend(found.into_iter().cloned());
        }
        chosen.sort_by(|a, b| a.name.cmp(&b.name));
        chosen.dedup_by(|a, b| a.name == b.name);
        Ok(chosen)
    };
    let tuning = if args.sequences.is_empty() {
        all.iter().filter(|s| !args.val_sequences.contains(&s.name)).cloned().collect()
    } else {
        pick(&args.sequences)?
    };
    if tuning.is_empty() {
        bail!("no tuning sequences left: every sequence with gt/gt.txt is a --val-seq");
    }
    let validation = pick(&args.val_sequences)?;
    let mut detections = BTreeMap::new();
    let mut missing = Vec::new();
    for sequence in tuning.iter().chain(&validation) {
        match detection_file(args, &root, sequence, needs_features) {
            Ok(path) => {
                detections.insert(sequence.name.clone(), path);
            }
            Err(looked) => missing.push(format!(
                "{}: no feature file ({}); the base config needs appearance features ({})",
                sequence.name,
                looked.iter().map(|p| p.shown().to_string()).collect::<Vec<_>>().join(", "),
                mottrack_data::mot::catalog::DATA_DOC_SECTION
            )),
        }
    }
    if !missing.is_empty() {
        bail!("{}", missing.join("\nerror: "));
    }
    Ok(TuneInputs { tuning, validation, detections, rules })
}

/// Every sequence with gt that the options can choose from, sorted by name.
fn candidates(args: &Selection, root: &DataRoot) -> Result<Vec<Sequence>> {
    let names: Vec<String> = args.sequences.iter().chain(&args.val_sequences).cloned().collect();
    if let Some(dir) = &args.mot_dir {
        return Ok(mottrack_data::mot::sequences::with_gt(dir, &names, args.split)?);
    }
    let with_gt =
        |sequences: Vec<Sequence>| -> Vec<Sequence> { sequences.into_iter().filter(Sequence::has_gt).collect() };
    if let Some(benchmark) = &args.benchmark {
        return Ok(with_gt(root.split(benchmark, args.split.unwrap_or(Split::Train))?));
    }
    if names.is_empty() {
        return Ok(with_gt(root.split(BUNDLED, args.split.unwrap_or(Split::Train))?));
    }
    let mut found = Vec::new();
    for name in &names {
        found.extend(root.find(name)?.into_iter().filter(|s| args.split.is_none_or(|x| s.split == Some(x))));
    }
    let split_of = |s: &Sequence| s.dir.parent().map(Path::to_path_buf);
    if let (Some(first), Some(other)) =
        (found.first(), found.iter().find(|s| found.first().is_some_and(|f| split_of(f) != split_of(s))))
    {
        bail!(
            "{} and {} lie in different split folders; tune on one split (or pass --mot-dir)",
            first.name,
            other.name
        );
    }
    // A name that is the start of others means all of them; the split folder's gt decides.
    let expanded: Vec<String> = found.iter().map(|s| s.name.clone()).collect();
    match found.first().and_then(split_of) {
        Some(dir) => Ok(mottrack_data::mot::sequences::with_gt(&dir, &expanded, args.split)?),
        None => Ok(Vec::new()),
    }
}

/// A sequence's detection file, or the paths looked at when there is none.
fn detection_file(
    args: &Selection,
    root: &DataRoot,
    sequence: &Sequence,
    needs_features: bool,
) -> std::result::Result<PathBuf, Vec<PathBuf>> {
    let candidates = match &args.detections {
        Some(dir) => vec![dir.join(format!("{}.npy", sequence.name))],
        None => root.feature_candidates(sequence),
    };
    if let Some(found) = candidates.iter().find(|p| p.is_file()) {
        return Ok(found.clone());
    }
    // As `run`: a tracker without appearance features reads det/det.txt where there is no
    // `.npy`, whether or not --detections names a folder.
    if needs_features {
        return Err(candidates);
    }
    Ok(mottrack_data::mot::det_txt::path(&sequence.dir))
}

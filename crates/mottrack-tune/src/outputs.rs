//! The files a search leaves in `--out`: `best.toml` (one objective) or `front/trial-<id>.toml`
//! (the Pareto front), `per-sequence/<SEQ>.toml` (with `--per-sequence`) and `trials.csv`.
//! Each config file is a complete tracker config that `mottrack run --config` runs to the
//! numbers reported for it; its comment lines say where it came from.

use crate::error::{Result, TuneError};
use crate::journal::{Header, TrialRecord};
use crate::leaderboard::{Ranking, rank, trials_csv};
use crate::objective::Objective;
use crate::search::{record_values, trial_name};
use crate::space::{Space, config_text};
use crate::trial::value;
use mottrack_data::io::atomic::write_atomic;
use std::path::{Path, PathBuf};

/// The longest sequence list a config file's comment names in full, in bytes.
const MAX_NAMES_SHOWN: usize = 4096;

/// The config file of a trial, with comments naming the search and the scores.
pub(crate) fn trial_config(
    space: &Space,
    header: &Header,
    objectives: &[Objective],
    record: &TrialRecord,
    sequence: Option<&str>,
) -> Result<String> {
    let config = space.apply(&record_values(space, record)?, &trial_name(space, record.trial))?;
    let fields = match sequence {
        Some(name) => record.scores.sequences.get(name).cloned().unwrap_or_default(),
        None => record.scores.combined.clone(),
    };
    let scores: Vec<String> =
        objectives.iter().map(|o| format!("{} = {}", o.field, value(&fields, &o.field))).collect();
    let params: Vec<String> = space
        .params
        .iter()
        .map(|p| format!("{} = {}", p.path, record.params.get(&p.path).map(|v| v.to_string()).unwrap_or_default()))
        .collect();
    let over = match sequence {
        Some(name) => name.to_string(),
        None => {
            // Thousands of long names would make a comment line that config readers refuse.
            let names = header.sequences.join(", ");
            if names.len() <= MAX_NAMES_SHOWN {
                format!("COMBINED over {names}")
            } else {
                format!("COMBINED over {} sequences, listed in trials.csv", header.sequences.len())
            }
        }
    };
    Ok(format!(
        "# mottrack tune: trial {} of {} (base {}, {} sampler, seed {})\n# {} ({over})\n# parameters: {}\n{}",
        record.trial,
        header.space_origin,
        space.base,
        header.sampler,
        header.seed,
        scores.join(", "),
        params.join(", "),
        config_text(&config)?
    ))
}

/// Writes the outputs; returns the files written.
pub fn write(
    out: &Path,
    space: &Space,
    header: &Header,
    objectives: &[Objective],
    records: &[TrialRecord],
    ranking: &Ranking,
    per_sequence: bool,
) -> Result<Vec<PathBuf>> {
    // Every file is made, and every path checked, before anything is written.
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    let front = out.join("front");
    if objectives.len() == 1 {
        if let Some(&best) = ranking.front.first() {
            files.push((out.join("best.toml"), trial_config(space, header, objectives, &records[best], None)?));
        }
    } else {
        refuse_special(&front, true)?;
        for &index in &ranking.front {
            let record = &records[index];
            let text = trial_config(space, header, objectives, record, None)?;
            files.push((front.join(format!("trial-{}.toml", record.trial)), text));
        }
    }
    if per_sequence {
        refuse_special(&out.join("per-sequence"), true)?;
        for name in &header.sequences {
            let ranking = rank(records, &objectives[..1], Some(name));
            if let Some(&best) = ranking.front.first() {
                let text = trial_config(space, header, &objectives[..1], &records[best], Some(name))?;
                files.push((out.join("per-sequence").join(format!("{name}.toml")), text));
            }
        }
    }
    let params: Vec<String> = space.params.iter().map(|p| p.path.clone()).collect();
    files.push((out.join("trials.csv"), trials_csv(header, &params, objectives, records)));
    for (path, _) in &files {
        refuse_special(path, false)?;
    }
    if objectives.len() > 1
        && let Ok(entries) = std::fs::read_dir(&front)
    {
        for entry in entries.flatten() {
            if entry.path().extension().is_some_and(|e| e == "toml") {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
    let mut written = Vec::new();
    for (path, text) in files {
        write_atomic(&path, text.as_bytes()).map_err(TuneError::Output)?;
        written.push(path);
    }
    Ok(written)
}

/// An output path that exists must be a regular file (`folder`: a folder), never a link, a
/// FIFO or a device: one is refused, as the folder lock refuses them, and left alone.
fn refuse_special(path: &Path, folder: bool) -> Result<()> {
    let Ok(metadata) = std::fs::symlink_metadata(path) else { return Ok(()) };
    let kind = metadata.file_type();
    if (folder && kind.is_dir()) || (!folder && kind.is_file()) {
        return Ok(());
    }
    Err(TuneError::NotAFile {
        path: path.to_path_buf(),
        what: mottrack_data::io::entry::what_is(&kind),
        expected: if folder { "folder" } else { "regular file" },
        fix: "remove it, or give another --out",
    })
}

//! `mottrack postprocess`: a config's `[postprocess]` stage (linear gap interpolation and/or
//! GSI smoothing) applied to result files already written, by `mottrack run` or by another
//! tool, into a new results folder `<out>/<config name>/`, with the rules of `run`'s
//! results folders: the folder is locked for the command, one holding another config's
//! results is refused unless `force`, every file is written atomically, and the config's
//! `config.toml` goes beside the results. Every input is read and checked before anything
//! is written; the rows come out as `run` writes them
//! ([`mottrack_track::postprocess::postprocess_rows`]), so post-processing a `run` result
//! gives, byte for byte, what `run` writes with the stage on.

use crate::error::{InputProblem, RunError};
use crate::jobs::{Commit, sync_in_place};
use crate::plan::{UnusedOnError, canonical_or_planned};
use crate::results::{
    CONFIG_FILE, clear_results, foreign_results, found_config, holds_config, holds_other_results, result_names_of,
};
use mottrack_core::error::InputError;
use mottrack_data::io::atomic::{AtomicFile, WriteError, remove_stale_temporaries, write_atomic};
use mottrack_data::io::lock::lock_folder;
use mottrack_data::mot::catalog::Sequence;
use mottrack_data::mot::parse::{FileKind, FrameTable, Row, read};
use mottrack_data::mot::rows::ResultRow;
use mottrack_track::config::VariantConfig;
use mottrack_track::postprocess::{PostprocessedRows, postprocess_rows};
use rayon::prelude::*;
use std::path::PathBuf;

/// Result files `postprocess` flushes at once.
const IO_THREADS: usize = 8;

/// The size of the pieces a result file's text is formatted in (the file's buffer gathers
/// them).
const TEXT_CHUNK: usize = 4096;

/// What to post-process.
#[derive(Debug, Clone)]
pub struct PostprocessRequest {
    /// Each result file with its sequence, whose `seqinfo.ini` length bounds the file's
    /// frames (as the evaluator reads it). The output file is `<SEQ>.txt`.
    pub files: Vec<(Sequence, PathBuf)>,
    /// The config whose `[postprocess]` table is applied; its name is the output folder.
    pub config: VariantConfig,
    /// The results folder: the files go to `<out_dir>/<config name>/<SEQ>.txt`.
    pub out_dir: PathBuf,
    /// Replace a folder holding results of another config.
    pub force: bool,
}

/// One file written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Postprocessed {
    /// The sequence's name.
    pub sequence: String,
    /// The result file written.
    pub path: PathBuf,
    /// Rows read.
    pub rows_in: usize,
    /// Rows written.
    pub rows_out: usize,
}

/// What [`postprocess`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PostprocessReport {
    /// The folder written, `<out_dir>/<config name>`.
    pub folder: PathBuf,
    /// One entry per file, in request order.
    pub written: Vec<Postprocessed>,
    /// Temporary files that killed runs had left there, removed (path, pid).
    pub removed_temporaries: Vec<(PathBuf, u32)>,
}

/// Applies `request.config`'s `[postprocess]` stage to every file of `request` (see the
/// module documentation). Nothing is written when a check fails: a config with neither step
/// on, an output folder that is an input folder, an input that is missing or invalid (all of
/// them listed, each naming its file and line), a folder of another config without `force`.
/// Runs on the caller's rayon pool; the output does not depend on its size.
pub fn postprocess(request: &PostprocessRequest) -> Result<PostprocessReport, RunError> {
    let config = &request.config;
    if !config.config.postprocess.needs_all_rows() {
        return Err(RunError::NoPostprocessing(config.name().to_string()));
    }
    let mut names = std::collections::BTreeSet::new();
    for (sequence, _) in &request.files {
        if let Err(reason) = mottrack_data::mot::catalog::sequence_name(&sequence.name) {
            return Err(RunError::BadSequenceName { name: sequence.name.clone(), reason });
        }
        if !names.insert(&sequence.name) {
            return Err(RunError::SharedSequence(sequence.name.clone()));
        }
    }
    let folder = request.out_dir.join(config.name());
    let planned = canonical_or_planned(&folder);
    for (_, path) in &request.files {
        if let Some(input) = path.parent()
            && canonical_or_planned(input) == planned
        {
            return Err(RunError::OutIsInput { folder: folder.clone(), input: path.clone() });
        }
    }
    let mut lock = UnusedOnError(Some(lock_folder(&request.out_dir, "mottrack postprocess")?));
    let read: Vec<Result<Vec<ResultRow>, InputError>> =
        request.files.par_iter().map(|(sequence, path)| read_rows(sequence, path)).collect();
    let mut problems = Vec::new();
    let mut tables = Vec::new();
    for outcome in read {
        match outcome {
            Ok(rows) => tables.push(rows),
            Err(error) => problems.push(InputProblem::Invalid(error)),
        }
    }
    if !problems.is_empty() {
        return Err(RunError::Inputs { problems, others: false });
    }
    let outputs: Vec<PostprocessedRows> = tables
        .par_iter()
        .map(|rows| postprocess_rows(rows, &config.config).expect("a step is on (checked above)"))
        .collect();
    let sequences: Vec<Sequence> = request.files.iter().map(|(s, _)| s.clone()).collect();
    let names = result_names_of(&sequences);
    if holds_other_results(found_config(&folder, config.text()), &folder, &names) {
        if !request.force {
            return Err(RunError::MixedResults(folder));
        }
        let foreign = foreign_results(&folder, &names);
        if !foreign.is_empty() {
            return Err(RunError::ForeignResults { dir: folder, files: foreign });
        }
        clear_results(&folder, &names)?;
    }
    let mut targets: Vec<&str> = names.iter().map(String::as_str).collect();
    targets.push(CONFIG_FILE);
    let removed_temporaries = remove_stale_temporaries(&folder, &targets);
    let config_path = folder.join(CONFIG_FILE);
    let current = holds_config(&folder, config.text());
    // As `run` writes: result files flushed and renamed side by side, up to IO_THREADS at a
    // time (the last of each batch on this thread, the others on I/O threads), and a
    // config.toml that holds the config's text already flushed in place at the same time.
    let files: Vec<(PathBuf, &PostprocessedRows)> = request
        .files
        .iter()
        .zip(&outputs)
        .map(|((sequence, _), rows)| (folder.join(format!("{}.txt", sequence.name)), rows))
        .collect();
    let (committed, in_place) = std::thread::scope(|io| {
        let sync = current
            .then(|| std::thread::Builder::new().spawn_scoped(io, || sync_in_place(&config_path)).ok())
            .flatten();
        let mut committed = Ok(());
        for batch in files.chunks(IO_THREADS) {
            let Some(((last, last_rows), others)) = batch.split_last() else { continue };
            let commits: Vec<Commit<'_>> =
                others.iter().map(|(path, rows)| Commit::start(io, move || write_rows(path, rows))).collect();
            let here = write_rows(last, last_rows);
            committed = commits.into_iter().map(Commit::join).chain([here]).collect::<Result<(), _>>();
            if committed.is_err() {
                break;
            }
        }
        (committed, sync.is_some_and(|sync| sync.join().is_ok_and(|synced| synced.is_ok())))
    });
    committed?;
    let written = request
        .files
        .iter()
        .zip(&outputs)
        .zip(&tables)
        .map(|(((sequence, _), out), rows)| Postprocessed {
            sequence: sequence.name.clone(),
            path: folder.join(format!("{}.txt", sequence.name)),
            rows_in: rows.len(),
            rows_out: out.len(),
        })
        .collect();
    // Else config.toml, once the result files are in place.
    if !in_place {
        write_atomic(&config_path, config.text().as_bytes())
            .map_err(|reason| RunError::ConfigCopy { variant: config.name().to_string(), reason })?;
    }
    // Written: the lock file goes when the lock is released, the folders stay.
    drop(lock.0.take());
    Ok(PostprocessReport { folder, written, removed_temporaries })
}

/// Writes the text of `rows` to `path` atomically, formatted piece by piece into the file.
fn write_rows(path: &std::path::Path, rows: &PostprocessedRows) -> Result<(), WriteError> {
    let mut file = AtomicFile::create(path)?;
    rows.write_text(TEXT_CHUNK, |piece| file.write_all(piece.as_bytes()))?;
    file.commit()
}

/// The rows of the result file `path` of `sequence`, in file order, read as the evaluator
/// reads them (its errors name the file and line); a negative id, or an id twice in one
/// frame (which the evaluator refuses), is refused: the first such row in file order.
fn read_rows(sequence: &Sequence, path: &std::path::Path) -> Result<Vec<ResultRow>, InputError> {
    let table = read(path, FileKind::Tracker, &sequence.name, sequence.info.length)?;
    let repeated = first_repeated_id(&table);
    let convert = |row: &Row| {
        let id = u64::try_from(row.id).map_err(|_| {
            InputError::line(path, row.line as usize, format!("id {} is negative; track ids are 0 or more", row.id))
        })?;
        if repeated == Some(row.line) {
            return Err(InputError::line(
                path,
                row.line as usize,
                format!(
                    "sequence {}, frame {}: the same id more than once in a single timestep (id {id}), \
                     which mottrack eval refuses",
                    sequence.name, row.frame
                ),
            ));
        }
        Ok(ResultRow { frame: row.frame, id, tlwh: row.tlwh })
    };
    let mut rows = Vec::with_capacity(table.rows.len());
    // The table groups rows by frame; a file written in frame order keeps its order.
    if table.rows.is_sorted_by_key(|r| r.line) {
        for row in &table.rows {
            rows.push(convert(row)?);
        }
    } else {
        let mut by_line: Vec<&Row> = table.rows.iter().collect();
        by_line.sort_by_key(|r| r.line);
        for row in by_line {
            rows.push(convert(row)?);
        }
    }
    Ok(rows)
}

/// The line of the first row (in file order) whose id an earlier row of its frame has.
fn first_repeated_id(table: &FrameTable) -> Option<u32> {
    let mut first: Option<u32> = None;
    let mut ids: Vec<(i64, u32)> = Vec::new();
    for t in 0..table.num_frames() {
        let frame = table.frame(t);
        if frame.len() < 2 {
            continue;
        }
        ids.clear();
        ids.extend(frame.iter().map(|r| (r.id, r.line)));
        ids.sort_unstable();
        for pair in ids.windows(2) {
            if pair[0].0 == pair[1].0 && first.is_none_or(|line| pair[1].1 < line) {
                first = Some(pair[1].1);
            }
        }
    }
    first
}

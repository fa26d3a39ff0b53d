//! Running a search: score the base config, open (or resume) the journal, decide the trials
//! of this shard with the sampler, and run every pending (trial, sequence) job in the current
//! rayon pool. A trial is journaled as soon as its last sequence is scored.

use crate::data::TuneSequence;
use crate::error::{Result, TuneError};
use crate::journal::{self, Header, Scores, TrialRecord, Writer};
use crate::objective::{Objective, parse_objectives};
use crate::sampler::{SamplerKind, grid_values, random_values};
use crate::space::Space;
use crate::{tpe, trial};
use mottrack_eval::Metrics;
use mottrack_eval::Workspace;
use mottrack_track::config::TrackerConfig;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Trials of a random or tpe search when `--trials` is not given.
pub const DEFAULT_TRIALS: u64 = 50;

/// How to search.
#[derive(Debug, Clone)]
pub struct Settings {
    pub sampler: SamplerKind,
    /// Trials of the whole search (all shards); `None`: the whole grid, or [`DEFAULT_TRIALS`].
    pub trials: Option<u64>,
    pub seed: u64,
    /// Trials per tpe batch (part of the search's identity: it changes what tpe draws).
    pub tpe_batch: u64,
    /// `HOTA,IDF1,-IDSW`.
    pub objectives: String,
    /// This process's shard `(index, count)`.
    pub shard: (u64, u64),
    pub journal: PathBuf,
}

/// What a search found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The journal's header.
    pub header: Header,
    pub objectives: Vec<Objective>,
    /// Every finished trial of the journal, by id.
    pub records: Vec<TrialRecord>,
    /// Trials run now.
    pub ran: u64,
    /// Trials found finished in the journal.
    pub reused: u64,
    /// Whether the journal ended in a torn line (ignored).
    pub torn: bool,
}

/// Called after every finished trial with (trials done in this shard, the record).
pub type OnTrial<'a> = &'a (dyn Fn(u64, &TrialRecord) + Sync);

/// The config name of trial `id`.
pub fn trial_name(space: &Space, id: u64) -> String {
    format!("{}-t{id}", space.base_name)
}

/// The parameters of a record, in [`Space::params`] order.
pub fn record_values(space: &Space, record: &TrialRecord) -> Result<Vec<toml::Value>> {
    space
        .params
        .iter()
        .map(|param| {
            let value = record
                .params
                .get(&param.path)
                .ok_or_else(|| TuneError::MissingValue { trial: record.trial, param: param.path.clone() })?;
            serde_json::from_value::<toml::Value>(value.clone()).map_err(|e| TuneError::BadValue {
                trial: record.trial,
                param: param.path.clone(),
                value: value.to_string(),
                reason: e,
            })
        })
        .collect()
}

fn params_json(space: &Space, values: &[toml::Value]) -> serde_json::Map<String, serde_json::Value> {
    space
        .params
        .iter()
        .zip(values)
        .map(|(p, v)| (p.path.clone(), serde_json::to_value(v).unwrap_or(serde_json::Value::Null)))
        .collect()
}

/// Scores one config on every sequence (in parallel) and combines them.
pub fn score_config(config: &TrackerConfig, data: &[TuneSequence]) -> Result<Scores> {
    let per: Vec<Metrics> = data
        .par_iter()
        .map_init(Workspace::new, |work, sequence| trial::score(sequence, config, work))
        .collect::<Result<_>>()?;
    let names: Vec<&str> = data.iter().map(|s| s.name.as_str()).collect();
    Ok(trial::scores(&names, &per))
}

/// Runs (or resumes) the search of `space` on `data` (sorted by name) in the current pool.
pub fn search(space: &Space, data: &[TuneSequence], settings: &Settings, on_trial: OnTrial<'_>) -> Result<Outcome> {
    let (shard, shards) = settings.shard;
    let base = TrackerConfig::from_toml(&space.base_text, "the base config").map_err(TuneError::config)?;
    let base_scores = score_config(&base, data)?;
    let known: Vec<String> = base_scores.combined.keys().cloned().collect();
    let objectives = parse_objectives(&settings.objectives, &known)?;
    let header = Header {
        mottrack_tune: journal::VERSION,
        space_origin: space.origin.clone(),
        space: space.text.clone(),
        base_config: space.base_text.clone(),
        sampler: settings.sampler.name().to_string(),
        seed: settings.seed,
        tpe_batch: settings.tpe_batch,
        objectives: objectives.iter().map(Objective::label).collect(),
        sequences: data.iter().map(|s| s.name.clone()).collect(),
        shard: [shard, shards],
        base_scores,
    };

    let (writer, mut records, torn) = match journal::read(&settings.journal)? {
        Some(contents) => {
            if let Some(what) = contents.header.difference(&header, false) {
                return Err(TuneError::OtherSearch { journal: settings.journal.clone(), differs: what });
            }
            (Writer::append(&settings.journal, contents.complete_len)?, contents.records, contents.torn)
        }
        None => (Writer::create(&settings.journal, &header)?, Default::default(), false),
    };
    let writer = Mutex::new(writer);
    let reused = records.len() as u64;

    // The ids of this shard, in order.
    let total = match settings.sampler {
        SamplerKind::Grid => {
            let size = space.grid_size()?;
            settings.trials.map_or(size, |t| t.min(size))
        }
        _ => settings.trials.unwrap_or(DEFAULT_TRIALS),
    };
    let ids: Vec<u64> = (0..total).filter(|k| k % shards == shard).collect();
    let done = AtomicUsize::new(ids.iter().filter(|id| records.contains_key(id)).count());
    let mut ran = 0;
    let names: Vec<&str> = data.iter().map(|s| s.name.as_str()).collect();
    let mut run = |batch: Vec<(u64, Vec<toml::Value>)>, records: &mut std::collections::BTreeMap<u64, TrialRecord>| {
        let mut pending = Vec::new();
        for (id, values) in batch {
            if let Some(record) = records.get(&id) {
                if record_values(space, record)? != values {
                    return Err(TuneError::OtherParameters { journal: settings.journal.clone(), trial: id });
                }
                continue;
            }
            let config = space.apply(&values, &trial_name(space, id)).map_err(|e| TuneError::TrialConfig {
                trial: id,
                params: format!("{:?}", params_json(space, &values)),
                reason: Box::new(e),
            })?;
            pending.push((id, values, config));
        }
        ran += pending.len() as u64;
        for record in run_batch(space, data, &names, &pending, &writer, &done, on_trial)? {
            records.insert(record.trial, record);
        }
        Ok(())
    };

    match settings.sampler {
        SamplerKind::Grid => run(ids.iter().map(|&k| (k, grid_values(space, k))).collect(), &mut records)?,
        SamplerKind::Random => {
            run(ids.iter().map(|&k| (k, random_values(space, settings.seed, k))).collect(), &mut records)?
        }
        SamplerKind::Tpe => {
            // Shard I runs its own stream (seed + I) over local indices j: trial id j * N + I.
            let stream = settings.seed.wrapping_add(shard);
            let local = ids.len() as u64;
            let startup = tpe::STARTUP_TRIALS.min(local);
            let id_of = |j: u64| j * shards + shard;
            run((0..startup).map(|j| (id_of(j), random_values(space, stream, j))).collect(), &mut records)?;
            let mut start = startup;
            let mut batch_index = 0;
            while start < local {
                let count = settings.tpe_batch.min(local - start);
                let history: Vec<(Vec<toml::Value>, f64)> = (0..start)
                    .map(|j| {
                        let record = records.get(&id_of(j)).expect("earlier batches are finished");
                        let value = trial::value(&record.scores.combined, &objectives[0].field);
                        Ok((record_values(space, record)?, objectives[0].score(value)))
                    })
                    .collect::<Result<_>>()?;
                let drawn = tpe::batch(space, &history, stream, batch_index, count as usize)?;
                run((start..start + count).map(id_of).zip(drawn).collect(), &mut records)?;
                start += count;
                batch_index += 1;
            }
        }
    }
    Ok(Outcome { header, objectives, records: records.into_values().collect(), ran, reused, torn })
}

/// Runs `trials` on every sequence: all (trial, sequence) jobs in one parallel iterator; the
/// worker that scores a trial's last sequence combines it and appends it to the journal.
fn run_batch(
    space: &Space,
    data: &[TuneSequence],
    names: &[&str],
    trials: &[(u64, Vec<toml::Value>, TrackerConfig)],
    writer: &Mutex<Writer>,
    done: &AtomicUsize,
    on_trial: OnTrial<'_>,
) -> Result<Vec<TrialRecord>> {
    let per_trial = data.len();
    let slots: Vec<Mutex<Vec<Option<Metrics>>>> = trials.iter().map(|_| Mutex::new(vec![None; per_trial])).collect();
    let remaining: Vec<AtomicUsize> = trials.iter().map(|_| AtomicUsize::new(per_trial)).collect();
    let finished = Mutex::new(Vec::with_capacity(trials.len()));
    let jobs: Vec<(usize, usize)> = (0..trials.len()).flat_map(|t| (0..per_trial).map(move |s| (t, s))).collect();
    jobs.par_iter()
        .map_init(Workspace::new, |work, &(t, s)| -> Result<()> {
            let (id, values, config) = &trials[t];
            let metrics = trial::score(&data[s], config, work)?;
            lock(&slots[t])[s] = Some(metrics);
            if remaining[t].fetch_sub(1, Ordering::AcqRel) == 1 {
                let per: Vec<Metrics> =
                    lock(&slots[t]).iter_mut().map(|m| m.take().expect("every sequence scored")).collect();
                let record =
                    TrialRecord { trial: *id, params: params_json(space, values), scores: trial::scores(names, &per) };
                lock(writer).record(&record)?;
                let count = done.fetch_add(1, Ordering::AcqRel) as u64 + 1;
                on_trial(count, &record);
                lock(&finished).push(record);
            }
            Ok(())
        })
        .collect::<Result<Vec<()>>>()?;
    let mut finished = finished.into_inner().unwrap_or_else(|e| e.into_inner());
    finished.sort_by_key(|r| r.trial);
    Ok(finished)
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|e| e.into_inner())
}

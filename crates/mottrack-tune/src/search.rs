//! Running a search: lock the journal, score the base config, open (or resume) the journal,
//! then decide the trials of this shard with the sampler one by one, as the current rayon
//! pool's workers become free for their (trial, sequence) jobs; nothing is enumerated up
//! front. A trial is journaled as soon as its last sequence is scored, and no trial starts
//! (and no tpe trial is drawn) after the deadline.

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
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Trials of a random or tpe search when `--trials` is not given.
pub const DEFAULT_TRIALS: u64 = 50;

/// The most trials of one search (`--trials`, or a whole grid).
pub const MAX_TRIALS: u64 = 1_000_000;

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
    /// No trial starts after this moment (`--time-budget`); trials in flight finish.
    pub deadline: Option<Instant>,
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
    /// Whether the deadline stopped the search before all its trials ran.
    pub stopped_by_deadline: bool,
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

/// The trials of the whole search (all shards): `--trials` (capping a grid), else the whole
/// grid (refused when it has more than [`MAX_TRIALS`] points) or [`DEFAULT_TRIALS`].
pub fn total_trials(space: &Space, settings: &Settings) -> Result<u64> {
    match settings.sampler {
        SamplerKind::Grid => {
            let size = space.grid_size()?;
            match settings.trials {
                Some(trials) => Ok(u64::try_from(size).map_or(trials, |size| trials.min(size))),
                None if size <= u128::from(MAX_TRIALS) => Ok(size as u64),
                None => Err(TuneError::GridTooLarge { origin: space.origin.clone(), points: size, max: MAX_TRIALS }),
            }
        }
        _ => Ok(settings.trials.unwrap_or(DEFAULT_TRIALS)),
    }
}

/// The number of trials of shard `(index, count)` among `total`: the ids `k < total` with
/// `k mod count == index`.
pub fn shard_trials(total: u64, (index, count): (u64, u64)) -> u64 {
    if total > index { (total - index - 1) / count.max(1) + 1 } else { 0 }
}

/// Runs (or resumes) the search of `space` on `data` (sorted by name) in the current pool.
/// Trials are decided one at a time as workers become free, so memory holds the trials in
/// flight and the finished records, whatever `--trials` or the grid's size.
pub fn search(space: &Space, data: &[TuneSequence], settings: &Settings, on_trial: OnTrial<'_>) -> Result<Outcome> {
    let total = total_trials(space, settings)?;
    if data.is_empty() {
        return Err(TuneError::NoSequences);
    }
    // The journal is this search's alone from here on; another fails at once.
    let locked = journal::lock(&settings.journal)?;
    let written = std::cell::Cell::new(false);
    let outcome = search_locked(space, data, settings, on_trial, total, locked.file, &written);
    if outcome.is_err() && !written.get() && locked.created {
        // A search refused before its header leaves no journal it created.
        let _ = std::fs::remove_file(&settings.journal);
    }
    outcome
}

/// [`search`] with the journal locked; `written` is set once the journal is written to.
fn search_locked(
    space: &Space,
    data: &[TuneSequence],
    settings: &Settings,
    on_trial: OnTrial<'_>,
    total: u64,
    file: std::fs::File,
    written: &std::cell::Cell<bool>,
) -> Result<Outcome> {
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
        params: space.params.iter().map(|p| p.path.clone()).collect(),
        base_scores,
    };
    let path = &settings.journal;
    let (writer, mut records, torn) = match journal::read_file(&file, path)? {
        Some(contents) => {
            if let Some(what) = contents.header.difference(&header, false) {
                return Err(TuneError::OtherSearch { journal: path.clone(), differs: what });
            }
            (Writer::resume(file, path, &contents)?, contents.records, contents.torn)
        }
        None => (Writer::start(file, path, &header)?, Default::default(), false),
    };
    written.set(true);
    let in_shard = |id: u64| id < total && id % shards == shard;
    let runner = Runner {
        space,
        data,
        names: data.iter().map(|s| s.name.as_str()).collect(),
        journal: path,
        writer: Mutex::new(writer),
        done: AtomicU64::new(records.keys().filter(|&&id| in_shard(id)).count() as u64),
        ran: AtomicU64::new(0),
        stopped: AtomicBool::new(false),
        deadline: settings.deadline,
        on_trial,
    };
    let reused = records.len() as u64;
    // The ids of this shard, in order: shard, shard + N, ... below total.
    let ids = (shard..total).step_by(usize::try_from(shards).unwrap_or(usize::MAX));
    match settings.sampler {
        SamplerKind::Grid => runner.run(ids.map(|k| (k, grid_values(space, k))), &mut records)?,
        SamplerKind::Random => runner.run(ids.map(|k| (k, random_values(space, settings.seed, k))), &mut records)?,
        SamplerKind::Tpe => {
            // Shard I runs its own stream (seed + I) over local indices j: trial id j * N + I.
            let stream = settings.seed.wrapping_add(shard);
            let local = shard_trials(total, settings.shard);
            let startup = tpe::STARTUP_TRIALS.min(local);
            let id_of = |j: u64| j * shards + shard;
            let first = (0..startup).map(|j| (id_of(j), random_values(space, stream, j)));
            runner.run(first, &mut records)?;
            let mut start = startup;
            let mut batch_index = 0;
            while start < local && !runner.stopped.load(Ordering::Acquire) {
                // Choosing a batch takes time too: the budget is checked before and while it is drawn.
                if runner.past_deadline() {
                    break;
                }
                let count = settings.tpe_batch.min(local - start);
                let history: Vec<(Vec<toml::Value>, f64)> = (0..start)
                    .map(|j| {
                        let record = records.get(&id_of(j)).expect("earlier batches are finished");
                        let value = trial::value(&record.scores.combined, &objectives[0].field);
                        Ok((record_values(space, record)?, objectives[0].score(value)))
                    })
                    .collect::<Result<_>>()?;
                let go_on = || !runner.past_deadline();
                let drawn = tpe::batch(space, &history, stream, batch_index, count as usize, &go_on)?;
                if (drawn.len() as u64) < count {
                    break; // the budget ran out while the batch was drawn
                }
                runner.run((start..start + count).map(id_of).zip(drawn), &mut records)?;
                start += count;
                batch_index += 1;
            }
        }
    }
    Ok(Outcome {
        header,
        objectives,
        records: records.into_values().collect(),
        ran: runner.ran.load(Ordering::Acquire),
        reused,
        torn,
        // (A deadline met while finished trials are checked again stops nothing that was left.)
        stopped_by_deadline: runner.stopped.load(Ordering::Acquire)
            && runner.done.load(Ordering::Acquire) < shard_trials(total, settings.shard),
    })
}

/// What the workers of a search share.
struct Runner<'a> {
    space: &'a Space,
    data: &'a [TuneSequence],
    names: Vec<&'a str>,
    journal: &'a std::path::Path,
    writer: Mutex<Writer>,
    /// Finished trials of this shard (journal and now).
    done: AtomicU64,
    /// Trials started now.
    ran: AtomicU64,
    /// Whether the deadline kept a trial from starting.
    stopped: AtomicBool,
    deadline: Option<Instant>,
    on_trial: OnTrial<'a>,
}

/// A trial in flight: its config and the metrics of the sequences scored so far.
struct Trial {
    id: u64,
    values: Vec<toml::Value>,
    config: TrackerConfig,
    metrics: Mutex<Vec<Option<Metrics>>>,
    /// Sequences not scored yet.
    remaining: AtomicUsize,
}

/// One (trial, sequence) job, or the error that ends the search.
type Job = Result<(Arc<Trial>, usize)>;

impl Runner<'_> {
    /// Whether the deadline has passed (then no trial may start); notes that it stopped the search.
    fn past_deadline(&self) -> bool {
        let past = self.deadline.is_some_and(|deadline| Instant::now() >= deadline);
        if past {
            self.stopped.store(true, Ordering::Release);
        }
        past
    }

    /// Runs the `trials` (id, parameters) not finished in `records` on every sequence, as
    /// (trial, sequence) jobs pulled by the pool's workers; a trial is decided (its config
    /// built) only when a worker is free for its first sequence, and none is started after
    /// the deadline. The worker that scores a trial's last sequence combines it, appends it to
    /// the journal and `records`.
    fn run(
        &self,
        trials: impl Iterator<Item = (u64, Vec<toml::Value>)> + Send,
        records: &mut BTreeMap<u64, TrialRecord>,
    ) -> Result<()> {
        let finished = Mutex::new(Vec::new());
        let jobs = Jobs { runner: self, trials, records, current: None, next_sequence: 0, ended: false };
        jobs.par_bridge().try_for_each_init(Workspace::new, |work, job| -> Result<()> {
            let (trial, s) = job?;
            let metrics = trial::score(&self.data[s], &trial.config, work)?;
            lock(&trial.metrics)[s] = Some(metrics);
            if trial.remaining.fetch_sub(1, Ordering::AcqRel) == 1 {
                let per: Vec<Metrics> =
                    lock(&trial.metrics).iter_mut().map(|m| m.take().expect("every sequence scored")).collect();
                let record = TrialRecord {
                    trial: trial.id,
                    params: params_json(self.space, &trial.values),
                    scores: trial::scores(&self.names, &per),
                };
                lock(&self.writer).record(&record)?;
                let count = self.done.fetch_add(1, Ordering::AcqRel) + 1;
                (self.on_trial)(count, &record);
                lock(&finished).push(record);
            }
            Ok(())
        })?;
        for record in finished.into_inner().unwrap_or_else(|e| e.into_inner()) {
            records.insert(record.trial, record);
        }
        Ok(())
    }
}

/// The (trial, sequence) jobs of a run, decided lazily.
struct Jobs<'a, I> {
    runner: &'a Runner<'a>,
    trials: I,
    records: &'a BTreeMap<u64, TrialRecord>,
    current: Option<Arc<Trial>>,
    next_sequence: usize,
    ended: bool,
}

impl<I: Iterator<Item = (u64, Vec<toml::Value>)>> Iterator for Jobs<'_, I> {
    type Item = Job;

    fn next(&mut self) -> Option<Job> {
        if self.ended {
            return None;
        }
        if let Some(trial) = &self.current
            && self.next_sequence < self.runner.data.len()
        {
            self.next_sequence += 1;
            return Some(Ok((Arc::clone(trial), self.next_sequence - 1)));
        }
        self.current = None;
        let job = self.next_trial();
        self.ended = !matches!(job, Some(Ok(_)));
        job
    }
}

impl<I: Iterator<Item = (u64, Vec<toml::Value>)>> Jobs<'_, I> {
    /// The first job of the next trial to run: finished trials are checked and skipped.
    fn next_trial(&mut self) -> Option<Job> {
        let runner = self.runner;
        let space = runner.space;
        loop {
            let (id, values) = self.trials.next()?;
            if let Some(record) = self.records.get(&id) {
                match record_values(space, record) {
                    Ok(found) if found == values => continue,
                    Ok(_) => {
                        return Some(Err(TuneError::OtherParameters {
                            journal: runner.journal.to_path_buf(),
                            trial: id,
                        }));
                    }
                    Err(e) => return Some(Err(e)),
                }
            }
            if runner.past_deadline() {
                return None;
            }
            let config = match space.apply(&values, &trial_name(space, id)) {
                Ok(config) => config,
                Err(e) => {
                    return Some(Err(TuneError::TrialConfig {
                        trial: id,
                        params: format!("{:?}", params_json(space, &values)),
                        reason: Box::new(e),
                    }));
                }
            };
            runner.ran.fetch_add(1, Ordering::AcqRel);
            let sequences = runner.data.len();
            let trial = Arc::new(Trial {
                id,
                values,
                config,
                metrics: Mutex::new(vec![None; sequences]),
                remaining: AtomicUsize::new(sequences),
            });
            self.current = Some(Arc::clone(&trial));
            self.next_sequence = 1;
            return Some(Ok((trial, 0)));
        }
    }
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|e| e.into_inner())
}

//! Running a plan's jobs ([`run`]) in parallel on a rayon pool, longest first, each writing
//! its result file as it tracks; reports come back in plan order.

use crate::detections::Detections;
use crate::error::RunError;
use crate::plan::Plan;
use crate::report::{JobError, JobReport};
use crate::results::{CONFIG_FILE, remove_stale_result, result_path};
use mottrack_data::io::atomic::{AtomicFile, WriteError, write_atomic};
use mottrack_data::io::detections::{DetectionStream, FrameSource};
use mottrack_track::TrackerStats;
use mottrack_track::camera::CameraMotion;
use mottrack_track::config::VariantConfig;
use mottrack_track::postprocess::{format_output, result_text};
use mottrack_track::{track_frames_with_camera, track_sequence_with_camera};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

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
    let jobs: Vec<(JobReport, Option<Commit<'scope>>)> = in_order_of(&order, &plan.jobs, |&(c, s, i), jobs_left| {
        let variant = &request.configs[c];
        let name = variant.name();
        let sequence = &request.sequences[s];
        let file = &plan.inputs[i].1;
        bar.message(|| format!("{} / {}", name, sequence.name));
        let mut report = JobReport {
            variant: name.to_string(),
            sequence: sequence.name.clone(),
            frames: sequence.info.length,
            rows: 0,
            ids_written: 0,
            ids_created: 0,
            reidentifications: 0,
            restored: 0,
            seconds: 0.0,
            outcome: Ok(PathBuf::new()),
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
        let camera = plan.camera_motion.get(&s).cloned();
        let tracked = match &**file {
            Detections::Npy(index) => match index.held_stream(variant.features()) {
                Some(stream) => track_into(stream, variant, camera, &path, on_frame),
                None => index.open().map_err(|e| JobError::Track(e.into())).and_then(|source| {
                    let stream = DetectionStream::new(index, &source, variant.features());
                    track_into(stream, variant, camera, &path, on_frame)
                }),
            },
            Detections::Text(file) => track_into(file, variant, camera, &path, on_frame),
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
                let (file, copy, current) = (written.file, &copies[c], plan.folders[c].config_current);
                let finish = move || {
                    let config = request.out_dir.join(name).join(CONFIG_FILE);
                    // A config.toml that holds the variant's text already is flushed in place,
                    // at the same time as the result file.
                    let (committed, in_place) = std::thread::scope(|scope| {
                        let sync = (current && copy.get().is_none())
                            .then(|| std::thread::Builder::new().spawn_scoped(scope, || sync_in_place(&config)).ok())
                            .flatten();
                        let committed = file.commit();
                        (committed, sync.is_some_and(|sync| sync.join().is_ok_and(|synced| synced.is_ok())))
                    });
                    committed?;
                    // Else the variant's config.toml, once its first result file is in place.
                    copy.get_or_init(|| {
                        if in_place || (current && sync_in_place(&config).is_ok()) {
                            return Ok(());
                        }
                        write_atomic(&config, variant.text().as_bytes())
                    });
                    Ok(())
                };
                // A worker with no job left to start commits its own file.
                commit = Some(if jobs_left() { Commit::start(io, finish) } else { Commit::Done(finish()) });
            }
            Err(error) => report.outcome = Err(error),
        }
        (report, commit)
    });
    let reports: Vec<JobReport> = jobs
        .into_iter()
        .zip(&plan.jobs)
        .map(|((mut report, commit), &(c, _, _))| {
            if let Some(Err(error)) = commit.map(Commit::join) {
                report.outcome = Err(JobError::Write(error));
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

/// Flushes the data of the regular file `path` to disk as it is (anything else is an error;
/// its access time, which reading it may have changed, is not waited for).
pub(crate) fn sync_in_place(path: &Path) -> std::io::Result<()> {
    if !std::fs::symlink_metadata(path)?.file_type().is_file() {
        return Err(std::io::ErrorKind::InvalidInput.into());
    }
    mottrack_data::io::entry::open_input(path)?.sync_data()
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
pub(crate) enum Commit<'scope> {
    Thread(std::thread::ScopedJoinHandle<'scope, Result<(), WriteError>>),
    Done(Result<(), WriteError>),
}

impl<'scope> Commit<'scope> {
    /// Runs `finish` on a new I/O thread of `io`, or here when the system refuses a thread.
    pub(crate) fn start(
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
    pub(crate) fn join(self) -> Result<(), WriteError> {
        match self {
            Commit::Thread(handle) => handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            Commit::Done(result) => result,
        }
    }
}

/// Tracks `source` with `variant` and writes the result file `path` into its temporary file
/// (the caller commits it). Without
/// post-processing each frame's rows go to the file as soon as they are tracked, so a job's
/// memory does not grow with the sequence; interpolation needs every row first.
fn track_into(
    source: impl FrameSource,
    variant: &VariantConfig,
    camera: Option<Arc<CameraMotion>>,
    path: &Path,
    on_frame: impl FnMut(u32),
) -> Result<Written, JobError> {
    let config = &variant.config;
    if config.postprocess.needs_all_rows() {
        let output = track_sequence_with_camera(source, config, camera, on_frame).map_err(JobError::Track)?;
        let mut ids = IdSet::default();
        output.rows.iter().for_each(|r| ids.insert(r.id));
        let ids = ids.len();
        let (text, rows) = result_text(&output.rows, config);
        let mut file = AtomicFile::create(path).map_err(JobError::Write)?;
        file.write_all(text.as_bytes()).map_err(JobError::Write)?;
        return Ok(Written { stats: output.stats, rows, ids, file });
    }
    let mut out = AtomicFile::create(path).map_err(JobError::Write)?;
    let mut failed: Option<WriteError> = None;
    let (mut rows, mut ids) = (0, IdSet::default());
    let stats = track_frames_with_camera(source, config, camera, on_frame, |frame| {
        rows += frame.len();
        frame.iter().for_each(|r| ids.insert(r.id));
        if !frame.is_empty() {
            failed = out.write_all(format_output(frame, config.output.format).as_bytes()).err();
        }
        // A failed write (a full disk) ends the job: the rest would not be written either.
        failed.is_none()
    })
    .map_err(JobError::Track)?;
    if let Some(error) = failed {
        return Err(JobError::Write(error));
    }
    Ok(Written { stats, rows, ids: ids.len(), file: out })
}

/// The distinct track ids of a job's rows: a flag per id for the small ids trackers give
/// (counting from 1), a set for any others.
#[derive(Default)]
struct IdSet {
    small: Vec<bool>,
    small_count: usize,
    others: BTreeSet<u64>,
}

impl IdSet {
    /// Ids below this have a flag.
    const SMALL: u64 = 1 << 20;

    fn insert(&mut self, id: u64) {
        if id >= Self::SMALL {
            self.others.insert(id);
            return;
        }
        let k = id as usize;
        if k >= self.small.len() {
            self.small.resize((k + 1).next_power_of_two(), false);
        }
        if !std::mem::replace(&mut self.small[k], true) {
            self.small_count += 1;
        }
    }

    fn len(&self) -> usize {
        self.small_count + self.others.len()
    }
}

/// `work(item, jobs_left)` for every item on the current rayon pool, started in `order` (a
/// permutation of the indices) by whichever worker is free; `jobs_left()` tells whether some
/// item is still to be started. The results come back in item order.
fn in_order_of<T: Sync, R: Send>(
    order: &[usize],
    items: &[T],
    work: impl Fn(&T, &dyn Fn() -> bool) -> R + Sync,
) -> Vec<R> {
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
                    let result = work(&items[index], &|| next.load(Ordering::Relaxed) < order.len());
                    *results[index].lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
                }
            });
        }
    });
    results.into_iter().filter_map(|slot| slot.into_inner().unwrap_or_else(|e| e.into_inner())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_id_set_counts_each_distinct_id_once() {
        let ids = [3, 1, 3, 0, IdSet::SMALL - 1, IdSet::SMALL, u64::MAX, 1, IdSet::SMALL, 700, 3];
        let mut set = IdSet::default();
        ids.iter().for_each(|&id| set.insert(id));
        assert_eq!(set.len(), ids.iter().collect::<BTreeSet<_>>().len());
        assert_eq!(set.len(), 7);
    }
}

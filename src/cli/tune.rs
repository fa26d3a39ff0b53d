//! `mottrack tune`: search tracker parameters over sequences, and `mottrack tune merge`.

use crate::cli::{Common, thread_pool};
use anyhow::{Result, anyhow, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mottrack_core::error::ShowPath as _;
use mottrack_eval::report::Format;
use mottrack_track::config::VariantConfig;
use mottrack_tune::journal::{self, Header, Scores, TrialRecord};
use mottrack_tune::leaderboard::{Board, rank};
use mottrack_tune::objective::{Objective, parse_objectives};
use mottrack_tune::sampler::SamplerKind;
use mottrack_tune::search::{Settings, record_values, score_config, search, shard_trials, total_trials, trial_name};
use mottrack_tune::space::Space;
use mottrack_tune::{data, outputs, trial};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Arguments of `mottrack tune` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Examples and details: mottrack tune --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack tune --space configs/tune/dice-memory.toml --trials 40 --out tune-out\n",
        "\n",
        "  mottrack tune --space configs/tune/dice-memory.toml --mot-dir MOT17/train \\\n",
        "      --detections dets/MOT17_train --seq MOT17-05-FRCNN --seq MOT17-09-FRCNN \\\n",
        "      --val-seq MOT17-09-SDP --sampler tpe --trials 200 --out tune-mot17\n",
        "\n",
        "  # shard 0 of 3 (the others: --shard 1/3 --out shard1, --shard 2/3 --out shard2)\n",
        "  mottrack tune --space configs/tune/baseline.toml --trials 60 --shard 0/3 \\\n",
        "      --out shard0\n",
        "\n",
        "  # their journals merged\n",
        "  mottrack tune merge shard*/journal.jsonl --out merged\n",
        "\n",
        "The space file (configs/tune/*.toml) names a base config and ranges for its keys by ",
        "dotted path:\n",
        "  base = \"dice-memory\"\n",
        "  # add step = 10 for a grid\n",
        "  lifecycle.max_age = { int = [10, 120] }\n",
        "  stages.cascade.max_cosine_distance = { float = [0.05, 0.5] }\n",
        "  stages.memory.max_age = { int = [31, 300], log = true }\n",
        "  stages.overlap.metric = { choice = [\"iou\", \"dice\"] }\n",
        "\n",
        "Outputs: the leaderboard on stdout, <out>/best.toml (several objectives: ",
        "<out>/front/trial-<id>.toml), <out>/trials.csv, and the journal <out>/journal.jsonl. ",
        "Re-running the same command resumes from the journal.",
    )
)]
pub struct TuneArgs {
    /// `merge`: combine shard journals.
    #[command(subcommand)]
    pub command: Option<TuneCommand>,
    /// A built-in space's name, or a space file
    ///
    /// `bytetrack`, `dice-memory`, ... (`--list-spaces`), or a file like configs/tune/*.toml.
    #[arg(long, value_name = "NAME|FILE", required_unless_present = "list_spaces")]
    pub space: Option<PathBuf>,
    /// List the built-in search spaces
    #[arg(long)]
    pub list_spaces: bool,
    /// Benchmark whose split to tune on (as in run)
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,
    /// Split of --benchmark: train (default), val, test
    #[arg(long, value_parser = crate::cli::named::<mottrack_data::mot::benchmark::Split>(), ignore_case = true, hide_possible_values = true)]
    pub split: Option<mottrack_data::mot::benchmark::Split>,
    /// Override: the split folder
    ///
    /// The split folder holding the sequence folders (each with seqinfo.ini and gt/gt.txt).
    /// Default: the split folder of the --seq/--val-seq names in the data root (--data;
    /// MOT16-02 is <data>/MOT16/train), or the bundled <data>/synth/train.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,
    /// Override: the folder of <SEQ>.npy files
    ///
    /// The folder of Deep SORT detection files <SEQ>.npy. Default: each sequence's feature
    /// file in the data root (<data>/detections/MOT16_train, ...), else, for a base config
    /// without appearance features (sort, bytetrack, ocsort), its det/det.txt.
    #[arg(long, value_name = "DIR")]
    pub detections: Option<PathBuf>,
    #[command(flatten)]
    pub camera_motion: crate::cli::input::CameraMotionArgs,
    /// Feature dimension D (0 to 65536)
    ///
    /// Dimension D of the appearance features in the .npy files.
    #[arg(long, value_name = "D", default_value_t = 128, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(0..=65536))]
    pub feature_dim: usize,
    /// A tuning sequence (repeatable)
    ///
    /// Default: every sequence with gt of the chosen split that is not a --val-seq.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = mottrack_data::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,
    /// A validation sequence (repeatable)
    ///
    /// Not searched on; the shown trials are re-scored on these and both columns are
    /// printed, so over-fitting shows.
    #[arg(long = "val-seq", value_name = "NAME", value_delimiter = ',', value_parser = mottrack_data::mot::catalog::sequence_name)]
    pub val_sequences: Vec<String>,
    /// Fields to maximise, e.g. HOTA,-IDSW
    ///
    /// What to maximise: TrackEval field names of the COMBINED result, comma-separated; a
    /// leading '-' minimises (e.g. HOTA,-IDSW). Two or more give a Pareto front.
    #[arg(long, value_name = "FIELDS", default_value = "HOTA", allow_hyphen_values = true)]
    pub objective: String,
    /// grid, random or tpe
    ///
    /// How trials are chosen. Possible values:
    ///
    /// - grid: every combination of choices and stepped int ranges, first parameter slowest
    ///
    /// - random: independent uniform (or log-uniform) draws, one seeded stream per trial
    ///
    /// - tpe: Tree-structured Parzen Estimator (the `tpe` crate): random start-up trials,
    ///   then batches of trials drawn from the history
    #[arg(long, value_parser = crate::cli::named::<SamplerKind>(), default_value = "random", hide_possible_values = true)]
    pub sampler: SamplerKind,
    /// Trials of the whole search (1 to 1 000 000)
    ///
    /// Over all shards. Default: the whole grid, or 50.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=crate::cli::MAX_TRIALS))]
    pub trials: Option<u64>,
    /// Stop starting trials after SEC seconds
    ///
    /// Counted from the start of the command, also while tpe draws a batch. Trials in flight
    /// finish and are journaled; the journal stays complete, and the same command resumes the
    /// search.
    #[arg(long, value_name = "SEC", value_parser = parse_seconds)]
    pub time_budget: Option<std::time::Duration>,
    /// Seed of the random and tpe samplers
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Trials per tpe batch
    ///
    /// Decided together, run in parallel. Part of the search: another value draws other
    /// trials.
    #[arg(long, value_name = "N", default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..))]
    pub tpe_batch: u64,
    /// The journal (default <out>/journal.jsonl)
    ///
    /// One JSON line per finished trial.
    #[arg(long, value_name = "FILE")]
    pub journal: Option<PathBuf>,
    /// Run only shard I of N (0-based)
    ///
    /// Grid/random trial k belongs to shard k mod N; tpe shard I runs its own stream with
    /// seed + I. Give each shard its own --journal (or --out), then `mottrack tune merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// Worker threads (0: one per core)
    ///
    /// At most 1024. The trials and results are the same for any value.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
    /// Output folder
    #[arg(long, value_name = "DIR", default_value = "tune-out")]
    pub out: PathBuf,
    /// table, markdown, csv or json
    ///
    /// Leaderboard format: `table` (a readable console table, a row per trial shown),
    /// `markdown` (the same table in Markdown), `csv` (the same rows, raw values) or `json`.
    #[arg(long, value_parser = crate::cli::named::<Format>(), default_value = "table", hide_possible_values = true)]
    pub format: Format,
    /// Leaderboard rows (0: all trials)
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub top: usize,
    /// Also find the best config of each sequence
    ///
    /// Also find the best config of each tuning sequence: <out>/per-sequence/<SEQ>.toml.
    #[arg(long)]
    pub per_sequence: bool,
}

// Subcommands of `mottrack tune` (no doc comment: see `cli::Command`).
#[derive(Debug, Subcommand)]
pub enum TuneCommand {
    /// Combine the journals of shards into the outputs of `tune`
    ///
    /// Combine the journals of shards (or of separate runs of one search) into the outputs of
    /// `tune`: leaderboard, best.toml (or front/), trials.csv.
    #[command(
        after_help = "Examples and details: mottrack tune merge --help",
        after_long_help = concat!(
            "Examples:\n",
            "  # three shards of one random search, then their merge\n",
            "  mottrack tune --space configs/tune/baseline.toml --trials 60 --shard 0/3 \\\n",
            "      --out shard0\n",
            "  mottrack tune --space configs/tune/baseline.toml --trials 60 --shard 1/3 \\\n",
            "      --out shard1\n",
            "  mottrack tune --space configs/tune/baseline.toml --trials 60 --shard 2/3 \\\n",
            "      --out shard2\n",
            "  mottrack tune merge shard*/journal.jsonl --out merged",
        )
    )]
    Merge(MergeArgs),
}

/// Arguments of `mottrack tune merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The journals to merge (all of one search)
    ///
    /// All of one search: same space, base config, sampler, seed, sequences and objectives.
    #[arg(value_name = "JOURNAL", required = true)]
    pub journals: Vec<PathBuf>,
    /// Output folder
    #[arg(long, value_name = "DIR", default_value = "tune-out")]
    pub out: PathBuf,
    /// table, markdown, csv or json
    ///
    /// Leaderboard format: `table` (a readable console table, a row per trial shown),
    /// `markdown` (the same table in Markdown), `csv` (the same rows, raw values) or `json`.
    #[arg(long, value_parser = crate::cli::named::<Format>(), default_value = "table", hide_possible_values = true)]
    pub format: Format,
    /// Leaderboard rows (0: all trials)
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub top: usize,
    /// Also write the best config of each tuning sequence
    #[arg(long)]
    pub per_sequence: bool,
}

fn parse_seconds(text: &str) -> Result<std::time::Duration, String> {
    let bad = || format!("expected a number of seconds from 0 to 31536000 (a year), e.g. 3600 or 0.5, found {text:?}");
    let seconds: f64 = text.trim().parse().map_err(|_| bad())?;
    if !(0.0..=31_536_000.0).contains(&seconds) {
        return Err(bad());
    }
    Ok(std::time::Duration::from_secs_f64(seconds))
}

fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    // clap prints the value (shortened) before this. Only plain decimal numbers: no sign, no
    // space, no leading zero, so that one shard has one spelling.
    let bad = || "expected I/N: two plain decimal numbers with 0 <= I < N, e.g. 0/4".to_string();
    let number = |part: &str| -> Result<u64, String> {
        let plain =
            !part.is_empty() && part.bytes().all(|b| b.is_ascii_digit()) && (part == "0" || !part.starts_with('0'));
        if plain { part.parse().map_err(|_| bad()) } else { Err(bad()) }
    };
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n) = (number(i)?, number(n)?);
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Runs `mottrack tune`.
pub fn execute(args: TuneArgs, common: &Common) -> Result<ExitCode> {
    let deadline = args.time_budget.map(|budget| std::time::Instant::now() + budget);
    if let Some(TuneCommand::Merge(merge_args)) = args.command {
        return merge(merge_args);
    }
    if args.list_spaces {
        for (name, text) in mottrack_tune::space::BUILT_IN_SPACES {
            let about = text.lines().next().unwrap_or("").trim_start_matches('#').trim();
            let about = about.strip_prefix("mottrack tune search space for ").unwrap_or(about);
            let about = about.split(". Keys").next().unwrap_or(about);
            outln!("{name:<12} {about}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let space_arg = args.space.clone().ok_or_else(|| anyhow!("--space NAME|FILE is required"))?;
    let space = match Space::built_in(&space_arg.to_string_lossy()).filter(|_| !space_arg.is_file()) {
        Some(space) => space?,
        None if !space_arg.is_file() && space_arg.extension().is_none() => {
            let names: Vec<&str> = mottrack_tune::space::BUILT_IN_SPACES.iter().map(|(n, _)| *n).collect();
            bail!(
                "--space {}: no such file and no built-in space of that name; the built-in spaces are {} (mottrack tune --list-spaces)",
                space_arg.shown(),
                names.join(", ")
            );
        }
        None => Space::read(&space_arg)?,
    };
    let pool = thread_pool(args.threads)?;
    // The same files `run` looks for: `--cmc DIR`, or the data root's (also the one a
    // `--mot-dir` lies in); the first that exists, else the first looked for (named in the error).
    let camera_files = args.camera_motion.resolve(common);
    let camera_file = |sequence: &mottrack_data::mot::catalog::Sequence| {
        let (found, looked_for) = camera_files.file(sequence);
        found.or_else(|| looked_for.into_iter().next()).unwrap_or_default()
    };
    // What the base tracker reads of the features (tuned keys change numbers, not stages).
    let base = VariantConfig::from_toml(&space.base_text, &space.base)?;
    let selection = crate::cli::tune_inputs::Selection {
        mot_dir: args.mot_dir.clone(),
        detections: args.detections.clone(),
        benchmark: args.benchmark.clone(),
        split: args.split,
        sequences: args.sequences.clone(),
        val_sequences: args.val_sequences.clone(),
    };
    let inputs = crate::cli::tune_inputs::find(&selection, common, base.needs_features())?;
    // Loaded when any trial may compensate camera motion (the base, or a tuned motion.cmc).
    let camera: Option<&(dyn Fn(&mottrack_data::mot::catalog::Sequence) -> PathBuf + Sync)> =
        space.may_use_camera_motion().then_some(&camera_file);
    pool.install(|| run_tune(&args, &space, &inputs, base.features(), camera, common.quiet, deadline))
}

fn run_tune(
    args: &TuneArgs,
    space: &Space,
    inputs: &crate::cli::tune_inputs::TuneInputs,
    features: mottrack_data::io::detections::Features,
    camera: Option<&(dyn Fn(&mottrack_data::mot::catalog::Sequence) -> PathBuf + Sync)>,
    quiet: bool,
    deadline: Option<std::time::Instant>,
) -> Result<ExitCode> {
    let settings = Settings {
        sampler: args.sampler,
        trials: args.trials,
        seed: args.seed,
        tpe_batch: args.tpe_batch,
        objectives: args.objective.clone(),
        shard: args.shard.unwrap_or((0, 1)),
        journal: args.journal.clone().unwrap_or_else(|| args.out.join("journal.jsonl")),
        deadline,
    };
    if space.params.is_empty() {
        bail!("{}: no parameters", space.origin);
    }
    // Counted, never enumerated: a grid of any size starts at once.
    let total = total_trials(space, &settings)?;
    let shard_total = shard_trials(total, settings.shard);
    let detection_file = |s: &mottrack_data::mot::catalog::Sequence| inputs.detections[&s.name].clone();
    let tuning = data::load(&inputs.tuning, &detection_file, args.feature_dim, features, camera, inputs.rules)?;
    let validation = if inputs.validation.is_empty() {
        None
    } else {
        Some(data::load(&inputs.validation, &detection_file, args.feature_dim, features, camera, inputs.rules)?)
    };
    let log = !quiet;
    if log {
        let total_frames: usize = tuning.iter().map(|s| s.gt.num_frames()).sum();
        let mut names = tuning.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ");
        if names.len() > 300
            && let (Some(first), Some(last)) = (tuning.first(), tuning.last())
        {
            names = format!("{} sequences, {} to {}", tuning.len(), first.name, last.name);
        }
        eprintln!(
            "tuning {} parameters of {} on {} ({} frames); journal {}",
            space.params.len(),
            space.base_name,
            names,
            total_frames,
            settings.journal.shown()
        );
        if args.sampler == SamplerKind::Grid
            && let Ok(points) = space.grid_size()
            && points > u128::from(total)
        {
            eprintln!("the grid has {points} points: running its first {total} (--trials)");
        }
    }
    let bar = progress_bar(quiet);
    let best = std::sync::Mutex::new(f64::NEG_INFINITY);
    let first = args.objective.split(',').next().unwrap_or("HOTA").trim().to_string();
    let started = std::time::Instant::now();
    let on_trial = |done: u64, record: &TrialRecord| {
        let objective =
            Objective { field: first.trim_start_matches('-').to_string(), minimise: first.starts_with('-') };
        let score = objective.score(trial::value(&record.scores.combined, &objective.field));
        let mut best = best.lock().unwrap_or_else(|e| e.into_inner());
        if score > *best {
            *best = score;
        }
        let shown = if objective.minimise { -*best } else { *best };
        bar.set_position(done);
        bar.set_message(format!("best {} {}", objective.label(), pretty(shown)));
    };
    bar.set_length(shard_total);
    // Every check passed: the output folder (and its journal) is this search's alone while
    // it runs; another search on it fails at once, naming this one.
    let lock = mottrack_data::io::lock::lock_folder(&args.out, "mottrack tune")?;
    let outcome = match search(space, &tuning, &settings, &on_trial) {
        Ok(outcome) => outcome,
        Err(error) => {
            // A refused or failed search leaves no lock file, nor the folders the lock made
            // if they stayed empty.
            lock.remove_if_unused();
            return Err(error.into());
        }
    };
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    if log {
        if outcome.torn {
            eprintln!("note: ignored the torn last line of {}", settings.journal.shown());
        }
        eprintln!(
            "{} trials run ({:.2} trials/s, {:.3} s including the base config), {} found in the journal",
            outcome.ran,
            outcome.ran as f64 / seconds.max(1e-9),
            seconds,
            outcome.reused
        );
    }
    if outcome.stopped_by_deadline {
        let seconds = args.time_budget.map_or(0.0, |b| b.as_secs_f64());
        let finished = outcome
            .records
            .iter()
            .filter(|r| r.trial < total && r.trial % settings.shard.1 == settings.shard.0)
            .count();
        eprintln!(
            "note: stopped by --time-budget {seconds} s: {finished} of {shard_total} trials finished, the journal {} is complete; the same command continues the search",
            settings.journal.shown()
        );
        if outcome.records.is_empty() {
            eprintln!("note: no trial finished within the budget: nothing to rank");
            return Ok(ExitCode::SUCCESS);
        }
    }
    if shard_total == 0 && outcome.records.is_empty() {
        // More shards than trials: this shard's share is empty, which is no failure (a
        // Slurm array's merge job waits for every shard to succeed).
        let (i, n) = settings.shard;
        if log {
            eprintln!(
                "shard {i}/{n} has no trials to run; its journal {} holds only the search's header (merge it with the others)",
                settings.journal.shown()
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let val_scores = match &validation {
        None => None,
        Some(val) => {
            let ranking = rank(&outcome.records, &outcome.objectives, None);
            let shown: Vec<usize> = ranking
                .order
                .iter()
                .copied()
                .take(if args.top == 0 { usize::MAX } else { args.top })
                .chain(ranking.front.iter().copied())
                .collect();
            let base = mottrack_track::config::TrackerConfig::from_toml(&space.base_text, "the base config")?;
            let base_scores = score_config(&base, val)?;
            let mut by_id = BTreeMap::new();
            for index in shown {
                let record = &outcome.records[index];
                if by_id.contains_key(&record.trial) {
                    continue;
                }
                let config = space.apply(&record_values(space, record)?, &trial_name(space, record.trial))?;
                by_id.insert(record.trial, score_config(&config, val)?);
            }
            Some((base_scores, by_id))
        }
    };
    finish(
        &args.out,
        space,
        &outcome.header,
        &outcome.objectives,
        &outcome.records,
        val_scores.as_ref().map(|(b, v)| (b, v)),
        args.format,
        args.top,
        args.per_sequence,
        log,
    )?;
    Ok(ExitCode::SUCCESS)
}

#[allow(clippy::too_many_arguments)]
fn finish(
    out: &Path,
    space: &Space,
    header: &Header,
    objectives: &[Objective],
    records: &[TrialRecord],
    validation: Option<(&Scores, &BTreeMap<u64, Scores>)>,
    format: Format,
    top: usize,
    per_sequence: bool,
    log: bool,
) -> Result<()> {
    if records.is_empty() {
        bail!("no finished trials (nothing to rank)");
    }
    let ranking = rank(records, objectives, None);
    let board = Board {
        header,
        params: space.params.iter().map(|p| p.path.clone()).collect(),
        objectives,
        records,
        ranking: &ranking,
        top,
        validation,
    };
    let written = outputs::write(out, space, header, objectives, records, &ranking, per_sequence)?;
    crate::cli::print_out(&board.render(format))?;
    if log {
        for path in written {
            eprintln!("wrote {}", path.shown());
        }
    }
    Ok(())
}

/// Runs `mottrack tune merge`.
fn merge(args: MergeArgs) -> Result<ExitCode> {
    let mut header: Option<Header> = None;
    let mut shards_seen = std::collections::BTreeSet::new();
    let mut records: BTreeMap<u64, TrialRecord> = BTreeMap::new();
    for path in &args.journals {
        let Some(contents) = journal::read(path)? else {
            bail!("{}: not a journal (missing or empty)", path.shown());
        };
        if contents.torn {
            eprintln!("note: ignored the torn last line of {}", path.shown());
        }
        match &header {
            None => header = Some(contents.header.clone()),
            Some(first) => {
                if let Some(what) = first.difference(&contents.header, true) {
                    bail!(
                        "{}: a journal of another search (its {what} differs from {})",
                        path.shown(),
                        args.journals[0].shown()
                    );
                }
            }
        }
        shards_seen.insert(contents.header.shard[0]);
        for (id, record) in contents.records {
            if records.get(&id).is_some_and(|previous| previous != &record) {
                bail!("{}: trial {id} differs from the same trial in another journal", path.shown());
            }
            records.insert(id, record);
        }
    }
    let mut header = header.ok_or_else(|| anyhow!("no journals given"))?;
    let count = header.shard[1];
    if shards_seen.len() as u64 != count {
        let missing: Vec<String> =
            (0..count).filter(|i| !shards_seen.contains(i)).map(|i| format!("{i}/{count}")).collect();
        eprintln!("note: merging {} of {count} shards (missing: {})", shards_seen.len(), missing.join(", "));
    }
    header.shard = [0, 1];
    let space = Space::parse_with_base(&header.space, &header.space_origin, Path::new("."), Some(&header.base_config))?;
    let objectives = parse_objectives(
        &header.objectives.join(","),
        &header.base_scores.combined.keys().cloned().collect::<Vec<_>>(),
    )?;
    let records: Vec<TrialRecord> = records.into_values().collect();
    eprintln!("merged {} trials from {} journals", records.len(), args.journals.len());
    // The output folder is the merge's alone while it writes, as a search's is.
    let _lock = mottrack_data::io::lock::lock_folder(&args.out, "mottrack tune merge")?;
    finish(&args.out, &space, &header, &objectives, &records, None, args.format, args.top, args.per_sequence, true)?;
    Ok(ExitCode::SUCCESS)
}

fn pretty(value: f64) -> String {
    if value.is_finite() && value.abs() <= 1.0 && value.fract() != 0.0 {
        format!("{:.2}", value * 100.0)
    } else {
        format!("{value}")
    }
}

fn progress_bar(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) =
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} trials {per_sec} {msg}")
    {
        bar.set_style(style);
    }
    bar
}

//! `mottrack run`: track sequences with one or more variants and write result files.

use crate::cli::{Common, EXIT_FAILURE};
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::{Benchmark, Split};
use mottrack_data::mot::catalog::{self, BUNDLED, DataRoot, Sequence};
use mottrack_run::{ChoiceProblem, FeatureSource, Input, JobReport, Plan, RunError, RunRequest, plan, run};
use mottrack_track::config::{VariantConfig, built_in_names};
use mottrack_track::variants::{self, Assignment};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Arguments of `mottrack run` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack run --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # every built-in tracker on the bundled benchmark (data/synth)\n",
        "  mottrack run\n",
        "\n",
        "  # data/MOT16/train/MOT16-02 with data/detections/MOT16_train/MOT16-02.npy\n",
        "  mottrack run --seq MOT16-02\n",
        "\n",
        "  # MOT17-09-DPM, -FRCNN and -SDP\n",
        "  mottrack run --seq MOT17-09 --variant baseline,dice\n",
        "\n",
        "  mottrack run --benchmark MOT16 --split test --out results-test\n",
        "\n",
        "  mottrack run --mot-dir MOT17/train --detections deep_sort_dets/MOT17_train \\\n",
        "      --seq MOT17-09-FRCNN\n",
        "\n",
        "  mottrack run --variant dice-memory --set stages.memory.max_age=90\n",
        "\n",
        "Results: <out>/<variant>/<SEQ>.txt (frame,id,x,y,w,h,1,-1,-1,-1) and ",
        "<out>/<variant>/config.toml.\n",
        "\n",
        "Variants that need appearance features are skipped (one line) on sequences without a ",
        "feature .npy; the featureless ones (sort, bytetrack, ocsort, botsort) then run from det/det.txt.\n",
        "Variants with motion.cmc = \"file\" (botsort, botsort-reid) are skipped (one line) on ",
        "sequences without a camera-motion file <data>/cmc/GMC-<VIDEO>.txt (or --cmc DIR).",
    )
)]
pub struct RunArgs {
    /// Sequences to run (repeatable, comma-separated)
    ///
    /// A name alone finds its benchmark and split in the data root (MOT16-02 is
    /// MOT16/train/MOT16-02); a name that starts others means all of them (MOT17-09: its
    /// DPM, FRCNN and SDP versions). Default: every sequence of --benchmark/--split, or of
    /// --mot-dir, or the bundled benchmark.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = mottrack_data::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,
    /// Run this benchmark of the data root
    ///
    /// A benchmark of the data root: MOT15, MOT16, MOT17, MOT20, synth or any folder of the
    /// data root with train/ and test/ (any case); the split chosen with --split. With
    /// --mot-dir it names the evaluation rules only (MOT15, MOT16, MOT17 or MOT20), as in eval.
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,
    /// Split: train (default), val or test
    ///
    /// The split of --benchmark (default train), or the split --seq names are looked up in.
    /// Runs track whole sequences: evaluate a train run's second halves with `mottrack eval
    /// --split val-half`.
    #[arg(long, value_parser = crate::cli::named::<Split>(), ignore_case = true, hide_possible_values = true)]
    pub split: Option<Split>,
    /// Override: the split folder (e.g. MOT16/train)
    ///
    /// A split folder holding the sequence folders (each with a seqinfo.ini), e.g.
    /// MOT16/train, instead of the data root.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,
    /// Override: the folder of feature files <SEQ>.npy
    ///
    /// The folder of Deep SORT feature files <SEQ>.npy (N x (10+D) or N x (7+D), float64 or
    /// float32), instead of the data root's detections/<BENCH>_<split>/. A missing file is
    /// then an error for the variants that need features (not a skip); the featureless ones
    /// fall back to det/det.txt.
    #[arg(long, value_name = "DIR")]
    pub detections: Option<PathBuf>,
    #[command(flatten)]
    pub camera_motion: crate::cli::input::CameraMotionArgs,
    /// Built-in variant to run (repeatable; `all`)
    ///
    /// Repeatable or comma-separated; `all` for every one; see `mottrack config list`:
    /// baseline, dice, dice-memory, strongsort (appearance features), or the peer trackers
    /// sort, bytetrack, ocsort (boxes and scores only, from the .npy or else the sequence's
    /// det/det.txt). Default: every built-in variant (none with --config); with --set, those
    /// that have the key.
    #[arg(long = "variant", value_name = "NAME", value_delimiter = ',')]
    pub variants: Vec<String>,
    /// A tracker config file to run (repeatable)
    ///
    /// `mottrack config show NAME` prints one.
    #[arg(long = "config", value_name = "FILE", value_delimiter = ',')]
    pub configs: Vec<PathBuf>,
    /// Change a config key for this run (repeatable)
    ///
    /// E.g. stages.memory.max_age=90: each chosen variant runs as a changed copy named
    /// <variant>+max_age=90, whose config.toml records the change. Keys are dotted paths of
    /// the config file: `detections.min_confidence`, `stages.<kind>.<key>` or
    /// `stages.<index>.<key>` (e.g. `stages.0.match_thresh` for ByteTrack),
    /// `lifecycle.max_age` (`mottrack config show NAME` lists them).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output folder
    ///
    /// Results go to <out>/<variant>/<SEQ>.txt. It is locked for the run
    /// (<out>/.mottrack.lock, removed at the end), and may not lie inside, or contain, a split or sequence folder
    /// the run reads (so `--out .` is refused when the data is below the current folder).
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub out: PathBuf,
    /// Replace results of another config
    ///
    /// Replace a results folder that holds results of another config (same name, different
    /// config.toml); without it the run is refused.
    #[arg(long)]
    pub force: bool,
    /// Run what can run when inputs are missing
    ///
    /// Run what can run when inputs are missing or invalid (each is noted) instead of
    /// refusing the whole run.
    #[arg(long)]
    pub skip_missing: bool,
    /// Worker threads (0: one per core)
    ///
    /// At most 1024. Output is identical for any value.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
    /// Feature dimension D (0: boxes only)
    ///
    /// Dimension D of the appearance features in the .npy files (0: boxes and scores only,
    /// for the trackers without appearance: sort, bytetrack, ocsort).
    #[arg(long, value_name = "D", default_value_t = 128, value_parser = parse_dimension)]
    pub feature_dim: usize,
    /// Do not evaluate after the run
    ///
    /// By default, when every sequence run has gt/gt.txt, the variants are evaluated
    /// (TrackEval rules) and compared in one table on stdout.
    #[arg(long)]
    pub no_eval: bool,
    /// table, markdown, csv or json
    ///
    /// Format of the comparison printed after the run. Possible values:
    ///
    /// - table: a readable console table (percentages, as papers print them)
    ///
    /// - markdown: the same table in Markdown, for a README
    ///
    /// - csv: one row per tracker and sequence with every field, raw values
    ///
    /// - json: `{"benchmark", "trackers": [{"name", "sequences": [{"name", "metrics"}],
    ///   "combined"}]}`
    #[arg(long, value_name = "FORMAT", value_parser = crate::cli::named::<mottrack_eval::report::Format>(), default_value = "table", hide_possible_values = true)]
    pub format: mottrack_eval::report::Format,
    /// Add Δ columns against this variant
    ///
    /// Add a Δ column after each metric of the comparison (table or markdown): the
    /// difference from this variant on the same sequence, e.g. `--delta baseline`.
    #[arg(long, value_name = "VARIANT")]
    pub delta: Option<String>,
    /// Also write the HTML report to DIR
    ///
    /// After the evaluation, write the HTML report (comparison, plots, identity switches;
    /// see `mottrack report`) to DIR/index.html, compared with --delta or `baseline`. A run
    /// that makes several evaluations (two splits, or variants run on different sequences)
    /// writes one page each, to DIR/<NAME>/index.html, NAME being the last two components of
    /// the split folder joined by '-' (e.g. DIR/MOT17-train/), numbered when needed
    /// (DIR/MOT17-train-2/).
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

fn parse_dimension(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(value) if value <= 65536 => Ok(value),
        // clap prints the value (shortened) before this.
        _ => Err("expected a feature dimension from 0 to 65536".to_string()),
    }
}

/// The configs to run: the named built-in variants (every built-in one when neither
/// --variant nor --config is given), files, then `--set` changes.
fn choose_configs(args: &RunArgs) -> anyhow::Result<Vec<VariantConfig>> {
    let defaulted = args.variants.is_empty() && args.configs.is_empty();
    let names: Vec<String> =
        if defaulted { built_in_names().iter().map(|n| n.to_string()).collect() } else { args.variants.clone() };
    let mut configs = variants::built_in(&names)?;
    for path in &args.configs {
        configs.push(VariantConfig::read(path)?);
    }
    if args.feature_dim == 0
        && let Some(config) = configs.iter().find(|c| c.needs_features())
    {
        anyhow::bail!("variant {:?} uses appearance features, which --feature-dim 0 leaves out", config.name());
    }
    let assignments: Vec<Assignment> = args.sets.iter().map(|s| Assignment::parse(s)).collect::<Result<_, _>>()?;
    if !defaulted {
        let configs = configs.iter().map(|c| variants::apply(c, &assignments)).collect::<Result<_, _>>()?;
        return Ok(configs);
    }
    // Every built-in variant: a --set key that some of them do not have leaves those out
    // (e.g. `--set stages.memory.max_age=90` runs dice-memory only). A value that a variant
    // having the key refuses fails the command, naming that variant.
    let mut applied = Vec::new();
    let mut missing_key = None;
    for config in &configs {
        match variants::apply(config, &assignments) {
            Ok(changed) => applied.push(changed),
            Err(error @ variants::VariantError::NoSuchKey { .. }) => {
                missing_key.get_or_insert(error);
            }
            Err(error) => return Err(error.into()),
        }
    }
    match missing_key {
        Some(error) if applied.is_empty() => Err(error.into()),
        _ => Ok(applied),
    }
}

/// The sequences to run, and every problem found choosing them.
fn choose_sequences(args: &RunArgs, root: &DataRoot) -> (Vec<Sequence>, Vec<ChoiceProblem>) {
    let mut problems = Vec::new();
    let mut sequences: Vec<Sequence> = Vec::new();
    if let Some(mot_dir) = &args.mot_dir {
        let (found, errors) = catalog::split_folder(mot_dir, &args.sequences);
        problems.extend(errors.into_iter().map(ChoiceProblem::Catalog));
        sequences = found;
    } else if !args.sequences.is_empty() {
        for name in &args.sequences {
            match root.find(name) {
                Ok(found) => {
                    let found: Vec<Sequence> = found
                        .into_iter()
                        .filter(|s| args.split.is_none_or(|split| s.split == Some(split)))
                        .filter(|s| {
                            args.benchmark
                                .as_ref()
                                .is_none_or(|b| s.benchmark_folder.as_ref().is_some_and(|f| f.eq_ignore_ascii_case(b)))
                        })
                        .collect();
                    if found.is_empty() {
                        problems.push(ChoiceProblem::OutsideChoice {
                            name: name.clone(),
                            benchmark: args.benchmark.clone(),
                            split: args.split,
                            root: root.dir.clone(),
                        });
                    }
                    for sequence in found {
                        if !sequences.iter().any(|s| s.dir == sequence.dir) {
                            sequences.push(sequence);
                        }
                    }
                }
                Err(error) => problems.push(ChoiceProblem::Catalog(error)),
            }
        }
    } else {
        let benchmark = args.benchmark.clone().unwrap_or_else(|| BUNDLED.to_string());
        match root.split(&benchmark, args.split.unwrap_or(Split::Train)) {
            Ok(found) => sequences = found,
            // The bundled benchmark is there when only one of its files is bad: that file is the error.
            Err(reason)
                if args.benchmark.is_none()
                    && !matches!(
                        reason,
                        mottrack_data::mot::catalog::CatalogError::Input(_)
                            | mottrack_data::mot::catalog::CatalogError::NoSeqInfo(_)
                            | mottrack_data::mot::catalog::CatalogError::Folder(_)
                    ) =>
            {
                problems.push(ChoiceProblem::NoBundled {
                    reason,
                    root: root.dir.clone(),
                    benchmarks: root.benchmarks(),
                })
            }
            Err(error) => problems.push(ChoiceProblem::Catalog(error)),
        }
    }
    (sequences, problems)
}

/// Runs `mottrack run`.
pub fn execute(args: RunArgs, common: &Common) -> anyhow::Result<ExitCode> {
    if let (Some(_), Some(name)) = (&args.mot_dir, &args.benchmark)
        && Benchmark::from_name(name).is_none()
    {
        anyhow::bail!("--benchmark {name}: with --mot-dir it names the rules, one of MOT15, MOT16, MOT17, MOT20");
    }
    if args.split == Some(Split::ValHalf) {
        anyhow::bail!(
            "--split val-half: run tracks whole sequences; run --split train, then evaluate the second halves with mottrack eval --split val-half"
        );
    }
    if args.delta.is_some()
        && !matches!(args.format, mottrack_eval::report::Format::Table | mottrack_eval::report::Format::Markdown)
    {
        anyhow::bail!(
            "--delta adds a column to the table and markdown formats; for csv or json use `mottrack compare`"
        );
    }
    let configs = choose_configs(&args)?;
    let root = DataRoot::new(&common.data);
    let (sequences, problems) = choose_sequences(&args, &root);
    if common.verbose && args.sequences.is_empty() {
        let splits: std::collections::BTreeSet<&Path> = sequences.iter().filter_map(|s| s.dir.parent()).collect();
        for split in splits {
            for (name, reason) in catalog::odd_folders(split) {
                eprintln!(
                    "note: skipped the folder {name:?} of {}: not a valid sequence name ({reason})",
                    split.shown()
                );
            }
        }
    }
    let features = match &args.detections {
        Some(dir) => FeatureSource::Folder(dir.clone()),
        None => FeatureSource::DataRoot(root.clone()),
    };
    let request = RunRequest {
        sequences,
        configs,
        features,
        camera_motion: args.camera_motion.resolve(common),
        out_dir: args.out.clone(),
        feature_dim: args.feature_dim,
        skip_missing: args.skip_missing,
        force: args.force,
        progress: crate::cli::progress::hook(common.quiet),
        problems,
    };
    // Reading and checking the inputs runs on the same --threads workers as the jobs.
    let pool = crate::cli::main_thread_pool(args.threads)?;
    let plan = match pool.install(|| plan(request)) {
        Ok(plan) => plan,
        Err(RunError::NothingToRun { reason, skipped, dropped }) => {
            crate::cli::run_notes::print_skips(&skipped, common.verbose);
            crate::cli::run_notes::print_dropped(&dropped, common.verbose);
            return Err(RunError::NothingToRun { reason, skipped: Vec::new(), dropped: Vec::new() }.into());
        }
        Err(error) => return Err(error.into()),
    };
    // Work not done is said under -q too, one line per reason.
    crate::cli::run_notes::print_skips(&plan.skipped, common.verbose);
    crate::cli::run_notes::print_dropped(&plan.dropped, common.verbose);
    for warning in &plan.warnings {
        eprintln!("warning: {warning}");
    }
    for (path, pid) in plan.removed_temporaries.iter().filter(|_| !common.quiet) {
        eprintln!("note: removed {}, a temporary file left by process {pid}, which is no longer running", path.shown());
    }
    if !common.quiet {
        for (input, file) in &plan.inputs {
            let sequence = match input {
                Input::Features(path) => path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
                Input::DetTxt(path) => sequence_of_det_txt(path),
            };
            let length = file.length();
            eprintln!("{sequence}: {} detections in {length} frames, {}", file.len(), file.layout().describe());
        }
    }
    let reports = pool.install(|| run(&plan))?;
    let failed: Vec<&JobReport> = reports.iter().filter(|r| r.outcome.is_err()).collect();
    if !common.quiet {
        print_summary(&reports, common.verbose);
        print_written(&plan, &reports, &args.out);
    }
    for report in &failed {
        if let Err(error) = &report.outcome {
            eprintln!("error: {} / {}: {}", report.variant, report.sequence, error);
        }
    }
    if !failed.is_empty() {
        eprintln!("{} of {} jobs failed", failed.len(), reports.len());
        return Ok(ExitCode::from(EXIT_FAILURE));
    }
    if args.no_eval {
        if !common.quiet {
            eprintln!("not evaluated (--no-eval); evaluate with: mottrack eval --results {}", args.out.shown());
        }
        return Ok(ExitCode::SUCCESS);
    }
    // One evaluation per split folder and set of sequences: the gt is read and preprocessed
    // once for all variants that ran on the same sequences (a variant skipped on some of them
    // is compared on the ones it ran on).
    let mut splits: BTreeMap<PathBuf, Vec<usize>> = BTreeMap::new();
    for &(_, s, _) in &plan.jobs {
        let dir = plan.request.sequences[s].dir.parent().map(Path::to_path_buf).unwrap_or_default();
        let members = splits.entry(dir).or_default();
        if !members.contains(&s) {
            members.push(s);
        }
    }
    // Every evaluation group first, so that `--report` knows whether one page is enough.
    let mut evaluations: Vec<(PathBuf, Vec<usize>, Vec<String>)> = Vec::new();
    for (split_dir, members) in splits {
        let sequences: Vec<&Sequence> = members.iter().map(|&s| &plan.request.sequences[s]).collect();
        let without_gt: Vec<&str> = sequences.iter().filter(|s| !s.has_gt()).map(|s| s.name.as_str()).collect();
        if !without_gt.is_empty() {
            if !common.quiet {
                eprintln!(
                    "not evaluated: {} {} no gt/gt.txt (test sequences are scored by the MOTChallenge server: \
                     pack them with mottrack submit)",
                    without_gt.join(", "),
                    if without_gt.len() == 1 { "has" } else { "have" }
                );
            }
            continue;
        }
        // (sequence indices, config names) in first-appearance order.
        let mut groups: Vec<(Vec<usize>, Vec<String>)> = Vec::new();
        for (c, variant) in plan.request.configs.iter().enumerate() {
            let mut ran: Vec<usize> =
                plan.jobs.iter().filter(|j| j.0 == c && members.contains(&j.1)).map(|j| j.1).collect();
            ran.sort_unstable();
            ran.dedup();
            if ran.is_empty() {
                continue;
            }
            match groups.iter_mut().find(|(set, _)| *set == ran) {
                Some((_, names)) => names.push(variant.name().to_string()),
                None => groups.push((ran, vec![variant.name().to_string()])),
            }
        }
        evaluations.extend(groups.into_iter().map(|(set, trackers)| (split_dir.clone(), set, trackers)));
    }
    let report_dirs = args.report.as_deref().map(|dir| report_dirs(dir, &evaluations)).unwrap_or_default();
    let warnings: Vec<String> = plan.warnings.iter().map(ToString::to_string).collect();
    for (k, (split_dir, set, trackers)) in evaluations.iter().enumerate() {
        let group: Vec<&Sequence> = set.iter().map(|&s| &plan.request.sequences[s]).collect();
        let report = report_dirs.get(k).map(PathBuf::as_path);
        pool.install(|| compare(split_dir, &group, trackers, report, &warnings, &args, common))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Where `--report DIR` writes each evaluation's page: `DIR/index.html` when the run makes one
/// evaluation; with several (sequences of two splits, or variants that ran on different sets of
/// sequences), one sub-folder each, named after the split (`DIR/MOT17-train/`) and numbered when a
/// split has several groups (`DIR/MOT17-train-2/`), so that no page replaces another.
fn report_dirs(dir: &Path, evaluations: &[(PathBuf, Vec<usize>, Vec<String>)]) -> Vec<PathBuf> {
    if evaluations.len() <= 1 {
        return vec![dir.to_path_buf(); evaluations.len()];
    }
    let label = |split: &Path| -> String {
        let names: Vec<String> =
            split.components().rev().take(2).map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
        names.into_iter().rev().collect::<Vec<_>>().join("-")
    };
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    evaluations
        .iter()
        .map(|(split, _, _)| {
            let base = label(split);
            let count = seen.entry(base.clone()).or_default();
            *count += 1;
            if *count == 1 { dir.join(base) } else { dir.join(format!("{base}-{count}")) }
        })
        .collect()
}

/// `<SEQ>` of `<SEQ>/det/det.txt`.
fn sequence_of_det_txt(path: &Path) -> String {
    path.ancestors().nth(2).and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Where the results went: the variants that wrote at least one result file.
fn print_written(plan: &Plan, reports: &[JobReport], out: &Path) {
    let written = reports.iter().filter(|r| r.outcome.is_ok()).count();
    if written == 0 {
        eprintln!("wrote no result files");
        return;
    }
    let folders: Vec<String> = plan
        .configs_run()
        .iter()
        .filter(|c| reports.iter().any(|r| r.variant == c.name() && r.outcome.is_ok()))
        .map(|c| format!("{}/", c.name()))
        .collect();
    eprintln!(
        "wrote {written} result file{} and a config.toml per variant under {}: {}",
        if written == 1 { "" } else { "s" },
        out.shown(),
        folders.join(", ")
    );
}

/// Evaluates the variants just run on `sequences` (only those, not other folders under
/// `--out`) and prints them in one comparison.
fn compare(
    split_dir: &Path,
    sequences: &[&Sequence],
    trackers: &[String],
    report_dir: Option<&Path>,
    warnings: &[String],
    args: &RunArgs,
    common: &Common,
) -> anyhow::Result<()> {
    let mut config = mottrack_eval::EvalConfig::new(split_dir, &args.out);
    config.sequences = sequences.iter().map(|s| s.name.clone()).collect();
    // Sequences not named one by one: the report says how much of the split ran.
    config.what_is_there = args.sequences.is_empty();
    config.trackers = trackers.to_vec();
    // The rules: with --mot-dir those --benchmark names, else inferred from the sequence
    // names (and said), as `mottrack eval` does.
    config.benchmark = args.mot_dir.as_ref().and(args.benchmark.as_deref()).and_then(Benchmark::from_name);
    // With --report, one pass gives the metrics and the events of the page.
    let input = crate::cli::input::Input { config, threads: args.threads };
    let mut comparison = None;
    if report_dir.is_some() {
        let baseline = crate::cli::report::baseline_of(&input, args.delta.as_deref())
            .map_err(|e| anyhow::anyhow!("evaluating the run: {e:#}"))?;
        if input.config.trackers.contains(&baseline) {
            let window = mottrack_report::compare::DEFAULT_WINDOW;
            let compared = crate::cli::compare::comparison(&input, &baseline, &[], window)
                .map_err(|e| anyhow::anyhow!("evaluating the run: {e:#}"))?;
            comparison = Some(compared);
        }
    }
    let evaluated;
    let evaluation = match &comparison {
        Some(comparison) => comparison.evaluation(),
        None => {
            evaluated =
                mottrack_eval::evaluate(&input.config).map_err(|e| anyhow::anyhow!("evaluating the run: {e:#}"))?;
            &evaluated
        }
    };
    let markdown = args.format == mottrack_eval::report::Format::Markdown;
    let report = match &args.delta {
        Some(baseline) => mottrack_report::compare::render_delta_table(evaluation, baseline, markdown)?,
        None => mottrack_eval::report::render(evaluation, args.format),
    };
    let report = match (args.format, warnings.is_empty()) {
        (mottrack_eval::report::Format::Json, false) => crate::cli::run_notes::with_warnings(&report, warnings),
        _ => report,
    };
    if args.format == mottrack_eval::report::Format::Table && !common.quiet {
        eprintln!();
    }
    crate::cli::print_out(&report)?;
    if !report.ends_with('\n') {
        outln!();
    }
    if let Some(dir) = report_dir {
        let path = match &comparison {
            Some(comparison) => crate::cli::report::write_page(comparison, &input, dir)?,
            None => {
                let window = mottrack_report::compare::DEFAULT_WINDOW;
                crate::cli::report::write_report(&input, dir, args.delta.as_deref(), window)?
            }
        };
        if !common.quiet {
            eprintln!("report: {}", path.shown());
        }
    }
    Ok(())
}

fn print_summary(reports: &[JobReport], verbose: bool) {
    eprintln!(
        "{:<14} {:<18} {:>7} {:>8} {:>6} {:>8} {:>7}{}",
        "variant",
        "sequence",
        "frames",
        "rows",
        "ids",
        "re-ids",
        "status",
        if verbose { "      ms  restored  ids-created" } else { "" }
    );
    for r in reports {
        let status = if r.outcome.is_ok() { "ok" } else { "FAILED" };
        let extra = if verbose {
            format!(" {:>7.1} {:>9} {:>12}", r.seconds * 1e3, r.restored, r.ids_created)
        } else {
            String::new()
        };
        eprintln!(
            "{:<14} {:<18} {:>7} {:>8} {:>6} {:>8} {:>7}{}",
            r.variant, r.sequence, r.frames, r.rows, r.ids_written, r.reidentifications, status, extra
        );
    }
}

//! `mottrack eval`: evaluate result files against ground truth exactly as TrackEval (the
//! official MOTChallenge kit) does, and print or write the report.

use crate::cli::Common;
use crate::eval::{self, Benchmark, EvalConfig, Format, MetricSet};
use crate::mot::Split;
use crate::mot::catalog::{BUNDLED, DataRoot};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// A metric family for `--metrics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Metric {
    /// CLEAR MOT: MOTA, MOTP, MODA, recall, precision, MT/PT/ML, IDSW, Frag.
    Clear,
    /// Identity: IDF1, IDR, IDP.
    Identity,
    /// HOTA, DetA, AssA, LocA over the 19 localisation thresholds.
    Hota,
}

/// Arguments of `mottrack eval`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  mottrack eval --results results/                       # the bundled benchmark data/synth/train\n  mottrack eval --benchmark MOT16 --results results-mot16/   # data/MOT16/train\n  mottrack eval --seq MOT17-09 --results results/         # its split folder, found in the data root\n  mottrack eval --mot-dir ../shared/data/MOT16/train --results results/\n  mottrack eval --mot-dir MOT17/train --results results/ --seq MOT17-09-FRCNN --format json --output eval.json\n  mottrack eval --mot-dir MOT16/train --results res/ --trackeval-dir te-out/   # TrackEval's own files\n\nThe numbers are TrackEval's (HOTA, CLEAR, Identity, Count), bit for bit."
)]
pub struct EvalArgs {
    /// Override: the split folder with one folder per sequence, each holding `seqinfo.ini`
    /// and `gt/gt.txt` (e.g. MOT16/train). Default: the split of --benchmark/--split or of
    /// the --seq names in the data root, or the bundled benchmark's train split.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,

    /// Results: a folder of `<SEQ>.txt` files (one tracker), or a folder of tracker or
    /// variant folders each holding `<SEQ>.txt` (what `mottrack run` writes; TrackEval's
    /// `<tracker>/data/<SEQ>.txt` also works). Every tracker found is evaluated and they
    /// are compared in one table. Non-.txt files are ignored.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,

    /// Benchmark (any case): its split folder in the data root (without --mot-dir) and its
    /// rules. MOT15: no preprocessing; MOT16/MOT17: tracker boxes on distractors removed,
    /// only pedestrians scored; MOT20: also non-MOT vehicles as distractors. Default rules:
    /// inferred from the sequence names (MOT17 rules when no name tells).
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,

    /// The split of --benchmark (default train).
    #[arg(long, value_enum, ignore_case = true)]
    pub split: Option<Split>,

    /// Evaluate only these sequences (repeatable or comma-separated). Default: every
    /// sequence folder of the split that has gt/gt.txt.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = crate::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,

    /// Evaluate only these trackers, subfolders of --results (repeatable or
    /// comma-separated). Default: every tracker found.
    #[arg(long = "tracker", value_name = "NAME", value_delimiter = ',')]
    pub trackers: Vec<String>,

    /// Metric families to compute, comma-separated (TrackEval's Count is always included).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "clear,identity,hota")]
    pub metrics: Vec<Metric>,

    /// Report format: `table` (readable, percentages), `markdown`, `csv` or `json` (every
    /// TrackEval field, raw fractions, counts as integers).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Write the report to FILE instead of standard output (`-`: standard output). A regular
    /// file is replaced atomically; a FIFO or device is written through. The evaluation's
    /// own inputs (gt, seqinfo.ini, result files) are refused.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write TrackEval's own result files, byte-identical to TrackEval's:
    /// `DIR/<tracker>/pedestrian_summary.txt` and `DIR/<tracker>/pedestrian_detailed.csv`.
    #[arg(long, value_name = "DIR")]
    pub trackeval_dir: Option<PathBuf>,

    /// Worker threads; sequences are evaluated in parallel (0 = one per core). The
    /// results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
}

/// The split folder to evaluate on, the rules `benchmark` names and the sequence names:
/// `mot_dir` when given (then `benchmark` names the rules only), else the data root's split
/// of `benchmark`, or the split the `sequences` names lie in, or the bundled benchmark's.
/// Shared by `eval`, `explain`, `compare`, `plot` and `report`.
pub fn split_dir(
    mot_dir: Option<&std::path::Path>,
    benchmark: Option<&str>,
    split: Option<Split>,
    sequences: &[String],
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
        0 => bail!("no sequence {} in the {chosen} split of {}", sequences.join(", "), root.dir.display()),
        _ => bail!(
            "the sequences {} lie in different split folders ({}); evaluate one split at a time",
            sequences.join(", "),
            dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Refuses an `--output` that is one of the files an evaluation of `config` reads: a
/// `gt.txt`, a `seqinfo.ini` or a tracker's result file (the same file, by device and inode).
pub fn refuse_inputs(output: &std::path::Path, config: &EvalConfig) -> Result<()> {
    use crate::eval::layout::{find_sequences, find_trackers};
    let Ok(sequences) = find_sequences(&config.mot_dir, &config.sequences) else { return Ok(()) };
    let trackers = find_trackers(&config.results, &sequences).unwrap_or_default();
    let mut inputs: Vec<(PathBuf, String)> = Vec::new();
    for sequence in &sequences {
        inputs.push((sequence.gt_path.clone(), format!("the gt file of {}", sequence.name)));
        if let Some(dir) = sequence.gt_path.parent().and_then(std::path::Path::parent) {
            inputs.push((dir.join("seqinfo.ini"), format!("the seqinfo.ini of {}", sequence.name)));
        }
        for tracker in &trackers {
            inputs.push((
                tracker.file(&sequence.name),
                format!("the result file of {} on {}", tracker.name, sequence.name),
            ));
        }
    }
    crate::io::atomic::refuse_input(output, inputs.iter().map(|(p, w)| (p.as_path(), w.clone())))?;
    Ok(())
}

/// The hidden files (temporary files of interrupted writers among them) in the tracker
/// folders of `config`: never read, listed with `-v`.
fn hidden_files(config: &EvalConfig) -> Vec<PathBuf> {
    use crate::eval::layout::{find_sequences, find_trackers};
    let Ok(sequences) = find_sequences(&config.mot_dir, &config.sequences) else { return Vec::new() };
    let mut found = Vec::new();
    for tracker in find_trackers(&config.results, &sequences).unwrap_or_default() {
        for entry in std::fs::read_dir(&tracker.data_dir).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if crate::io::entry::is_hidden(&name) && name != crate::io::lock::LOCK_FILE {
                found.push(entry.path());
            }
        }
    }
    found.sort();
    found
}

impl EvalArgs {
    /// The validated configuration.
    pub fn config(&self, common: &Common) -> Result<EvalConfig> {
        if self.metrics.is_empty() {
            bail!("--metrics needs at least one of clear, identity, hota");
        }
        let (mot_dir, benchmark, sequences) =
            split_dir(self.mot_dir.as_deref(), self.benchmark.as_deref(), self.split, &self.sequences, common)?;
        Ok(EvalConfig {
            mot_dir,
            results: self.results.clone(),
            benchmark,
            sequences,
            trackers: self.trackers.clone(),
            metrics: MetricSet {
                hota: self.metrics.contains(&Metric::Hota),
                clear: self.metrics.contains(&Metric::Clear),
                identity: self.metrics.contains(&Metric::Identity),
            },
            quiet: common.quiet,
        })
    }
}

/// Runs `mottrack eval`.
pub fn execute(args: EvalArgs, common: &Common) -> Result<ExitCode> {
    let config = args.config(common)?;
    let pool = crate::cli::thread_pool(args.threads)?;
    let evaluation = pool.install(|| eval::evaluate(&config))?;
    if common.verbose {
        for path in hidden_files(&config) {
            eprintln!("note: ignored {} (a hidden or temporary file, never read)", path.display());
        }
    }
    let report = eval::render(&evaluation, args.format);
    let machine_readable = matches!(args.format, Format::Csv | Format::Json);
    if machine_readable && !common.quiet && evaluation.benchmark_source != eval::BenchmarkSource::Given {
        // The readable formats print this line themselves.
        eprintln!("note: {}", eval::report::benchmark_note(&evaluation));
    }
    // The report file first: if it cannot be written, no TrackEval file is left behind.
    if let Some(path) = &args.output {
        refuse_inputs(path, &config)?;
        crate::io::atomic::write_output(path, report.as_bytes())?;
        if !common.quiet && !crate::io::atomic::is_stdout(path) {
            eprintln!("wrote {}", path.display());
        }
    }
    if let Some(dir) = &args.trackeval_dir {
        eval::trackeval_files::write(dir, &evaluation)?;
        if !common.quiet {
            eprintln!("wrote TrackEval's files under {}", dir.display());
        }
    }
    if args.output.is_none() {
        let mut stdout = std::io::stdout().lock();
        stdout.write_all(report.as_bytes())?;
        stdout.flush()?;
    }
    Ok(ExitCode::SUCCESS)
}

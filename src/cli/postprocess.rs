//! `mottrack postprocess`: a config's `[postprocess]` stage applied to result files already
//! written, into a new results folder.

use crate::cli::Common;
use anyhow::{Context as _, bail};
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_data::mot::benchmark::Split;
use mottrack_run::{PostprocessRequest, postprocess};
use mottrack_track::config::VariantConfig;
use mottrack_track::variants::{self, Assignment};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `mottrack postprocess`.
#[derive(Debug, Args)]
#[command(
    override_usage = concat!(
        "mottrack postprocess [OPTIONS] --results <DIR> \\\n",
        "       <--variant <NAME>|--config <FILE>>",
    ),
    after_help = "Examples and details: mottrack postprocess --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # StrongSORT++'s GSI on a strongsort run: writes results/strongsort+smoothing=gsi/,\n",
        "  # the same files as `mottrack run --variant strongsort --set postprocess.smoothing=gsi`\n",
        "  mottrack postprocess --results results/strongsort --variant strongsort \\\n",
        "      --set postprocess.smoothing=gsi\n",
        "\n",
        "  # GSI on another tracker's MOT17 train results (frames checked against\n",
        "  # data/MOT17/train/<SEQ>/seqinfo.ini), into smoothed/gsi/\n",
        "  mottrack postprocess --results their-tracker --config gsi.toml --out smoothed\n",
        "\n",
        "  # ByteTrack's linear interpolation (dti) of gaps up to 18 frames, tracks of 26+ rows\n",
        "  mottrack postprocess --results results/sort --variant sort \\\n",
        "      --set postprocess.interpolate_max_gap=18 --set postprocess.interpolate_min_track_len=26\n",
        "\n",
        "Only the config's [postprocess] table is used (interpolate_max_gap, ",
        "interpolate_min_track_len, smoothing, gsi_interval, gsi_tau; `mottrack config show ",
        "strongsort` shows them); at least one step must be on. Results: ",
        "<out>/<config name>/<SEQ>.txt (frame,id,x,y,w,h,1,-1,-1,-1; kept and smoothed rows ",
        "with two decimals, rows the linear interpolation alone adds with every digit) and ",
        "<out>/<config name>/config.toml, ",
        "as `mottrack run` writes them. Each input is read as `mottrack eval` reads it (an ",
        "error names its file and line), with its frames checked against the sequence's ",
        "seqinfo.ini, found in the data root as eval finds it (or --mot-dir); its other ",
        "columns (confidence, class) are not kept. Every input is checked before anything is ",
        "written. The output folder follows run's rules: it is locked for the command, one ",
        "holding another config's results is refused without --force, files are written ",
        "atomically.",
    )
)]
pub struct PostprocessArgs {
    /// The result files: a folder of <SEQ>.txt
    ///
    /// One tracker's MOTChallenge result files (written by `mottrack run` or another tool;
    /// comma, tab or space separated). Files that are not `.txt` (such as config.toml) and
    /// hidden files are ignored.
    #[arg(long, value_name = "DIR")]
    pub results: PathBuf,
    /// The built-in config whose [postprocess] table to apply
    ///
    /// With --set to turn a step on (`mottrack config list` lists them). Its name, with the
    /// --set changes, names the output folder.
    #[arg(long, value_name = "NAME", conflicts_with = "config", required_unless_present = "config")]
    pub variant: Option<String>,
    /// A config file whose [postprocess] table to apply
    ///
    /// Its `name` is the output folder.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Change a config key (repeatable)
    ///
    /// E.g. postprocess.smoothing=gsi, postprocess.gsi_tau=5: the config is renamed
    /// <name>+smoothing=gsi, as in `mottrack run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Only these sequences (repeatable, comma-separated)
    ///
    /// Default: every <SEQ>.txt of --results.
    #[arg(long = "seq", value_name = "NAME", value_delimiter = ',', value_parser = mottrack_data::mot::catalog::sequence_name)]
    pub sequences: Vec<String>,
    /// Override: the split folder (e.g. MOT17/train)
    ///
    /// Where each sequence's seqinfo.ini is, instead of the data root's split of
    /// --benchmark/--split, of the --seq names or of the result files.
    #[arg(long, value_name = "DIR")]
    pub mot_dir: Option<PathBuf>,
    /// Benchmark whose split holds the sequences
    #[arg(long, value_name = "NAME")]
    pub benchmark: Option<String>,
    /// Split of --benchmark: train, val, test, val-half
    ///
    /// Default: train. `val-half` takes its sequences from the train folder: the result
    /// files are post-processed whole, as `run` wrote them.
    #[arg(long, value_parser = crate::cli::named::<Split>(), ignore_case = true, hide_possible_values = true)]
    pub split: Option<Split>,
    /// Output folder
    ///
    /// The results go to <out>/<config name>/. It is locked for the command
    /// (<out>/.mottrack.lock, removed at the end).
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub out: PathBuf,
    /// Replace results of another config
    ///
    /// Replace an <out>/<config name>/ that holds results of another config (a different
    /// config.toml); without it the command is refused.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (0: one per core)
    ///
    /// Files are processed in parallel; the output does not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::threads_parser())]
    pub threads: usize,
}

/// The config: `--variant` or `--config`, with the `--set` changes.
fn choose_config(args: &PostprocessArgs) -> anyhow::Result<VariantConfig> {
    let config = match (&args.variant, &args.config) {
        (Some(name), _) => variants::built_in(std::slice::from_ref(name))?.remove(0),
        (None, Some(path)) => VariantConfig::read(path)?,
        (None, None) => bail!("give --variant NAME or --config FILE"),
    };
    let assignments: Vec<Assignment> = args.sets.iter().map(|s| Assignment::parse(s)).collect::<Result<_, _>>()?;
    Ok(variants::apply(&config, &assignments)?)
}

/// The sequence names of the `<SEQ>.txt` files of `dir` (regular, visible), sorted.
fn result_files(dir: &Path) -> anyhow::Result<Vec<String>> {
    if !dir.is_dir() {
        bail!("--results {}: {}", dir.shown(), if dir.exists() { "not a folder" } else { "no such folder" });
    }
    let entries = std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.shown()))?;
    let mut names: Vec<String> = entries
        .flatten()
        // A link to a file counts (its target is read as any input is).
        .filter(|entry| std::fs::metadata(entry.path()).is_ok_and(|m| m.is_file()))
        .filter_map(|entry| entry.file_name().to_str().and_then(|n| n.strip_suffix(".txt")).map(str::to_string))
        .filter(|name| !name.starts_with('.'))
        .collect();
    names.sort();
    Ok(names)
}

/// Runs `mottrack postprocess`.
pub fn execute(args: PostprocessArgs, common: &Common) -> anyhow::Result<ExitCode> {
    let config = choose_config(&args)?;
    let mut names = result_files(&args.results)?;
    if args.sequences.is_empty() {
        if let Some(bad) = names.iter().find(|n| mottrack_data::mot::catalog::sequence_name(n).is_err()) {
            bail!("{}: {bad}.txt is not named after a sequence (<SEQ>.txt)", args.results.shown());
        }
    } else {
        let missing: Vec<&String> = args.sequences.iter().filter(|s| !names.contains(s)).collect();
        if let Some(name) = missing.first() {
            bail!("{}: no result file {name}.txt", args.results.shown());
        }
        names = args.sequences.clone();
    }
    if names.is_empty() {
        bail!("{}: no result files (<SEQ>.txt) in it", args.results.shown());
    }
    let (split_dir, _, _) = crate::cli::input::split_dir(
        args.mot_dir.as_deref(),
        args.benchmark.as_deref(),
        args.split,
        &args.sequences,
        &args.results,
        common,
    )?;
    let (sequences, problems) = mottrack_data::mot::catalog::split_folder(&split_dir, &names);
    if !problems.is_empty() {
        let lines: Vec<String> = problems.iter().map(ToString::to_string).collect();
        bail!(
            "the frame counts of the result files come from their sequences' seqinfo.ini (choose the split with \
             --benchmark/--split or --mot-dir):\n  {}",
            lines.join("\n  ")
        );
    }
    let files = sequences
        .into_iter()
        .map(|s| {
            let path = args.results.join(format!("{}.txt", s.name));
            (s, path)
        })
        .collect();
    let request = PostprocessRequest { files, config, out_dir: args.out.clone(), force: args.force };
    let report = crate::cli::main_thread_pool(args.threads)?.install(|| postprocess(&request))?;
    if !common.quiet {
        for (path, pid) in &report.removed_temporaries {
            eprintln!(
                "note: removed {}, a temporary file left by process {pid}, which is no longer running",
                path.shown()
            );
        }
        for file in &report.written {
            eprintln!("{}: {} rows read, {} written", file.sequence, file.rows_in, file.rows_out);
        }
        eprintln!(
            "wrote {} result file{} and config.toml to {}",
            report.written.len(),
            if report.written.len() == 1 { "" } else { "s" },
            report.folder.shown()
        );
    }
    Ok(ExitCode::SUCCESS)
}

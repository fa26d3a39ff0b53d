//! `mottrack run`: track sequences with one or more variants and write result files.

use crate::cli::{EXIT_FAILURE, thread_pool};
use crate::io::sequences::discover;
use crate::runner::{JobReport, RunPlan, run};
use crate::track::config::DEFAULT_VARIANTS;
use crate::track::variant::{VariantConfig, built_in_names};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mottrack run`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  mottrack run                                   # all variants on the bundled benchmark\n  mottrack run --mot-dir MOT17/train --detections deep_sort_dets/MOT17_train --seq MOT17-09-FRCNN --variant baseline\n  mottrack run --config my.toml --out results/\n\nResults: <out>/<variant>/<SEQ>.txt (frame,id,x,y,w,h,1,-1,-1,-1) and <out>/<variant>/config.toml."
)]
pub struct RunArgs {
    /// Split folder holding the sequence folders (each with a seqinfo.ini), e.g. MOT16/train.
    #[arg(long, value_name = "DIR", default_value = "data/synth/train")]
    pub mot_dir: PathBuf,
    /// Folder of Deep SORT detection files <SEQ>.npy (N x (10+D) or N x (7+D), float64 or float32).
    #[arg(long, value_name = "DIR", default_value = "data/synth/detections")]
    pub detections: PathBuf,
    /// Sequence to run (repeatable); default: every sequence folder under --mot-dir.
    #[arg(long = "seq", value_name = "NAME")]
    pub sequences: Vec<String>,
    /// Built-in variant to run (repeatable): one of the configs/*.toml names: baseline, dice,
    /// dice-memory (Deep SORT and the thesis variants), or the peer trackers sort, bytetrack,
    /// ocsort (boxes and scores only, exact to their reference code). Default: baseline, dice
    /// and dice-memory (or none when --config is given).
    #[arg(long = "variant", value_name = "NAME", value_parser = clap::builder::PossibleValuesParser::new(built_in_names()))]
    pub variants: Vec<String>,
    /// A tracker config file to run (repeatable); see configs/*.toml for every key.
    #[arg(long = "config", value_name = "FILE")]
    pub configs: Vec<PathBuf>,
    /// Output folder; results go to <out>/<variant>/<SEQ>.txt.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub out: PathBuf,
    /// Worker threads (0: one per core). Output is identical for any value.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Dimension D of the appearance features in the .npy files (0: boxes and scores only,
    /// for the trackers without appearance: sort, bytetrack, ocsort).
    #[arg(long, value_name = "D", default_value_t = 128, value_parser = parse_dimension)]
    pub feature_dim: usize,
    /// No progress bar, no log lines (errors are still printed).
    #[arg(long, short)]
    pub quiet: bool,
    /// Print per-job details (timing, memory re-identifications).
    #[arg(long, short)]
    pub verbose: bool,
    /// Do not evaluate after the run. By default, when every sequence has gt/gt.txt, the
    /// variants are evaluated (TrackEval rules) and compared in one table on stdout.
    #[arg(long)]
    pub no_eval: bool,
    /// Format of the comparison printed after the run.
    #[arg(long, value_name = "FORMAT", value_enum, default_value = "table")]
    pub format: crate::eval::Format,
    /// Add a Δ column after each metric of the comparison (table or markdown): the
    /// difference from this variant on the same sequence, e.g. `--delta baseline`.
    #[arg(long, value_name = "VARIANT")]
    pub delta: Option<String>,
    /// After the evaluation, write the HTML report (comparison, plots, identity switches;
    /// see `mottrack report`) to DIR/index.html, compared with --delta or `baseline`.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

fn parse_dimension(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(value) if value <= 65536 => Ok(value),
        _ => Err(format!("expected a feature dimension from 0 to 65536, found {text:?}")),
    }
}

/// Runs `mottrack run`.
pub fn execute(args: RunArgs) -> anyhow::Result<ExitCode> {
    if args.delta.is_some() && !matches!(args.format, crate::eval::Format::Table | crate::eval::Format::Markdown) {
        anyhow::bail!(
            "--delta adds a column to the table and markdown formats; for csv or json use `mottrack compare`"
        );
    }
    let mut configs: Vec<VariantConfig> = Vec::new();
    let variants: Vec<String> = if args.variants.is_empty() && args.configs.is_empty() {
        DEFAULT_VARIANTS.iter().map(|name| name.to_string()).collect()
    } else {
        args.variants.clone()
    };
    for name in &variants {
        configs.push(VariantConfig::built_in(name)?);
    }
    for path in &args.configs {
        configs.push(VariantConfig::read(path)?);
    }
    if args.feature_dim == 0
        && let Some(config) = configs.iter().find(|c| c.needs_features())
    {
        anyhow::bail!("variant {:?} uses appearance features, which --feature-dim 0 leaves out", config.name());
    }
    let sequences = discover(&args.mot_dir, &args.sequences)?;
    let plan = RunPlan {
        sequences,
        configs,
        detections_dir: args.detections.clone(),
        out_dir: args.out.clone(),
        feature_dim: args.feature_dim,
        quiet: args.quiet,
    };
    let pool = thread_pool(args.threads)?;
    let reports = pool.install(|| run(&plan))?;
    let failed: Vec<&JobReport> = reports.iter().filter(|r| r.outcome.is_err()).collect();
    if !args.quiet {
        print_summary(&reports, args.verbose);
    }
    let mut reported_inputs = std::collections::BTreeSet::new();
    for report in &failed {
        if let Err(error) = &report.outcome {
            if report.input_error {
                // One line per bad input file, not one per variant.
                if reported_inputs.insert(report.sequence.clone()) {
                    eprintln!("error: {}: {}", report.sequence, error);
                }
            } else {
                eprintln!("error: {} / {}: {}", report.variant, report.sequence, error);
            }
        }
    }
    if failed.is_empty() {
        let with_gt = plan.sequences.iter().all(|s| s.dir.join("gt").join("gt.txt").is_file());
        if !args.no_eval && with_gt {
            compare(&plan, &args)?;
        }
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("{} of {} jobs failed", failed.len(), reports.len());
        Ok(ExitCode::from(EXIT_FAILURE))
    }
}

/// Evaluates the variants just run (only those, not other folders under `--out`) and
/// prints them in one comparison.
fn compare(plan: &RunPlan, args: &RunArgs) -> anyhow::Result<()> {
    let mut config = crate::eval::EvalConfig::new(&args.mot_dir, &args.out);
    config.sequences = plan.sequences.iter().map(|s| s.name.clone()).collect();
    config.trackers = plan.configs.iter().map(|c| c.name().to_string()).collect();
    config.threads = args.threads;
    // One evaluation for all variants: the gt is read and preprocessed once.
    let combined = Some(crate::eval::evaluate(&config).map_err(|e| anyhow::anyhow!("evaluating the run: {e:#}"))?);
    if let Some(evaluation) = combined {
        let markdown = args.format == crate::eval::Format::Markdown;
        let report = match &args.delta {
            Some(baseline) => crate::report::compare::render_delta_table(&evaluation, baseline, markdown)?,
            None => crate::eval::render(&evaluation, args.format),
        };
        if args.format == crate::eval::Format::Table && !args.quiet {
            eprintln!();
        }
        print!("{report}");
        if !report.ends_with('\n') {
            println!();
        }
    }
    if let Some(dir) = &args.report {
        let input = crate::cli::explain::InputArgs {
            results: args.out.clone(),
            mot_dir: args.mot_dir.clone(),
            benchmark: None,
            sequences: config.sequences.clone(),
            trackers: config.trackers.clone(),
            threads: args.threads,
        };
        let window = crate::report::compare::DEFAULT_WINDOW;
        let path = crate::cli::report::write_report(&input, dir, args.delta.as_deref(), window)?;
        if !args.quiet {
            eprintln!("report: {}", path.display());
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

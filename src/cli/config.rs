//! `mottrack config`: the built-in tracker configs.

use crate::cli::Common;
use mottrack_track::config::{BUILT_IN, built_in_names};
use mottrack_track::variants::VariantError;
use clap::{Args, Subcommand};
use std::process::ExitCode;

/// Arguments of `mottrack config`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  mottrack config list\n  mottrack config show dice-memory > my.toml   # edit, then: mottrack run --config my.toml\n  mottrack run --variant dice-memory --set stages.memory.max_age=90   # a changed copy, no file needed"
)]
pub struct ConfigArgs {
    /// What to show.
    #[command(subcommand)]
    pub action: Action,
}

/// `config` actions.
#[derive(Debug, Subcommand)]
pub enum Action {
    /// Print a built-in config (TOML, every key; the file `run` copies into its results folder).
    Show {
        /// The variant name.
        name: String,
    },
    /// List the built-in variant names.
    List,
}

/// Runs `mottrack config`.
pub fn execute(args: ConfigArgs, _common: &Common) -> anyhow::Result<ExitCode> {
    match args.action {
        Action::Show { name } => {
            let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) else {
                let suggestions = mottrack_data::mot::suggest::nearest(&name, built_in_names());
                return Err(VariantError::Unknown { name, suggestions }.into());
            };
            crate::cli::print_out(text)?;
        }
        Action::List => {
            for name in built_in_names() {
                outln!("{name}");
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

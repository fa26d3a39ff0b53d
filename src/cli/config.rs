//! `mottrack config`: the built-in tracker configs.

use crate::cli::Common;
use clap::{Args, Subcommand};
use mottrack_track::config::{BUILT_IN, built_in_names};
use mottrack_track::variants::VariantError;
use std::process::ExitCode;

// Arguments of `mottrack config` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack config --help",
    after_long_help = concat!(
        "Examples:\n",
        "  mottrack config list\n",
        "\n",
        "  # edit, then: mottrack run --config my.toml\n",
        "  mottrack config show dice-memory > my.toml\n",
        "\n",
        "  # a changed copy, no file needed\n",
        "  mottrack run --variant dice-memory --set stages.memory.max_age=90",
    )
)]
pub struct ConfigArgs {
    /// What to show.
    #[command(subcommand)]
    pub action: Action,
}

// `config` actions (no doc comment: see `cli::Command`).
#[derive(Debug, Subcommand)]
pub enum Action {
    /// Print a built-in config as TOML
    ///
    /// Every key; the file `run` copies into its results folder.
    #[command(
        after_help = "Examples and details: mottrack config show --help",
        after_long_help = concat!(
            "Examples:\n",
            "  # edit, then: mottrack run --config my.toml\n",
            "  mottrack config show dice-memory > my.toml",
        )
    )]
    Show {
        /// The variant name
        ///
        /// One of `mottrack config list`.
        name: String,
    },
    /// List the built-in variant names
    #[command(
        after_help = "Examples and details: mottrack config list --help",
        after_long_help = concat!(
            "Examples:\n",
            "  mottrack config list\n",
            "\n",
            "  # every built-in config as a file of its own\n",
            "  for name in $(mottrack config list); do\n",
            "      mottrack config show $name > $name.toml\n",
            "  done",
        )
    )]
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

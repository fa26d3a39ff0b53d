//! `mottrack run`.

use clap::Args;
use std::process::ExitCode;

/// Arguments of `mottrack run`.
#[derive(Debug, Args)]
pub struct RunArgs {}

/// Runs `mottrack run`.
pub fn execute(_args: RunArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("mottrack run is not implemented yet")
}

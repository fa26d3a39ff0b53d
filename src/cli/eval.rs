//! `mottrack eval`.

use clap::Args;
use std::process::ExitCode;

/// Arguments of `mottrack eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {}

/// Runs `mottrack eval`.
pub fn execute(_args: EvalArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("mottrack eval is not implemented yet")
}

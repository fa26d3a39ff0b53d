//! `mottrack submit`.

use clap::Args;
use std::process::ExitCode;

/// Arguments of `mottrack submit`.
#[derive(Debug, Args)]
pub struct SubmitArgs {}

/// Runs `mottrack submit`.
pub fn execute(_args: SubmitArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("mottrack submit is not implemented yet")
}

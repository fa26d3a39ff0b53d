//! `mottrack synth`.

use clap::Args;
use std::process::ExitCode;

/// Arguments of `mottrack synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {}

/// Runs `mottrack synth`.
pub fn execute(_args: SynthArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("mottrack synth is not implemented yet")
}

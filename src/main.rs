//! The `mottrack` binary: parses the command line and turns the library's result into an
//! exit code. Everything else lives in the library.

use clap::Parser;
use std::process::ExitCode;

/// mimalloc keeps freed memory for reuse, which saves page faults between sequences.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let cli = mottrack::cli::Cli::parse();
    match mottrack::cli::execute(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(mottrack::cli::EXIT_FAILURE)
        }
    }
}

//! The `mottrack` binary: parses the command line, turns it into settings and calls the
//! library crates; the exit code says how it went.

mod cli;

use clap::Parser;
use std::process::ExitCode;

/// mimalloc keeps freed memory for reuse, which saves page faults between sequences.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

unsafe extern "C" {
    /// mimalloc's `mi_option_set` (part of the linked mimalloc).
    fn mi_option_set(option: std::ffi::c_int, value: std::ffi::c_long);
}

/// `mi_option_purge_delay` in mimalloc's `mi_option_e` (libmimalloc-sys does not export it; the
/// test below checks the index).
const MI_OPTION_PURGE_DELAY: std::ffi::c_int = 15;

fn main() -> ExitCode {
    // Freed memory is never handed back to the system: the process is short or reuses it,
    // and a purge (madvise of part of a huge page, as a worker thread ends) costs more.
    // SAFETY: sets an integer option; mimalloc is initialised before main.
    unsafe { mi_option_set(MI_OPTION_PURGE_DELAY, -1) };
    let cli = cli::Cli::try_parse().unwrap_or_else(|error| cli::exit_refused(error));
    match cli::execute(cli) {
        Ok(code) => code,
        Err(error) if cli::is_broken_pipe(&error) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(cli::EXIT_FAILURE)
        }
    }
}

#[cfg(test)]
mod tests {
    unsafe extern "C" {
        fn mi_option_get(option: std::ffi::c_int) -> std::ffi::c_long;
    }

    /// The index is a position in mimalloc's enum: its default (1000 ms in mimalloc 3) tells
    /// it from its neighbours (1 and 0), so a mimalloc whose enum moved fails here.
    #[test]
    fn the_purge_delay_index_is_mimallocs() {
        // SAFETY: reads an integer option.
        assert_eq!(unsafe { mi_option_get(super::MI_OPTION_PURGE_DELAY) }, 1000);
    }
}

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
    /// mimalloc's `mi_reserve_os_memory`: adds an arena of `size` bytes (returns 0 if it did).
    fn mi_reserve_os_memory(size: usize, commit: bool, allow_large: bool) -> std::ffi::c_int;
}

/// `mi_option_purge_delay` and `mi_option_arena_reserve` in mimalloc's `mi_option_e`
/// (libmimalloc-sys does not export them; the test below checks the indices).
const MI_OPTION_PURGE_DELAY: std::ffi::c_int = 15;
const MI_OPTION_ARENA_RESERVE: std::ffi::c_int = 23;

/// The blocks of address space mimalloc reserves beyond the first, in KiB (its default, 1 GiB,
/// needs bitmaps that fill a huge page of their own, zeroed by every run).
const ARENA_RESERVE_KIB: std::ffi::c_long = 256 << 10;

/// The first block, without transparent huge pages: mimalloc's smallest arena (32 MiB). A huge
/// page costs a 2 MiB zeroing at its first touch (and more where the host took the freed memory
/// back, as a VM's free page reporting does), which a short run that touches a few MiB pays
/// many times over; a run that outgrows this block gets huge pages in the next ones.
const FIRST_ARENA_BYTES: usize = 32 << 20;

/// Sets mimalloc's options and reserves its first arena before the first allocation (before
/// main): run as a constructor of the binary (ELF `.init_array`; elsewhere mimalloc keeps its
/// defaults). Options set here win over mimalloc's `MIMALLOC_*` environment variables.
#[cfg(all(not(test), target_os = "linux"))]
#[used]
#[unsafe(link_section = ".init_array")]
static SET_ALLOCATOR_OPTIONS: extern "C" fn() = set_allocator_options;

#[cfg_attr(test, allow(dead_code))]
extern "C" fn set_allocator_options() {
    // Freed memory is never handed back to the system: the process is short or reuses it,
    // and a purge (madvise of part of a huge page, as a worker thread ends) costs more.
    // SAFETY: sets integer options of the linked mimalloc and gives it address space.
    unsafe {
        mi_option_set(MI_OPTION_PURGE_DELAY, -1);
        mi_option_set(MI_OPTION_ARENA_RESERVE, ARENA_RESERVE_KIB);
        // Committed at once (one mapping; committing as it goes costs an mprotect per page
        // of the arena). On failure mimalloc reserves its own first block, with huge pages.
        mi_reserve_os_memory(FIRST_ARENA_BYTES, true, false);
    }
}

fn main() -> ExitCode {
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

    /// The indices are positions in mimalloc's enum: their defaults (1000 ms and 1 GiB in KiB
    /// in mimalloc 3) tell them from their neighbours (1 and 0; 0 and 10), so a mimalloc
    /// whose enum moved fails here (the test binary does not set them).
    #[test]
    fn the_option_indices_are_mimallocs() {
        // SAFETY: reads integer options.
        assert_eq!(unsafe { mi_option_get(super::MI_OPTION_PURGE_DELAY) }, 1000);
        assert_eq!(unsafe { mi_option_get(super::MI_OPTION_ARENA_RESERVE) }, 1 << 20);
    }
}

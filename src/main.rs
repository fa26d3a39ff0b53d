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

/// The message of a bus error in a map of an input file: the file shrank while it was read.
const BUS_ERROR_TAIL: &[u8] = b" changed while it was read (truncated?); run again\n";

/// `SIGBUS` in a map of an input file (a page beyond the end of a file truncated meanwhile):
/// one line naming the file (once, whichever threads fault), then the exit status of bad
/// input. Async-signal-safe: atomic operations, write(2), sigaction, raise and _exit only. A
/// bus error elsewhere, or one sent by another process, gets the default action.
extern "C" fn on_bus_error(_: std::ffi::c_int, info: *mut libc::siginfo_t, _: *mut std::ffi::c_void) {
    static REPORTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    // SAFETY: the kernel passes a valid siginfo_t to an SA_SIGINFO handler; si_addr is
    // meaningful only for a fault the kernel raised (si_code > 0).
    let (code, address) = unsafe { ((*info).si_code, (*info).si_addr() as usize) };
    let path = if code > 0 { mottrack_data::io::map::path_at(address) } else { None };
    let Some(path) = path else {
        // SAFETY: sigaction and raise are async-signal-safe; a zeroed action with SIG_DFL is
        // valid. The raised signal is delivered once this handler returns (a fault raises
        // it again anyway when the access is retried).
        unsafe {
            let mut default: libc::sigaction = std::mem::zeroed();
            default.sa_sigaction = libc::SIG_DFL;
            libc::sigaction(libc::SIGBUS, &default, std::ptr::null_mut());
            libc::raise(libc::SIGBUS);
        }
        return;
    };
    if !REPORTED.swap(true, std::sync::atomic::Ordering::AcqRel) {
        for part in [&b"error: "[..], path, BUS_ERROR_TAIL] {
            // SAFETY: writes bytes of live slices to stderr.
            unsafe { libc::write(2, part.as_ptr().cast(), part.len()) };
        }
    }
    // SAFETY: ends the process without running anything else.
    unsafe { libc::_exit(cli::EXIT_FAILURE.into()) }
}

/// Installs [`on_bus_error`], then lets the input files be read through memory maps (only
/// a process that handles their bus errors may map them).
fn map_inputs() {
    // SAFETY: a zeroed sigaction is valid; the handler has the SA_SIGINFO signature.
    let installed = unsafe {
        let mut action: libc::sigaction = std::mem::zeroed();
        action.sa_sigaction = on_bus_error as *const () as libc::sighandler_t;
        action.sa_flags = libc::SA_SIGINFO | libc::SA_ONSTACK;
        libc::sigemptyset(&mut action.sa_mask);
        libc::sigaction(libc::SIGBUS, &action, std::ptr::null_mut()) == 0
    };
    if installed {
        // SAFETY: the handler just installed reports a bus error in a map and exits.
        unsafe { mottrack_data::io::map::enable() };
    }
}

fn main() -> ExitCode {
    map_inputs();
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

    /// Set in the child process of [`a_bus_error_in_a_map_names_the_file_and_exits_1`] (the
    /// same test, run again): the detection file it truncates.
    const CHILD: &str = "MOTTRACK_TEST_BUS_ERROR_FILE";

    /// Frame, -1, box, confidence, then a 2-value feature, as a float64 `.npy` of `rows` rows.
    fn npy(rows: usize) -> Vec<u8> {
        let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, 9), }}");
        let mut header = format!("{dict:<117}\n").into_bytes();
        header.splice(0..0, *b"\x93NUMPY\x01\x00\x76\x00");
        for i in 0..rows {
            let row = [(i / 4 + 1) as f64, -1.0, 10.0, 20.0, 30.0, 60.0, 0.9, 1.0, 0.5];
            header.extend(row.iter().flat_map(|v| v.to_le_bytes()));
        }
        header
    }

    /// The child of [`a_bus_error_in_a_map_names_the_file_and_exits_1`]: maps a checked file
    /// with the handler installed, truncates the file once its stream is open, and reads a
    /// frame, which touches a page past the file's new end.
    fn bus_error_child(path: &std::path::Path) {
        use mottrack_data::io::detections::{DetectionIndex, Features, FrameSource};
        super::map_inputs();
        let index = DetectionIndex::check(path, 1000, 2, Features::Float32, |_| {}).unwrap();
        let mut stream = index.held_stream(Features::Float32).expect("the file is mapped");
        std::fs::File::options().write(true).open(path).unwrap().set_len(0).unwrap();
        let frame = stream.frame(900);
        panic!("the truncated map was read without a bus error: {:?}", frame.map(|f| f.rows.len()));
    }

    #[test]
    fn a_bus_error_in_a_map_names_the_file_and_exits_1() {
        if let Some(path) = std::env::var_os(CHILD) {
            return bus_error_child(std::path::Path::new(&path));
        }
        let temp = tempfile::tempdir().unwrap();
        let path = temp.path().join("SEQ-01.npy");
        std::fs::write(&path, npy(4000)).unwrap();
        let child = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "tests::a_bus_error_in_a_map_names_the_file_and_exits_1",
                "--nocapture",
                "--test-threads",
                "1",
            ])
            .env(CHILD, &path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&child.stderr);
        assert_eq!(child.status.code(), Some(i32::from(crate::cli::EXIT_FAILURE)), "{stderr}");
        let line = format!("error: {} changed while it was read (truncated?); run again\n", path.display());
        assert!(stderr.ends_with(&line), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

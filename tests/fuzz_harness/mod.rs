//! The fuzz harness of the reader tests (`fuzz_readers`, `fuzz_journal_names`), on stable
//! Rust: a small seeded mutator (bit flips, interesting bytes and tokens, deleted, repeated and
//! swapped ranges) and [`fuzz`], which runs a reader on mutations of real files, each in a
//! worker thread under a [`TIME_CAP`]: a panic, a hang, an error message of several lines or
//! over [`MAX_MESSAGE`] characters is a failure. Every input is at most [`MAX_INPUT`] bytes.
//!
//! `MOTTRACK_FUZZ_CASES=N` sets the number of inputs per reader (default [`DEFAULT_CASES`]),
//! `MOTTRACK_FUZZ_SEED=S` the mutator's seed; the counts are printed (run with
//! `--nocapture` to see them).
#![allow(dead_code)]

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Inputs per reader by default: the whole harness stays well under a minute in CI.
pub const DEFAULT_CASES: usize = 1500;
/// The largest input, in bytes.
pub const MAX_INPUT: usize = 256 * 1024;
/// A hang guard, not a speed limit: an input still unread after this long is a hang (the
/// slowest input takes milliseconds; the printed line gives the slowest time).
pub const TIME_CAP: Duration = Duration::from_secs(60);
/// The longest error message accepted (the readers quote at most 80 characters of a field).
pub const MAX_MESSAGE: usize = 1000;
/// The peak resident memory of the whole harness.
pub const MAX_PEAK_RSS: u64 = 1 << 30;

/// xorshift64*: a deterministic generator without dependencies.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
}

pub const BYTES: &[u8] = b"\0\n\r\t ,.-+eE0159[]=:;#\"'{}()_\x7f\xff\xef\xbb\xbf";
pub const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "-3",
    "0",
    "1e308",
    "1e-320",
    "4294967296",
    "99999999999999999999999",
    "-0.0",
    "1.5",
    "\u{feff}",
    "[Sequence]",
    "[sequence]",
    "seqLength=",
    "seqLength=4000000000\n",
    ",,,,",
    "\r\n",
    "\n\n",
    "= = =",
    "max_age = 4294967295\n",
    "'shape': (",
    "'descr': '<f4', ",
    "'fortran_order': True, ",
    "True",
    "}",
    "((((((((",
    "\u{0}\u{0}",
    "\u{301}",
];

/// One to four mutations of `seed`, at most [`MAX_INPUT`] bytes; with `head`, half of them
/// hit the first `head` bytes (the `.npy` header).
pub fn mutate(seed: &[u8], rng: &mut Rng, head: usize) -> Vec<u8> {
    let mut data = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let limit = if head > 0 && rng.below(2) == 0 { head.min(data.len()) } else { data.len() };
        let at = rng.below(limit + 1).min(data.len());
        match rng.below(9) {
            0 if !data.is_empty() => {
                let i = at.min(data.len() - 1);
                data[i] ^= 1 << rng.below(8);
            }
            1 if !data.is_empty() => {
                let i = at.min(data.len() - 1);
                data[i] = BYTES[rng.below(BYTES.len())];
            }
            2 => {
                let token = TOKENS[rng.below(TOKENS.len())].as_bytes();
                data.splice(at..at, token.iter().copied());
            }
            3 => {
                let end = (at + 1 + rng.below(64)).min(data.len());
                data.drain(at..end);
            }
            4 => {
                // Repeat a range, sometimes many times (long lines, many rows).
                let end = (at + 1 + rng.below(200)).min(data.len());
                let piece = data[at..end].to_vec();
                let times = if rng.below(8) == 0 { 1 + rng.below(2000) } else { 1 + rng.below(3) };
                for _ in 0..times {
                    data.splice(at..at, piece.iter().copied());
                    if data.len() > MAX_INPUT {
                        break;
                    }
                }
            }
            5 => data.truncate(at),
            6 => {
                // Swap two lines.
                let lines: Vec<&[u8]> = data.split(|&b| b == b'\n').collect();
                if lines.len() > 2 {
                    let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                    let mut lines: Vec<Vec<u8>> = lines.iter().map(|l| l.to_vec()).collect();
                    lines.swap(i, j);
                    data = lines.join(&b'\n');
                }
            }
            7 => {
                // Replace a number-like run with a token.
                let token = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let mut end = at;
                while end < data.len() && (data[end].is_ascii_digit() || data[end] == b'.') {
                    end += 1;
                }
                data.splice(at..end, token.iter().copied());
            }
            _ => {
                if !data.is_empty() {
                    let i = at.min(data.len() - 1);
                    data[i] = rng.next() as u8;
                }
            }
        }
    }
    data.truncate(MAX_INPUT);
    data
}

/// What went wrong with one input.
#[derive(Debug)]
pub enum Failure {
    Panic(String),
    Hang,
    BadMessage(String),
}

/// The start of a message that reports a broken property (not a refusal): always a failure.
pub const BROKEN: &str = "submit packs what eval refuses";

/// A reader under test: a name and a function from input bytes to `Ok` or an error message.
pub type Reader = fn(&[u8], &Path) -> Result<(), String>;

/// Runs `reader` on `cases` mutations of `seeds` and returns the failures (with their input).
pub fn fuzz(
    name: &str,
    reader: Reader,
    seeds: &[Vec<u8>],
    cases: usize,
    head: usize,
    strict_messages: bool,
) -> Vec<(Failure, Vec<u8>)> {
    let seed = std::env::var("MOTTRACK_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5EED_u64);
    let mut rng =
        Rng(seed ^ name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)));
    let scratch_dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    let (mut accepted, mut refused, mut slowest, mut long_messages) = (0usize, 0usize, Duration::ZERO, 0usize);
    let started = Instant::now();
    // Each reader once on its unmutated seeds, then on the mutations.
    let inputs =
        seeds.iter().cloned().chain((0..cases).map(|_| mutate(&seeds[rng.below(seeds.len())], &mut rng, head)));
    for (index, input) in inputs.take(cases).enumerate() {
        let (sender, receiver) = mpsc::channel();
        let scratch = scratch_dir.path().join(format!("input-{index}.npy"));
        let shared_input = input.clone();
        let begun = Instant::now();
        std::thread::spawn(move || {
            let result = std::panic::catch_unwind(|| reader(&shared_input, &scratch));
            let _ = std::fs::remove_file(&scratch);
            let _ = sender.send(result);
        });
        match receiver.recv_timeout(TIME_CAP) {
            Ok(Ok(Ok(()))) => accepted += 1,
            Ok(Ok(Err(message))) if message.starts_with(BROKEN) => {
                failures.push((Failure::BadMessage(message.chars().take(400).collect()), input));
            }
            Ok(Ok(Err(message))) => {
                refused += 1;
                if message.contains('\n') || message.chars().count() > MAX_MESSAGE {
                    long_messages += 1;
                    if strict_messages {
                        failures.push((Failure::BadMessage(message.chars().take(400).collect()), input));
                    }
                }
            }
            Ok(Err(panic)) => {
                let text = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                failures.push((Failure::Panic(text), input));
            }
            Err(_) => failures.push((Failure::Hang, input)),
        }
        slowest = slowest.max(begun.elapsed());
    }
    println!(
        "fuzz_readers: {name}: {cases} inputs ({} seeds), {accepted} accepted, {refused} refused, {} failures, {long_messages} messages of several lines or over {MAX_MESSAGE} characters{}; slowest {:.1} ms, total {:.2} s",
        seeds.len(),
        failures.len(),
        if strict_messages { "" } else { " (not yet enforced for this reader)" },
        slowest.as_secs_f64() * 1e3,
        started.elapsed().as_secs_f64()
    );
    failures
}

pub fn cases() -> usize {
    std::env::var("MOTTRACK_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_CASES)
}

/// Peak resident memory of this process in bytes (Linux), if known.
pub fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

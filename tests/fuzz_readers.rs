//! A fuzz harness over every input reader, on stable Rust. A small
//! seeded mutator (bit flips, interesting bytes and tokens, deleted, repeated and swapped
//! ranges) turns real files (the bundled `data/synth` files, `configs/`, and `../shared`'s
//! MOT16/17 files when present, as they must be with `MOTTRACK_REQUIRE_SHARED=1`) into
//! malformed inputs for the gt, result-file (`eval`'s reader, `submit`'s rules and
//! `submit::pack` on a results folder), det.txt, seqinfo.ini, config and `.npy` readers, and
//! `tune`'s journal reader (with the header's space parsed as `tune merge` does). Every input is at
//! most [`MAX_INPUT`] bytes and runs in a worker thread under a [`TIME_CAP`]; a panic, a hang,
//! an error message of several lines or over [`MAX_MESSAGE`] characters fails the test, and so
//! does a peak memory over [`MAX_PEAK_RSS`] for the whole run.
//!
//! The name writers ([`mottrack_core::names`] and the tables built on it) get mutated hostile
//! names ([`common::hostile_names`]): each output must stay on one line, forge no Markdown
//! cell or HTML, read back from CSV as the name (formulas with OWASP's `'`), and give an
//! anchor no other name has.
//!
//! `MOTTRACK_FUZZ_CASES=N` sets the number of inputs per reader (default [`DEFAULT_CASES`]),
//! `MOTTRACK_FUZZ_SEED=S` the mutator's seed; the counts are printed (run with
//! `--nocapture` to see them).

use mottrack_data::io::detections::DetectionFile;
use mottrack_data::mot::det_txt;
use mottrack_data::mot::parse::{self, FileKind};
use mottrack_data::mot::seqinfo::SeqInfo;
use mottrack_submit::results_file;
use mottrack_track::config::TrackerConfig;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod common;

/// Inputs per reader by default: the whole harness stays well under a minute in CI.
const DEFAULT_CASES: usize = 1500;
/// The largest input, in bytes.
const MAX_INPUT: usize = 256 * 1024;
/// A hang guard, not a speed limit: an input still unread after this long is a hang (the
/// slowest input takes milliseconds; the printed line gives the slowest time).
const TIME_CAP: Duration = Duration::from_secs(60);
/// The longest error message accepted (the readers quote at most 80 characters of a field).
const MAX_MESSAGE: usize = 1000;
/// The peak resident memory of the whole harness.
const MAX_PEAK_RSS: u64 = 1 << 30;

/// xorshift64*: a deterministic generator without dependencies.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
}

const BYTES: &[u8] = b"\0\n\r\t ,.-+eE0159[]=:;#\"'{}()_\x7f\xff\xef\xbb\xbf";
const TOKENS: &[&str] = &[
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
fn mutate(seed: &[u8], rng: &mut Rng, head: usize) -> Vec<u8> {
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
enum Failure {
    Panic(String),
    Hang,
    BadMessage(String),
}

/// The start of a message that reports a broken property (not a refusal): always a failure.
const BROKEN: &str = "submit packs what eval refuses";

/// A reader under test: a name and a function from input bytes to `Ok` or an error message.
type Reader = fn(&[u8], &Path) -> Result<(), String>;

fn gt_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    parse::parse(Path::new("gt.txt"), bytes, FileKind::GroundTruth, "S", 700).map(drop).map_err(|e| e.to_string())
}

fn tracker_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    parse::parse(Path::new("S.txt"), bytes, FileKind::Tracker, "S", 700).map(drop).map_err(|e| e.to_string())
}

fn submit_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    let with_length = results_file::validate_bytes(Path::new("S.txt"), bytes, Some(700));
    let without = results_file::validate_bytes(Path::new("S.txt"), bytes, None);
    // One reader's rules: whatever submit packs, the evaluator reads.
    if with_length.is_ok() {
        tracker_reader(bytes, Path::new("")).map_err(|e| format!("{BROKEN}: {e}"))?;
    }
    with_length.and(without).map(drop).map_err(|e| e.to_string())
}

/// `submit::pack` from files: the input is a test result file of a results folder (with
/// a `seqinfo.ini` of 700 frames), packed into a zip; what it packs, the evaluator reads, and
/// the zip holds the file's bytes unchanged.
fn pack_reader(bytes: &[u8], scratch: &Path) -> Result<(), String> {
    let dir = scratch.with_extension("pack");
    let _ = std::fs::remove_dir_all(&dir);
    let (results, split) = (dir.join("results"), dir.join("MOT17/test"));
    std::fs::create_dir_all(split.join("MOT17-01-DPM")).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&results).map_err(|e| e.to_string())?;
    std::fs::write(split.join("MOT17-01-DPM/seqinfo.ini"), "[Sequence]\nname=MOT17-01-DPM\nseqLength=700\n")
        .map_err(|e| e.to_string())?;
    std::fs::write(results.join("MOT17-01-DPM.txt"), bytes).map_err(|e| e.to_string())?;
    let config = mottrack_submit::SubmitConfig {
        results_dir: results,
        benchmark: mottrack_data::mot::benchmark::Benchmark::Mot17,
        mot_dir: Some(split),
        train_results_dir: None,
        allow_missing: true,
        out: dir.join("submission.zip"),
    };
    let packed = mottrack_submit::pack(&config);
    let outcome = match packed {
        Ok(packed) => {
            let broken = |what: String| format!("{BROKEN}: {what}");
            let zip = std::fs::read(&packed.out).map_err(|e| broken(format!("the zip is not there: {e}")))?;
            let mut archive =
                zip::ZipArchive::new(std::io::Cursor::new(zip)).map_err(|e| broken(format!("bad zip: {e}")))?;
            let mut entry = archive.by_name("MOT17-01-DPM.txt").map_err(|e| broken(format!("no entry: {e}")))?;
            let mut inside = Vec::new();
            std::io::Read::read_to_end(&mut entry, &mut inside).map_err(|e| broken(e.to_string()))?;
            if inside != bytes {
                return Err(broken("the zip entry differs from the file".to_string()));
            }
            parse::parse(Path::new("S.txt"), bytes, FileKind::Tracker, "S", 700)
                .map(drop)
                .map_err(|e| broken(e.to_string()))
        }
        Err(error) => Err(error.to_string()),
    };
    let _ = std::fs::remove_dir_all(&dir);
    outcome
}

fn det_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    det_txt::parse(Path::new("det.txt"), &String::from_utf8_lossy(bytes), 700).map(drop).map_err(|e| e.to_string())
}

fn seqinfo_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    SeqInfo::parse(Path::new("seqinfo.ini"), &String::from_utf8_lossy(bytes)).map(drop).map_err(|e| e.to_string())
}

fn config_reader(bytes: &[u8], _: &Path) -> Result<(), String> {
    TrackerConfig::from_toml(&String::from_utf8_lossy(bytes), "c.toml").map(drop).map_err(|e| e.to_string())
}

/// The `.npy` reader through its public file API (its internals belong to `io::detections`).
fn npy_reader(bytes: &[u8], scratch: &Path) -> Result<(), String> {
    std::fs::write(scratch, bytes).map_err(|e| format!("cannot write the input: {e}"))?;
    DetectionFile::read(scratch, 700, 128).map(drop).map_err(|e| e.to_string())
}

/// Text seeds: the bundled files, plus `../shared`'s when present (first 64 KiB of each,
/// cut at a line end).
fn text_seeds(kind: &str) -> Vec<Vec<u8>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = Vec::new();
    let synth = root.join("data/synth/train");
    for sequence in ["SYNTH-01", "SYNTH-02", "SYNTH-03"] {
        let dir = synth.join(sequence);
        match kind {
            "gt" | "tracker" => files.push(dir.join("gt/gt.txt")),
            "det" => files.push(dir.join("det/det.txt")),
            "seqinfo" => files.push(dir.join("seqinfo.ini")),
            _ => {}
        }
    }
    if kind == "config" {
        let mut configs: Vec<PathBuf> = std::fs::read_dir(root.join("configs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        configs.sort();
        files.extend(configs);
    }
    if let Some(shared) = common::shared() {
        let shared = shared.join("data");
        let mot = shared.join("MOT16/train/MOT16-02");
        match kind {
            "gt" => files.push(mot.join("gt/gt.txt")),
            "det" => files.push(mot.join("det/det.txt")),
            "seqinfo" => files.push(mot.join("seqinfo.ini")),
            "tracker" => {
                let results = shared.join("tracker-results");
                let entries = std::fs::read_dir(&results).unwrap_or_else(|e| panic!("{}: {e}", results.display()));
                let mut trackers: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
                trackers.sort();
                files.push(trackers.first().expect("a tracker in ../shared/data/tracker-results").join("MOT16-02.txt"));
            }
            _ => {}
        }
    }
    let mut seeds = Vec::new();
    for file in files {
        let bytes = std::fs::read(&file).unwrap_or_else(|e| panic!("seed file {}: {e}", file.display()));
        let mut cut = bytes.len().min(64 * 1024);
        while cut < bytes.len() && cut > 0 && bytes[cut - 1] != b'\n' {
            cut -= 1;
        }
        seeds.push(bytes[..cut].to_vec());
    }
    if kind == "tracker" {
        // Result files as mottrack writes them.
        let gt = seeds.first().cloned().unwrap_or_default();
        let text = String::from_utf8_lossy(&gt);
        let rows: String = text
            .lines()
            .take(500)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                format!("{},{},{},{},{},{},1,-1,-1,-1\n", f[0], f[1], f[2], f[3], f[4], f[5])
            })
            .collect();
        seeds.push(rows.into_bytes());
    }
    assert!(!seeds.is_empty(), "no seed files for {kind}");
    seeds
}

/// `.npy` seeds: the bundled feature files cut to their first 40 rows (the header's shape
/// rewritten to match), so that an input is small but well formed before mutation.
fn npy_seeds() -> Vec<Vec<u8>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut seeds = Vec::new();
    for sequence in ["SYNTH-01", "SYNTH-02", "SYNTH-03"] {
        let bytes = std::fs::read(root.join(format!("data/synth/detections/{sequence}.npy"))).unwrap();
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        let (header_len, start) = match bytes[6] {
            1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
            _ => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        };
        let header = String::from_utf8_lossy(&bytes[start..start + header_len]).into_owned();
        let open = header.find("'shape': (").unwrap() + "'shape': (".len();
        let close = open + header[open..].find(')').unwrap();
        let dims: Vec<usize> = header[open..close].split(',').filter_map(|d| d.trim().parse().ok()).collect();
        let columns = dims[1];
        let item = if header.contains("<f4") { 4 } else { 8 };
        let rows = 40.min(dims[0]);
        let mut new_header = format!("{}{rows}, {columns}{}", &header[..open], &header[close..]);
        new_header = new_header.trim_end().to_string();
        while (start + new_header.len() + 1) % 64 != 0 {
            new_header.push(' ');
        }
        new_header.push('\n');
        let mut seed = bytes[..start].to_vec();
        match start {
            10 => seed[8..10].copy_from_slice(&(new_header.len() as u16).to_le_bytes()),
            _ => seed[8..12].copy_from_slice(&(new_header.len() as u32).to_le_bytes()),
        }
        seed.extend_from_slice(new_header.as_bytes());
        let data = start + header_len;
        seed.extend_from_slice(&bytes[data..data + rows * columns * item]);
        seeds.push(seed);
    }
    seeds
}

/// Runs `reader` on `cases` mutations of `seeds` and returns the failures (with their input).
fn fuzz(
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

fn cases() -> usize {
    std::env::var("MOTTRACK_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_CASES)
}

/// Peak resident memory of this process in bytes (Linux), if known.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[test]
fn no_reader_panics_hangs_or_writes_a_bad_message_on_mutated_real_files() {
    let cases = cases();
    let readers: [(&str, &str, Reader, usize, bool); 8] = [
        ("gt.txt", "gt", gt_reader, 0, true),
        ("result file (eval)", "tracker", tracker_reader, 0, true),
        ("result file (submit)", "tracker", submit_reader, 0, true),
        // Its refusal lists every problem, one per line.
        ("result folder (submit::pack)", "tracker", pack_reader, 0, false),
        ("det.txt", "det", det_reader, 0, true),
        ("seqinfo.ini", "seqinfo", seqinfo_reader, 0, true),
        ("config", "config", config_reader, 0, true),
        (".npy", "npy", npy_reader, 128, true),
    ];
    // Packing is checked on something: real result files pack.
    let packed = text_seeds("tracker")
        .iter()
        .filter(|seed| {
            pack_reader(seed, &std::env::temp_dir().join(format!("mottrack-fuzz-{}", std::process::id()))).is_ok()
        })
        .count();
    assert!(packed > 0, "no unmutated result file packs");
    let mut all = Vec::new();
    let mut total = 0;
    for (name, kind, reader, head, strict) in readers {
        let seeds = if kind == "npy" { npy_seeds() } else { text_seeds(kind) };
        // Packing writes files: a third of the inputs keeps the harness quick.
        let cases = if name.contains("pack") { cases.div_ceil(3) } else { cases };
        for (failure, input) in fuzz(name, reader, &seeds, cases, head, strict) {
            all.push(format!("{name}: {failure:?} on {:?}", String::from_utf8_lossy(&input[..input.len().min(300)])));
        }
        total += cases;
    }
    let peak = peak_rss();
    println!(
        "fuzz_readers: {total} inputs in all, {} failures, peak RSS {} MiB",
        all.len(),
        peak.map_or("unknown".to_string(), |p| (p >> 20).to_string())
    );
    assert!(all.is_empty(), "{} failures:\n{}", all.len(), all.iter().take(20).cloned().collect::<Vec<_>>().join("\n"));
    if let Some(peak) = peak {
        assert!(peak <= MAX_PEAK_RSS, "peak RSS {} MiB", peak >> 20);
    }
}

#[test]
fn the_mutator_changes_its_input_and_is_deterministic() {
    let seed = b"1,1,10,10,20,40,1,1,1\n2,1,11,10,20,40,1,1,1\n".to_vec();
    let run = || {
        let mut rng = Rng(7);
        (0..50).map(|_| mutate(&seed, &mut rng, 0)).collect::<Vec<_>>()
    };
    let first = run();
    assert_eq!(first, run());
    assert!(first.iter().filter(|m| **m != seed).count() > 40);
    assert!(first.iter().all(|m| m.len() <= MAX_INPUT));
}

#[test]
fn the_harness_reports_panics_hangs_and_long_messages() {
    fn panics(bytes: &[u8], _: &Path) -> Result<(), String> {
        if bytes.contains(&b'1') { panic!("a bug") } else { Ok(()) }
    }
    fn hangs(_: &[u8], _: &Path) -> Result<(), String> {
        std::thread::sleep(TIME_CAP * 2);
        Ok(())
    }
    fn rambles(_: &[u8], _: &Path) -> Result<(), String> {
        Err("two\nlines".into())
    }
    let seeds = [b"1,2\n".to_vec()];
    let failures = fuzz("panics", panics, &seeds, 1, 0, true);
    assert!(matches!(&failures[..], [(Failure::Panic(text), _)] if text == "a bug"), "{failures:?}");
    let failures = fuzz("hangs", hangs, &seeds, 1, 0, true);
    assert!(matches!(&failures[..], [(Failure::Hang, _)]), "{failures:?}");
    let failures = fuzz("rambles", rambles, &seeds, 1, 0, true);
    assert!(matches!(&failures[..], [(Failure::BadMessage(m), _)] if m == "two\nlines"), "{failures:?}");
    assert!(fuzz("rambles", rambles, &seeds, 1, 0, false).is_empty());
}

/// The tune journal reader through its file API, then what `tune merge` does with a journal
/// it accepts: the header's space parsed with its stored base config.
fn journal_reader(bytes: &[u8], scratch: &Path) -> Result<(), String> {
    std::fs::write(scratch, bytes).map_err(|e| format!("cannot write the input: {e}"))?;
    let contents = mottrack_tune::journal::read(scratch).map_err(|e| e.to_string())?;
    if let Some(contents) = contents {
        let header = &contents.header;
        mottrack_tune::space::Space::parse_with_base(
            &header.space,
            &header.space_origin,
            Path::new("."),
            Some(&header.base_config),
        )
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Journal seeds: one a search writes (a header and four trials), the same with a torn last
/// line, the same with its header as part lines (as a header over 1 MiB is written), and a
/// journal of the first format (trials naming their parameters, fields and sequences).
fn journal_seeds() -> Vec<Vec<u8>> {
    let dir = tempfile::tempdir().unwrap();
    let space = dir.path().join("space.toml");
    std::fs::write(&space, "base = \"sort\"\nlifecycle.max_age = { int = [1, 4], step = 1 }\n").unwrap();
    let out = dir.path().join("out");
    let mut command = common::mottrack();
    command.arg("tune").arg("--space").arg(&space).arg("--out").arg(&out);
    command.args(["--quiet", "--sampler", "grid", "--seq", "SYNTH-01", "--threads", "1"]);
    assert!(command.output().unwrap().status.success(), "tune writes the seed journal");
    let whole = std::fs::read(out.join("journal.jsonl")).unwrap();
    let torn = whole[..whole.len() - 40].to_vec();
    let header_end = whole.iter().position(|&b| b == b'\n').unwrap();
    let header = std::str::from_utf8(&whole[..header_end]).unwrap();
    let third = header.char_indices().map(|(i, _)| i).find(|&i| i >= header.len() / 3).unwrap();
    let quoted = |text: &str| serde_json::Value::from(text).to_string();
    let parts = [
        format!("{{\"part\":{}}}", quoted(&header[..third])),
        format!("{{\"part\":{},\"end\":true}}", quoted(&header[third..])),
    ];
    let mut split: Vec<u8> = parts.iter().flat_map(|p| format!("{p}\n").into_bytes()).collect();
    split.extend_from_slice(&whole[header_end + 1..]);
    assert!(
        mottrack_tune::journal::read(&{
            let path = dir.path().join("split.jsonl");
            std::fs::write(&path, &split).unwrap();
            path
        })
        .unwrap()
        .is_some_and(|c| c.records.len() == 4),
        "the split seed reads back"
    );
    let format_1 = std::fs::read(common::root().join("tests/data/tune/journal-format1-sort-shard0of2.jsonl")).unwrap();
    assert!(
        mottrack_tune::journal::read(&{
            let path = dir.path().join("format1.jsonl");
            std::fs::write(&path, &format_1).unwrap();
            path
        })
        .unwrap()
        .is_some_and(|c| c.header.mottrack_tune == 1 && c.records.len() == 2),
        "the format-1 seed reads back"
    );
    vec![whole, torn, split, format_1]
}

#[test]
fn the_tune_journal_reader_neither_panics_nor_hangs_on_mutated_journals() {
    let seeds = journal_seeds();
    let failures = fuzz("tune journal", journal_reader, &seeds, cases(), 0, true);
    let shown: Vec<String> = failures
        .iter()
        .take(20)
        .map(|(failure, input)| format!("{failure:?} on {:?}", String::from_utf8_lossy(&input[..input.len().min(300)])))
        .collect();
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), shown.join("\n"));
}

/// The checks every name writer must pass on `name` (see [`mottrack_core::names`]); the first
/// broken one, if any.
fn name_writer_problem(name: &str) -> Option<String> {
    use mottrack_core::names;
    let layout_chars = |c: char| {
        c.is_control()
            || matches!(c, '\u{200B}'..='\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2060}'..='\u{2069}' | '\u{FEFF}')
    };
    let text = names::text_cell(name);
    if text.chars().any(layout_chars) {
        return Some(format!("text cell {text:?} holds a control or layout character"));
    }
    let header = vec!["Tracker".to_string(), "IDSW".to_string()];
    let body = vec![vec![name.to_string(), "1".to_string()]];
    let widths = mottrack_core::table::widths(&header, &body);
    let line = mottrack_core::table::line(&body[0], &widths, 1);
    if line.matches('\n').count() != 1 || !line.ends_with('\n') {
        return Some(format!("table line {line:?} is not one line"));
    }
    let markdown = mottrack_core::table::markdown(&header, &body, 1);
    let unescaped = |line: &str, wanted: char| {
        let (mut count, mut escaped) = (0, false);
        for c in line.chars() {
            if c == '\\' && !escaped {
                escaped = true;
                continue;
            }
            if c == wanted && !escaped {
                count += 1;
            }
            escaped = false;
        }
        count
    };
    let lines: Vec<&str> = markdown.lines().collect();
    if lines.len() != 3 || unescaped(lines[2], '|') != unescaped(lines[0], '|') || unescaped(lines[2], '<') > 0 {
        return Some(format!("markdown {markdown:?} forges cells, rows or HTML"));
    }
    for delimiter in [',', ' '] {
        let field = names::csv_name(name, delimiter);
        let inner = match field.strip_prefix('"').and_then(|f| f.strip_suffix('"')) {
            Some(quoted) if quoted.replace("\"\"", "").contains('"') => {
                return Some(format!("csv {field:?}: a bare quote"));
            }
            Some(quoted) => quoted.replace("\"\"", "\""),
            None if field.contains([delimiter, '"', '\n', '\r']) => return Some(format!("csv {field:?} unquoted")),
            None => field.clone(),
        };
        let formula =
            name.starts_with(['=', '+', '-', '@', '\t', '\r', '\u{FF1D}', '\u{FF0B}', '\u{FF0D}', '\u{FF20}']);
        let expected = if formula { format!("'{name}") } else { name.to_string() };
        if inner != expected {
            return Some(format!("csv {field:?} reads back as {inner:?}"));
        }
    }
    let html = names::html(name);
    if html.contains(['<', '>', '"', '\'']) || html.chars().any(char::is_control) {
        return Some(format!("html {html:?}"));
    }
    for (at, _) in html.match_indices('&') {
        if !["&amp;", "&lt;", "&gt;", "&quot;", "&#39;"].iter().any(|e| html[at..].starts_with(e)) {
            return Some(format!("html {html:?}: a bare &"));
        }
    }
    let anchor = names::anchor(&["t", name]);
    if !anchor.chars().all(|c| c.is_ascii_alphanumeric() || "-_.~".contains(c)) || anchor.len() > 80 {
        return Some(format!("anchor {anchor:?}"));
    }
    if let Ok(entry) = names::zip_entry(name, ".txt")
        && (entry.contains(['/', '\\', ':']) || entry.starts_with('.') || entry.chars().any(char::is_control))
    {
        return Some(format!("zip entry {entry:?}"));
    }
    None
}

#[test]
fn no_name_writer_lets_a_mutated_hostile_name_through() {
    let seeds: Vec<Vec<u8>> = common::hostile_names()
        .into_iter()
        .chain(["=cmd|' /C calc'!A0".to_string(), "a\u{202e}b\u{2066}c".to_string(), "x\r\ny".to_string()])
        .map(String::into_bytes)
        .collect();
    let mut rng = Rng(std::env::var("MOTTRACK_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5eed_0024));
    let mut anchors: std::collections::HashMap<String, String> = std::collections::HashMap::new();
    let mut failures = Vec::new();
    let cases = cases() * 4;
    for case in 0..cases {
        let seed = &seeds[case % seeds.len()];
        let mut bytes = mutate(seed, &mut rng, 0);
        bytes.truncate(4096);
        let name = String::from_utf8_lossy(&bytes).into_owned();
        if let Some(problem) = name_writer_problem(&name) {
            failures.push(format!("{name:?}: {problem}"));
        }
        // Anchors of different names differ.
        let anchor = mottrack_core::names::anchor(&["t", &name]);
        if let Some(other) = anchors.insert(anchor.clone(), name.clone())
            && other != name
        {
            failures.push(format!("{name:?} and {other:?} share the anchor {anchor}"));
        }
    }
    println!("fuzz_readers: {cases} names through every name writer, {} failures", failures.len());
    assert!(failures.is_empty(), "{}", failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n"));
}

//! A fuzz harness over every input reader ([`fuzz_harness`]): mutations of real files (the
//! bundled `data/synth` files, `configs/`, and `../shared`'s MOT16/17 files when present, as
//! they must be with `MOTTRACK_REQUIRE_SHARED=1`) fed to the gt, result-file (`eval`'s reader,
//! `submit`'s rules and `submit::pack` on a results folder), det.txt, seqinfo.ini, config and
//! `.npy` readers. A panic, a hang or a bad message fails the test, and so does a peak memory
//! over [`MAX_PEAK_RSS`] for the whole run. The tune journal reader and the name writers are
//! fuzzed in `fuzz_journal_names`.

use mottrack_data::io::detections::DetectionFile;
use mottrack_data::mot::det_txt;
use mottrack_data::mot::parse::{self, FileKind};
use mottrack_data::mot::seqinfo::SeqInfo;
use mottrack_submit::results_file;
use mottrack_track::config::TrackerConfig;
use std::path::{Path, PathBuf};

mod common;
mod fuzz_harness;

use fuzz_harness::{BROKEN, Failure, MAX_INPUT, MAX_PEAK_RSS, Reader, Rng, TIME_CAP, cases, fuzz, mutate, peak_rss};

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

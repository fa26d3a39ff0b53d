//! The readers: bounded errors and memory for every text reader, one reader's rules for
//! `eval` and `submit`, negative ids, and the `seqinfo.ini` / config-name / TOML-message
//! rules.

mod common;
use common::{DataRoot, stderr_of, stdout_of};
use mottrack_core::error::{InputError, Location};
use mottrack_data::mot::parse::{self, FileKind};
use mottrack_data::mot::seqinfo::SeqInfo;
use mottrack_data::mot::{det_txt, text};
use mottrack_submit::results_file;
use mottrack_track::config::{TrackerConfig, VariantConfig};
use std::path::Path;

const GT_ROW: &str = "1,1,10,10,20,40,1,1,1\n";
const TRACKER_ROW: &str = "1,1,10,10,20,40,1,-1,-1,-1\n";

/// Every reader that reads a file by path, with the name of what it reads.
fn read_with_every_reader(dir: &Path, bytes: &[u8]) -> Vec<(&'static str, String)> {
    let file = dir.join("input.txt");
    std::fs::write(&file, bytes).unwrap();
    let sequence = dir.join("SEQ");
    std::fs::create_dir_all(&sequence).unwrap();
    std::fs::write(sequence.join("seqinfo.ini"), bytes).unwrap();
    let message = |result: Result<(), String>| result.expect_err("the reader refuses the file");
    vec![
        ("gt", message(parse::read(&file, FileKind::GroundTruth, "S", 10).map(drop).map_err(|e| e.to_string()))),
        ("tracker", message(parse::read(&file, FileKind::Tracker, "S", 10).map(drop).map_err(|e| e.to_string()))),
        ("det.txt", message(det_txt::read(&file, 10).map(drop).map_err(|e| e.to_string()))),
        ("seqinfo", message(SeqInfo::read(&sequence).map(drop).map_err(|e| e.to_string()))),
        ("config", message(VariantConfig::read(&file).map(drop).map_err(|e| e.to_string()))),
    ]
}

#[test]
fn a_file_of_zeros_fails_at_once_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let zeros = vec![0u8; 4 << 20];
    for (reader, message) in read_with_every_reader(dir.path(), &zeros) {
        assert!(message.contains(":1: binary data (a NUL byte), not a text file"), "{reader}: {message}");
        assert!(message.len() < 200 && !message.contains('\n'), "{reader}: {message}");
    }
    // The reader stops at the first chunk: the buffer never grows to the file's size.
    let mut buffer = Vec::new();
    let error = text::read_into(&dir.path().join("input.txt"), &mut buffer, |e| e.to_string()).unwrap_err();
    assert_eq!(error.location, Location::Line(1));
    assert!(buffer.capacity() <= 3 << 20, "read {} bytes of a 4 MiB file", buffer.capacity());
    // A NUL byte after good lines names its own line.
    let mut bytes = TRACKER_ROW.repeat(3).into_bytes();
    bytes.extend(b"1,2,3\0,4\n");
    let error = parse::parse(Path::new("t.txt"), &bytes, FileKind::Tracker, "S", 5).unwrap_err();
    assert_eq!(error.to_string(), "t.txt:4: binary data (a NUL byte), not a text file");
}

#[test]
fn an_endless_line_fails_after_one_mebibyte() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = TRACKER_ROW.as_bytes().to_vec();
    bytes.extend(std::iter::repeat_n(b'1', 4 << 20));
    for (reader, message) in read_with_every_reader(dir.path(), &bytes) {
        let expected = if reader == "seqinfo" || reader == "config" { ":" } else { ":2: line longer than 1048576" };
        assert!(message.contains("line longer than 1048576 bytes"), "{reader}: {message}");
        assert!(message.contains(expected), "{reader}: {message}");
        assert!(message.len() < 300, "{reader}: {message}");
    }
    let mut buffer = Vec::new();
    let error = text::read_into(&dir.path().join("input.txt"), &mut buffer, |e| e.to_string()).unwrap_err();
    assert_eq!(error.location, Location::Line(2));
    assert!(buffer.capacity() <= 3 << 20, "read {} bytes of a 4 MiB file", buffer.capacity());
    // In memory too, also as the last line without a line end and with CR-only line ends.
    let error = parse::parse(Path::new("t.txt"), &bytes, FileKind::Tracker, "S", 5).unwrap_err();
    assert!(error.to_string().starts_with("t.txt:2: line longer than 1048576 bytes"), "{error}");
    let mut cr = TRACKER_ROW.replace('\n', "\r").into_bytes();
    cr.extend(std::iter::repeat_n(b' ', (1 << 20) + 10));
    cr.extend(b"\r");
    let error = parse::parse(Path::new("t.txt"), &cr, FileKind::Tracker, "S", 5).unwrap_err();
    assert!(error.to_string().starts_with("t.txt:2: line longer"), "{error}");
    let error = det_txt::parse(Path::new("d.txt"), std::str::from_utf8(&bytes).unwrap(), 5).unwrap_err();
    assert!(error.to_string().starts_with("d.txt:2: line longer"), "{error}");
}

#[test]
fn errors_quote_at_most_eighty_characters_of_a_bad_field() {
    let field = "x".repeat(500_000);
    let gt = format!("{GT_ROW}1,2,{field},10,20,40,1,1,1\n");
    let error = parse::parse(Path::new("gt.txt"), gt.as_bytes(), FileKind::GroundTruth, "S", 5).unwrap_err();
    let message = error.to_string();
    assert!(message.starts_with("gt.txt:2: sequence S: column 3 is not a number: \"xxxx"), "{message:.200}");
    assert!(message.ends_with(&format!("\"{}\"...", "x".repeat(80))), "{message:.200}");
    assert!(message.len() < 200, "{} characters", message.len());
    let det = format!("1,-1,1,1,{field},1,1\n");
    let message = det_txt::parse(Path::new("det.txt"), &det, 3).unwrap_err().to_string();
    assert!(message.len() < 200 && message.ends_with("\"..."), "{message:.200}");
    let ini = format!("[Sequence]\nseqLength={field}\n");
    let message = SeqInfo::parse(Path::new("seqinfo.ini"), &ini).unwrap_err().to_string();
    assert!(message.starts_with("seqinfo.ini:2: seqLength must be"), "{message:.200}");
    assert!(message.len() < 200, "{message:.200}");
    let result = format!("1,1,0,0,10,10,1,-1,-1,{field}\n");
    let message = results_file::validate(Path::new("r/S.txt"), &result, Some(5)).unwrap_err().to_string();
    assert!(message.len() < 200 && message.contains("column 10 is not a number"), "{message:.200}");
    // A control character in a field is escaped: the message stays on one line.
    let error = parse::parse(Path::new("t.txt"), b"1,2,3\r4,5\x0b,6,7\n", FileKind::Tracker, "S", 5).unwrap_err();
    assert!(!error.to_string().contains(['\n', '\r', '\x0b']), "{error}");
    let config =
        format!("name = \"{field}\"\n{}", &config_text("baseline")[config_text("baseline").find('\n').unwrap()..]);
    let message = TrackerConfig::from_toml(&config, "c.toml").unwrap_err().to_string();
    assert!(message.len() < 400 && !message.contains('\n'), "{message:.400}");
}

fn config_text(name: &str) -> String {
    VariantConfig::built_in(name).unwrap().text
}

#[test]
fn eval_refuses_a_gt_file_of_zeros_in_one_line() {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true);
    let gt = data.path("data/MOT16/train/MOT16-02/gt/gt.txt");
    std::fs::write(&gt, vec![0u8; 3 << 20]).unwrap();
    std::fs::create_dir_all(data.path("results/t")).unwrap();
    std::fs::write(data.path("results/t/MOT16-02.txt"), TRACKER_ROW).unwrap();
    let output = data.mottrack(&["eval", "--benchmark", "MOT16", "--results", "results/t"]).assert().failure().code(1);
    let stderr = stderr_of(output.get_output());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("gt.txt:1: binary data (a NUL byte)"), "{stderr}");
}

/// Texts every reader agrees on: (text, TrackEval's reader accepts it, the server's rules do).
const RESULT_FILES: [(&str, bool, bool); 12] = [
    ("1,1,0,0,10,10,1,-1,-1,-1\n2,1,0,0,10,10,1,-1,-1,-1\n", true, true),
    // A trailing comma is dropped by the csv reader.
    ("1,1,0,0,10,10,1,-1,-1,-1,\n2,1,0,0,10,10,1,-1,-1,-1,\n", true, true),
    // CR-only and CRLF line ends.
    ("1,1,0,0,10,10,1,-1,-1,-1\r2,1,0,0,10,10,1,-1,-1,-1\r", true, true),
    ("1,1,0,0,10,10,1,-1,-1,-1\r\n2,1,0,0,10,10,1,-1,-1,-1", true, true),
    // Spaces after the delimiter, runs of spaces as the delimiter.
    ("1, 1, 0, 0, 10, 10, 1, -1, -1, -1\n", true, true),
    ("1  1 0 0 10   10 1 -1 -1 -1\n2 1 0 0 10 10 1 -1 -1 -1\n", true, true),
    // A comma on line 1 makes ',' the delimiter: the spaces of line 2 are one field.
    ("1,1,0,0,10,10,1,-1,-1,-1\n2 1 0 0 10 10 1 -1 -1 -1\n", false, false),
    // An empty line.
    ("1,1,0,0,10,10,1,-1,-1,-1\n\n2,1,0,0,10,10,1,-1,-1,-1\n", false, false),
    // The evaluator reads these; the server refuses them.
    ("1,1,0,0,10,10,1,-1,-1,-1,7\n", true, false),
    ("1.5,1,0,0,10,10,1,-1,-1,-1\n", true, false),
    ("1,1,0,0,0,10,1,-1,-1,-1\n", true, false),
    ("1,0,0,0,10,10,1,-1,-1,-1\n", true, false),
];

#[test]
fn submit_packs_exactly_what_the_evaluator_reads_and_the_server_allows() {
    for (text, read, allowed) in RESULT_FILES {
        let evaluator = parse::parse(Path::new("S.txt"), text.as_bytes(), FileKind::Tracker, "S", 10);
        assert_eq!(evaluator.is_ok(), read, "{text:?}: {:?}", evaluator.err());
        let submit = results_file::validate(Path::new("S.txt"), text, Some(10));
        assert_eq!(submit.is_ok(), allowed, "{text:?}: {:?}", submit.err());
        if let (Ok(table), Ok(summary)) = (&evaluator, &submit) {
            assert_eq!(table.rows.len(), summary.rows, "{text:?}");
        }
    }
}

#[test]
fn submit_packs_files_with_trailing_commas_and_cr_line_ends_and_refuses_mixed_delimiters() {
    let data = DataRoot::new();
    let dir = data.path("results-test/t");
    std::fs::create_dir_all(&dir).unwrap();
    let texts = [RESULT_FILES[1].0, RESULT_FILES[2].0, RESULT_FILES[3].0, RESULT_FILES[5].0];
    for (sequence, text) in ["MOT20-04", "MOT20-06", "MOT20-07", "MOT20-08"].iter().zip(texts) {
        std::fs::write(dir.join(format!("{sequence}.txt")), text).unwrap();
    }
    let args = ["submit", "--results", "results-test/t", "--benchmark", "MOT20", "--output", "t.zip"];
    let output = data.succeeds(&args);
    assert!(stdout_of(&output).contains("packed 4 MOT20 sequences"), "{}", stdout_of(&output));
    std::fs::write(dir.join("MOT20-06.txt"), RESULT_FILES[6].0).unwrap();
    let output = data.fails(&args);
    assert!(
        stderr_of(&output).contains("MOT20-06.txt:2: sequence MOT20-06: column 1 is not a number"),
        "{}",
        stderr_of(&output)
    );
}

#[test]
fn negative_ids_are_refused_naming_file_and_line() {
    for kind in [FileKind::GroundTruth, FileKind::Tracker] {
        let text = "1,1,10,10,20,40,1,1,1\n2,-3,10,10,20,40,1,1,1\n";
        let error = parse::parse(Path::new("f.txt"), text.as_bytes(), kind, "S", 5).unwrap_err();
        assert_eq!(error.location, Location::Line(2));
        assert!(error.message.contains("the id -3 is negative"), "{}", error.message);
    }
    // int(-0.5) == 0: not negative.
    let table = parse::parse(Path::new("f.txt"), b"1,-0.5,10,10,20,40,1\n", FileKind::Tracker, "S", 5).unwrap();
    assert_eq!(table.rows[0].id, 0);
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true);
    std::fs::create_dir_all(data.path("results/t")).unwrap();
    std::fs::write(data.path("results/t/MOT16-02.txt"), format!("{TRACKER_ROW}2,-3,1,1,5,5,1,-1,-1,-1\n")).unwrap();
    let output = data.mottrack(&["eval", "--benchmark", "MOT16", "--results", "results/t"]).assert().failure().code(1);
    let stderr = stderr_of(output.get_output());
    assert!(stderr.contains("MOT16-02.txt:2: sequence MOT16-02: the id -3 is negative"), "{stderr}");
}

fn seqinfo(text: &str) -> Result<SeqInfo, InputError> {
    SeqInfo::parse(Path::new("S/seqinfo.ini"), text)
}

#[test]
fn seqinfo_follows_configparser() {
    // A UTF-8 byte-order mark is skipped (configparser would refuse it; the issue asks to accept it).
    assert_eq!(seqinfo("\u{feff}[Sequence]\nname=S\nseqLength=600\n").unwrap().length, 600);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("seqinfo.ini"), "\u{feff}[Sequence]\r\nseqLength=7\r\n").unwrap();
    assert_eq!(SeqInfo::read(dir.path()).unwrap().length, 7);
    // Option names are case-insensitive, section names are not.
    assert_eq!(seqinfo("[Sequence]\nSEQLENGTH = 5\n").unwrap().length, 5);
    assert_eq!(seqinfo("[Sequence]\nseqLength: 5\n").unwrap().length, 5);
    let error = seqinfo("[sequence]\nseqLength=5\n").unwrap_err().to_string();
    assert!(error.contains("no [Sequence] section (section names are case-sensitive"), "{error}");
    assert!(error.contains("found [sequence]"), "{error}");
    // Duplicates are configparser's DuplicateOptionError / DuplicateSectionError, in any section.
    let error = seqinfo("[Sequence]\nseqLength=5\nseqlength=6\n").unwrap_err().to_string();
    assert_eq!(
        error,
        "S/seqinfo.ini:3: option \"seqlength\" appears twice in its section (first on line 2; configparser: DuplicateOptionError)"
    );
    let error = seqinfo("[Other]\na=1\nA=2\n[Sequence]\nseqLength=5\n").unwrap_err().to_string();
    assert!(error.starts_with("S/seqinfo.ini:3: option \"a\" appears twice"), "{error}");
    let error = seqinfo("[Sequence]\nseqLength=5\n[Sequence]\nname=x\n").unwrap_err().to_string();
    assert!(error.starts_with("S/seqinfo.ini:3: section [Sequence] appears twice"), "{error}");
    // An option before any section, a line without a delimiter, an empty option name.
    assert!(seqinfo("seqLength=5\n[Sequence]\n").unwrap_err().to_string().contains("MissingSectionHeaderError"));
    assert!(
        seqinfo("[Sequence]\nseqLength\n").unwrap_err().to_string().starts_with("S/seqinfo.ini:2: expected key=value")
    );
    assert!(seqinfo("[Sequence]\n=5\nseqLength=5\n").is_err());
    // An indented line continues the value above it: "5\n6" is no integer.
    assert!(seqinfo("[Sequence]\nseqLength=5\n  6\n").is_err());
    // Comments (also indented) and [DEFAULT] values.
    assert_eq!(seqinfo("[Sequence]\n  # note\nseqLength=5\n; more\n").unwrap().length, 5);
    assert_eq!(seqinfo("[DEFAULT]\nseqLength=9\n[Sequence]\nname=S\n").unwrap().length, 9);
    // Python's int(): "+5", " 05 ", "1_000".
    assert_eq!(seqinfo("[Sequence]\nseqLength=+1_000\n").unwrap().length, 1000);
    assert!(seqinfo("[Sequence]\nseqLength=1__0\n").is_err());
}

#[test]
fn a_config_name_with_a_newline_or_control_character_is_refused() {
    let base = config_text("baseline");
    for bad in ["a\\nb", "tab\\there", "bell\\u0007", "del\\u007f"] {
        let text = base.replacen("name = \"baseline\"", &format!("name = \"{bad}\""), 1);
        let error = TrackerConfig::from_toml(&text, "c.toml").unwrap_err().to_string();
        assert!(error.contains("must be a plain folder name"), "{bad}: {error}");
        assert!(!error.contains('\n'), "{error}");
    }
    let text = base.replacen("name = \"baseline\"", &format!("name = \"{}\"", "n".repeat(101)), 1);
    assert!(TrackerConfig::from_toml(&text, "c.toml").is_err());
}

#[test]
fn toml_errors_are_one_line_with_file_line_and_column() {
    let base = config_text("baseline");
    let broken = base.replacen("max_age = 30", "max_age = = 30", 1);
    let line = broken.lines().position(|l| l.starts_with("max_age = =")).unwrap() + 1;
    let error = TrackerConfig::from_toml(&broken, "my.toml").unwrap_err().to_string();
    assert!(error.starts_with(&format!("my.toml:{line}:11: invalid tracker config: ")), "{error}");
    assert!(!error.contains('\n'), "{error}");
    let wrong_type = base.replacen("max_age = 30", "max_age = \"thirty\"", 1);
    let error = TrackerConfig::from_toml(&wrong_type, "my.toml").unwrap_err().to_string();
    // A type error points at the table holding the key.
    let table = broken.lines().position(|l| l == "[lifecycle]").unwrap() + 1;
    assert!(error.starts_with(&format!("my.toml:{table}:1: invalid tracker config: invalid type")), "{error}");
    assert!(!error.contains('\n'), "{error}");
    // Through the command line, too.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("my.toml"), &broken).unwrap();
    let output = common::mottrack()
        .current_dir(dir.path())
        .args(["run", "--config", "my.toml", "--out", "out"])
        .assert()
        .failure()
        .get_output()
        .clone();
    let stderr = stderr_of(&output);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&format!("my.toml:{line}:11: invalid tracker config")), "{stderr}");
}

/// The docs' table of config ranges, as [`mottrack_track::config::documented_ranges`] gives it.
fn range_table() -> String {
    let mut table = String::from("| key | accepted values | unit |\n|---|---|---|\n");
    for entry in mottrack_track::config::documented_ranges() {
        table.push_str(&format!("| `{}` | {} | {} |\n", entry.key, entry.range.describe(), entry.unit));
    }
    table
}

#[test]
fn the_trackers_doc_documents_every_config_range() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/trackers.md")).unwrap();
    let table = range_table();
    assert!(readme.contains(&table), "docs/trackers.md should hold this table:\n{table}");
}

#[test]
fn every_config_value_is_checked_against_its_range() {
    use mottrack_track::config::{documented_ranges, set_parameter};
    // Every key of a built-in config: one past each end is refused, naming the key and range.
    let mut checked = 0;
    for (name, text) in mottrack_track::config::BUILT_IN {
        let table: toml::Table = toml::from_str(text).unwrap();
        for entry in documented_ranges() {
            let path = entry.key.to_string();
            let Ok(value) = mottrack_track::config::parameter(&table, &path) else { continue };
            if !(value.is_integer() || value.is_float()) {
                continue;
            }
            let integer = value.is_integer();
            let range = entry.range;
            let above = if range.high_exclusive {
                range.high
            } else {
                range.high + if integer { 1.0 } else { range.high.abs() * 1e-9 + 1e-9 }
            };
            let mut probes = vec![f64::NAN, above];
            if !range.minus_infinity {
                probes.push(if range.low_exclusive { range.low } else { range.low - 1.0 });
            }
            for probe in probes {
                if integer && (probe.is_nan() || probe < 0.0) {
                    continue;
                }
                let value = if integer { toml::Value::Integer(probe as i64) } else { toml::Value::Float(probe) };
                let mut changed = table.clone();
                set_parameter(&mut changed, &path, value.clone()).unwrap();
                let error = TrackerConfig::from_toml(&toml::to_string(&changed).unwrap(), "c.toml")
                    .expect_err(&format!("{name}: {path} = {value} is refused"))
                    .to_string();
                let key = path.rsplit('.').next().unwrap();
                assert!(error.contains(key) && !error.contains('\n'), "{name}: {path} = {value}: {error}");
                assert!(error.contains("must be from") || error.contains("is outside"), "{error}");
                checked += 1;
            }
            // Both ends themselves are accepted.
            for end in [range.low, range.high] {
                if (range.low_exclusive && end == range.low) || (range.high_exclusive && end == range.high) {
                    continue;
                }
                let value = if integer { toml::Value::Integer(end as i64) } else { toml::Value::Float(end) };
                let mut changed = table.clone();
                set_parameter(&mut changed, &path, value.clone()).unwrap();
                if let Err(error) = TrackerConfig::from_toml(&toml::to_string(&changed).unwrap(), "c.toml") {
                    assert!(!error.to_string().contains(key_of(&path)), "{name}: {path} = {value}: {error}");
                }
            }
        }
    }
    assert!(checked > 60, "only {checked} probes");
}

fn key_of(path: &str) -> &str {
    path.rsplit('.').next().unwrap()
}

#[test]
fn out_of_range_values_are_refused_through_set_and_tune_spaces() {
    let dir = tempfile::tempdir().unwrap();
    let output = common::fails(common::mottrack().current_dir(dir.path()).args([
        "run",
        "--variant",
        "baseline",
        "--set",
        "lifecycle.max_age=4294967295",
        "--out",
        "out",
    ]));
    let stderr = stderr_of(&output);
    assert!(stderr.contains("lifecycle.max_age = 4294967295 must be from 0 to 10000 frames"), "{stderr}");
    let space = dir.path().join("space.toml");
    std::fs::write(&space, "base = \"baseline\"\nappearance.nn_budget = { int = [10, 100000] }\n").unwrap();
    let error = format!("{:#}", mottrack_tune::space::Space::read(&space).unwrap_err());
    assert!(
        error.contains("space.toml:2") && error.contains("appearance.nn_budget = 100000 is outside 1..=1000"),
        "{error}"
    );
    std::fs::write(&space, "base = \"sort\"\nstages.sort-iou.iou_threshold = { float = [0.1, 1.5] }\n").unwrap();
    let error = format!("{:#}", mottrack_tune::space::Space::read(&space).unwrap_err());
    assert!(error.contains("stages.0.iou_threshold (sort-iou) = 1.5 is outside 0..=1"), "{error}");
}

#[test]
fn flags_have_ranges() {
    let dir = tempfile::tempdir().unwrap();
    let refused = |args: &[&str], expected: &str| {
        let output =
            common::mottrack().current_dir(dir.path()).args(args).assert().failure().code(2).get_output().clone();
        let stderr = stderr_of(&output);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    };
    for command in ["run", "eval", "explain", "tune"] {
        refused(&[command, "--threads", "100000"], "100000 is not in 0..=1024");
    }
    refused(&["synth", "--out", "s", "--crowd", "0"], "0 is not in 1..=50000");
    refused(&["synth", "--out", "s", "--crowd", "50001"], "50001 is not in 1..=50000");
    refused(&["synth", "--out", "s", "--crowd", "5", "--frames", "10001"], "10001 is not in 1..=10000");
    refused(&["tune", "--trials", "0"], "0 is not in 1..=1000000");
    refused(&["tune", "--trials", "1000001"], "1000001 is not in 1..=1000000");
    let output = common::fails(
        common::mottrack()
            .current_dir(dir.path())
            .args(["synth", "--out", "s", "--crowd", "50000", "--frames", "1000"]),
    );
    assert!(stderr_of(&output).contains("at most 20000000 (people x frames)"), "{}", stderr_of(&output));
    assert!(!dir.path().join("s").exists(), "nothing is written");
}

fn mkfifo(path: &Path) {
    assert!(std::process::Command::new("mkfifo").arg(path).status().unwrap().success());
}

#[test]
fn fifos_and_folders_given_as_input_files_are_refused_saying_what_they_are() {
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    mkfifo(&data.path("fifo"));
    mkfifo(&data.path("fifo.npy"));
    std::fs::create_dir_all(data.path("folder.npy")).unwrap();
    let det = "data/B/train/S-01/det/det.txt";
    fn import<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["import", "--format", "mot", "--output", "out.npy"];
        args.extend_from_slice(extra);
        args
    }
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (import(&["--det", det, "--seqinfo", "fifo"]), "fifo: cannot read seqinfo.ini: is a FIFO, not a file"),
        (import(&["--det", "fifo", "--seqinfo", "data/B/train/S-01"]), "fifo: cannot read the detections: is a FIFO"),
        (import(&["--det", det, "--features", "fifo"]), "fifo: cannot read the embeddings: is a FIFO"),
        (
            import(&["--det", det, "--features", "folder.npy"]),
            "folder.npy: cannot read the embeddings: is a folder, not a file",
        ),
        (import(&["--det", det, "--features", "fifo.npy"]), "fifo.npy: cannot read the embeddings: is a FIFO"),
        (import(&["--det", det, "--features", "/dev/zero"]), "/dev/zero: cannot read the embeddings: is a device"),
        (
            vec!["run", "--mot-dir", "data/B/train", "--config", "fifo"],
            "fifo: cannot read config: is a FIFO, not a file",
        ),
    ];
    for (args, expected) in cases {
        // A reader that opened the FIFO would wait for a writer for ever.
        let output =
            data.mottrack(&args).timeout(std::time::Duration::from_secs(60)).assert().failure().get_output().clone();
        let stderr = stderr_of(&output);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    std::fs::create_dir_all(data.path("npy")).unwrap();
    mkfifo(&data.path("npy/S-01.npy"));
    let args = ["run", "--mot-dir", "data/B/train", "--variant", "baseline", "--detections", "npy", "--no-eval"];
    let output =
        data.mottrack(&args).timeout(std::time::Duration::from_secs(60)).assert().failure().get_output().clone();
    let stderr = stderr_of(&output);
    assert!(stderr.contains("npy/S-01.npy: cannot read detection file: is a FIFO, not a file"), "{stderr}");
}

#[test]
fn a_camera_motion_file_that_is_a_folder_is_named_as_one_with_the_fix() {
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    std::fs::create_dir_all(data.path("cmc/GMC-S-01.txt")).unwrap();
    let args = ["run", "--mot-dir", "data/B/train", "--variant", "botsort", "--cmc", "cmc", "--no-eval"];
    let stderr = stderr_of(&data.fails(&args));
    assert_eq!(
        stderr,
        "error: cmc/GMC-S-01.txt: is a folder, not a file: a camera-motion file GMC-<VIDEO>.txt is one text file; \
         move it aside (--cmc DIR names the folder that holds the files)\n"
    );
    assert!(!stderr.contains("does not exist"), "{stderr}");
}

#[test]
fn a_seqinfo_or_gt_that_is_a_fifo_is_refused_not_taken_for_missing() {
    let run = |data: &DataRoot, args: &[&str]| {
        let output =
            data.mottrack(args).timeout(std::time::Duration::from_secs(60)).assert().failure().get_output().clone();
        stderr_of(&output)
    };
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    let ini = data.path("data/B/train/S-01/seqinfo.ini");
    std::fs::remove_file(&ini).unwrap();
    mkfifo(&ini);
    for args in [
        &["run", "--mot-dir", "data/B/train", "--variant", "sort", "--no-eval"][..],
        &["run", "--data", "data", "--benchmark", "B", "--variant", "sort", "--no-eval"],
    ] {
        let stderr = run(&data, args);
        assert!(stderr.contains("seqinfo.ini") && stderr.contains("is a FIFO, not a file"), "{args:?}: {stderr}");
    }
    let data = DataRoot::new();
    data.sequence("B", "train", "S-01", true);
    let gt = data.path("data/B/train/S-01/gt/gt.txt");
    std::fs::remove_file(&gt).unwrap();
    mkfifo(&gt);
    let stderr = run(&data, &["run", "--mot-dir", "data/B/train", "--variant", "sort"]);
    assert!(stderr.contains("gt.txt") && stderr.contains("is a FIFO, not a file"), "{stderr}");
}

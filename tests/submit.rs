//! End-to-end tests of `mottrack submit`: run the binary on temporary results folders.

mod common;
use assert_cmd::Command;
use predicates::prelude::*;
use std::io::Cursor;
use std::path::{Path, PathBuf};

const MOT16_TEST: [&str; 7] = ["MOT16-01", "MOT16-03", "MOT16-06", "MOT16-07", "MOT16-08", "MOT16-12", "MOT16-14"];

/// A small valid result file: two tracks over three frames.
const VALID: &str = "1,1,100.00,200.00,50.00,120.00,1,-1,-1,-1\n\
                     1,2,400.50,210.25,48.00,118.00,1,-1,-1,-1\n\
                     2,1,102.00,200.00,50.00,120.00,1,-1,-1,-1\n\
                     3,2,404.00,211.00,48.00,118.00,1,-1,-1,-1\n";

fn mottrack() -> Command {
    Command::cargo_bin("mottrack").expect("the mottrack binary is built")
}

/// A results folder holding `sequences` (each with [`VALID`] rows) and a tracker config.
fn results_folder(root: &Path, sequences: &[&str]) -> PathBuf {
    let dir = root.join("results");
    std::fs::create_dir_all(&dir).unwrap();
    for sequence in sequences {
        std::fs::write(dir.join(format!("{sequence}.txt")), VALID).unwrap();
    }
    std::fs::write(dir.join("config.toml"), "variant = \"baseline\"\n").unwrap();
    dir
}

/// `mottrack submit --benchmark BENCHMARK --results RESULTS --output OUTPUT`.
fn submit(benchmark: &str, results: &Path, output: &Path) -> assert_cmd::Command {
    let mut command = mottrack();
    command.args(["submit", "--benchmark", benchmark, "--results"]).arg(results).arg("--output").arg(output);
    command
}

fn zip_names(bytes: &[u8]) -> Vec<String> {
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).expect("a readable zip");
    (0..archive.len()).map(|index| archive.by_index(index).unwrap().name().unwrap().into_owned()).collect()
}

#[test]
fn submit_packs_a_valid_mot16_folder_into_a_deterministic_zip() {
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &MOT16_TEST);
    let out = temp.path().join("out.zip");
    let run = |out: &Path| {
        submit("MOT16", &results, out)
            .assert()
            .success()
            .stdout(predicate::str::contains("packed 7 MOT16 sequences, 28 rows, into"))
            .stdout(predicate::str::contains("MOT16-03.txt"))
            .stderr(predicate::str::contains("note: skipped").and(predicate::str::contains("config.toml")))
    };
    run(&out);
    let first = std::fs::read(&out).unwrap();
    let mut names = zip_names(&first);
    assert_eq!(names, MOT16_TEST.iter().map(|s| format!("{s}.txt")).collect::<Vec<_>>());
    names.sort();
    assert_eq!(names.len(), 7, "entries are at the zip root, sorted");
    let mut archive = zip::ZipArchive::new(Cursor::new(first.clone())).unwrap();
    let mut text = String::new();
    std::io::Read::read_to_string(&mut archive.by_name("MOT16-07.txt").unwrap(), &mut text).unwrap();
    assert_eq!(text, VALID, "files are packed unchanged");

    std::thread::sleep(std::time::Duration::from_millis(1100));
    let again = temp.path().join("again.zip");
    let assert = run(&again);
    let second = std::fs::read(&again).unwrap();
    assert_eq!(first, second, "a rerun gives byte-identical zips");
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(stdout.contains(&format!("({} bytes)", second.len())), "{stdout}");
}

#[test]
fn submit_refuses_a_folder_lacking_mot16_03_and_names_it() {
    let temp = tempfile::tempdir().unwrap();
    let present: Vec<&str> = MOT16_TEST.iter().copied().filter(|s| *s != "MOT16-03").collect();
    let results = results_folder(temp.path(), &present);
    let out = temp.path().join("out.zip");
    submit("MOT16", &results, &out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("missing 1 result file: MOT16-03"));
    assert!(!out.exists(), "a failed validation writes no zip");
}

#[test]
fn submit_with_allow_missing_packs_the_others_and_says_what_is_missing() {
    let temp = tempfile::tempdir().unwrap();
    let present: Vec<&str> = MOT16_TEST.iter().copied().filter(|s| *s != "MOT16-03" && *s != "MOT16-14").collect();
    let results = results_folder(temp.path(), &present);
    let out = temp.path().join("partial.zip");
    submit("MOT16", &results, &out)
        .arg("--allow-missing")
        .assert()
        .success()
        .stdout(predicate::str::contains("packed 5 MOT16 sequences, 20 rows"))
        .stderr(predicate::str::contains(
            "2 expected sequences are missing and not packed (--allow-missing): MOT16-03, MOT16-14",
        ));
    let names = zip_names(&std::fs::read(&out).unwrap());
    assert_eq!(names.len(), 5);
    assert!(!names.contains(&"MOT16-03.txt".to_string()));
}

#[test]
fn submit_lists_every_missing_sequence_in_one_error() {
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &["MOT16-01", "MOT16-08"]);
    submit("MOT16", &results, &temp.path().join("out.zip"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("missing 5 result files: MOT16-03, MOT16-06, MOT16-07, MOT16-12, MOT16-14"));
}

#[test]
fn submit_rejects_each_bad_row_naming_file_and_line() {
    let cases = [
        ("1,1,0,0,10,10,1\n2,1,0,0,10\n", "MOT16-06.txt:2: sequence MOT16-06: tracker rows need at least 7 columns"),
        (
            "1,1,0,0,10,10,1\n2,1,0,0,10,inf,1\n",
            "MOT16-06.txt:2: sequence MOT16-06: the height must be a finite number",
        ),
        (
            "1,1,0,0,10,10,1\n2,1,0,0,10,abc,1,-1,-1,-1\n",
            "MOT16-06.txt:2: sequence MOT16-06: column 6 is not a number: \"abc\"",
        ),
        ("1,0,0,0,10,10,1\n", "MOT16-06.txt:1: id must be a whole number >= 1, found 0"),
        ("1,-2,0,0,10,10,1\n", "MOT16-06.txt:1: id must be a whole number >= 1, found -2"),
        ("1,1,0,0,0,10,1\n", "MOT16-06.txt:1: box width and height must be positive"),
        ("1,1,0,0,10,-4,1\n", "MOT16-06.txt:1: box width and height must be positive"),
        ("0,1,0,0,10,10,1\n", "MOT16-06.txt:1: sequence MOT16-06: frame 0 is outside 1..="),
        ("1.5,1,0,0,10,10,1\n", "MOT16-06.txt:1: frame must be a whole number >= 1, found 1.5"),
        ("1,1,0,0,10,10,1\n1,1,50,0,10,10,1\n", "MOT16-06.txt:2: id 1 appears twice in frame 1 (first on line 1)"),
        ("1,1,0,0,10,10,1\n\n2,1,50,0,10,10,1\n", "MOT16-06.txt:2: sequence MOT16-06: empty line"),
        (
            "1,1,0,0,10,10,1\n1,2,50,0,10,10\n",
            "MOT16-06.txt:2: sequence MOT16-06: tracker rows need at least 7 columns",
        ),
        (
            "1,1,0,0,10,10,1,-1,-1,-1\n1,2,50,0,10,10,1\n",
            "MOT16-06.txt:2: sequence MOT16-06: frame 1 mixes rows of 10 columns (line 1) and 7 columns",
        ),
        ("1,1,0,0,10,10,1,3.2,1.1,0\n", "MOT16-06.txt:1: column 8 is 3.2"),
    ];
    for (contents, expected) in cases {
        let temp = tempfile::tempdir().unwrap();
        let results = results_folder(temp.path(), &MOT16_TEST);
        std::fs::write(results.join("MOT16-06.txt"), contents).unwrap();
        let out = temp.path().join("out.zip");
        submit("MOT16", &results, &out)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(expected).and(predicate::str::contains("no zip written")));
        assert!(!out.exists(), "no zip after {expected:?}");
    }
}

#[test]
fn submit_reports_problems_in_several_files_together_and_keeps_an_old_zip() {
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &MOT16_TEST);
    std::fs::write(results.join("MOT16-01.txt"), "1,1,0,0,10,10,1\n1,1,0,0,10,10,1\n").unwrap();
    std::fs::write(results.join("MOT16-12.txt"), "1,1,0,0,10,nan,1\n").unwrap();
    std::fs::write(results.join("notes.txt"), "").unwrap();
    let out = temp.path().join("out.zip");
    std::fs::write(&out, b"previous").unwrap();
    submit("MOT16", &results, &out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("(3 problems)"))
        .stderr(predicate::str::contains("MOT16-01.txt:2: id 1 appears twice in frame 1"))
        .stderr(predicate::str::contains("MOT16-12.txt:1: sequence MOT16-12: the height must be a finite number"))
        .stderr(predicate::str::contains("notes.txt: unexpected result file: notes is not a MOT16 sequence"));
    assert_eq!(std::fs::read(&out).unwrap(), b"previous", "a failed run leaves the old zip alone");
    let leftovers: Vec<_> = std::fs::read_dir(temp.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 2, "no temporary file left: {leftovers:?}");
}

#[test]
fn submit_checks_frames_against_seqlength_from_mot_dir() {
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &MOT16_TEST);
    let mot_dir = temp.path().join("MOT16/test");
    for sequence in MOT16_TEST {
        std::fs::create_dir_all(mot_dir.join(sequence)).unwrap();
        let ini = format!(
            "[Sequence]\nname={sequence}\nimDir=img1\nframeRate=30\nseqLength=3\nimWidth=1920\nimHeight=1080\nimExt=.jpg\n"
        );
        std::fs::write(mot_dir.join(sequence).join("seqinfo.ini"), ini).unwrap();
    }
    let run = || {
        let mut command = submit("MOT16", &results, &temp.path().join("out.zip"));
        command.arg("--mot-dir").arg(&mot_dir);
        command
    };
    run().assert().success().stdout(predicate::str::contains("3 of 3 frames"));
    std::fs::write(results.join("MOT16-08.txt"), format!("{VALID}4,1,0,0,10,10,1,-1,-1,-1\n")).unwrap();
    run()
        .assert()
        .code(1)
        .stderr(predicate::str::contains("MOT16-08.txt:5: sequence MOT16-08: frame 4 is outside 1..=3 (seqLength)"));
    std::fs::remove_file(mot_dir.join("MOT16-14/seqinfo.ini")).unwrap();
    run()
        .assert()
        .code(1)
        .stderr(predicate::str::contains("MOT16-14").and(predicate::str::contains("cannot read seqinfo.ini")));
}

#[test]
fn submit_packs_mot17_test_and_train_files() {
    let temp = tempfile::tempdir().unwrap();
    let mut test = Vec::new();
    let mut train = Vec::new();
    for detector in ["DPM", "FRCNN", "SDP"] {
        for video in ["01", "03", "06", "07", "08", "12", "14"] {
            test.push(format!("MOT17-{video}-{detector}"));
        }
        for video in ["02", "04", "05", "09", "10", "11", "13"] {
            train.push(format!("MOT17-{video}-{detector}"));
        }
    }
    let test_refs: Vec<&str> = test.iter().map(String::as_str).collect();
    let results = results_folder(temp.path(), &test_refs);
    let train_dir = temp.path().join("train");
    std::fs::create_dir_all(&train_dir).unwrap();
    for name in &train {
        std::fs::write(train_dir.join(format!("{name}.txt")), VALID).unwrap();
    }
    let out = temp.path().join("mot17.zip");
    submit("MOT17", &results, &out).assert().success().stdout(predicate::str::contains("packed 21 MOT17 sequences"));
    assert_eq!(zip_names(&std::fs::read(&out).unwrap()).len(), 21);
    submit("MOT17", &results, &out)
        .arg("--with-train")
        .arg(&train_dir)
        .assert()
        .success()
        .stdout(predicate::str::contains("packed 42 MOT17 sequences, 168 rows"));
    let names = zip_names(&std::fs::read(&out).unwrap());
    assert_eq!(names.len(), 42);
    assert_eq!(names[..4], ["MOT17-01-DPM.txt", "MOT17-01-FRCNN.txt", "MOT17-01-SDP.txt", "MOT17-02-DPM.txt"]);
}

#[test]
fn submit_refuses_train_results_without_with_train() {
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &MOT16_TEST);
    std::fs::write(results.join("MOT16-02.txt"), VALID).unwrap();
    submit("MOT16", &results, &temp.path().join("out.zip"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("MOT16-02.txt: unexpected result file: MOT16-02 is a MOT16 train sequence"));
    submit("MOT16", &results, &temp.path().join("out.zip"))
        .arg("--with-train")
        .arg(&results)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--with-train is for MOT17 only"));
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared, the MOTChallenge data")]
fn submit_accepts_frames_within_the_real_mot16_and_mot17_test_seqinfo() {
    let Some(shared) = common::shared_with(&["data/MOT16/test/MOT16-01/seqinfo.ini", "data/MOT17/test"]) else {
        return;
    };
    let shared = shared.join("data");
    let temp = tempfile::tempdir().unwrap();
    let results = results_folder(temp.path(), &MOT16_TEST);
    // MOT16-01 has seqLength 450: the last frame passes, the one after it does not.
    std::fs::write(results.join("MOT16-01.txt"), "450,1,0,0,10,10,1,-1,-1,-1\n").unwrap();
    let run = |benchmark: &str, results: &Path, split: &str| {
        let mut command = submit(benchmark, results, &temp.path().join(format!("{benchmark}.zip")));
        command.arg("--mot-dir").arg(shared.join(split));
        command
    };
    run("MOT16", &results, "MOT16/test").assert().success().stdout(predicate::str::contains("1 of 450 frames"));
    std::fs::write(results.join("MOT16-01.txt"), "451,1,0,0,10,10,1,-1,-1,-1\n").unwrap();
    run("MOT16", &results, "MOT16/test").assert().code(1).stderr(predicate::str::contains(
        "MOT16-01.txt:1: sequence MOT16-01: frame 451 is outside 1..=450 (seqLength)",
    ));

    let mot17 = temp.path().join("mot17");
    std::fs::create_dir_all(&mot17).unwrap();
    for entry in std::fs::read_dir(shared.join("MOT17/test")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        std::fs::write(mot17.join(format!("{name}.txt")), VALID).unwrap();
    }
    run("MOT17", &mot17, "MOT17/test").assert().success().stdout(predicate::str::contains("packed 21 MOT17 sequences"));
}

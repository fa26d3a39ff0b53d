//! `mottrack tune` at any size, and its journal as hostile input: a 10^11-point grid and
//! `--trials 1000000` start at once in bounded memory, `--time-budget` stops a search with a
//! complete, resumable journal, the journal is locked while a search writes it, lines stay
//! under the readers' 1 MiB limit with thousands of long sequence names, torn tails of any
//! size are cut, split lines over the 32 MiB record bound are refused, so is a header whose
//! shard or lists break the rules, a journal of the first format resumes and merges, and
//! links, FIFOs and devices are refused as the journal or as output files.

mod common;

use common::{fails_with, mottrack, stderr_of, succeeds};
use std::path::{Path, PathBuf};

/// Three stepped int ranges of SORT: 10^4 x 10^4 x 10^3 = 10^11 grid points.
const HUGE_GRID: &str = "base = \"sort\"\nlifecycle.max_age = { int = [1, 10000], step = 1 }\nlifecycle.min_hits = { int = [1, 10000], step = 1 }\npostprocess.interpolate_max_gap = { int = [1, 1000], step = 1 }\n";
/// A small random space of SORT.
const SORT_SPACE: &str =
    "base = \"sort\"\nlifecycle.max_age = { int = [1, 30] }\nlifecycle.min_hits = { int = [1, 5] }\n";
/// The 1 MiB line limit of the journal reader (and every text reader).
const MAX_LINE: usize = 1 << 20;

fn write_space(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("space.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `mottrack tune --space SPACE --out OUT ARGS` on SYNTH-01 unless ARGS name sequences.
fn tune(space: &Path, out: &Path, args: &[&str]) -> assert_cmd::Command {
    let mut command = mottrack();
    command.arg("tune").arg("--space").arg(space).arg("--out").arg(out).args(args);
    if !args.iter().any(|a| *a == "--seq" || *a == "--mot-dir") {
        command.args(["--seq", "SYNTH-01"]);
    }
    command.timeout(std::time::Duration::from_secs(300));
    command
}

/// The trial ids of a journal, read back by `mottrack tune merge` (which must accept it).
fn merged_trials(journal: &Path, dir: &Path) -> usize {
    let out = dir.join(format!("merged-{}", journal.file_name().unwrap().to_string_lossy()));
    let output =
        succeeds(mottrack().arg("tune").arg("merge").arg(journal).arg("--out").arg(&out).arg("--top").arg("0"));
    let csv = std::fs::read_to_string(out.join("trials.csv")).unwrap();
    assert!(stderr_of(&output).contains("merged"), "{}", stderr_of(&output));
    csv.lines().count() - 1
}

fn line_lengths(path: &Path) -> Vec<usize> {
    std::fs::read(path).unwrap().split(|&b| b == b'\n').map(<[u8]>::len).collect()
}

#[test]
fn a_grid_of_1e11_points_is_refused_without_trials_and_starts_at_once_with_them() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), HUGE_GRID);
    let out = dir.path().join("refused");
    fails_with(
        &mut tune(&space, &out, &["--sampler", "grid"]),
        &["the grid has 100000000000 points", "more than the 1000000 trials", "--trials N"],
    );
    assert!(!out.exists(), "a refused search writes nothing");
    // Its first million points: the search starts, the budget stops it, nothing is enumerated.
    let out = dir.path().join("budget");
    let args = ["--sampler", "grid", "--trials", "1000000", "--time-budget", "1", "--top", "3"];
    let output = succeeds(&mut tune(&space, &out, &args));
    let stderr = stderr_of(&output);
    assert!(stderr.contains("the grid has 100000000000 points: running its first 1000000"), "{stderr}");
    assert!(stderr.contains("stopped by --time-budget 1 s"), "{stderr}");
    let journal = out.join("journal.jsonl");
    let first = merged_trials(&journal, dir.path());
    assert!((1..1_000_000).contains(&first), "{first} trials");
    // The same command continues the grid where it stopped.
    let stderr = stderr_of(&succeeds(&mut tune(&space, &out, &args)));
    assert!(stderr.contains(&format!("{first} found in the journal")), "{stderr}");
    let second = merged_trials(&journal, dir.path());
    assert!(second > first, "{second} after {first}");
    // Grid trials are its first points in order: ids 0..n, the last parameter fastest.
    let csv = std::fs::read_to_string(dir.path().join("merged-journal.jsonl/trials.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(row[..4], ["1", "1", "1", "2"], "trial 1 is the second grid point: {csv:.300}");
}

#[test]
fn a_million_trials_run_in_bounded_memory_and_the_budget_stops_them() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    for sampler in ["random", "tpe"] {
        let out = dir.path().join(sampler);
        let text = [
            "tune",
            "--space",
            space.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--seq",
            "SYNTH-01,SYNTH-02,SYNTH-03",
            "--sampler",
            sampler,
            "--trials",
            "1000000",
            "--time-budget",
            "1",
        ];
        let args: Vec<&std::ffi::OsStr> = text.iter().map(std::ffi::OsStr::new).collect();
        let (code, stderr, peak_kib) = common::peak_memory_kib(&args);
        assert_eq!(code, Some(0), "{stderr}");
        assert!(stderr.contains("stopped by --time-budget 1 s"), "{stderr}");
        // Before, a slot per (trial, sequence) and every config came first: 4.8 GB.
        assert!(peak_kib < 400 * 1024, "{sampler}: peak RSS {} MiB", peak_kib / 1024);
        let trials = merged_trials(&out.join("journal.jsonl"), dir.path());
        assert!(trials < 1_000_000, "{sampler}: {trials}");
    }
}

#[test]
fn a_budget_spent_before_the_first_trial_succeeds_with_a_journal_to_resume() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let out = dir.path().join("out");
    let output = succeeds(&mut tune(&space, &out, &["--trials", "5", "--time-budget", "0"]));
    let stderr = stderr_of(&output);
    assert!(stderr.contains("stopped by --time-budget 0 s: 0 of 5 trials finished"), "{stderr}");
    assert!(stderr.contains("no trial finished within the budget"), "{stderr}");
    assert_eq!(common::lines(&out.join("journal.jsonl")).len(), 1, "the header only");
    let stderr = stderr_of(&succeeds(&mut tune(&space, &out, &["--trials", "5"])));
    assert!(stderr.contains("5 trials run") && !stderr.contains("stopped"), "{stderr}");
    // A bad budget is refused by the command line.
    let output = tune(&space, &out, &["--time-budget=-1"]).assert().code(2).get_output().clone();
    assert!(stderr_of(&output).contains("expected a number of seconds"), "{}", stderr_of(&output));
}

#[test]
fn a_second_search_on_a_journal_in_use_fails_at_once_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let journal = dir.path().join("shared.jsonl");
    let journal_arg = journal.to_str().unwrap();
    let binary = assert_cmd::cargo::cargo_bin("mottrack");
    let mut first = std::process::Command::new(binary)
        .args(["tune", "--quiet", "--space", space.to_str().unwrap(), "--trials", "1000000"])
        .args(["--time-budget", "120", "--seq", "SYNTH-01,SYNTH-02,SYNTH-03", "--journal", journal_arg])
        .arg("--out")
        .arg(dir.path().join("first"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait (a hang guard, not a timing) until the first search has journaled a trial.
    for _ in 0..600 {
        if std::fs::read_to_string(&journal).is_ok_and(|text| text.lines().count() >= 2) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let stderr = fails_with(
        &mut tune(&space, &dir.path().join("second"), &["--trials", "3", "--journal", journal_arg]),
        &[journal_arg, "is the journal of a search that is running", &format!("pid {}", first.id()), "--journal"],
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    first.kill().unwrap();
    first.wait().unwrap();
    // The first search's journal is whole: it resumes, and nothing of the second got in.
    let done = merged_trials(&journal, dir.path());
    assert!(done >= 1);
    let stderr = stderr_of(&succeeds(&mut tune(
        &space,
        &dir.path().join("first"),
        &[
            "--trials",
            "1000000",
            "--time-budget",
            "0.2",
            "--seq",
            "SYNTH-01,SYNTH-02,SYNTH-03",
            "--journal",
            journal_arg,
        ],
    )));
    assert!(stderr.contains(&format!("{done} found in the journal")), "{stderr}");
}

/// Sequence folders with long names, one box each in two frames, for `--mot-dir`.
fn many_sequences(dir: &Path, count: usize) -> PathBuf {
    let root = dir.join("many");
    for index in 0..count {
        let name = format!("{index:05}-{}", "a-long-sequence-name-".repeat(10));
        let sequence = root.join(&name);
        std::fs::create_dir_all(sequence.join("gt")).unwrap();
        std::fs::create_dir_all(sequence.join("det")).unwrap();
        std::fs::write(
            sequence.join("seqinfo.ini"),
            format!("[Sequence]\nname={name}\nimDir=img1\nframeRate=30\nseqLength=2\nimWidth=640\nimHeight=480\nimExt=.jpg\n"),
        )
        .unwrap();
        let x = 10 + index % 50;
        std::fs::write(sequence.join("gt/gt.txt"), format!("1,1,{x},20,30,60,1,1,1\n2,1,{x},21,30,60,1,1,1\n"))
            .unwrap();
        std::fs::write(
            sequence.join("det/det.txt"),
            format!("1,-1,{x},20,30,60,0.9,-1,-1,-1\n2,-1,{x},21,30,60,0.9,-1,-1,-1\n"),
        )
        .unwrap();
    }
    root
}

#[test]
fn thousands_of_long_sequence_names_give_bounded_lines_that_resume_and_merge_read_back() {
    let dir = tempfile::tempdir().unwrap();
    // A long comment in the space makes the header longer than a line may be.
    let comment = "# a comment line in the search space, copied into the journal's header\n".repeat(20_000);
    let space = write_space(dir.path(), &format!("{comment}{SORT_SPACE}"));
    let mot_dir = many_sequences(dir.path(), 1200);
    let out = dir.path().join("out");
    let args = ["--mot-dir", mot_dir.to_str().unwrap(), "--trials", "3", "--quiet"];
    succeeds(&mut tune(&space, &out, &args));
    let journal = out.join("journal.jsonl");
    let lengths = line_lengths(&journal);
    let bytes: usize = lengths.iter().sum();
    assert!(bytes > 2 * MAX_LINE, "the header and trials hold over 2 MiB: {bytes}");
    assert!(lengths.iter().all(|&n| n <= MAX_LINE), "a line over 1 MiB: {:?}", lengths.iter().max());
    // The header is split; the names of sequences and fields are in it once, not in the trials.
    let text = std::fs::read_to_string(&journal).unwrap();
    assert!(text.starts_with("{\"part\":\"{\\\"header\\\":"), "{:.100}", text);
    assert_eq!(text.matches("00000-a-long").count(), 1, "one sequence's name, once in the journal");
    let trials: Vec<&str> = text.lines().filter(|l| l.starts_with("{\"trial\":")).collect();
    assert!(trials.len() == 3 && trials.iter().all(|l| !l.contains("HOTA")), "{:.300}", trials.join("\n"));
    // Resumed: nothing runs again; merged: every trial.
    let output = succeeds(&mut tune(&space, &out, &args[..4]));
    assert!(stderr_of(&output).contains("0 trials run"), "{}", stderr_of(&output));
    assert_eq!(merged_trials(&journal, dir.path()), 3);
    // best.toml stays a config that `run` reads.
    let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
    assert!(best.lines().all(|l| l.len() < 10_000) && best.contains("COMBINED over 1200 sequences"), "{best:.400}");
    let first = format!("00000-{}", "a-long-sequence-name-".repeat(10));
    let mut run = mottrack();
    run.arg("run").arg("--config").arg(out.join("best.toml")).arg("--mot-dir").arg(&mot_dir);
    succeeds(run.args(["--seq", &first, "--quiet", "--out"]).arg(dir.path().join("run")));
}

#[test]
fn torn_tails_of_any_size_are_cut_and_the_search_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let whole = dir.path().join("whole");
    succeeds(&mut tune(&space, &whole, &["--trials", "4", "--quiet"]));
    let text = std::fs::read(whole.join("journal.jsonl")).unwrap();
    let lines: Vec<&[u8]> = text.split_inclusive(|&b| b == b'\n').collect();
    let kept: Vec<u8> = lines[..3].concat();
    let half = &lines[3][..lines[3].len() / 2];
    for (name, tail) in
        [("one byte", b"{".to_vec()), ("mid-line", half.to_vec()), ("garbage", vec![b'#'; MAX_LINE + 4096])]
    {
        let out = dir.path().join(name.replace(' ', "-"));
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("journal.jsonl"), [kept.as_slice(), &tail].concat()).unwrap();
        let output = succeeds(&mut tune(&space, &out, &["--trials", "4"]));
        let stderr = stderr_of(&output);
        assert!(stderr.contains("ignored the torn last line"), "{name}: {stderr}");
        assert!(stderr.contains("2 trials run") && stderr.contains("2 found in the journal"), "{name}: {stderr}");
        let resumed = std::fs::read(out.join("journal.jsonl")).unwrap();
        assert!(resumed.starts_with(&kept) && !resumed.contains(&0), "{name}");
        assert_eq!(resumed.len(), text.len(), "{name}: the tail is cut, the two trials appended");
        assert_eq!(std::fs::read(out.join("trials.csv")).unwrap(), std::fs::read(whole.join("trials.csv")).unwrap());
    }
    // A whole line over the limit is no torn tail: refused, naming it, the file left alone.
    let out = dir.path().join("long-line");
    std::fs::create_dir_all(&out).unwrap();
    let long = [kept.as_slice(), &vec![b'#'; MAX_LINE + 1], b"\n"].concat();
    std::fs::write(out.join("journal.jsonl"), &long).unwrap();
    fails_with(&mut tune(&space, &out, &["--trials", "4"]), &["journal.jsonl:4: a line longer than 1048576 bytes"]);
    assert_eq!(std::fs::read(out.join("journal.jsonl")).unwrap(), long);
}

#[test]
fn links_fifos_and_devices_are_refused_as_journals_and_output_files() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let precious = dir.path().join("precious.txt");
    std::fs::write(&precious, "precious").unwrap();
    let fifo = dir.path().join("fifo");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let link = dir.path().join("link.jsonl");
    std::os::unix::fs::symlink(&precious, &link).unwrap();
    let cases: [(&Path, &str); 4] = [
        (&link, "is a link"),
        (&fifo, "is a FIFO"),
        (Path::new("/dev/null"), "is a device"),
        (dir.path(), "is a folder"),
    ];
    for (journal, what) in cases {
        let out = dir.path().join("out");
        let journal_arg = journal.to_str().unwrap();
        fails_with(
            &mut tune(&space, &out, &["--trials", "1", "--journal", journal_arg]),
            &[journal_arg, what, "not a regular file", "--journal"],
        );
        fails_with(mottrack().arg("tune").arg("merge").arg(journal).arg("--out").arg(&out), &[journal_arg, what]);
        assert!(!out.exists(), "{what}: a refused search leaves nothing");
    }
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
    // Output files: a link and a FIFO where best.toml and trials.csv go.
    let out = dir.path().join("outputs");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&precious, out.join("trials.csv")).unwrap();
    fails_with(&mut tune(&space, &out, &["--trials", "1"]), &["trials.csv: is a link, not a regular file", "--out"]);
    assert!(!out.join("best.toml").exists(), "nothing is written when one output is refused");
    std::fs::remove_file(out.join("trials.csv")).unwrap();
    assert!(std::process::Command::new("mkfifo").arg(out.join("best.toml")).status().unwrap().success());
    fails_with(&mut tune(&space, &out, &["--trials", "1"]), &["best.toml: is a FIFO, not a regular file"]);
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
}

/// A journal written by the format-1 mottrack (every trial naming its parameters, fields and
/// sequences): `tune --space configs/tune/sort.toml --trials 4 --shard 0/2 --threads 1`.
const FORMAT_1_JOURNAL: &str = "tests/data/tune/journal-format1-sort-shard0of2.jsonl";

/// `mottrack tune --space configs/tune/sort.toml --threads 1 --quiet --out OUT ARGS` on the bundled data.
fn tune_sort(out: &Path, args: &[&str]) -> assert_cmd::Command {
    let mut command = mottrack();
    command.current_dir(common::root()).args(["tune", "--space", "configs/tune/sort.toml", "--threads", "1"]);
    command.arg("--out").arg(out).args(args);
    command.timeout(std::time::Duration::from_secs(300));
    command
}

#[test]
fn a_format_1_journal_resumes_in_its_format_and_merges_with_format_2_shards() {
    let dir = tempfile::tempdir().unwrap();
    let old = std::fs::read(common::root().join(FORMAT_1_JOURNAL)).unwrap();
    assert!(old.starts_with(b"{\"header\":{\"mottrack_tune\":1,"));
    // Resumed: trials 0 and 2 are found, trial 4 runs and is appended as format 1.
    let resumed = dir.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    std::fs::write(resumed.join("journal.jsonl"), &old).unwrap();
    let output = succeeds(&mut tune_sort(&resumed, &["--trials", "6", "--shard", "0/2"]));
    assert!(stderr_of(&output).contains("1 trials run") && stderr_of(&output).contains("2 found"), "{output:?}");
    let journal = std::fs::read_to_string(resumed.join("journal.jsonl")).unwrap();
    assert!(journal.as_bytes().starts_with(&old));
    let appended = &journal[old.len()..];
    assert!(appended.starts_with("{\"trial\":4,\"params\":{\"lifecycle.max_age\":") && appended.contains("SYNTH-03"));
    // The same search from scratch writes format 2, and the same outputs.
    let fresh = dir.path().join("fresh");
    succeeds(&mut tune_sort(&fresh, &["--trials", "6", "--shard", "0/2", "--quiet"]));
    let fresh_journal = std::fs::read_to_string(fresh.join("journal.jsonl")).unwrap();
    assert!(fresh_journal.starts_with("{\"header\":{\"mottrack_tune\":2,"));
    assert!(fresh_journal.len() < journal.len(), "{} >= {}", fresh_journal.len(), journal.len());
    for file in ["trials.csv", "best.toml"] {
        assert_eq!(std::fs::read(resumed.join(file)).unwrap(), std::fs::read(fresh.join(file)).unwrap(), "{file}");
    }
    // Merged with shard 1 in format 2: the unsharded search's outputs.
    let shard = dir.path().join("shard1");
    succeeds(&mut tune_sort(&shard, &["--trials", "4", "--shard", "1/2", "--quiet"]));
    let merged = dir.path().join("merged");
    let mut merge = mottrack();
    merge.args(["tune", "merge"]).arg(common::root().join(FORMAT_1_JOURNAL)).arg(shard.join("journal.jsonl"));
    let output = succeeds(merge.arg("--out").arg(&merged));
    assert!(stderr_of(&output).contains("merged 4 trials from 2 journals"), "{}", stderr_of(&output));
    let whole = dir.path().join("whole");
    succeeds(&mut tune_sort(&whole, &["--trials", "4", "--quiet"]));
    for file in ["trials.csv", "best.toml"] {
        assert_eq!(std::fs::read(merged.join(file)).unwrap(), std::fs::read(whole.join(file)).unwrap(), "{file}");
    }
    assert_eq!(std::fs::read(common::root().join(FORMAT_1_JOURNAL)).unwrap(), old, "merge leaves journals alone");
}

#[test]
fn split_lines_over_the_record_bound_are_refused_naming_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let out = dir.path().join("out");
    succeeds(&mut tune(&space, &out, &["--trials", "1", "--quiet"]));
    let journal = out.join("journal.jsonl");
    let header = std::fs::read(&journal).unwrap();
    let header = &header[..=header.iter().position(|&b| b == b'\n').unwrap()];
    // 33 MiB of part lines that never end: more than one record may hold (32 MiB).
    let part = format!("{{\"part\":\"{}\"}}\n", "y".repeat(1 << 18));
    let hostile = [header, part.repeat(132).as_bytes()].concat();
    std::fs::write(&journal, &hostile).unwrap();
    let needle = "journal.jsonl:2: split lines of more than 33554432 bytes";
    fails_with(mottrack().args(["tune", "merge"]).arg(&journal).arg("--out").arg(dir.path().join("m")), &[needle]);
    fails_with(&mut tune(&space, &out, &["--trials", "2"]), &[needle]);
    assert!(std::fs::read(&journal).unwrap() == hostile, "the file is left alone");
    // A search whose header would be over the bound is refused before it writes anything.
    let comment = format!("# {}\n", "c".repeat(1000)).repeat(33 << 10);
    let space = write_space(dir.path(), &format!("{comment}{SORT_SPACE}"));
    let out = dir.path().join("too-large");
    let journal_arg = out.join("journal.jsonl");
    fails_with(
        &mut tune(&space, &out, &["--trials", "1"]),
        &[journal_arg.to_str().unwrap(), "the header", "over the 33554432 bytes one journal record may hold"],
    );
    assert!(!journal_arg.exists(), "no journal is left");
}

#[test]
fn a_header_whose_shard_or_lists_break_the_rules_is_refused_naming_the_file_line_1_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), SORT_SPACE);
    let out = dir.path().join("out");
    succeeds(&mut tune(&space, &out, &["--trials", "1", "--quiet"]));
    let good = std::fs::read_to_string(out.join("journal.jsonl")).unwrap();
    let broken = [
        (
            "\"shard\":[0,1]",
            "\"shard\":[5,2]",
            "the header's shard [5, 2] is no shard: a shard is [index, count] with index < count",
        ),
        ("\"shard\":[0,1]", "\"shard\":[0,0]", "the header's shard [0, 0] is no shard"),
        (
            "\"sequences\":[\"SYNTH-01\"]",
            "\"sequences\":[]",
            "the header lists no sequences: a search tunes on at least one",
        ),
        ("\"objectives\":[\"HOTA\"]", "\"objectives\":[]", "the header lists no objectives"),
    ];
    for (i, (from, to, rule)) in broken.into_iter().enumerate() {
        assert_eq!(good.matches(from).count(), 1, "{from}");
        let mut text = good.replacen(from, to, 1);
        if to == "\"sequences\":[]" {
            // The base config's scores of no sequence too, so that only the rule is broken.
            let start = text.find("\"sequences\":[[").unwrap();
            let end = start + text[start..].find("]]").unwrap() + 2;
            text.replace_range(start..end, to);
        }
        let journal = dir.path().join(format!("broken{i}.jsonl"));
        std::fs::write(&journal, text).unwrap();
        let at = format!("{}:1: {rule}", journal.display());
        fails_with(mottrack().args(["tune", "merge"]).arg(&journal).arg("--out").arg(dir.path().join("m")), &[&at]);
        fails_with(&mut tune(&space, &out, &["--trials", "2", "--journal", journal.to_str().unwrap()]), &[&at]);
    }
}

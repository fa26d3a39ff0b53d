//! `mottrack tune` end to end on the bundled synthetic benchmark (data/synth): sampler
//! determinism over thread counts, resuming a killed search, best.toml reproduced through
//! `mottrack run` + `mottrack eval`, sharded = unsharded, refused journals.

mod common;

use common::mottrack;
use std::path::{Path, PathBuf};

/// A small space: 3 x 2 x 2 = 12 grid points, also searchable by random and tpe.
const GRID_SPACE: &str = "base = \"dice-memory\"\nlifecycle.max_age = { int = [20, 60], step = 20 }\nlifecycle.n_init = { int = [2, 3], step = 1 }\nstages.overlap.metric = { choice = [\"iou\", \"dice\"] }\n";
/// A space with every kind of range.
const MIXED_SPACE: &str = "base = \"dice-memory\"\nstages.cascade.max_cosine_distance = { float = [0.1, 0.4] }\nlifecycle.max_age = { int = [10, 90] }\nstages.memory.max_age = { int = [31, 200], log = true }\nstages.memory.max_cosine_distance = { choice = [\"off\", 0.3] }\n";

fn write_space(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `mottrack tune` (quiet, two synthetic sequences unless `extra` names others) and
/// returns stdout.
fn tune(space: &Path, out: &Path, extra: &[&str]) -> String {
    let mut command = mottrack();
    command.arg("tune").arg("--space").arg(space).arg("--out").arg(out).arg("--quiet");
    if !extra.contains(&"--seq") {
        command.args(["--seq", "SYNTH-01", "--seq", "SYNTH-03"]);
    }
    command.args(extra);
    let output = command.output().unwrap();
    assert!(output.status.success(), "tune failed: {}", String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).unwrap()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The trials of a journal read back, by id, as JSON values naming their parameters, fields
/// and sequences (asserting no id appears twice).
fn journal_trials(path: &Path) -> Vec<serde_json::Value> {
    // Trial lines start with their id: each appears once.
    let text = read(path);
    let mut ids: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    let count = ids.len();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), count, "a trial appears twice in {}", path.display());
    // Read back as `tune merge` does, each trial with its parameters, fields and sequences named.
    let contents = mottrack_tune::journal::read(path).unwrap().expect("a journal");
    contents.records.values().map(|record| serde_json::to_value(record).unwrap()).collect()
}

#[test]
fn every_sampler_is_deterministic_over_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mixed = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let grid = write_space(dir.path(), "grid.toml", GRID_SPACE);
    let cases: [(&str, &Path, &[&str]); 3] = [
        ("grid", &grid, &["--sampler", "grid", "--trials", "6"]),
        ("random", &mixed, &["--sampler", "random", "--trials", "6", "--seed", "3"]),
        // 10 random start-up trials, then two tpe batches of 2.
        ("tpe", &mixed, &["--sampler", "tpe", "--trials", "14", "--tpe-batch", "2", "--seed", "3"]),
    ];
    for (name, space, args) in cases {
        let one = dir.path().join(format!("{name}-1"));
        let two = dir.path().join(format!("{name}-2"));
        let board_one = tune(space, &one, &[args, &["--threads", "1"]].concat());
        let board_two = tune(space, &two, &[args, &["--threads", "2"]].concat());
        assert_eq!(board_one, board_two, "{name}: leaderboards differ between 1 and 2 threads");
        assert_eq!(read(&one.join("trials.csv")), read(&two.join("trials.csv")), "{name}");
        assert_eq!(read(&one.join("best.toml")), read(&two.join("best.toml")), "{name}");
        assert_eq!(journal_trials(&one.join("journal.jsonl")), journal_trials(&two.join("journal.jsonl")), "{name}");
        let trials = journal_trials(&one.join("journal.jsonl"));
        let expected = if name == "tpe" { 14 } else { 6 };
        assert_eq!(trials.len(), expected, "{name}");
        let distinct: std::collections::BTreeSet<String> = trials.iter().map(|t| t["params"].to_string()).collect();
        assert!(distinct.len() >= expected - 1, "{name}: trials repeat parameters: {distinct:?}");
    }
    // Another seed draws other trials.
    let other = dir.path().join("random-seed-4");
    tune(&mixed, &other, &["--sampler", "random", "--trials", "6", "--seed", "4"]);
    let a: Vec<String> =
        journal_trials(&dir.path().join("random-1/journal.jsonl")).iter().map(|t| t["params"].to_string()).collect();
    let b: Vec<String> = journal_trials(&other.join("journal.jsonl")).iter().map(|t| t["params"].to_string()).collect();
    assert_ne!(a, b);
}

#[test]
fn a_torn_journal_resumes_without_running_a_trial_twice() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let whole = dir.path().join("whole");
    let args = ["--sampler", "tpe", "--trials", "14", "--tpe-batch", "2", "--seed", "9", "--seq", "SYNTH-02"];
    let board = tune(&space, &whole, &args);

    // The journal as a run killed while writing its 7th trial line leaves it, padded with NUL
    // bytes as a power loss can leave a file.
    let resumed = dir.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    let text = read(&whole.join("journal.jsonl"));
    let lines: Vec<&str> = text.lines().collect();
    let mut torn: String = lines[..7].iter().map(|l| format!("{l}\n")).collect();
    torn.push_str(&lines[7][..lines[7].len() / 2]);
    torn.push_str("\0\0\0\0\0\0\0\0");
    std::fs::write(resumed.join("journal.jsonl"), &torn).unwrap();

    let output =
        mottrack().arg("tune").arg("--space").arg(&space).arg("--out").arg(&resumed).args(args).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("ignored the torn last line"), "{stderr}");
    assert!(stderr.contains("8 trials run") && stderr.contains("6 found in the journal"), "{stderr}");
    assert_eq!(String::from_utf8(output.stdout).unwrap(), board);
    assert_eq!(journal_trials(&resumed.join("journal.jsonl")), journal_trials(&whole.join("journal.jsonl")));
    assert_eq!(read(&resumed.join("trials.csv")), read(&whole.join("trials.csv")));
    // The first six lines were kept as they were.
    assert!(
        read(&resumed.join("journal.jsonl"))
            .starts_with(&lines[..7].iter().map(|l| format!("{l}\n")).collect::<String>())
    );

    // Re-running a finished search runs nothing.
    let output =
        mottrack().arg("tune").arg("--space").arg(&space).arg("--out").arg(&resumed).args(args).output().unwrap();
    assert!(String::from_utf8_lossy(&output.stderr).contains("0 trials run"));
}

#[test]
fn a_killed_process_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let out = dir.path().join("killed");
    let journal = out.join("journal.jsonl");
    let args = ["--sampler", "random", "--trials", "120", "--seed", "5", "--seq", "SYNTH-01", "--threads", "1"];
    let binary = assert_cmd::cargo::cargo_bin("mottrack");
    let mut child = std::process::Command::new(&binary)
        .arg("tune")
        .arg("--space")
        .arg(&space)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    loop {
        let lines = std::fs::read_to_string(&journal).map(|t| t.lines().count()).unwrap_or(0);
        if lines >= 4 || start.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    let before = journal_trials(&journal).len();
    assert!((3..120).contains(&before), "the kill came after {before} trials");
    tune(&space, &out, &args);
    let trials = journal_trials(&journal);
    assert_eq!(trials.len(), 120);
    assert_eq!(trials.iter().map(|t| t["trial"].as_u64().unwrap()).collect::<Vec<_>>(), (0..120).collect::<Vec<_>>());
    let fresh = dir.path().join("fresh");
    tune(&space, &fresh, &args);
    assert_eq!(
        read(&fresh.join("trials.csv")),
        read(&out.join("trials.csv")),
        "killed after {before} trials ({status})"
    );
}

/// The `best.toml` of the search in `out`, run and evaluated in `dir` on SYNTH-01 and
/// SYNTH-03, gives the scores its journal records for it; returns the journal and that record.
fn best_reproduces(out: &Path, dir: &Path) -> (Vec<serde_json::Value>, serde_json::Value) {
    let journal = journal_trials(&out.join("journal.jsonl"));
    let best_text = read(&out.join("best.toml"));
    let best_id: u64 = best_text.split_whitespace().nth(4).unwrap().parse().unwrap();
    let record = journal.iter().find(|t| t["trial"] == best_id).unwrap().clone();
    let combined = run_and_eval(&out.join("best.toml"), dir, &["SYNTH-01", "SYNTH-03"]);
    for field in ["HOTA", "MOTA", "IDF1", "IDSW", "AssA", "DetA"] {
        assert_eq!(combined[field], record["combined"][field], "{field}");
    }
    (journal, record)
}

/// The objective values of a config: `mottrack run --config` then `mottrack eval --format json`.
fn run_and_eval(config: &Path, dir: &Path, sequences: &[&str]) -> serde_json::Value {
    let results = dir.join("results");
    let mut run = mottrack();
    run.arg("run").arg("--config").arg(config).arg("--out").arg(&results).args(["--quiet", "--no-eval"]);
    for s in sequences {
        run.args(["--seq", s]);
    }
    run.assert().success();
    let name =
        read(config).lines().find_map(|l| l.strip_prefix("name = ").map(|n| n.trim_matches('"').to_string())).unwrap();
    let mut eval = mottrack();
    eval.arg("eval").arg("--results").arg(results.join(&name)).args(["--format", "json"]);
    for s in sequences {
        eval.args(["--seq", s]);
    }
    let output = eval.output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    json["trackers"][0]["combined"].clone()
}

#[test]
fn best_toml_and_the_front_reproduce_their_numbers_through_run_and_eval() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let out = dir.path().join("single");
    tune(&space, &out, &["--trials", "6", "--seed", "1"]);
    let (journal, record) = best_reproduces(&out, &dir.path().join("single-run"));
    let best_hota = journal.iter().map(|t| t["combined"]["HOTA"].as_f64().unwrap()).fold(f64::MIN, f64::max);
    assert_eq!(record["combined"]["HOTA"].as_f64().unwrap(), best_hota);
    let best_text = read(&out.join("best.toml"));
    assert!(best_text.contains(&format!("HOTA = {best_hota} ")), "{best_text}");

    let out = dir.path().join("front");
    let board = tune(&space, &out, &["--trials", "8", "--seed", "2", "--objective", "IDF1,-IDSW", "--format", "json"]);
    let board: serde_json::Value = serde_json::from_str(&board).unwrap();
    let front: Vec<u64> = board["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["front"] == true)
        .map(|r| r["trial"].as_str().unwrap().parse().unwrap())
        .collect();
    assert!(!front.is_empty());
    let journal = journal_trials(&out.join("journal.jsonl"));
    for id in front {
        let config = out.join("front").join(format!("trial-{id}.toml"));
        let combined = run_and_eval(&config, &dir.path().join(format!("front-{id}")), &["SYNTH-01", "SYNTH-03"]);
        let record = journal.iter().find(|t| t["trial"] == id).unwrap();
        assert_eq!(combined["IDF1"], record["combined"]["IDF1"]);
        assert_eq!(combined["IDSW"], record["combined"]["IDSW"]);
        // Nothing in the journal dominates a front member.
        let (f, s) = (record["combined"]["IDF1"].as_f64().unwrap(), record["combined"]["IDSW"].as_f64().unwrap());
        assert!(!journal.iter().any(|t| {
            let (g, w) = (t["combined"]["IDF1"].as_f64().unwrap(), t["combined"]["IDSW"].as_f64().unwrap());
            g >= f && w <= s && (g > f || w < s)
        }));
    }
    assert!(!out.join("best.toml").exists());
}

#[test]
fn three_concurrent_shards_merge_into_the_unsharded_search() {
    let dir = tempfile::tempdir().unwrap();
    let grid = write_space(dir.path(), "grid.toml", GRID_SPACE);
    let mixed = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let cases: [(&str, &Path, &[&str]); 2] =
        [("grid", &grid, &["--sampler", "grid"]), ("random", &mixed, &["--sampler", "random", "--trials", "7"])];
    for (name, space, args) in cases {
        let whole = dir.path().join(format!("{name}-whole"));
        let board = tune(space, &whole, &[args, &["--top", "0"]].concat());
        let binary = assert_cmd::cargo::cargo_bin("mottrack");
        let children: Vec<std::process::Child> = (0..3)
            .map(|i| {
                std::process::Command::new(&binary)
                    .arg("tune")
                    .arg("--space")
                    .arg(space)
                    .arg("--out")
                    .arg(dir.path().join(format!("{name}-shard{i}")))
                    .args([
                        "--quiet",
                        "--threads",
                        "1",
                        "--seq",
                        "SYNTH-01",
                        "--seq",
                        "SYNTH-03",
                        "--shard",
                        &format!("{i}/3"),
                    ])
                    .args(args)
                    .stdout(std::process::Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut child in children {
            assert!(child.wait().unwrap().success());
        }
        let merged = dir.path().join(format!("{name}-merged"));
        let mut merge = mottrack();
        merge.args(["tune", "merge"]);
        for i in 0..3 {
            merge.arg(dir.path().join(format!("{name}-shard{i}/journal.jsonl")));
        }
        let output = merge.arg("--out").arg(&merged).args(["--top", "0"]).output().unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        assert_eq!(String::from_utf8(output.stdout).unwrap(), board, "{name}");
        assert_eq!(read(&merged.join("trials.csv")), read(&whole.join("trials.csv")), "{name}");
        assert_eq!(read(&merged.join("best.toml")), read(&whole.join("best.toml")), "{name}");
        // Shard 1 ran only the trials k with k mod 3 == 1.
        let ids: Vec<u64> = journal_trials(&dir.path().join(format!("{name}-shard1/journal.jsonl")))
            .iter()
            .map(|t| t["trial"].as_u64().unwrap())
            .collect();
        assert!(!ids.is_empty() && ids.iter().all(|k| k % 3 == 1), "{name}: {ids:?}");
    }
    // A journal of another search is refused by merge.
    let output = mottrack()
        .args(["tune", "merge"])
        .arg(dir.path().join("grid-shard0/journal.jsonl"))
        .arg(dir.path().join("random-shard1/journal.jsonl"))
        .arg("--out")
        .arg(dir.path().join("bad-merge"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("another search"));
}

#[test]
fn a_journal_of_another_search_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let grid = write_space(dir.path(), "grid.toml", GRID_SPACE);
    let mixed = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let out = dir.path().join("out");
    tune(&mixed, &out, &["--trials", "2"]);
    for (space, args, what) in [
        (&grid, vec!["--sampler", "grid"], "search space"),
        (&mixed, vec!["--trials", "2", "--seed", "1"], "seed"),
        (&mixed, vec!["--trials", "2", "--objective", "IDF1"], "objectives"),
    ] {
        let output = mottrack()
            .arg("tune")
            .arg("--space")
            .arg(space)
            .arg("--out")
            .arg(&out)
            .args(["--quiet", "--seq", "SYNTH-01", "--seq", "SYNTH-03"])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("journal of another search") && stderr.contains(what), "{stderr}");
    }
    // The same space text over a base config file whose contents changed.
    let base = dir.path().join("base.toml");
    std::fs::write(&base, mottrack_track::config::BUILT_IN[2].1).unwrap();
    let space = write_space(dir.path(), "file.toml", &MIXED_SPACE.replace("\"dice-memory\"", "\"base.toml\""));
    let out = dir.path().join("file-out");
    tune(&space, &out, &["--trials", "2"]);
    std::fs::write(&base, mottrack_track::config::BUILT_IN[2].1.replace("min_height = 0.0", "min_height = 1.0"))
        .unwrap();
    let output = mottrack()
        .arg("tune")
        .arg("--space")
        .arg(&space)
        .arg("--out")
        .arg(&out)
        .args(["--quiet", "--seq", "SYNTH-01", "--seq", "SYNTH-03", "--trials", "2"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&output.stderr).contains("its base config differs"));
}

#[test]
fn tpe_shards_run_their_own_streams_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let mixed = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let args = ["--sampler", "tpe", "--trials", "25", "--tpe-batch", "3", "--seq", "SYNTH-02"];
    for i in 0..2 {
        tune(&mixed, &dir.path().join(format!("s{i}")), &[&args[..], &["--shard", &format!("{i}/2")]].concat());
    }
    let s0 = journal_trials(&dir.path().join("s0/journal.jsonl"));
    let s1 = journal_trials(&dir.path().join("s1/journal.jsonl"));
    // 25 trials: 13 for shard 0 (even ids), 12 for shard 1 (odd ids), each its own stream.
    assert_eq!(s0.len(), 13);
    assert_eq!(s1.len(), 12);
    assert!(s0.iter().all(|t| t["trial"].as_u64().unwrap() % 2 == 0));
    assert_ne!(s0[0]["params"], s1[0]["params"]);
    let output = mottrack()
        .args(["tune", "merge"])
        .arg(dir.path().join("s0/journal.jsonl"))
        .arg(dir.path().join("s1/journal.jsonl"))
        .arg("--out")
        .arg(dir.path().join("merged"))
        .args(["--format", "csv", "--top", "0"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(String::from_utf8(output.stdout).unwrap().lines().count(), 2 + 25);
    assert_eq!(read(&dir.path().join("merged/trials.csv")).lines().count(), 1 + 25);
}

#[test]
fn validation_sequences_and_per_sequence_bests() {
    let dir = tempfile::tempdir().unwrap();
    let mixed = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let out = dir.path().join("out");
    let board = tune(
        &mixed,
        &out,
        &[
            "--trials",
            "4",
            "--seq",
            "SYNTH-01",
            "--seq",
            "SYNTH-02",
            "--val-seq",
            "SYNTH-03",
            "--per-sequence",
            "--format",
            "csv",
        ],
    );
    let header = board.lines().next().unwrap();
    assert!(header.contains("HOTA,val HOTA"), "{header}");
    assert_eq!(board.lines().count(), 6, "{board}");
    for s in ["SYNTH-01", "SYNTH-02"] {
        assert!(out.join("per-sequence").join(format!("{s}.toml")).is_file());
    }
    // The validation column of the best trial is its score on SYNTH-03 alone.
    let best_row: Vec<&str> = board.lines().nth(2).unwrap().split(',').collect();
    let columns: Vec<&str> = header.split(',').collect();
    let val = best_row[columns.iter().position(|c| *c == "val HOTA").unwrap()].parse::<f64>().unwrap();
    let combined = run_and_eval(&out.join("best.toml"), &dir.path().join("val"), &["SYNTH-03"]);
    assert_eq!(combined["HOTA"].as_f64().unwrap(), val);
}

/// Runs `mottrack tune` with `--journal journal` (one grid trial) and returns its output.
fn tune_with_journal(dir: &Path, journal: &Path) -> std::process::Output {
    let space = write_space(dir, "grid.toml", GRID_SPACE);
    let mut command = mottrack();
    command.arg("tune").arg("--space").arg(&space).arg("--out").arg(dir.join("out")).arg("--journal").arg(journal);
    command.args(["--quiet", "--sampler", "grid", "--trials", "1", "--seq", "SYNTH-01"]);
    command.timeout(std::time::Duration::from_secs(60)).output().unwrap()
}

#[test]
fn a_file_that_is_not_a_journal_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    // One line without a line end, two lines, a torn header of another kind of file.
    for (name, text) in [("notes.txt", "a one-line note"), ("two.txt", "line one\nline two\n"), ("j.json", "{\"a\":")] {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let output = tune_with_journal(dir.path(), &path);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{name}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with(&format!("error: {}", path.display())), "{stderr}");
        assert!(stderr.contains("not a mottrack tune journal") && stderr.contains("--journal"), "{stderr}");
        assert_eq!(read(&path), text, "{name} was changed");
        assert!(!dir.path().join("out").exists(), "a refused search leaves no lock file or folder");
    }
    // A device (an endless file) is refused at once, a folder says why once.
    let output = tune_with_journal(dir.path(), Path::new("/dev/zero"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("error: /dev/zero: is a device, not a regular file"), "{stderr}");
    let folder = dir.path().join("jd");
    std::fs::create_dir(&folder).unwrap();
    let output = tune_with_journal(dir.path(), &folder);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.matches("folder").count(), 1, "{stderr}");
    // An empty file is a new journal.
    let empty = dir.path().join("empty.jsonl");
    std::fs::write(&empty, "").unwrap();
    let output = tune_with_journal(dir.path(), &empty);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(journal_trials(&empty).len(), 1);
}

/// StrongSORT's appearance is float64: `tune` must read the float64 features too, or its
/// trials silently score a StrongSORT without appearance (which `run` never is).
#[test]
fn a_strongsort_search_scores_what_run_and_eval_give() {
    let dir = tempfile::tempdir().unwrap();
    let space = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/tune/strongsort.toml");
    let out = dir.path().join("strongsort");
    tune(&space, &out, &["--trials", "2", "--seed", "3"]);
    best_reproduces(&out, &dir.path().join("run"));
}

/// More shards than trials: the empty shard succeeds with a journal of only the header, and
/// merging every shard (the empty one too) gives the unsharded search.
#[test]
fn an_empty_shard_succeeds_and_merges() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    let whole = dir.path().join("whole");
    tune(&space, &whole, &["--trials", "3"]);
    let mut journals = Vec::new();
    for shard in 0..4 {
        let journal = dir.path().join(format!("j{shard}.jsonl"));
        let shard_arg = format!("{shard}/4");
        let journal_arg = journal.to_str().unwrap().to_string();
        let out = dir.path().join(format!("shard{shard}"));
        tune(&space, &out, &["--trials", "3", "--shard", &shard_arg, "--journal", &journal_arg]);
        journals.push(journal);
    }
    assert_eq!(journal_trials(&journals[3]).len(), 0, "shard 3 of 4 has none of 3 trials");
    let merged = dir.path().join("merged");
    let output = mottrack().arg("tune").arg("merge").args(&journals).arg("--out").arg(&merged).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(read(&merged.join("best.toml")), read(&whole.join("best.toml")));
}

#[test]
fn a_space_that_switches_camera_motion_on_runs_its_trials_with_the_camera_motion() {
    // Regression: with a base whose motion.cmc is "none", the camera motion was not loaded
    // and every trial with motion.cmc = "file" failed.
    let dir = tempfile::tempdir().unwrap();
    let space =
        write_space(dir.path(), "cmc.toml", "base = \"ocsort\"\nmotion.cmc = { choice = [\"none\", \"file\"] }\n");
    // A camera panning 3 pixels a frame, so that compensating it changes the result.
    let cmc = dir.path().join("cmc");
    std::fs::create_dir_all(&cmc).unwrap();
    for (name, frames) in [("SYNTH-01", 300), ("SYNTH-03", 270)] {
        let text: String = (0..frames)
            .map(|k| format!("{k}\t1.000000\t0.000000\t3.000000\t0.000000\t1.000000\t0.000000\t\n"))
            .collect();
        std::fs::write(cmc.join(format!("GMC-{name}.txt")), text).unwrap();
    }
    let out = dir.path().join("out");
    tune(&space, &out, &["--sampler", "grid", "--trials", "2", "--cmc", cmc.to_str().unwrap()]);
    let trials = journal_trials(&out.join("journal.jsonl"));
    assert_eq!(trials.len(), 2);
    let params: Vec<String> = trials.iter().map(|t| t["params"].to_string()).collect();
    assert!(params[0].contains("none") && params[1].contains("file"), "{params:?}");
    assert!(trials[0]["combined"].is_object(), "{:?}", trials[0]);
    assert_ne!(trials[0]["combined"], trials[1]["combined"], "the panning camera changes the compensated trial");
}

#[test]
fn malformed_shards_are_refused_naming_the_expected_form() {
    let dir = tempfile::tempdir().unwrap();
    let space = write_space(dir.path(), "mixed.toml", MIXED_SPACE);
    // Spaces, signs and leading zeros are refused like any other malformed shard, so that one
    // shard has one spelling.
    for bad in [
        "0 /3", " 0/3", "1/3 ", "1/ 3", "+1/3", "-1/3", "01/3", "1/03", "1/0", "4/3", "3/3", "1", "1/3/4", "/3", "1/",
        "１/3",
    ] {
        let out = dir.path().join("out");
        let output = mottrack()
            .arg("tune")
            .arg("--space")
            .arg(&space)
            .arg("--out")
            .arg(&out)
            .arg(format!("--shard={bad}"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{bad:?}: {stderr}");
        assert!(stderr.contains("--shard") && stderr.contains("expected I/N"), "{bad:?}: {stderr}");
        assert!(!out.exists(), "{bad:?}: nothing written");
    }
    // The plain forms run.
    for good in ["0/1", "2/3"] {
        tune(&space, &dir.path().join(format!("ok-{}", &good[..1])), &["--trials", "3", "--shard", good]);
    }
}

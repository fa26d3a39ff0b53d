//! Messages that used to mislead, each checked: a misspelt `--seq` under `--skip-missing`
//! keeps its did-you-mean, `--results FILE` names its folder, `--data <BENCH>` points at the
//! data root, an error that stops a one-sequence run does not suggest `--skip-missing`, and a
//! huge or hostile argument is echoed briefly and escaped.

mod common;
use common::{DataRoot, mottrack, stderr_of};

fn mot16() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true).sequence("MOT16", "train", "MOT16-04", true);
    data
}

#[test]
fn a_misspelt_sequence_under_skip_missing_keeps_its_hint() {
    let data = mot16();
    let stderr = stderr_of(&data.fails(&["run", "--seq", "MOT16-2", "--skip-missing"]));
    assert_eq!(
        stderr.lines().collect::<Vec<_>>(),
        [
            "note: not run (--skip-missing): sequence MOT16-2 not found in data (did you mean MOT16-02?)",
            "error: nothing to run: every job's input is missing or invalid (the notes above)",
        ],
        "{stderr}"
    );
}

#[test]
fn results_given_as_a_file_says_so_in_every_report_command() {
    let data = mot16();
    data.succeeds(&["run", "--benchmark", "MOT16", "--variant", "sort", "--no-eval"]);
    for command in ["eval", "compare", "explain"] {
        let mut args = vec![command, "--results", "results/sort/MOT16-02.txt"];
        if command == "compare" {
            args.extend(["--baseline", "sort"]);
        }
        let stderr = stderr_of(&data.fails(&args));
        assert!(
            stderr.contains(
                "--results results/sort/MOT16-02.txt is a file: pass the folder that holds it (--results results/sort)"
            ),
            "{command}: {stderr}"
        );
        assert!(!stderr.contains("does not exist"), "{command}: {stderr}");
    }
}

#[test]
fn a_benchmark_folder_given_as_the_data_root_points_at_its_parent() {
    let data = mot16();
    let stderr = stderr_of(&data.fails(&["run", "--data", "data/MOT16", "--seq", "MOT16-02"]));
    assert!(stderr.contains("(data/MOT16 is a benchmark folder, not a data root: pass --data data)"), "{stderr}");
    assert!(!stderr.contains("unpack"), "{stderr}");
    let stderr = stderr_of(&data.fails(&["eval", "--data", "data/MOT16", "--benchmark", "MOT16"]));
    assert!(stderr.contains("data/MOT16 is a benchmark folder itself: pass its parent, --data data"), "{stderr}");
}

#[test]
fn skip_missing_is_suggested_only_when_other_jobs_could_run() {
    let data = mot16();
    std::fs::remove_file(data.path("data/MOT16/train/MOT16-02/det/det.txt")).unwrap();
    let one = stderr_of(&data.fails(&["run", "--seq", "MOT16-02", "--variant", "sort"]));
    assert!(one.contains("MOT16-02/det/det.txt: detection file not found") && !one.contains("--skip-missing"), "{one}");
    let two = stderr_of(&data.fails(&["run", "--seq", "MOT16-02,MOT16-04", "--variant", "sort"]));
    assert!(two.contains("(nothing was run; --skip-missing runs the rest)"), "{two}");
}

#[test]
fn a_huge_or_hostile_argument_is_not_echoed_whole() {
    let huge = format!("{}\u{1}", "x".repeat(100_000));
    for args in [
        vec!["run", "--seq", huge.as_str()],
        vec!["run", "--threads", huge.as_str()],
        vec!["eval", "--seq", "a\u{1b}[31mb"],
    ] {
        let output = mottrack().args(&args).assert().failure().code(2).get_output().clone();
        let stderr = stderr_of(&output);
        assert!(stderr.len() < 600, "{} bytes: {}", stderr.len(), &stderr[..600.min(stderr.len())]);
        assert!(!stderr.contains('\u{1b}') && !stderr.contains('\u{1}'), "{stderr:?}");
        assert!(stderr.contains("error: invalid value '"), "{stderr}");
    }
    let stderr = stderr_of(&mottrack().args(["run", "--seq", &huge]).assert().failure().code(2).get_output().clone());
    assert!(stderr.contains("x...' for '--seq <NAME>': a sequence is a plain folder name"), "{stderr}");
    let unknown = format!("--bogus{}", "x".repeat(100_000));
    for command in ["run", "compare", "tune"] {
        let stderr = stderr_of(&mottrack().args([command, &unknown]).assert().failure().code(2).get_output().clone());
        assert!(stderr.len() < 600 && stderr.contains("unexpected argument '--bogusxxx"), "{command}: {stderr}");
    }
    for args in [["run", "--feature-dim"], ["tune", "--shard"]] {
        let stderr = stderr_of(&mottrack().args(args).arg(&huge).assert().failure().code(2).get_output().clone());
        assert!(stderr.len() < 600 && stderr.contains("x...' for '"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_sequence_may_not_be_named_combined() {
    let data = mot16();
    let stderr =
        stderr_of(&data.mottrack(&["run", "--seq", "COMBINED"]).assert().failure().code(2).get_output().clone());
    assert!(stderr.contains("COMBINED names the rows that combine all sequences"), "{stderr}");
    std::fs::rename(data.path("data/MOT16/train/MOT16-04"), data.path("data/MOT16/train/Combined")).unwrap();
    data.succeeds(&[
        "run",
        "--mot-dir",
        "data/MOT16/train",
        "--seq",
        "MOT16-02",
        "--variant",
        "sort",
        "--no-eval",
        "--out",
        "res",
    ]);
    let stderr = stderr_of(&data.fails(&["eval", "--mot-dir", "data/MOT16/train", "--results", "res"]));
    assert!(
        stderr.contains("Combined\": COMBINED names the rows that combine all sequences; rename the folder"),
        "{stderr}"
    );
}

#[test]
fn our_own_messages_shorten_a_huge_value_or_path_as_clap_does() {
    let data = mot16();
    let huge = format!("{}\u{1}", "x".repeat(100_000));
    let setting = |key: &str| format!("{key}{huge}");
    let cases: Vec<Vec<String>> = vec![
        vec!["run".into(), "--benchmark".into(), huge.clone()],
        vec!["eval".into(), "--benchmark".into(), huge.clone()],
        vec!["run".into(), "--set".into(), huge.clone()],
        vec!["run".into(), "--set".into(), format!("{huge}=1")],
        vec!["run".into(), "--set".into(), setting("stages.x=")],
        vec!["run".into(), "--set".into(), format!("stages.{huge}.x=1")],
        vec!["run".into(), "--set".into(), setting("lifecycle.max_age=")],
        vec!["run".into(), "--set".into(), setting("motion.kind=")],
        vec!["run".into(), "--config".into(), huge.clone()],
        vec!["run".into(), "--config".into(), format!("{huge}/c.toml")],
        vec!["run".into(), "--data".into(), huge.clone()],
        vec!["run".into(), "--mot-dir".into(), huge.clone()],
        vec![
            "run".into(),
            "--seq".into(),
            "MOT16-02".into(),
            "--variant".into(),
            "baseline".into(),
            "--detections".into(),
            huge.clone(),
        ],
        vec!["eval".into(), "--benchmark".into(), "MOT16".into(), "--results".into(), huge.clone()],
        vec![
            "import".into(),
            "--format".into(),
            "mot".into(),
            "--det".into(),
            huge.clone(),
            "--output".into(),
            "x.npy".into(),
        ],
    ];
    for args in cases {
        let output =
            data.mottrack(&args.iter().map(String::as_str).collect::<Vec<_>>()).assert().failure().get_output().clone();
        let stderr = stderr_of(&output);
        let shown: Vec<String> = args.iter().map(|a| a.chars().take(40).collect()).collect();
        assert!(stderr.len() < 2000, "{shown:?}: {} bytes: {}", stderr.len(), &stderr[..2000.min(stderr.len())]);
        assert!(!stderr.contains('\u{1}'), "{shown:?}: {stderr:?}");
        assert!(stderr.contains("xxxxxxxxxx...") || stderr.contains("xxxxxxxxxx\"..."), "{shown:?}: {stderr}");
    }
}

#[test]
fn a_bad_seqinfo_is_named_once_in_each_message() {
    let data = mot16();
    let ini = data.path("data/MOT16/train/MOT16-02/seqinfo.ini");
    let text = std::fs::read_to_string(&ini).unwrap().replace("seqLength=30", "seqLength=abc");
    std::fs::write(&ini, text).unwrap();
    let problem = "data/MOT16/train/MOT16-02/seqinfo.ini:5: seqLength must be a non-negative integer, found \"abc\"";
    let stderr = stderr_of(&data.fails(&["eval", "--benchmark", "MOT16"]));
    assert_eq!(stderr, format!("error: sequence MOT16-02: {problem}\n"));
    let stderr = stderr_of(&data.fails(&["run", "--benchmark", "MOT16", "--variant", "sort"]));
    assert_eq!(stderr, format!("error: {problem}\n"));
    // The bundled benchmark is there: its bad seqinfo.ini is the error, not "not there".
    let bundled = data.path("data/synth/train/SYNTH-01");
    std::fs::create_dir_all(&bundled).unwrap();
    std::fs::write(bundled.join("seqinfo.ini"), "[Sequence]\nname=SYNTH-01\nseqLength=x\n").unwrap();
    let stderr = stderr_of(&data.fails(&["run", "--variant", "sort"]));
    assert_eq!(
        stderr,
        "error: data/synth/train/SYNTH-01/seqinfo.ini:3: seqLength must be a non-negative integer, found \"x\"\n"
    );
}

#[test]
fn run_refuses_a_listed_sequence_folder_named_with_a_control_character() {
    let data = mot16();
    std::fs::rename(data.path("data/MOT16/train/MOT16-04"), data.path("data/MOT16/train/MOT16\u{1b}[31m-04")).unwrap();
    let expected = "error: sequence folder \"data/MOT16/train/MOT16\\u{1b}[31m-04\": its name holds a control \
                    character (NUL, newline, escape, ...); rename the folder\n";
    for args in [
        vec!["run", "--benchmark", "MOT16", "--variant", "sort"],
        vec!["run", "--mot-dir", "data/MOT16/train", "--variant", "sort"],
        vec!["eval", "--benchmark", "MOT16"],
    ] {
        let stderr = stderr_of(&data.fails(&args));
        assert_eq!(stderr, expected, "{args:?}");
    }
    // Named, the other sequence still runs.
    data.succeeds(&["run", "--seq", "MOT16-02", "--variant", "sort", "--no-eval"]);
}

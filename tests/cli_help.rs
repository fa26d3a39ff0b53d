//! CLI manners: `-h` is a summary of one line per option within 80 columns, `--help` has the
//! details and the examples (comments on lines of their own), for the top level and every
//! subcommand; a reader that closes the pipe early ends a command quietly.

mod common;
use common::{mottrack, stderr_of, stdout_of};
use std::path::Path;
use std::process::Stdio;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The terminal width the help is measured at.
const COLUMNS: usize = 80;

/// `mottrack COMMAND... FLAG` (`-h` or `--help`) at 80 columns: its standard output, after
/// checking that it exits 0 and prints nothing on standard error.
fn help(command: &[String], flag: &str) -> String {
    let output = mottrack()
        .args(command)
        .arg(flag)
        .env("COLUMNS", COLUMNS.to_string())
        // `[env: MOTTRACK_DATA=...]` shows the variable's value.
        .env_remove("MOTTRACK_DATA")
        .output()
        .unwrap();
    let shown = command_line(command, flag);
    assert!(output.status.success(), "{shown}: {:?}\n{}", output.status, stderr_of(&output));
    assert_eq!(stderr_of(&output), "", "{shown}");
    stdout_of(&output)
}

/// `mottrack COMMAND... FLAG`, for messages.
fn command_line(command: &[String], flag: &str) -> String {
    std::iter::once("mottrack").chain(command.iter().map(String::as_str)).chain([flag]).collect::<Vec<_>>().join(" ")
}

/// The names listed in the `Commands:` section of a `-h` (without `help`).
fn subcommands(short_help: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut inside = false;
    for line in short_help.lines() {
        if line == "Commands:" {
            inside = true;
        } else if line.trim().is_empty() {
            inside = false;
        } else if inside && !line.starts_with("   ") {
            // (A wrapped help line is indented further: not a name.)
            let name = line.split_whitespace().next().unwrap_or_default();
            if name != "help" {
                names.push(name.to_string());
            }
        }
    }
    names
}

/// The top level and every subcommand, found through the `Commands:` sections.
fn every_command() -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let mut pending = vec![Vec::new()];
    while let Some(command) = pending.pop() {
        for name in subcommands(&help(&command, "-h")) {
            let mut sub = command.clone();
            sub.push(name);
            pending.push(sub);
        }
        found.push(command);
    }
    found.sort();
    let names: Vec<String> = found.iter().map(|c| c.join(" ")).collect();
    let expected = [
        "",
        "run",
        "postprocess",
        "eval",
        "submit",
        "explain",
        "compare",
        "plot",
        "report",
        "synth",
        "config",
        "config list",
        "config show",
        "tune",
        "tune merge",
    ];
    for expected in expected {
        assert!(names.iter().any(|n| n == expected), "`mottrack {expected}` not found: {names:?}");
    }
    found
}

/// The problems of a `-h` text: lines wider than 80 columns, and option, argument or
/// subcommand entries whose help goes on to a second line.
fn short_help_problems(text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let mut section = "";
    for line in text.lines() {
        let width = line.chars().count();
        if width > COLUMNS {
            problems.push(format!("{width} columns: {line:?}"));
        }
        if line.trim().is_empty() {
            section = "";
        } else if !line.starts_with(' ') && line.ends_with(':') {
            section = line;
        } else {
            let entry = match section {
                // `  -q, --quiet  ...` or `      --data <DIR>  ...`
                "Options:" => line.starts_with("  -") || line.starts_with("      --"),
                // `  <NAME>  ...` or `  [TRACKER]...  ...`
                "Arguments:" => line.starts_with("  <") || line.starts_with("  ["),
                // `  run  ...`
                "Commands:" => line.starts_with("  ") && !line.starts_with("   "),
                _ => true,
            };
            if !entry {
                problems.push(format!("a continuation line in {section} {line:?}"));
            }
        }
    }
    problems
}

/// The lines of the `Examples:` block of a `--help` text (up to the first line that is
/// neither indented nor blank).
fn example_lines(text: &str) -> Vec<&str> {
    let mut lines = text.lines().skip_while(|l| *l != "Examples:").skip(1);
    let mut block = Vec::new();
    for line in lines.by_ref() {
        if !line.is_empty() && !line.starts_with(' ') {
            break;
        }
        block.push(line);
    }
    block
}

#[test]
fn short_help_is_one_line_per_option_within_80_columns() {
    let mut problems = Vec::new();
    for command in every_command() {
        let text = help(&command, "-h");
        let shown = command_line(&command, "-h");
        problems.extend(short_help_problems(&text).into_iter().map(|p| format!("{shown}: {p}")));
        let pointer = format!("mottrack {}--help", command.iter().map(|c| format!("{c} ")).collect::<String>());
        if !text.contains(&pointer) {
            problems.push(format!("{shown}: does not point to `{pointer}`"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn long_help_has_the_details_and_examples_with_comments_on_their_own_lines() {
    let mut problems = Vec::new();
    for command in every_command() {
        let short = help(&command, "-h");
        let long = help(&command, "--help");
        let shown = command_line(&command, "--help");
        if long.lines().count() <= short.lines().count() {
            problems.push(format!("{shown}: not longer than -h"));
        }
        if !long.contains("Examples") {
            problems.push(format!("{shown}: no Examples"));
        }
        for line in long.lines().filter(|l| l.chars().count() > COLUMNS) {
            problems.push(format!("{shown}: a line of {} columns: {line:?}", line.chars().count()));
        }
        let examples = example_lines(&long);
        if !examples.iter().any(|l| l.starts_with("  mottrack")) {
            problems.push(format!("{shown}: no example command"));
        }
        for line in examples {
            if line.starts_with("  mottrack") && line.contains(" # ") {
                problems.push(format!("{shown}: a comment on a command line: {line:?}"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// (name, about) of each entry of the `Commands:` section of a `-h` (without `help`).
fn listed_abouts(short_help: &str) -> Vec<(String, String)> {
    let section = short_help.lines().skip_while(|l| *l != "Commands:").skip(1).take_while(|l| !l.trim().is_empty());
    section
        .filter_map(|line| {
            let line = line.trim_start();
            let (name, about) = line.split_once(' ')?;
            (name != "help").then(|| (name.to_string(), about.trim().to_string()))
        })
        .collect()
}

/// Each subcommand's own help opens with the about its parent lists (the arguments of a
/// subcommand are built when it is used, and a doc comment on them must not replace it).
#[test]
fn every_subcommand_help_opens_with_the_about_its_parent_lists() {
    let (mut problems, mut checked) = (Vec::new(), 0);
    for command in every_command() {
        let short = help(&command, "-h");
        let listed = listed_abouts(&short);
        let names: Vec<String> = listed.iter().map(|(name, _)| name.clone()).collect();
        assert_eq!(names, subcommands(&short), "{}: the listed abouts", command_line(&command, "-h"));
        for (name, about) in listed {
            checked += 1;
            let mut sub = command.clone();
            sub.push(name);
            for flag in ["-h", "--help"] {
                let first = help(&sub, flag).lines().next().unwrap_or_default().to_string();
                if first != about {
                    problems.push(format!("{}: opens with {first:?}, listed as {about:?}", command_line(&sub, flag)));
                }
            }
        }
    }
    assert!(checked >= 10, "only {checked} subcommands found");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_checks_catch_the_old_layout() {
    // A wrapped option help and a comment beside a command, as `-h` printed them before.
    let short = "Options:\n      --data <DIR>  Data root: the MOTChallenge downloads unpacked as\n                    <DIR>/MOT16/{train,test}/<SEQ>/\n  -q, --quiet       No progress bar\n";
    assert_eq!(short_help_problems(short).len(), 1, "{short}");
    let long = "Examples:\n  mottrack run                # every built-in tracker\n  mottrack run --seq MOT16-02\n\nNotes.\n  mottrack not an example\n";
    let examples = example_lines(long);
    assert_eq!(examples.len(), 3, "{examples:?}");
    assert_eq!(examples.iter().filter(|l| l.contains(" # ")).count(), 1);
}

/// Copies the folder `from` to `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

#[test]
fn a_closed_pipe_ends_explain_quietly() {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&Path::new(ROOT).join("data"), &dir.path().join("data"));
    mottrack().current_dir(dir.path()).args(["run", "--quiet", "--no-eval"]).assert().success();
    let args = ["explain", "--results", "results"];
    // The listing is larger than any pipe buffer (64 KiB by default on Linux, at most
    // /proc/sys/fs/pipe-max-size, 1 MiB by default): writing it into a pipe nobody reads
    // fails with EPIPE at the latest once the buffer is full.
    let output = mottrack().current_dir(dir.path()).args(args).output().unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(output.stdout.len() > 2 << 20, "only {} bytes", output.stdout.len());
    for round in 0..3 {
        let mut command = std::process::Command::new(assert_cmd::cargo::cargo_bin("mottrack"));
        let output = with_closed_stdout(command.current_dir(dir.path()).args(args));
        assert_eq!(output.status.code(), Some(0), "round {round}: {}", stderr_of(&output));
        assert_eq!(stderr_of(&output), "", "round {round}");
    }
}

/// `run --report` evaluates once for the table and the page: its table is `run`'s.
#[test]
fn run_report_prints_the_table_run_prints() {
    let dir = tempfile::tempdir().unwrap();
    let plain = common::bundled_run(&dir.path().join("plain"), &["--quiet"]).output().unwrap();
    assert!(plain.status.success(), "{}", stderr_of(&plain));
    let report = dir.path().join("report");
    let report_arg = format!("--report={}", report.display());
    let with_report = common::bundled_run(&dir.path().join("with-report"), &["--quiet", &report_arg]).output().unwrap();
    assert!(with_report.status.success(), "{}", stderr_of(&with_report));
    assert_eq!(stdout_of(&with_report), stdout_of(&plain));
    assert!(std::fs::read_to_string(report.join("index.html")).unwrap().contains("dice-memory"));
}

/// A closed stdout stops the table, not the run: the report is still written, status 0.
#[test]
fn a_closed_pipe_does_not_stop_run_report() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    let mut command = std::process::Command::new(assert_cmd::cargo::cargo_bin("mottrack"));
    command.args(["run", "--quiet", "--mot-dir"]).arg(common::root().join("data/synth/train"));
    command.arg("--detections").arg(common::root().join("data/synth/detections"));
    command.arg("--out").arg(dir.path().join("results")).arg("--report").arg(&report);
    let output = with_closed_stdout(&mut command);
    assert_eq!(output.status.code(), Some(0), "{}", stderr_of(&output));
    assert_eq!(stderr_of(&output), "");
    assert!(report.join("index.html").is_file(), "the report is written although stdout is closed");
}

/// Runs `command` with a stdout pipe whose reader goes away before reading anything
/// (`mottrack ... | head -0`).
fn with_closed_stdout(command: &mut std::process::Command) -> std::process::Output {
    let mut child = command.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

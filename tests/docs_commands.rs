//! Every command shown in the documentation runs.
//!
//! The rule, mechanical on purpose:
//!
//! - The files are `README.md` and every `docs/*.md`.
//! - Only fenced code blocks whose info string is exactly `sh` are read. Commands that need data
//!   the repository does not bundle (MOT16/MOT17 sequences, `--data` pointing elsewhere, a
//!   cluster) go in blocks marked `sh-real-data` instead, and output examples in `text` blocks:
//!   those are not run.
//! - In a `sh` block, a line starting with `mottrack ` runs the built binary with the rest of the
//!   line as arguments, and `cargo run --release -- ARGS` runs the binary with `ARGS`. Other lines
//!   (`cargo test --release`, comments, blank lines) are not run. A line ending in `\` continues
//!   on the next one.
//! - Shell features are kept minimal: words split at white space, `'...'` and `"..."` quote,
//!   an unquoted word starting with `#` begins a comment, and `> FILE` sends standard output to a
//!   file. Anything else (pipes, `;`, `&&`, `<`, `$`, backquotes) is refused by this test, so a
//!   command that needs it cannot sit in a `sh` block.
//! - All `sh` blocks of one file run in order, in one fresh temporary folder holding a copy of
//!   the repository's `data/` and `configs/`, which is the current folder: relative paths such as
//!   `data/synth`, `configs/tune/...` and `results/` resolve there, and nothing is written into
//!   the repository. A later command may read what an earlier one wrote. Each must exit with 0.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One command found in a `sh` block: where it is, and its arguments after `mottrack`.
#[derive(Debug, PartialEq)]
struct DocCommand {
    line: usize,
    text: String,
    args: Vec<String>,
    stdout_to: Option<String>,
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `README.md`, then `docs/*.md` in name order.
fn doc_files() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("a docs/ folder")
        .map(|entry| entry.expect("a readable docs/ entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

/// The logical lines (continuations joined) of every `sh` block, with their first line number.
fn sh_lines(text: &str) -> Vec<(usize, String)> {
    let mut lines = Vec::new();
    let mut in_block = false;
    let mut in_sh = false;
    let mut pending: Option<(usize, String)> = None;
    for (index, raw) in text.lines().enumerate() {
        let number = index + 1;
        let trimmed = raw.trim();
        if let Some(info) = trimmed.strip_prefix("```") {
            if in_block {
                assert!(pending.is_none(), "line {number}: a `\\` continuation runs into the end of the block");
                in_block = false;
                in_sh = false;
            } else {
                in_block = true;
                in_sh = info.trim() == "sh";
            }
            continue;
        }
        if !in_sh {
            continue;
        }
        let (start, mut joined) = pending.take().unwrap_or((number, String::new()));
        if let Some(head) = trimmed.strip_suffix('\\') {
            joined.push_str(head);
            joined.push(' ');
            pending = Some((start, joined));
        } else {
            joined.push_str(trimmed);
            lines.push((start, joined));
        }
    }
    assert!(!in_block, "a fenced block is not closed");
    lines
}

/// Splits a command line into words: white space separates, quotes group, `#` starts a comment.
fn words(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' => {
                if in_word {
                    words.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            '#' if !in_word => break,
            '\'' | '"' => {
                in_word = true;
                loop {
                    match chars.next() {
                        Some(q) if q == c => break,
                        Some(other) => word.push(other),
                        None => return Err(format!("unclosed {c} quote")),
                    }
                }
            }
            '|' | ';' | '&' | '<' | '$' | '`' | '(' | ')' | '*' | '?' => {
                return Err(format!("the shell feature {c:?} is not supported in a sh block"));
            }
            other => {
                in_word = true;
                word.push(other);
            }
        }
    }
    if in_word {
        words.push(word);
    }
    Ok(words)
}

/// The command of one logical line, or `None` for a line that is not run.
fn parse_command(line: usize, text: &str) -> Option<DocCommand> {
    let rest = text.strip_prefix("mottrack ").or_else(|| text.strip_prefix("cargo run --release -- "))?;
    let mut args = words(rest).unwrap_or_else(|e| panic!("line {line}: {e}: {text}"));
    let mut stdout_to = None;
    if let Some(at) = args.iter().position(|word| word == ">") {
        assert_eq!(at + 2, args.len(), "line {line}: `> FILE` must end the command: {text}");
        stdout_to = Some(args[at + 1].clone());
        args.truncate(at);
    }
    assert!(!args.iter().any(|word| word.starts_with('>')), "line {line}: write `> FILE` with a space: {text}");
    Some(DocCommand { line, text: text.to_string(), args, stdout_to })
}

/// Every command of a documentation file, in order.
fn commands_of(text: &str) -> Vec<DocCommand> {
    sh_lines(text).into_iter().filter_map(|(line, text)| parse_command(line, &text)).collect()
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap_or_else(|e| panic!("cannot create {}: {e}", to.display()));
    for entry in std::fs::read_dir(from).unwrap_or_else(|e| panic!("cannot read {}: {e}", from.display())) {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target)
                .unwrap_or_else(|e| panic!("cannot copy {}: {e}", entry.path().display()));
        }
    }
}

/// The last `limit` characters of `text`, for a failure message.
fn tail(text: &[u8], limit: usize) -> String {
    let text = String::from_utf8_lossy(text);
    let start = text.char_indices().rev().nth(limit).map_or(0, |(at, _)| at);
    text[start..].to_string()
}

/// Runs the commands of one file in a fresh copy of `data/` and `configs/`; returns how many ran.
fn run_file(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let commands = commands_of(&text);
    if commands.is_empty() {
        return 0;
    }
    let work = tempfile::tempdir().expect("a temporary folder");
    copy_tree(&root().join("data"), &work.path().join("data"));
    copy_tree(&root().join("configs"), &work.path().join("configs"));
    let name = path.strip_prefix(root()).unwrap_or(path).display().to_string();
    for command in &commands {
        let stdout = match &command.stdout_to {
            Some(file) => Stdio::from(
                std::fs::File::create(work.path().join(file)).unwrap_or_else(|e| panic!("cannot create {file}: {e}")),
            ),
            None => Stdio::piped(),
        };
        let output = Command::new(env!("CARGO_BIN_EXE_mottrack"))
            .args(&command.args)
            .current_dir(work.path())
            .env_remove("MOTTRACK_DATA")
            .stdin(Stdio::null())
            .stdout(stdout)
            .stderr(Stdio::piped())
            .output()
            .unwrap_or_else(|e| panic!("{name}:{}: cannot start mottrack: {e}", command.line));
        assert!(
            output.status.success(),
            "{name}:{}: `{}` exited with {}\nstdout (end):\n{}\nstderr (end):\n{}",
            command.line,
            command.text,
            output.status,
            tail(&output.stdout, 2000),
            tail(&output.stderr, 2000),
        );
    }
    commands.len()
}

#[test]
fn every_sh_command_of_the_readme_and_the_docs_runs_on_the_bundled_data() {
    let mut total = 0;
    for path in doc_files() {
        let count = run_file(&path);
        eprintln!("{}: {count} commands ran", path.display());
        if path.ends_with("README.md") {
            assert!(count >= 10, "README.md should show the set-up command and one per command; found {count}");
        }
        total += count;
    }
    assert!(total >= 30, "only {total} commands found: is the sh-block rule still followed?");
}

#[test]
fn the_command_reader_follows_the_rule_at_the_top_of_this_file() {
    let text = "intro\n```sh\ncargo run --release -- run   # a comment\ncargo test --release\n\
                mottrack eval --results 'my results' \\\n    --format json > out.json\n```\n\
                ```sh-real-data\nmottrack run --seq MOT16-02\n```\n```text\n$ mottrack run\n```\n\
                ```sh\n# a comment line\nmottrack synth --out synth-demo\n```\n";
    let commands = commands_of(text);
    let args: Vec<Vec<&str>> = commands.iter().map(|c| c.args.iter().map(String::as_str).collect()).collect();
    assert_eq!(
        args,
        [
            vec!["run"],
            vec!["eval", "--results", "my results", "--format", "json"],
            vec!["synth", "--out", "synth-demo"]
        ]
    );
    assert_eq!(commands[1].line, 5);
    assert_eq!(commands[1].stdout_to.as_deref(), Some("out.json"));
    assert!(words("mottrack eval | head").is_err());
    assert!(words("a && b").is_err());
    assert_eq!(words("--set 'a=b c'  # note").unwrap(), ["--set", "a=b c"]);
}

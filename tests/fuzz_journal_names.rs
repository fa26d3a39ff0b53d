//! The tune journal reader and the name writers under the fuzz harness ([`fuzz_harness`]):
//! mutated journals (one a search writes, torn, with a split header, and one of the first
//! format) go through `tune`'s journal reader with the header's space parsed as `tune merge`
//! does, and must neither panic nor hang nor give a bad message. The name writers
//! ([`mottrack_core::names`] and the tables built on it) get mutated hostile names
//! ([`common::hostile_names`]): each output must stay on one line, forge no Markdown cell or
//! HTML, read back from CSV as the name (formulas with OWASP's `'`), and give an anchor no
//! other name has.

use std::path::Path;

mod common;
mod fuzz_harness;

use fuzz_harness::{MAX_PEAK_RSS, Rng, cases, fuzz, mutate, peak_rss};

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
    // The journal reader's memory stays bounded however hostile the journal.
    let peak = peak_rss();
    println!("fuzz_journal_names: peak RSS {} MiB", peak.map_or("unknown".to_string(), |p| (p >> 20).to_string()));
    if let Some(peak) = peak {
        assert!(peak <= MAX_PEAK_RSS, "peak RSS {} MiB", peak >> 20);
    }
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
    println!("fuzz_journal_names: {cases} names through every name writer, {} failures", failures.len());
    assert!(failures.is_empty(), "{}", failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n"));
}

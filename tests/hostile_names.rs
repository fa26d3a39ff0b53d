//! Names are untrusted input: every writer (eval's table, Markdown, CSV, JSON and TrackEval
//! files; compare's four formats; explain's three; the HTML report) is run on trackers and
//! sequences named by [`common::hostile_names`], and what it writes is parsed back. Control
//! characters are refused where names enter: tracker folders, sequence folders, seqinfo.ini.

mod common;
use std::path::Path;

/// A tiny sequence: `frames` frames of two people walking apart.
fn write_sequence(dir: &Path, name: &str, frames: u32) {
    std::fs::create_dir_all(dir.join("gt")).unwrap();
    std::fs::write(
        dir.join("seqinfo.ini"),
        format!("[Sequence]\nname={name}\nimDir=img1\nframeRate=30\nseqLength={frames}\nimWidth=640\nimHeight=480\nimExt=.jpg\n"),
    )
    .unwrap();
    let mut gt = String::new();
    for f in 1..=frames {
        for p in 1..=2 {
            gt.push_str(&format!("{f},{p},{},{},40,90,1,1,1.0\n", 50 + 200 * p + 3 * f, 100));
        }
    }
    std::fs::write(dir.join("gt/gt.txt"), gt).unwrap();
}

/// A result file: the gt boxes, with an identity switch of person 2 halfway for odd `k`.
fn write_result(path: &Path, frames: u32, k: usize) {
    let mut out = String::new();
    for f in 1..=frames {
        for p in 1..=2u32 {
            let id = if p == 2 && k % 2 == 1 && f > frames / 2 { 7 } else { p };
            out.push_str(&format!("{f},{id},{},{},40,90,1,-1,-1,-1\n", 50 + 200 * p + 3 * f, 100));
        }
    }
    std::fs::write(path, out).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// (gt split folder, results folder) with every hostile name as a sequence and a tracker.
fn hostile_benchmark(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf, Vec<String>) {
    let names = common::hostile_names();
    let mot = dir.join("mot");
    let results = dir.join("results");
    for name in &names {
        write_sequence(&mot.join(name), name, 12);
    }
    for (k, tracker) in names.iter().enumerate() {
        std::fs::create_dir_all(results.join(tracker)).unwrap();
        for sequence in &names {
            write_result(&results.join(tracker).join(format!("{sequence}.txt")), 12, k);
        }
    }
    (mot, results, names)
}

/// RFC 4180 records of `text` (quoted fields, doubled quotes, CRLF or LF line ends).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let (mut record, mut field, mut quoted, mut at_start) = (Vec::new(), String::new(), false, true);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' if quoted => quoted = false,
            '"' if at_start => quoted = true,
            ',' if !quoted => {
                record.push(std::mem::take(&mut field));
                at_start = true;
                continue;
            }
            '\r' if !quoted => continue,
            '\n' if !quoted => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
                at_start = true;
                continue;
            }
            c => field.push(c),
        }
        at_start = false;
    }
    records
}

/// A name as a CSV cell reads back: formulas carry OWASP's leading `'`.
fn csv_form(name: &str) -> String {
    if name.starts_with(['=', '+', '-', '@']) { format!("'{name}") } else { name.to_string() }
}

/// The unescaped `<` of a Markdown line (raw HTML).
fn raw_angles(line: &str) -> usize {
    unescaped(line, '<')
}

/// The unescaped `|` of a Markdown table line.
fn pipes(line: &str) -> usize {
    unescaped(line, '|')
}

/// The occurrences of `wanted` in `line` not escaped by a backslash.
fn unescaped(line: &str, wanted: char) -> usize {
    let mut count = 0;
    let mut escaped = false;
    for c in line.chars() {
        match c {
            '\\' if !escaped => {
                escaped = true;
                continue;
            }
            c if c == wanted && !escaped => count += 1,
            _ => {}
        }
        escaped = false;
    }
    count
}

fn check_markdown(text: &str, what: &str) {
    let mut header_pipes = None;
    for line in text.lines() {
        if !line.starts_with('|') {
            header_pipes = None;
            assert_eq!(raw_angles(line), 0, "{what}: raw HTML outside a table: {line}");
            continue;
        }
        let n = pipes(line);
        let expected = *header_pipes.get_or_insert(n);
        assert_eq!(n, expected, "{what}: a name forged a cell: {line}");
        assert_eq!(raw_angles(line), 0, "{what}: raw HTML in a cell: {line}");
    }
}

fn check_csv(text: &str, names: &[String], name_columns: &[usize], what: &str) {
    let records = parse_csv(text.trim_start_matches(|c| c != '\n' && text.starts_with('#')));
    let records: Vec<&Vec<String>> = records.iter().filter(|r| !r[0].starts_with('#')).collect();
    let width = records[0].len();
    let allowed: Vec<String> = names.iter().map(|n| csv_form(n)).chain(["COMBINED".to_string()]).collect();
    for record in &records[1..] {
        assert_eq!(record.len(), width, "{what}: a name forged a field: {record:?}");
        for &i in name_columns {
            assert!(allowed.contains(&record[i]), "{what}: name cell {:?} is none of the names", record[i]);
            assert!(!record[i].starts_with(['=', '+', '-', '@']), "{what}: a formula: {:?}", record[i]);
        }
    }
    for name in names {
        assert!(records.iter().any(|r| name_columns.iter().any(|&i| r[i] == csv_form(name))), "{what}: {name} missing");
    }
}

fn check_json_names(value: &serde_json::Value, names: &[String], what: &str) {
    let trackers: Vec<String> =
        value["trackers"].as_array().unwrap().iter().map(|t| t["name"].as_str().unwrap().to_string()).collect();
    let mut sorted = names.to_vec();
    sorted.sort();
    let mut got = trackers.clone();
    got.sort();
    assert_eq!(got, sorted, "{what}: tracker names round-trip exactly");
    let sequences: Vec<String> = value["trackers"][0]["sequences"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect();
    let mut got = sequences;
    got.sort();
    assert_eq!(got, sorted, "{what}: sequence names round-trip exactly");
}

fn output(args: &[&str], mot: &Path, results: &Path) -> String {
    let out = common::results_command(args, mot, results).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_writer_prints_hostile_names_safely() {
    let dir = tempfile::tempdir().unwrap();
    let (mot, results, names) = hostile_benchmark(dir.path());
    let first = names.iter().min().unwrap().clone();

    // eval: table, markdown, csv, json, TrackEval's files.
    let table = output(&["eval", "--format", "table"], &mot, &results);
    assert!(!table.chars().any(|c| c.is_control() && c != '\n'), "a control character in the table");
    check_markdown(&output(&["eval", "--format", "markdown"], &mot, &results), "eval markdown");
    check_csv(&output(&["eval", "--format", "csv"], &mot, &results), &names, &[1, 2], "eval csv");
    let json: serde_json::Value = serde_json::from_str(&output(&["eval", "--format", "json"], &mot, &results)).unwrap();
    check_json_names(&json, &names, "eval json");
    let trackeval = dir.path().join("te");
    output(&["eval", "--trackeval-dir", trackeval.to_str().unwrap(), "--quiet"], &mot, &results);
    let mut detailed = 0;
    for entry in walk(&trackeval) {
        if entry.file_name().is_some_and(|n| n == "pedestrian_detailed.csv") {
            check_csv(&std::fs::read_to_string(&entry).unwrap(), &names, &[0], "pedestrian_detailed.csv");
            detailed += 1;
        }
    }
    assert_eq!(detailed, names.len(), "one pedestrian_detailed.csv per tracker");

    // compare: the four formats.
    let compare = |format: &str| output(&["compare", "--baseline", &first, "--format", format], &mot, &results);
    let text = compare("table");
    assert!(!text.chars().any(|c| c.is_control() && c != '\n'), "a control character in compare's table");
    check_markdown(&compare("markdown"), "compare markdown");
    check_csv(&compare("csv"), &names, &[0, 1], "compare csv");
    check_json_names(&serde_json::from_str(&compare("json")).unwrap(), &names, "compare json");

    // explain: csv, json, table.
    let explain = |format: &str| output(&["explain", "--kind", "idsw", "--format", format], &mot, &results);
    check_csv(&explain("csv"), &names, &[0, 1], "explain csv");
    check_json_names(&serde_json::from_str(&explain("json")).unwrap(), &names, "explain json");
    assert!(!explain("table").chars().any(|c| c.is_control() && c != '\n'));

    // The HTML report: no markup from a name, unique ids, every link has its target.
    let report = dir.path().join("report");
    common::results_command(&["report", "--baseline", &first], &mot, &results)
        .arg("--out")
        .arg(&report)
        .assert()
        .success();
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(!html.contains("<script"), "a name became markup");
    let ids = attribute_values(&html, " id=\"");
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), ids.len(), "every id is unique");
    for href in attribute_values(&html, " href=\"#") {
        assert!(ids.contains(&href), "a link without its target: #{href}");
    }
    for id in &ids {
        assert!(id.chars().all(|c| c.is_ascii_alphanumeric() || "-_.~".contains(c)), "an id needing escapes: {id}");
    }
    for name in &names {
        assert!(html.contains(&mottrack_core::names::html(name)), "{name} is shown");
    }
}

/// The values of every attribute starting with `prefix` (`' id="'`).
fn attribute_values(html: &str, prefix: &str) -> Vec<String> {
    html.match_indices(prefix)
        .map(|(at, _)| {
            let rest = &html[at + prefix.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() { found.extend(walk(&path)) } else { found.push(path) }
    }
    found
}

#[test]
fn control_characters_are_refused_where_names_enter() {
    let dir = tempfile::tempdir().unwrap();
    let mot = dir.path().join("mot");
    let results = dir.path().join("results");
    write_sequence(&mot.join("S-1"), "S-1", 6);
    std::fs::create_dir_all(results.join("ok")).unwrap();
    write_result(&results.join("ok/S-1.txt"), 6, 0);
    common::results_command(&["eval", "--quiet"], &mot, &results).assert().success();

    // A tracker folder.
    let evil = results.join("ev\u{1b}[31mil");
    std::fs::create_dir_all(&evil).unwrap();
    write_result(&evil.join("S-1.txt"), 6, 0);
    let out = common::results_command(&["eval"], &mot, &results).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("tracker folder") && stderr.contains("ev\\u{1b}[31mil"), "{stderr}");
    assert!(!stderr.contains('\u{1b}'), "the error shows the name escaped: {stderr}");
    std::fs::remove_dir_all(&evil).unwrap();

    // A sequence folder found by listing.
    write_sequence(&mot.join("S\n2"), "S2", 6);
    let out = common::results_command(&["eval"], &mot, &results).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("sequence folder") && stderr.contains("S\\n2"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    std::fs::remove_dir_all(mot.join("S\n2")).unwrap();

    // seqinfo.ini's name, with its line.
    let ini = mot.join("S-1/seqinfo.ini");
    let text = std::fs::read_to_string(&ini).unwrap().replace("name=S-1", "name=S\u{7}1");
    std::fs::write(&ini, text).unwrap();
    let out = common::results_command(&["eval"], &mot, &results).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("seqinfo.ini:2") && stderr.contains("control character"), "{stderr}");
}

#[test]
fn trials_csv_neutralises_hostile_sequence_names() {
    let dir = tempfile::tempdir().unwrap();
    let (mot, detections) = (dir.path().join("mot"), dir.path().join("det"));
    std::fs::create_dir_all(&detections).unwrap();
    let names = ["=1+1", "a,b\"c"];
    for (name, from) in names.iter().zip(["SYNTH-01", "SYNTH-02"]) {
        let source = common::root().join("data/synth/train").join(from);
        std::fs::create_dir_all(mot.join(name).join("gt")).unwrap();
        let ini = std::fs::read_to_string(source.join("seqinfo.ini"))
            .unwrap()
            .replace(&format!("name={from}"), &format!("name={name}"));
        std::fs::write(mot.join(name).join("seqinfo.ini"), ini).unwrap();
        std::fs::copy(source.join("gt/gt.txt"), mot.join(name).join("gt/gt.txt")).unwrap();
        std::fs::copy(
            common::root().join("data/synth/detections").join(format!("{from}.npy")),
            detections.join(format!("{name}.npy")),
        )
        .unwrap();
    }
    let out = dir.path().join("out");
    common::mottrack()
        .args(["tune", "--space", "dice-memory", "--trials", "1", "--quiet", "--mot-dir"])
        .arg(&mot)
        .arg("--detections")
        .arg(&detections)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let records = parse_csv(&std::fs::read_to_string(out.join("trials.csv")).unwrap());
    let header = &records[0];
    assert!(header.contains(&"'=1+1/HOTA".to_string()), "{header:?}");
    assert!(header.contains(&"a,b\"c/HOTA".to_string()), "{header:?}");
    for record in &records {
        assert_eq!(record.len(), header.len(), "a name forged a field: {record:?}");
        for cell in record {
            assert!(!cell.starts_with(['=', '@', '+']), "a formula: {cell:?}");
        }
    }
}

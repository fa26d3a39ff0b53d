//! Rendering an [`Evaluation`]: a console `table` (the columns papers report, one row per
//! sequence and tracker plus COMBINED; sequence x tracker rows when several trackers are
//! compared), `markdown` (the same as a pipe table), `csv` and `json` (every TrackEval
//! field, raw fractions, counts as integers).

use crate::evaluation::{BenchmarkSource, Evaluation, Metrics};
use crate::hota;
use crate::pyformat::repr;
use mottrack_data::mot::benchmark::Benchmark;
use std::fmt::Write as _;

/// An output format of `mottrack eval`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A readable console table (percentages, as papers print them).
    Table,
    /// The same table in Markdown, for a README.
    Markdown,
    /// One row per tracker and sequence with every field, raw values.
    Csv,
    /// `{"benchmark", "trackers": [{"name", "sequences": [{"name", "metrics"}], "combined"}]}`.
    Json,
}

impl mottrack_core::named::Named for Format {
    const NAMES: &'static [(Self, &'static str)] =
        &[(Format::Table, "table"), (Format::Markdown, "markdown"), (Format::Csv, "csv"), (Format::Json, "json")];
}

/// A field value for CSV and JSON.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldValue {
    /// A fraction or other real value.
    Float(f64),
    /// A count.
    Integer(u64),
}

/// Every scalar field of `metrics` under TrackEval's name: HOTA family (means over the
/// alphas, and the first alpha's values), CLEAR, Identity, Count.
pub fn fields(metrics: &Metrics) -> Vec<(&'static str, FieldValue)> {
    use FieldValue::{Float, Integer};
    let mut out = Vec::new();
    if let Some(h) = &metrics.hota {
        let s = h.finalize();
        let mean = |v: &hota::PerAlpha| Float(hota::mean(v));
        out.extend([
            ("HOTA", mean(&s.hota)),
            ("DetA", mean(&s.det_a)),
            ("AssA", mean(&s.ass_a)),
            ("DetRe", mean(&s.det_re)),
            ("DetPr", mean(&s.det_pr)),
            ("AssRe", mean(&s.ass_re)),
            ("AssPr", mean(&s.ass_pr)),
            ("LocA", mean(&s.loc_a)),
            ("OWTA", mean(&s.owta)),
        ]);
        let (h0, l0, hl0) = if h.early_return { (0.0, 1.0, 0.0) } else { (s.hota_0(), s.loc_a_0(), s.hota_loc_a_0()) };
        out.extend([("HOTA(0)", Float(h0)), ("LocA(0)", Float(l0)), ("HOTALocA(0)", Float(hl0))]);
    }
    if let Some(c) = &metrics.clear {
        let s = c.finalize();
        out.extend([
            ("MOTA", Float(s.mota)),
            ("MOTP", Float(s.motp)),
            ("MODA", Float(s.moda)),
            ("CLR_Re", Float(s.recall)),
            ("CLR_Pr", Float(s.precision)),
            ("MTR", Float(s.mostly_tracked_ratio)),
            ("PTR", Float(s.partially_tracked_ratio)),
            ("MLR", Float(s.mostly_lost_ratio)),
            ("sMOTA", Float(s.smota)),
            ("CLR_F1", Float(s.f1)),
            ("FP_per_frame", Float(s.false_positives_per_frame)),
            ("MOTAL", Float(s.motal)),
            ("MOTP_sum", Float(c.motp_sum)),
            ("CLR_TP", Integer(c.true_positives)),
            ("CLR_FN", Integer(c.false_negatives)),
            ("CLR_FP", Integer(c.false_positives)),
            ("IDSW", Integer(c.id_switches)),
            ("MT", Integer(c.mostly_tracked)),
            ("PT", Integer(c.partially_tracked)),
            ("ML", Integer(c.mostly_lost)),
            ("Frag", Integer(c.fragmentations)),
            ("CLR_Frames", Integer(c.frames)),
        ]);
    }
    if let Some(i) = &metrics.identity {
        let s = i.finalize();
        out.extend([
            ("IDF1", Float(s.idf1)),
            ("IDR", Float(s.recall)),
            ("IDP", Float(s.precision)),
            ("IDTP", Integer(i.true_positives)),
            ("IDFN", Integer(i.false_negatives)),
            ("IDFP", Integer(i.false_positives)),
        ]);
    }
    let c = &metrics.count;
    out.extend([
        ("Dets", Integer(c.tracker_dets)),
        ("GT_Dets", Integer(c.gt_dets)),
        ("IDs", Integer(c.tracker_ids)),
        ("GT_IDs", Integer(c.gt_ids)),
    ]);
    out
}

/// HOTA_TP / HOTA_FN / HOTA_FP per alpha (counts), for JSON.
fn hota_count_arrays(metrics: &Metrics) -> Vec<(&'static str, Vec<u64>)> {
    match &metrics.hota {
        Some(h) => {
            let ints = |v: &hota::PerAlpha| v.iter().map(|&x| x as u64).collect();
            vec![
                ("HOTA_TP", ints(&h.true_positives)),
                ("HOTA_FN", ints(&h.false_negatives)),
                ("HOTA_FP", ints(&h.false_positives)),
            ]
        }
        None => Vec::new(),
    }
}

/// The benchmark line of the human-readable formats (and, when the evaluation covers part
/// of its split, how much: "COMBINED covers 3 of 21 MOT17 train sequences").
pub fn benchmark_note(evaluation: &Evaluation) -> String {
    let note = benchmark_note_of(evaluation.benchmark, evaluation.benchmark_source);
    match coverage_note(evaluation) {
        Some(coverage) => format!("{note}; {coverage}"),
        None => note,
    }
}

/// "COMBINED covers 3 of 21 MOT17 train sequences", when the evaluation covers part of its
/// split.
pub fn coverage_note(evaluation: &Evaluation) -> Option<String> {
    evaluation.coverage.as_ref().map(|c| format!("COMBINED covers {c}"))
}

/// The benchmark line for rules `b` chosen by `source`.
pub fn benchmark_note_of(b: Benchmark, source: BenchmarkSource) -> String {
    match source {
        BenchmarkSource::Given => format!("Benchmark: {b} rules (--benchmark)"),
        BenchmarkSource::Inferred => {
            format!("Benchmark: {b} rules (inferred from the sequence names)")
        }
        BenchmarkSource::Default => {
            format!("Benchmark: {b} rules (the sequence names match no benchmark; MOT17 rules apply)")
        }
    }
}

/// The columns of the readable table.
const TABLE_COLUMNS: [&str; 12] =
    ["MOTA", "IDF1", "HOTA", "MOTP", "Recall", "Precision", "FP", "FN", "IDSW", "MT", "ML", "Frag"];

/// The readable-table cells of `metrics` (percentages with 2 decimals, counts; `-` for a
/// metric family that was not computed).
fn table_cells(metrics: &Metrics) -> [String; 12] {
    let percent = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{:.2}", 100.0 * x));
    let count = |x: Option<u64>| x.map_or("-".to_string(), |x| x.to_string());
    let clear = metrics.clear.map(|c| (c, c.finalize()));
    let idf1 = metrics.identity.map(|i| i.finalize().idf1);
    let hota_value = metrics.hota.as_ref().map(|h| hota::mean(&h.finalize().hota));
    [
        percent(clear.map(|(_, s)| s.mota)),
        percent(idf1),
        percent(hota_value),
        percent(clear.map(|(_, s)| s.motp)),
        percent(clear.map(|(_, s)| s.recall)),
        percent(clear.map(|(_, s)| s.precision)),
        count(clear.map(|(c, _)| c.false_positives)),
        count(clear.map(|(c, _)| c.false_negatives)),
        count(clear.map(|(c, _)| c.id_switches)),
        count(clear.map(|(c, _)| c.mostly_tracked)),
        count(clear.map(|(c, _)| c.mostly_lost)),
        count(clear.map(|(c, _)| c.fragmentations)),
    ]
}

/// The sequence names of `evaluation`, sorted: every sequence some tracker has a result for.
fn sequence_names(evaluation: &Evaluation) -> Vec<&str> {
    let mut names: Vec<&str> =
        evaluation.trackers.iter().flat_map(|t| t.sequences.iter().map(|s| s.name.as_str())).collect();
    names.sort_unstable();
    names.dedup();
    names
}

/// Rows `(sequence label, tracker label, metrics)`: per sequence, one row per tracker
/// evaluated on it (sequence x tracker when several are compared), then COMBINED for every
/// tracker whose sequences were all evaluated.
fn table_rows(evaluation: &Evaluation) -> Vec<(String, String, &Metrics)> {
    let mut rows = Vec::new();
    for name in sequence_names(evaluation) {
        let mut first = true;
        for tracker in &evaluation.trackers {
            if let Some(s) = tracker.sequences.iter().find(|s| s.name == name) {
                let label = if first { name.to_string() } else { String::new() };
                first = false;
                rows.push((label, tracker.name.clone(), &s.metrics));
            }
        }
    }
    let mut first = true;
    for tracker in evaluation.trackers.iter().filter(|t| t.is_complete()) {
        let label = if first { "COMBINED".to_string() } else { String::new() };
        first = false;
        rows.push((label, tracker.name.clone(), &tracker.combined));
    }
    rows
}

/// `note: COMBINED left out for T (sequences not evaluated: A, B)` per incomplete tracker.
fn incomplete_notes(evaluation: &Evaluation) -> String {
    let mut out = String::new();
    for tracker in evaluation.trackers.iter().filter(|t| !t.is_complete()) {
        let _ = writeln!(
            out,
            "note: COMBINED left out for {} (not evaluated: {})",
            mottrack_core::names::visible(&tracker.name),
            mottrack_core::names::visible(&tracker.failed.join(", "))
        );
    }
    out
}

fn render_table(evaluation: &Evaluation, markdown: bool) -> String {
    let several = evaluation.trackers.len() > 1;
    let mut header: Vec<String> = vec!["Sequence".into()];
    if several {
        header.push("Tracker".into());
    }
    header.extend(TABLE_COLUMNS.iter().map(|c| c.to_string()));
    let mut body: Vec<Vec<String>> = Vec::new();
    for (sequence, tracker, metrics) in table_rows(evaluation) {
        let mut row = vec![sequence];
        if several {
            row.push(tracker);
        }
        row.extend(table_cells(metrics));
        body.push(row);
    }
    let mut out = String::new();
    out.push_str(&benchmark_note(evaluation));
    if !several && let Some(tracker) = evaluation.trackers.first() {
        let _ = write!(out, "; tracker: {}", mottrack_core::names::visible(&tracker.name));
    }
    out.push('\n');
    let labels = if several { 2 } else { 1 };
    if markdown {
        out.push('\n');
        // COMBINED in bold: cells are escaped, so the emphasis is added to the laid-out row.
        let combined = body.iter().position(|row| row[0] == "COMBINED");
        for (i, line) in mottrack_core::table::markdown(&header, &body, labels).lines().enumerate() {
            match line.strip_prefix("| COMBINED |") {
                Some(rest) if combined == Some(i.wrapping_sub(2)) => {
                    let _ = writeln!(out, "| **COMBINED** |{rest}");
                }
                _ => {
                    let _ = writeln!(out, "{line}");
                }
            }
        }
        out.push_str(&incomplete_notes(evaluation));
        return out;
    }
    let widths = mottrack_core::table::widths(&header, &body);
    out.push_str(&mottrack_core::table::line(&header, &widths, labels));
    for (i, row) in body.iter().enumerate() {
        if row[0] == "COMBINED" || (several && !row[0].is_empty() && i > 0) {
            out.push_str(&mottrack_core::table::rule(&widths));
        }
        out.push_str(&mottrack_core::table::line(row, &widths, labels));
    }
    out.push_str(&incomplete_notes(evaluation));
    out
}

fn render_csv(evaluation: &Evaluation) -> String {
    let mut out = String::new();
    let Some(first) = evaluation.trackers.first() else {
        return out;
    };
    let names: Vec<&str> = fields(&first.combined).iter().map(|(n, _)| *n).collect();
    let quote = |text: &str| mottrack_core::names::csv_name(text, ',');
    if let Some(coverage) = coverage_note(evaluation) {
        let _ = writeln!(out, "# {coverage}");
    }
    let _ = writeln!(out, "benchmark,tracker,sequence,{}", names.join(","));
    for tracker in &evaluation.trackers {
        let rows = tracker
            .sequences
            .iter()
            .map(|s| (s.name.as_str(), &s.metrics))
            .chain(tracker.is_complete().then_some(("COMBINED", &tracker.combined)));
        for (sequence, metrics) in rows {
            let values: Vec<String> = fields(metrics)
                .into_iter()
                .map(|(_, v)| match v {
                    FieldValue::Float(x) => repr(x),
                    FieldValue::Integer(i) => i.to_string(),
                })
                .collect();
            let _ = writeln!(
                out,
                "{},{},{},{}",
                evaluation.benchmark,
                quote(&tracker.name),
                quote(sequence),
                values.join(",")
            );
        }
    }
    out
}

fn json_string(text: &str) -> String {
    serde_json::to_string(text).unwrap_or_else(|_| "\"\"".into())
}

fn json_metrics(metrics: &Metrics) -> String {
    let mut parts: Vec<String> = fields(metrics)
        .into_iter()
        .map(|(name, value)| {
            let value = match value {
                FieldValue::Float(x) => serde_json::to_string(&x).unwrap_or_else(|_| "null".into()),
                FieldValue::Integer(i) => i.to_string(),
            };
            format!("{}: {value}", json_string(name))
        })
        .collect();
    for (name, values) in hota_count_arrays(metrics) {
        let list: Vec<String> = values.iter().map(u64::to_string).collect();
        parts.push(format!("{}: [{}]", json_string(name), list.join(", ")));
    }
    format!("{{{}}}", parts.join(", "))
}

fn render_json(evaluation: &Evaluation) -> String {
    let trackers: Vec<String> = evaluation
        .trackers
        .iter()
        .map(|tracker| {
            let sequences: Vec<String> = tracker
                .sequences
                .iter()
                .map(|s| {
                    format!("        {{\"name\": {}, \"metrics\": {}}}", json_string(&s.name), json_metrics(&s.metrics))
                })
                .collect();
            // An incomplete tracker: `"combined": null` and the sequences not evaluated.
            let combined = if tracker.is_complete() { json_metrics(&tracker.combined) } else { "null".into() };
            let failed = if tracker.is_complete() {
                String::new()
            } else {
                let names: Vec<String> = tracker.failed.iter().map(|n| json_string(n)).collect();
                format!(",\n      \"not_evaluated\": [{}]", names.join(", "))
            };
            format!(
                "    {{\n      \"name\": {},\n      \"sequences\": [\n{}\n      ],\n      \"combined\": {combined}{failed}\n    }}",
                json_string(&tracker.name),
                sequences.join(",\n"),
            )
        })
        .collect();
    let coverage = match &evaluation.coverage {
        Some(c) => format!(
            "\n  \"coverage\": {{\"evaluated\": {}, \"total\": {}, \"split\": {}, \"text\": {}}},",
            c.evaluated,
            c.total,
            json_string(&c.split),
            json_string(&c.to_string())
        ),
        None => String::new(),
    };
    format!(
        "{{\n  \"benchmark\": {},{coverage}\n  \"trackers\": [\n{}\n  ]\n}}\n",
        json_string(&evaluation.benchmark.to_string()),
        trackers.join(",\n")
    )
}

/// Renders `evaluation` in `format`.
pub fn render(evaluation: &Evaluation, format: Format) -> String {
    match format {
        Format::Table => render_table(evaluation, false),
        Format::Markdown => render_table(evaluation, true),
        Format::Csv => render_csv(evaluation),
        Format::Json => render_json(evaluation),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::{MetricSet, SequenceResult, TrackerResult};
    use crate::pair::{Workspace, evaluate_sequence};
    use crate::sequence::Sequence;

    fn evaluation(trackers: &[&str]) -> Evaluation {
        let sequence = Sequence::from_frames("S", &[(vec![0], vec![0], vec![0.9]), (vec![0], vec![0], vec![0.8])]);
        let metrics = evaluate_sequence(&sequence, MetricSet::ALL, &mut Workspace::new()).unwrap();
        Evaluation {
            benchmark: Benchmark::Mot17,
            benchmark_source: BenchmarkSource::Default,
            coverage: None,
            metrics: MetricSet::ALL,
            trackers: trackers
                .iter()
                .map(|name| TrackerResult {
                    name: name.to_string(),
                    sequences: vec![SequenceResult { name: "S".into(), metrics: metrics.clone() }],
                    combined: metrics.clone(),
                    failed: Vec::new(),
                })
                .collect(),
            failures: Vec::new(),
        }
    }

    #[test]
    fn json_parses_back_with_integer_counts() {
        let text = render(&evaluation(&["a"]), Format::Json);
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["benchmark"], "MOT17");
        let combined = &value["trackers"][0]["combined"];
        assert!(combined["CLR_TP"].is_u64());
        assert_eq!(combined["CLR_TP"], 2);
        assert_eq!(combined["MOTA"], 1.0);
        assert_eq!(value["trackers"][0]["sequences"][0]["name"], "S");
        assert_eq!(combined["HOTA_TP"].as_array().unwrap().len(), 19);
    }

    #[test]
    fn table_compares_trackers_per_sequence() {
        let text = render(&evaluation(&["baseline", "dice"]), Format::Table);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("Benchmark: MOT17 rules"));
        assert!(lines[1].starts_with("Sequence  Tracker"), "{text}");
        assert!(lines[2].starts_with("S         baseline  100.00  100.00"), "{text}");
        assert!(lines[3].starts_with("          dice"), "{text}");
        assert!(text.contains("COMBINED  baseline"));
        let markdown = render(&evaluation(&["baseline"]), Format::Markdown);
        assert!(markdown.contains("| Sequence | MOTA | IDF1 |"), "{markdown}");
    }

    #[test]
    fn csv_has_one_row_per_sequence_and_combined() {
        let text = render(&evaluation(&["a"]), Format::Csv);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("benchmark,tracker,sequence,HOTA,DetA"));
        assert_eq!(lines.len(), 3);
        assert!(lines[2].starts_with("MOT17,a,COMBINED,"));
    }
}

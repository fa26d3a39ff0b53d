//! Trackers against a baseline (`mottrack compare`, `mottrack run --delta`): every metric
//! with its difference from the baseline (`Δ`), and the identity switches the other tracker
//! fixed and introduced.
//!
//! **Matching switches.** A baseline switch and a switch of the other tracker are the same
//! event when they concern the same gt id and their frames differ by at most `window`
//! frames ([`DEFAULT_WINDOW`] = 10 unless given): after an occlusion two trackers re-acquire
//! a person a few frames apart, and the tracker ids differ between trackers anyway, so only
//! the gt id and the time say "the same switch". Pairs are formed one to one, closest frames
//! first (ties: earlier baseline frame first). A baseline switch left unpaired is *fixed*,
//! a switch of the other tracker left unpaired is *introduced*, paired ones *persist*.

use crate::error::ReportError;
use mottrack_eval::events::{Event, Explanation, SequenceEvents};
use mottrack_eval::report::Format;
use mottrack_eval::report::{FieldValue, fields};
use mottrack_eval::{Evaluation, Metrics};

type Result<T> = std::result::Result<T, ReportError>;
use mottrack_core::names::{self, visible};
use serde_json::{Value, json};
use std::fmt::Write as _;

/// Default matching window, in frames, of [`switch_diff`].
pub const DEFAULT_WINDOW: u32 = 10;

/// The switches of one tracker on one sequence against the baseline's.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SwitchDiff {
    pub sequence: String,
    /// Number of baseline switches.
    pub baseline: usize,
    /// Number of switches of the other tracker.
    pub other: usize,
    /// Baseline switches the other tracker does not make.
    pub fixed: Vec<Event>,
    /// Switches of the other tracker the baseline does not make.
    pub introduced: Vec<Event>,
    /// Pairs `(baseline, other)` of the same switch.
    pub persisting: Vec<(Event, Event)>,
}

/// Pairs the identity switches of `baseline` and `other` on one sequence (see the module
/// documentation for the rule).
pub(crate) fn switch_diff(baseline: &SequenceEvents, other: &SequenceEvents, window: u32) -> SwitchDiff {
    let a: Vec<&Event> = baseline.switches().collect();
    let b: Vec<&Event> = other.switches().collect();
    // Every (baseline, other) pair of one gt id within the window: `other`'s switches sorted
    // by (gt id, frame), each baseline switch looking up its window by binary search.
    let mut index: Vec<(_, u32, usize)> = b.iter().enumerate().map(|(j, y)| (y.gt_id, y.frame, j)).collect();
    index.sort_unstable();
    let mut candidates: Vec<(u32, u32, usize, usize)> = Vec::new();
    for (i, x) in a.iter().enumerate() {
        let start = index.partition_point(|&(gt, frame, _)| (gt, frame) < (x.gt_id, x.frame.saturating_sub(window)));
        for &(_, frame, j) in index[start..]
            .iter()
            .take_while(|&&(gt, frame, _)| gt == x.gt_id && frame <= x.frame.saturating_add(window))
        {
            candidates.push((x.frame.abs_diff(frame), x.frame, i, j));
        }
    }
    candidates.sort_unstable();
    let (mut used_a, mut used_b) = (vec![false; a.len()], vec![false; b.len()]);
    let mut persisting = Vec::new();
    for (_, _, i, j) in candidates {
        if !used_a[i] && !used_b[j] {
            used_a[i] = true;
            used_b[j] = true;
            persisting.push((a[i].clone(), b[j].clone()));
        }
    }
    persisting.sort_by_key(|(x, _)| x.frame);
    SwitchDiff {
        sequence: baseline.sequence.clone(),
        baseline: a.len(),
        other: b.len(),
        fixed: a.iter().zip(&used_a).filter(|(_, u)| !**u).map(|(e, _)| (*e).clone()).collect(),
        introduced: b.iter().zip(&used_b).filter(|(_, u)| !**u).map(|(e, _)| (*e).clone()).collect(),
        persisting,
    }
}

/// One tracker against the baseline.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TrackerDiff {
    pub tracker: String,
    /// Per sequence, in the evaluation's order.
    pub sequences: Vec<SwitchDiff>,
}

impl TrackerDiff {
    /// `(baseline, other, fixed, introduced)` over all sequences.
    pub(crate) fn totals(&self) -> (usize, usize, usize, usize) {
        self.sequences.iter().fold((0, 0, 0, 0), |(a, b, f, i), s| {
            (a + s.baseline, b + s.other, f + s.fixed.len(), i + s.introduced.len())
        })
    }
}

/// Trackers compared with a baseline: their metrics and their switch diffs.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub(crate) baseline: String,
    /// The matching window in frames.
    pub(crate) window: u32,
    /// Metrics of every tracker (the baseline among them).
    pub(crate) evaluation: Evaluation,
    /// Events of every tracker, in the same order.
    pub(crate) events: Explanation,
    /// Every other tracker against the baseline, in the evaluation's order.
    pub(crate) diffs: Vec<TrackerDiff>,
    /// The fields the table and markdown formats show, in TrackEval's order (empty: all).
    pub(crate) shown: Vec<String>,
}

impl Comparison {
    /// Metrics of every tracker (the baseline among them).
    pub fn evaluation(&self) -> &Evaluation {
        &self.evaluation
    }

    /// Builds the comparison; fails if `baseline` is not among the trackers.
    pub fn new(evaluation: Evaluation, events: Explanation, baseline: &str, window: u32) -> Result<Self> {
        let Some(base) = events.trackers.iter().find(|t| t.name == baseline) else {
            let names: Vec<&str> = events.trackers.iter().map(|t| t.name.as_str()).collect();
            return Err(ReportError::UnknownTracker {
                flag: "baseline",
                name: baseline.to_string(),
                known: names.iter().map(|n| n.to_string()).collect(),
            });
        };
        let diffs = events
            .trackers
            .iter()
            .filter(|t| t.name != baseline)
            .map(|t| TrackerDiff {
                tracker: t.name.clone(),
                sequences: base.sequences.iter().zip(&t.sequences).map(|(a, b)| switch_diff(a, b, window)).collect(),
            })
            .collect();
        Ok(Self { baseline: baseline.to_string(), window, evaluation, events, diffs, shown: Vec::new() })
    }

    /// Shows only `fields` (TrackEval names, e.g. `HOTA`, `IDSW`) in the table and markdown
    /// formats; CSV and JSON keep every field.
    pub fn showing(mut self, fields: Vec<String>) -> Self {
        self.shown = fields;
        self
    }
}

/// Whether a larger value of the field is better (`Some(true)`), worse (`Some(false)`),
/// or neither (counts of boxes and ids, frames).
pub(crate) fn higher_is_better(field: &str) -> Option<bool> {
    match field {
        "CLR_FN" | "CLR_FP" | "IDSW" | "ML" | "Frag" | "FP_per_frame" | "MLR" | "IDFN" | "IDFP" => Some(false),
        "CLR_Frames" | "Dets" | "GT_Dets" | "IDs" | "GT_IDs" | "PT" | "PTR" | "MOTP_sum" => None,
        _ => Some(true),
    }
}

/// Whether a float field is a fraction shown as a percentage.
fn is_fraction(field: &str) -> bool {
    !matches!(field, "MOTP_sum" | "FP_per_frame")
}

/// A field's value as shown: percentages with 2 decimals, counts as integers.
pub(crate) fn show(field: &str, value: FieldValue) -> String {
    match value {
        FieldValue::Integer(i) => i.to_string(),
        FieldValue::Float(x) if is_fraction(field) => format!("{:.2}", 100.0 * x),
        FieldValue::Float(x) => format!("{x:.2}"),
    }
}

/// The difference `value - baseline` as shown (`+1.23`, `-4`, `0`).
pub(crate) fn show_delta(field: &str, value: FieldValue, baseline: FieldValue) -> String {
    match (value, baseline) {
        (FieldValue::Integer(a), FieldValue::Integer(b)) => {
            let d = a as i64 - b as i64;
            if d == 0 { "0".to_string() } else { format!("{d:+}") }
        }
        (FieldValue::Float(a), FieldValue::Float(b)) => {
            let scale = if is_fraction(field) { 100.0 } else { 1.0 };
            let d = scale * (a - b);
            let text = format!("{d:+.2}");
            if text == "+0.00" || text == "-0.00" { "0.00".to_string() } else { text }
        }
        _ => String::new(),
    }
}

/// The sign of `value - baseline`: 1 better, -1 worse, 0 same or neutral.
pub(crate) fn delta_sign(field: &str, value: FieldValue, baseline: FieldValue) -> i32 {
    let d = match (value, baseline) {
        (FieldValue::Integer(a), FieldValue::Integer(b)) => a as f64 - b as f64,
        (FieldValue::Float(a), FieldValue::Float(b)) => {
            let d = a - b;
            if d.abs() < 5e-5 { 0.0 } else { d }
        }
        _ => 0.0,
    };
    match higher_is_better(field) {
        _ if d == 0.0 => 0,
        Some(true) => d.signum() as i32,
        Some(false) => -d.signum() as i32,
        None => 0,
    }
}

/// The value of `field` in `metrics`.
pub(crate) fn field(metrics: &Metrics, name: &str) -> Option<FieldValue> {
    fields(metrics).into_iter().find(|(n, _)| *n == name).map(|(_, v)| v)
}

/// The columns of the wide table (`run --delta`, `compare`, the HTML report), as
/// `(field, heading)`.
pub(crate) const WIDE_COLUMNS: [(&str, &str); 14] = [
    ("HOTA", "HOTA"),
    ("DetA", "DetA"),
    ("AssA", "AssA"),
    ("MOTA", "MOTA"),
    ("IDF1", "IDF1"),
    ("MOTP", "MOTP"),
    ("CLR_Re", "Recall"),
    ("CLR_Pr", "Precision"),
    ("CLR_FP", "FP"),
    ("CLR_FN", "FN"),
    ("IDSW", "IDSW"),
    ("Frag", "Frag"),
    ("MT", "MT"),
    ("ML", "ML"),
];

/// Rows `(sequence, tracker, metrics, baseline metrics)` in table order: per sequence one
/// row per tracker, then COMBINED.
pub(crate) fn table_rows<'a>(
    evaluation: &'a Evaluation,
    baseline: &str,
) -> Vec<(String, &'a str, &'a Metrics, &'a Metrics)> {
    let mut rows = Vec::new();
    let Some(base) = evaluation.trackers.iter().find(|t| t.name == baseline) else { return rows };
    let names: Vec<&str> = base.sequences.iter().map(|s| s.name.as_str()).collect();
    for (index, name) in names.iter().chain(std::iter::once(&"COMBINED")).enumerate() {
        let base_metrics = base.sequences.get(index).map_or(&base.combined, |s| &s.metrics);
        for tracker in &evaluation.trackers {
            let metrics = tracker.sequences.get(index).map_or(&tracker.combined, |s| &s.metrics);
            rows.push((name.to_string(), tracker.name.as_str(), metrics, base_metrics));
        }
    }
    rows
}

/// Lays out `rows` as aligned text (first `labels` columns left-aligned) or a Markdown
/// pipe table; a rule line before each row whose first cell is not empty (but the first).
fn layout(header: &[String], body: &[Vec<String>], labels: usize, markdown: bool) -> String {
    if markdown {
        return mottrack_core::table::markdown(header, body, labels);
    }
    let widths = mottrack_core::table::widths(header, body);
    let mut out = mottrack_core::table::line(header, &widths, labels);
    for (i, row) in body.iter().enumerate() {
        if i > 0 && !row[0].is_empty() {
            out.push_str(&mottrack_core::table::rule(&widths));
        }
        out.push_str(&mottrack_core::table::line(row, &widths, labels));
    }
    out
}

/// The table `run` prints, with a `Δ` column after each metric: the difference from
/// `baseline` on the same sequence (percentage points, or counts). Fails if `baseline` is
/// not among the trackers.
pub fn render_delta_table(evaluation: &Evaluation, baseline: &str, markdown: bool) -> Result<String> {
    if !evaluation.trackers.iter().any(|t| t.name == baseline) {
        let names: Vec<&str> = evaluation.trackers.iter().map(|t| t.name.as_str()).collect();
        return Err(ReportError::UnknownTracker {
            flag: "--delta",
            name: baseline.to_string(),
            known: names.iter().map(|n| n.to_string()).collect(),
        });
    }
    let mut header: Vec<String> = vec!["Sequence".into(), "Tracker".into()];
    for (_, heading) in WIDE_COLUMNS {
        header.push(heading.to_string());
        header.push("Δ".to_string());
    }
    let mut body = Vec::new();
    let mut last = String::new();
    for (sequence, tracker, metrics, base) in table_rows(evaluation, baseline) {
        let label = if sequence != last { sequence.clone() } else { String::new() };
        last = sequence;
        let mut row = vec![label, tracker.to_string()];
        for (name, _) in WIDE_COLUMNS {
            match (field(metrics, name), field(base, name)) {
                (Some(v), Some(b)) => {
                    row.push(show(name, v));
                    row.push(if tracker == baseline { String::new() } else { show_delta(name, v, b) });
                }
                _ => row.extend(["-".to_string(), String::new()]),
            }
        }
        body.push(row);
    }
    let mut out = mottrack_eval::report::benchmark_note(evaluation);
    let _ = writeln!(out, "; Δ = difference from {}", visible(baseline));
    if markdown {
        out.push('\n');
    }
    out.push_str(&layout(&header, &body, 2, markdown));
    Ok(out)
}

/// One line describing a switch: `frame 123, gt 17: 5 -> 9 (last matched 31 frames before,
/// unmatched in between)`.
pub(crate) fn describe_switch(e: &Event) -> String {
    let ids = |v: Option<i64>| v.map_or("?".to_string(), |v| v.to_string());
    let since = e.since_last_match.unwrap_or(0);
    let how = if e.unmatched_between == Some(true) { "unmatched in between" } else { "taken over directly" };
    format!(
        "frame {}, gt {}: {} -> {} (last matched {since} frame{} before, {how})",
        e.frame,
        ids(e.gt_id),
        ids(e.previous_id),
        ids(e.tracker_id),
        if since == 1 { "" } else { "s" }
    )
}

/// A name in running text: escaped as a Markdown cell is, or shown as [`visible`] text.
fn heading(name: &str, markdown: bool) -> String {
    if markdown { names::markdown_cell(name) } else { visible(name) }
}

fn render_text(c: &Comparison, markdown: bool) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}", mottrack_eval::report::benchmark_note(&c.evaluation));
    let _ = writeln!(
        out,
        "Baseline: {}; Δ = tracker - baseline (percentage points for scores, counts otherwise)",
        heading(&c.baseline, markdown)
    );
    let names: Vec<&str> = c.evaluation.trackers.iter().map(|t| t.name.as_str()).collect();
    let Some(base) = c.evaluation.trackers.iter().find(|t| t.name == c.baseline) else { return out };
    let sequences: Vec<&str> = base.sequences.iter().map(|s| s.name.as_str()).chain(["COMBINED"]).collect();
    for (index, sequence) in sequences.iter().enumerate() {
        let metrics_of = |name: &str| {
            let t = c.evaluation.trackers.iter().find(|t| t.name == name).expect("a tracker of the evaluation");
            t.sequences.get(index).map_or(&t.combined, |s| &s.metrics)
        };
        let base_metrics = metrics_of(&c.baseline);
        let mut header = vec!["Metric".to_string(), c.baseline.clone()];
        for name in names.iter().filter(|n| **n != c.baseline) {
            header.push(name.to_string());
            header.push("Δ".to_string());
        }
        let mut body = Vec::new();
        for (name, base_value) in fields(base_metrics) {
            if !c.shown.is_empty() && !c.shown.iter().any(|f| f == name) {
                continue;
            }
            let mut row = vec![name.to_string(), show(name, base_value)];
            for other in names.iter().filter(|n| **n != c.baseline) {
                match field(metrics_of(other), name) {
                    Some(v) => {
                        row.push(show(name, v));
                        row.push(show_delta(name, v, base_value));
                    }
                    None => row.extend(["-".to_string(), String::new()]),
                }
            }
            body.push(row);
        }
        let _ = writeln!(out, "\n{}{}", if markdown { "### " } else { "" }, heading(sequence, markdown));
        if markdown {
            out.push('\n');
        }
        // No rule lines between metric rows.
        let body: Vec<Vec<String>> = body;
        let text = layout(&header, &body, 1, markdown);
        out.push_str(&text.lines().filter(|l| !l.starts_with("---") || markdown).collect::<Vec<_>>().join("\n"));
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "\n{}Identity switches against {} (the same switch: same gt id, frames at most {} apart)",
        if markdown { "### " } else { "" },
        heading(&c.baseline, markdown),
        c.window
    );
    if markdown {
        out.push('\n');
    }
    let header: Vec<String> =
        ["Tracker", "Sequence", "baseline IDSW", "tracker IDSW", "fixed", "introduced", "persist"]
            .map(String::from)
            .into();
    let mut body = Vec::new();
    for d in &c.diffs {
        for (k, s) in d.sequences.iter().enumerate() {
            body.push(vec![
                if k == 0 { d.tracker.clone() } else { String::new() },
                s.sequence.clone(),
                s.baseline.to_string(),
                s.other.to_string(),
                s.fixed.len().to_string(),
                s.introduced.len().to_string(),
                s.persisting.len().to_string(),
            ]);
        }
        let (a, b, f, i) = d.totals();
        body.push(vec![
            String::new(),
            "COMBINED".into(),
            a.to_string(),
            b.to_string(),
            f.to_string(),
            i.to_string(),
            (b - i).to_string(),
        ]);
    }
    out.push_str(&layout(&header, &body, 2, markdown));
    for d in &c.diffs {
        for (title, pick) in [("fixed", true), ("introduced", false)] {
            let total: usize = d.sequences.iter().map(|s| if pick { s.fixed.len() } else { s.introduced.len() }).sum();
            let _ = writeln!(
                out,
                "\n{} {title} by {} ({total}){}",
                if pick { "Baseline switches" } else { "Switches" },
                heading(&d.tracker, markdown),
                if markdown { "\n" } else { ":" }
            );
            for s in &d.sequences {
                for e in if pick { &s.fixed } else { &s.introduced } {
                    let _ = writeln!(
                        out,
                        "{}{}  {}",
                        if markdown { "- " } else { "  " },
                        heading(&s.sequence, markdown),
                        describe_switch(e)
                    );
                }
            }
        }
    }
    out
}

fn metrics_json(metrics: &Metrics) -> Value {
    let map: serde_json::Map<String, Value> = fields(metrics)
        .into_iter()
        .map(|(n, v)| {
            let value = match v {
                FieldValue::Integer(i) => json!(i),
                FieldValue::Float(x) => json!(x),
            };
            (n.to_string(), value)
        })
        .collect();
    Value::Object(map)
}

fn delta_json(metrics: &Metrics, base: &Metrics) -> Value {
    let map: serde_json::Map<String, Value> = fields(metrics)
        .into_iter()
        .filter_map(|(n, v)| {
            let b = field(base, n)?;
            let value = match (v, b) {
                (FieldValue::Integer(a), FieldValue::Integer(b)) => json!(a as i64 - b as i64),
                (FieldValue::Float(a), FieldValue::Float(b)) => json!(a - b),
                _ => return None,
            };
            Some((n.to_string(), value))
        })
        .collect();
    Value::Object(map)
}

fn render_json(c: &Comparison) -> String {
    let Some(base) = c.evaluation.trackers.iter().find(|t| t.name == c.baseline) else { return String::new() };
    let trackers: Vec<Value> = c
        .evaluation
        .trackers
        .iter()
        .map(|t| {
            let sequences: Vec<Value> = t
                .sequences
                .iter()
                .zip(&base.sequences)
                .map(|(s, b)| {
                    json!({"name": s.name, "metrics": metrics_json(&s.metrics), "delta": delta_json(&s.metrics, &b.metrics)})
                })
                .collect();
            let mut object = json!({
                "name": t.name,
                "sequences": sequences,
                "combined": {"metrics": metrics_json(&t.combined), "delta": delta_json(&t.combined, &base.combined)},
            });
            if let Some(d) = c.diffs.iter().find(|d| d.tracker == t.name) {
                let (a, b, f, i) = d.totals();
                object["id_switches"] = json!({
                    "baseline": a, "tracker": b, "fixed": f, "introduced": i,
                    "sequences": d.sequences.iter().map(|s| json!({
                        "name": s.sequence,
                        "baseline": s.baseline,
                        "tracker": s.other,
                        "fixed": s.fixed.iter().map(crate::explain::event_json).collect::<Vec<_>>(),
                        "introduced": s.introduced.iter().map(crate::explain::event_json).collect::<Vec<_>>(),
                        "persisting": s.persisting.len(),
                    })).collect::<Vec<_>>(),
                });
            }
            object
        })
        .collect();
    let value = json!({
        "benchmark": c.evaluation.benchmark.to_string(),
        "baseline": c.baseline,
        "window": c.window,
        "trackers": trackers,
    });
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

fn render_csv(c: &Comparison) -> String {
    let mut out = String::from("tracker,sequence,field,value,baseline,delta\n");
    for (sequence, tracker, metrics, base) in table_rows(&c.evaluation, &c.baseline) {
        for (name, v) in fields(metrics) {
            let Some(b) = field(base, name) else { continue };
            let raw = |x: FieldValue| match x {
                FieldValue::Integer(i) => i.to_string(),
                FieldValue::Float(f) => mottrack_eval::pyformat::repr(f),
            };
            let delta = match (v, b) {
                (FieldValue::Integer(a), FieldValue::Integer(b)) => (a as i64 - b as i64).to_string(),
                (FieldValue::Float(a), FieldValue::Float(b)) => mottrack_eval::pyformat::repr(a - b),
                _ => String::new(),
            };
            let _ = writeln!(
                out,
                "{},{},{name},{},{},{delta}",
                names::csv_name(tracker, ','),
                names::csv_name(&sequence, ','),
                raw(v),
                raw(b)
            );
        }
    }
    out
}

/// Renders the comparison: `table`/`markdown` (per sequence every metric with Δ columns,
/// then the switch counts and lists), `csv` (one row per tracker, sequence and field) or
/// `json`.
pub fn render(c: &Comparison, format: Format) -> String {
    match format {
        Format::Table => render_text(c, false),
        Format::Markdown => render_text(c, true),
        Format::Csv => render_csv(c),
        Format::Json => render_json(c),
    }
}

#[cfg(test)]
mod tests;

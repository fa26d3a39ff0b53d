//! Rendering the error events of `mottrack explain`: one row per event (or, with
//! `summary`, per frame), as a readable table, CSV or JSON, each sequence closed by its
//! totals next to CLEAR's counts of the same pass.

use mottrack_core::names;
use mottrack_eval::events::{Event, EventKind, EventTotals, Explanation, SequenceEvents};
use serde_json::{Value, json};
use std::fmt::Write as _;

/// An output format of `mottrack explain`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventFormat {
    /// Aligned columns, one event per line, with totals per sequence.
    Table,
    /// `tracker,sequence,kind,frame,gt_id,tracker_id,previous_id,since_last_match,unmatched_between,gap,x,y,w,h`.
    Csv,
    /// `{"benchmark", "trackers": [{"name", "sequences": [{"name", "frames", "totals", "clear", "events"}]}]}`.
    Json,
}

impl mottrack_core::named::Named for EventFormat {
    const NAMES: &'static [(Self, &'static str)] =
        &[(EventFormat::Table, "table"), (EventFormat::Csv, "csv"), (EventFormat::Json, "json")];
}

/// What to render.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EventSelection {
    /// The kinds of event to list (the totals always count every kind).
    pub kinds: Vec<EventKind>,
    /// Per-frame counts instead of the events.
    pub summary: bool,
}

impl Default for EventSelection {
    fn default() -> Self {
        Self { kinds: EventKind::ALL.to_vec(), summary: false }
    }
}

/// The CSV and table columns of an event.
const EVENT_COLUMNS: [&str; 14] = [
    "tracker",
    "sequence",
    "kind",
    "frame",
    "gt_id",
    "tracker_id",
    "previous_id",
    "since_last_match",
    "unmatched_between",
    "gap",
    "x",
    "y",
    "w",
    "h",
];

/// The columns of a per-frame summary.
const SUMMARY_COLUMNS: [&str; 7] = ["tracker", "sequence", "frame", "idsw", "frag", "fp", "fn"];

fn optional<T: ToString>(value: Option<T>) -> String {
    value.map_or_else(String::new, |v| v.to_string())
}

fn event_cells(tracker: &str, sequence: &str, e: &Event) -> Vec<String> {
    vec![
        tracker.to_string(),
        sequence.to_string(),
        e.kind.name().to_string(),
        e.frame.to_string(),
        optional(e.gt_id),
        optional(e.tracker_id),
        optional(e.previous_id),
        optional(e.since_last_match),
        optional(e.unmatched_between),
        optional(e.gap),
        format!("{:.2}", e.tlwh.x),
        format!("{:.2}", e.tlwh.y),
        format!("{:.2}", e.tlwh.w),
        format!("{:.2}", e.tlwh.h),
    ]
}

fn summary_cells(tracker: &str, sequence: &str, frame: u32, t: &EventTotals) -> Vec<String> {
    vec![
        tracker.to_string(),
        sequence.to_string(),
        frame.to_string(),
        t.id_switches.to_string(),
        t.fragmentations.to_string(),
        t.false_positives.to_string(),
        t.false_negatives.to_string(),
    ]
}

/// Rows of one sequence, as cells.
fn rows(tracker: &str, s: &SequenceEvents, selection: &EventSelection) -> Vec<Vec<String>> {
    if selection.summary {
        s.per_frame().iter().map(|(frame, totals)| summary_cells(tracker, &s.sequence, *frame, totals)).collect()
    } else {
        s.events
            .iter()
            .filter(|e| selection.kinds.contains(&e.kind))
            .map(|e| event_cells(tracker, &s.sequence, e))
            .collect()
    }
}

/// The totals line of a sequence: event counts, and CLEAR's own counts beside them.
pub(crate) fn totals_line(s: &SequenceEvents) -> String {
    let ours = s.totals();
    let clear = EventTotals::of_clear(&s.clear);
    let verdict = if ours == clear { "equal to CLEAR's counts" } else { "DIFFERENT from CLEAR's counts" };
    format!(
        "IDSW {}  Frag {}  FP {}  FN {}  ({verdict}: IDSW {}, Frag {}, FP {}, FN {})",
        ours.id_switches,
        ours.fragmentations,
        ours.false_positives,
        ours.false_negatives,
        clear.id_switches,
        clear.fragmentations,
        clear.false_positives,
        clear.false_negatives
    )
}

fn render_csv(explanation: &Explanation, selection: &EventSelection) -> String {
    let columns: &[&str] = if selection.summary { &SUMMARY_COLUMNS } else { &EVENT_COLUMNS };
    let mut out = columns.join(",") + "\n";
    for tracker in &explanation.trackers {
        for s in &tracker.sequences {
            for row in rows(&tracker.name, s, selection) {
                // The first two cells are the tracker's and the sequence's names.
                let cells: Vec<String> = row
                    .iter()
                    .enumerate()
                    .map(|(i, c)| if i < 2 { names::csv_name(c, ',') } else { names::csv_field(c, ',') })
                    .collect();
                let _ = writeln!(out, "{}", cells.join(","));
            }
        }
    }
    out
}

fn render_table(explanation: &Explanation, selection: &EventSelection) -> String {
    let columns: &[&str] = if selection.summary { &SUMMARY_COLUMNS } else { &EVENT_COLUMNS };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}",
        mottrack_eval::report::benchmark_note_of(explanation.benchmark, explanation.benchmark_source)
    );
    for tracker in &explanation.trackers {
        for s in &tracker.sequences {
            let body = rows(&tracker.name, s, selection);
            let header: Vec<String> = columns.iter().map(|c| c.to_string()).collect();
            let widths = mottrack_core::table::widths(&header, &body);
            let labels = if selection.summary { 2 } else { 3 };
            let _ = writeln!(
                out,
                "\n{} on {} ({} frames)",
                names::visible(&tracker.name),
                names::visible(&s.sequence),
                s.frames
            );
            out.push_str(&mottrack_core::table::line(&header, &widths, labels));
            for row in &body {
                out.push_str(&mottrack_core::table::line(row, &widths, labels));
            }
            let _ = writeln!(out, "totals: {}", totals_line(s));
        }
    }
    out
}

fn totals_json(t: &EventTotals) -> Value {
    json!({"IDSW": t.id_switches, "Frag": t.fragmentations, "CLR_FP": t.false_positives, "CLR_FN": t.false_negatives})
}

/// One event as JSON (fields that do not apply are left out).
pub(crate) fn event_json(e: &Event) -> Value {
    let mut object = serde_json::Map::new();
    object.insert("kind".into(), json!(e.kind.name()));
    object.insert("frame".into(), json!(e.frame));
    let mut put = |name: &str, value: Option<Value>| {
        if let Some(value) = value {
            object.insert(name.into(), value);
        }
    };
    put("gt_id", e.gt_id.map(|v| json!(v)));
    put("tracker_id", e.tracker_id.map(|v| json!(v)));
    put("previous_id", e.previous_id.map(|v| json!(v)));
    put("since_last_match", e.since_last_match.map(|v| json!(v)));
    put("unmatched_between", e.unmatched_between.map(|v| json!(v)));
    put("gap", e.gap.map(|v| json!(v)));
    put("box", Some(json!([e.tlwh.x, e.tlwh.y, e.tlwh.w, e.tlwh.h])));
    Value::Object(object)
}

fn render_json(explanation: &Explanation, selection: &EventSelection) -> String {
    let trackers: Vec<Value> = explanation
        .trackers
        .iter()
        .map(|tracker| {
            let sequences: Vec<Value> = tracker
                .sequences
                .iter()
                .map(|s| {
                    let mut object = json!({
                        "name": s.sequence,
                        "frames": s.frames,
                        "totals": totals_json(&s.totals()),
                        "clear": totals_json(&EventTotals::of_clear(&s.clear)),
                    });
                    if selection.summary {
                        object["per_frame"] = s
                            .per_frame()
                            .iter()
                            .map(|(frame, t)| {
                                json!({"frame": frame, "IDSW": t.id_switches, "Frag": t.fragmentations,
                                       "CLR_FP": t.false_positives, "CLR_FN": t.false_negatives})
                            })
                            .collect();
                    } else {
                        object["events"] =
                            s.events.iter().filter(|e| selection.kinds.contains(&e.kind)).map(event_json).collect();
                    }
                    object
                })
                .collect();
            json!({"name": tracker.name, "sequences": sequences})
        })
        .collect();
    let value = json!({"benchmark": explanation.benchmark.to_string(), "trackers": trackers});
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

/// Renders `explanation` in `format`.
pub fn render(explanation: &Explanation, selection: &EventSelection, format: EventFormat) -> String {
    match format {
        EventFormat::Table => render_table(explanation, selection),
        EventFormat::Csv => render_csv(explanation, selection),
        EventFormat::Json => render_json(explanation, selection),
    }
}

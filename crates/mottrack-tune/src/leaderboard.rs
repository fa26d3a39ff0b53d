//! Ranking finished trials and printing them: the leaderboard (the base config, then the top
//! trials with their parameters, objectives and main metrics, best first) in four formats,
//! and `trials.csv` with every trial.
//!
//! One objective: ranked by it (ties: lower trial id first). Several: the Pareto front
//! (non-dominated trials) first, then the rest, each group ranked by the first objective.

use crate::journal::{Fields, Header, Scores, TrialRecord};
use crate::objective::Objective;
use crate::pareto;
use crate::trial::value;
use mottrack_eval::report::Format;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Main metrics shown beside the objectives.
pub(crate) const MAIN_METRICS: [&str; 4] = ["HOTA", "MOTA", "IDF1", "IDSW"];

/// The trials in rank order, and which of them form the front (the best one for a single
/// objective).
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking {
    /// Indices into the records, best first.
    pub order: Vec<usize>,
    /// Indices of the front (or of the single best trial), in rank order.
    pub front: Vec<usize>,
}

/// The objective scores (larger is better) of some fields.
pub fn points(fields: &Fields, objectives: &[Objective]) -> Vec<f64> {
    objectives.iter().map(|o| o.score(value(fields, &o.field))).collect()
}

/// Ranks records on their combined scores (or on one sequence's, with `sequence`).
pub fn rank(records: &[TrialRecord], objectives: &[Objective], sequence: Option<&str>) -> Ranking {
    let fields = |r: &TrialRecord| -> Fields {
        match sequence {
            Some(name) => r.scores.sequences.get(name).cloned().unwrap_or_default(),
            None => r.scores.combined.clone(),
        }
    };
    let pts: Vec<Vec<f64>> = records.iter().map(|r| points(&fields(r), objectives)).collect();
    let on_front: Vec<bool> = if objectives.len() > 1 {
        let front = pareto::front(&pts);
        (0..records.len()).map(|i| front.contains(&i)).collect()
    } else {
        vec![false; records.len()]
    };
    let mut order: Vec<usize> = (0..records.len()).collect();
    order.sort_by(|&a, &b| {
        on_front[b]
            .cmp(&on_front[a])
            .then(pts[b][0].total_cmp(&pts[a][0]))
            .then(records[a].trial.cmp(&records[b].trial))
    });
    let front = if objectives.len() > 1 {
        order.iter().copied().filter(|&i| on_front[i]).collect()
    } else {
        order.first().copied().into_iter().collect()
    };
    Ranking { order, front }
}

/// What a leaderboard shows.
#[derive(Debug, Clone)]
pub struct Board<'a> {
    pub header: &'a Header,
    /// Parameter paths, in space order.
    pub params: Vec<String>,
    pub objectives: &'a [Objective],
    /// Every finished trial.
    pub records: &'a [TrialRecord],
    pub ranking: &'a Ranking,
    /// Rows to show (0: all).
    pub top: usize,
    /// Validation scores: the base config's and some trials' (by id).
    pub validation: Option<(&'a Scores, &'a BTreeMap<u64, Scores>)>,
}

struct Row {
    rank: String,
    trial: String,
    params: Vec<String>,
    fields: Fields,
    validation: Option<Fields>,
    front: bool,
}

impl Board<'_> {
    fn rows(&self) -> Vec<Row> {
        let mut rows = vec![Row {
            rank: "-".into(),
            trial: "base".into(),
            params: self.params.iter().map(|_| "(base)".to_string()).collect(),
            fields: self.header.base_scores.combined.clone(),
            validation: self.validation.map(|(base, _)| base.combined.clone()),
            front: false,
        }];
        let shown = if self.top == 0 { self.ranking.order.len() } else { self.top.min(self.ranking.order.len()) };
        for (rank, &index) in self.ranking.order.iter().take(shown).enumerate() {
            let record = &self.records[index];
            rows.push(Row {
                rank: (rank + 1).to_string(),
                trial: record.trial.to_string(),
                params: self.params.iter().map(|p| param_text(record.params.get(p))).collect(),
                fields: record.scores.combined.clone(),
                validation: self
                    .validation
                    .map(|(_, by_id)| by_id.get(&record.trial).map(|s| s.combined.clone()).unwrap_or_default()),
                front: self.ranking.front.contains(&index),
            });
        }
        rows
    }

    /// Metric columns: (label, field, validation?).
    fn columns(&self) -> Vec<(String, String, bool)> {
        let mut columns = Vec::new();
        for o in self.objectives {
            columns.push((o.label(), o.field.clone(), false));
            if self.validation.is_some() {
                columns.push((format!("val {}", o.label()), o.field.clone(), true));
            }
        }
        for m in MAIN_METRICS {
            if !self.objectives.iter().any(|o| o.field == m) {
                columns.push((m.to_string(), m.to_string(), false));
            }
        }
        columns
    }

    pub fn render(&self, format: Format) -> String {
        let rows = self.rows();
        let columns = self.columns();
        let cell = |row: &Row, (_, field, val): &(String, String, bool), raw: bool| -> String {
            let fields = if *val { row.validation.as_ref() } else { Some(&row.fields) };
            match fields.and_then(|f| f.get(field)) {
                Some(v) if raw => v.to_string(),
                Some(v) => display(v),
                None => String::new(),
            }
        };
        let multi = self.objectives.len() > 1;
        let mut header: Vec<String> = vec!["rank".into(), "trial".into()];
        if multi {
            header.push("front".into());
        }
        header.extend(self.params.iter().cloned());
        header.extend(columns.iter().map(|c| c.0.clone()));
        let body: Vec<Vec<String>> = rows
            .iter()
            .map(|row| {
                let mut cells = vec![row.rank.clone(), row.trial.clone()];
                if multi {
                    cells.push(if row.front { "*".into() } else { String::new() });
                }
                cells.extend(row.params.iter().cloned());
                let raw = matches!(format, Format::Csv);
                cells.extend(columns.iter().map(|c| cell(row, c, raw)));
                cells
            })
            .collect();
        let note = format!(
            "{} trials of {} ({} sampler, seed {}) on {}; objective: {} of COMBINED{}\n",
            self.records.len(),
            mottrack_core::names::visible(&self.header.space_origin),
            self.header.sampler,
            self.header.seed,
            self.header.sequences.iter().map(|s| mottrack_core::names::visible(s)).collect::<Vec<_>>().join(", "),
            self.objectives.iter().map(Objective::label).collect::<Vec<_>>().join(", "),
            if multi { " (* = Pareto front)" } else { "" }
        );
        match format {
            Format::Table => {
                // Within 100 columns: parameters as p1, p2, ... with a legend (all details
                // are in trials.csv), the note wrapped.
                let first_param = if multi { 3 } else { 2 };
                let mut header = header;
                let mut legend = Vec::new();
                for (k, name) in self.params.iter().enumerate() {
                    legend.push(format!("p{}={name}", k + 1));
                    header[first_param + k] = format!("p{}", k + 1);
                }
                let widths: Vec<usize> = (0..header.len())
                    .map(|c| body.iter().map(|r| r[c].len()).chain([header[c].len()]).max().unwrap_or(0))
                    .collect();
                let mut out = wrap(&note, TABLE_WIDTH);
                if !legend.is_empty() {
                    out.push_str(&wrap(&format!("{}\n", legend.join(", ")), TABLE_WIDTH));
                }
                for line in std::iter::once(&header).chain(&body) {
                    let cells: Vec<String> = line
                        .iter()
                        .zip(&widths)
                        .enumerate()
                        .map(|(c, (text, &w))| if c < 2 { format!("{text:<w$}") } else { format!("{text:>w$}") })
                        .collect();
                    let _ = writeln!(out, "{}", cells.join("  ").trim_end());
                }
                out
            }
            Format::Markdown => {
                let mut out = note;
                out.push('\n');
                let row = |cells: &[String]| {
                    cells.iter().map(|c| mottrack_core::names::markdown_cell(c)).collect::<Vec<_>>().join(" | ")
                };
                let _ = writeln!(out, "| {} |", row(&header));
                let _ = writeln!(out, "|{}", header.iter().map(|_| "---|").collect::<String>());
                for line in &body {
                    let _ = writeln!(out, "| {} |", row(line));
                }
                out
            }
            Format::Csv => {
                let mut out = String::new();
                for line in std::iter::once(&header).chain(&body) {
                    let _ = writeln!(out, "{}", line.iter().map(|c| csv_cell(c)).collect::<Vec<_>>().join(","));
                }
                out
            }
            Format::Json => {
                let trial_json = |row: &Row| {
                    let mut object = serde_json::Map::new();
                    object.insert("rank".into(), serde_json::Value::from(row.rank.clone()));
                    object.insert("trial".into(), serde_json::Value::from(row.trial.clone()));
                    if multi {
                        object.insert("front".into(), serde_json::Value::from(row.front));
                    }
                    let params: serde_json::Map<String, serde_json::Value> = if row.trial == "base" {
                        Default::default()
                    } else {
                        let id: u64 = row.trial.parse().unwrap_or(0);
                        self.records.iter().find(|r| r.trial == id).map(|r| r.params.clone()).unwrap_or_default()
                    };
                    object.insert("params".into(), serde_json::Value::Object(params));
                    object.insert("combined".into(), serde_json::Value::Object(row.fields.clone()));
                    if let Some(v) = &row.validation {
                        object.insert("validation".into(), serde_json::Value::Object(v.clone()));
                    }
                    serde_json::Value::Object(object)
                };
                let json = serde_json::json!({
                    "space": self.header.space_origin,
                    "sampler": self.header.sampler,
                    "seed": self.header.seed,
                    "sequences": self.header.sequences,
                    "objectives": self.objectives.iter().map(Objective::label).collect::<Vec<_>>(),
                    "trials": self.records.len(),
                    "rows": rows.iter().map(trial_json).collect::<Vec<_>>(),
                });
                let mut text = serde_json::to_string_pretty(&json).unwrap_or_default();
                text.push('\n');
                text
            }
        }
    }
}

/// A metric for people: fractions as percentages with two decimals, counts as integers.
/// The widest line of the table leaderboard.
const TABLE_WIDTH: usize = 100;

/// `text` (one line and its newline) wrapped at spaces to lines of at most `width`
/// characters (a longer word stays whole), continuation lines indented by two spaces.
fn wrap(text: &str, width: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for word in text.trim_end().split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            out.push_str(&line);
            out.push('\n');
            line = String::from("  ");
        }
        if !line.is_empty() && line != "  " {
            line.push(' ');
        }
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

fn display(value: &serde_json::Value) -> String {
    match value {
        serde_json::Value::Number(n) if n.is_u64() || n.is_i64() => n.to_string(),
        serde_json::Value::Number(n) => format!("{:.2}", n.as_f64().unwrap_or(f64::NAN) * 100.0),
        serde_json::Value::Null => "nan".into(),
        other => other.to_string(),
    }
}

fn param_text(value: Option<&serde_json::Value>) -> String {
    match value {
        Some(serde_json::Value::String(s)) => s.clone(),
        Some(serde_json::Value::Number(n)) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            let text = format!("{x:.4}");
            if text.parse::<f64>() == Ok(x) { format!("{x}") } else { text }
        }
        Some(other) => other.to_string(),
        None => String::new(),
    }
}

/// A CSV cell: numbers as they are, anything else (parameter and sequence names, choices)
/// as a name, formulas neutralised ([`mottrack_core::names::csv_name`]).
fn csv_cell(text: &str) -> String {
    if text.parse::<f64>().is_ok() {
        mottrack_core::names::csv_field(text, ',')
    } else {
        mottrack_core::names::csv_name(text, ',')
    }
}

/// `trials.csv`: every trial in id order with its parameters, then every COMBINED field,
/// then the objectives per sequence (`SEQ/FIELD`), raw values.
pub(crate) fn trials_csv(
    header: &Header,
    params: &[String],
    objectives: &[Objective],
    records: &[TrialRecord],
) -> String {
    let fields: Vec<&String> = header.base_scores.combined.keys().collect();
    let mut head: Vec<String> = vec!["trial".into()];
    head.extend(params.iter().cloned());
    head.extend(fields.iter().map(|f| f.to_string()));
    for s in &header.sequences {
        head.extend(objectives.iter().map(|o| format!("{s}/{}", o.field)));
    }
    let mut out = String::new();
    let _ = writeln!(out, "{}", head.iter().map(|c| csv_cell(c)).collect::<Vec<_>>().join(","));
    for r in records {
        let mut cells = vec![r.trial.to_string()];
        cells.extend(params.iter().map(|p| match r.params.get(p) {
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(v) => v.to_string(),
            None => String::new(),
        }));
        cells.extend(fields.iter().map(|f| r.scores.combined.get(*f).map(|v| v.to_string()).unwrap_or_default()));
        for s in &header.sequences {
            let per = r.scores.sequences.get(s);
            cells.extend(
                objectives.iter().map(|o| per.and_then(|p| p.get(&o.field)).map(|v| v.to_string()).unwrap_or_default()),
            );
        }
        let _ = writeln!(out, "{}", cells.iter().map(|c| csv_cell(c)).collect::<Vec<_>>().join(","));
    }
    out
}

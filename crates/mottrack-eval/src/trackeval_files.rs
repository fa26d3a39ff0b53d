//! TrackEval's own output files, byte for byte (evaluation.md §6):
//! `pedestrian_summary.txt` (space-separated field names, then the COMBINED values as
//! TrackEval's console prints them, `'{:1.5g}'` of 100 x value) and
//! `pedestrian_detailed.csv` (raw values as Python `str()` writes them, one row per sequence
//! and COMBINED). Both use `csv.writer`'s `\r\n` line ends and minimal quoting.
//!
//! Python types matter in the detailed file: TrackEval's early-return sequences (no gt or
//! no tracker boxes) leave int zeros (`0`, not `0.0`), `Frag` is a numpy float (`7.0`).

use crate::clear::ClearCounts;
use crate::error::EvalError;
use crate::evaluation::{Evaluation, Metrics, TrackerResult};
use crate::hota::{self, HotaResult, PerAlpha};
use crate::identity::IdentityCounts;
use crate::pyformat::{general, repr};
use crate::report::{FieldValue, fields};
use std::path::Path;

/// File name of the summary.
const SUMMARY_FILE: &str = "pedestrian_summary.txt";
/// File name of the detailed results.
const DETAILED_FILE: &str = "pedestrian_detailed.csv";

/// A value with the Python type TrackEval gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PyValue {
    /// A Python/numpy int.
    Int(i64),
    /// A Python/numpy float.
    Float(f64),
}

impl PyValue {
    /// `str(value)`.
    fn to_python_string(self) -> String {
        match self {
            Self::Int(i) => i.to_string(),
            Self::Float(f) => repr(f),
        }
    }
}

/// How a value is summarised on the console and in the summary file.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Summary {
    /// `'{0:1.5g}'.format(100 * x)`.
    Percent(f64),
    /// `'{0:d}'.format(int(x))`.
    Integer(i64),
}

impl Summary {
    fn text(self) -> String {
        match self {
            Self::Percent(x) => general(100.0 * x, 5),
            Self::Integer(i) => i.to_string(),
        }
    }
}

fn int(x: u64) -> PyValue {
    PyValue::Int(x as i64)
}

/// One value of TrackEval's per-metric result dicts (`res[seq][cls][metric][field]`), with
/// its Python type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackEvalValue {
    /// A Python/numpy int.
    Int(i64),
    /// A Python/numpy float.
    Float(f64),
    /// A float array over the 19 alphas (HOTA's fields).
    Alphas(PerAlpha),
}

impl From<PyValue> for TrackEvalValue {
    fn from(value: PyValue) -> Self {
        match value {
            PyValue::Int(i) => Self::Int(i),
            PyValue::Float(x) => Self::Float(x),
        }
    }
}

/// A metric's fields, in the detailed CSV's order.
pub type MetricValues = Vec<(&'static str, TrackEvalValue)>;

/// HOTA's fields, in TrackEval's detailed order (the scalars, then the arrays).
fn hota_values(r: &HotaResult) -> MetricValues {
    let s = r.finalize();
    let mut out = Vec::with_capacity(15);
    if r.early_return {
        out.push(("HOTA(0)", TrackEvalValue::Int(0)));
        out.push(("LocA(0)", TrackEvalValue::Float(1.0)));
        out.push(("HOTALocA(0)", TrackEvalValue::Int(0)));
    } else {
        out.push(("HOTA(0)", TrackEvalValue::Float(s.hota_0())));
        out.push(("LocA(0)", TrackEvalValue::Float(s.loc_a_0())));
        out.push(("HOTALocA(0)", TrackEvalValue::Float(s.hota_loc_a_0())));
    }
    let arrays: [(&str, &PerAlpha); 12] = [
        ("HOTA", &s.hota),
        ("DetA", &s.det_a),
        ("AssA", &s.ass_a),
        ("DetRe", &s.det_re),
        ("DetPr", &s.det_pr),
        ("AssRe", &s.ass_re),
        ("AssPr", &s.ass_pr),
        ("LocA", &s.loc_a),
        ("OWTA", &s.owta),
        ("HOTA_TP", &r.true_positives),
        ("HOTA_FN", &r.false_negatives),
        ("HOTA_FP", &r.false_positives),
    ];
    out.extend(arrays.into_iter().map(|(name, values)| (name, TrackEvalValue::Alphas(*values))));
    out
}

/// The detailed-CSV columns of CLEAR.
fn clear_values(c: &ClearCounts) -> MetricValues {
    let s = c.finalize();
    let early = c.python.early_return;
    let ratio = |x: f64| {
        if early { PyValue::Int(0) } else { PyValue::Float(x) }
    };
    let motp_sum = if c.python.motp_sum_is_float { PyValue::Float(c.motp_sum) } else { PyValue::Int(0) };
    let frag = if c.python.frag_is_float { PyValue::Float(c.fragmentations as f64) } else { int(c.fragmentations) };
    let fields = [
        ("MOTA", ratio(s.mota)),
        ("MOTP", ratio(s.motp)),
        ("MODA", ratio(s.moda)),
        ("CLR_Re", ratio(s.recall)),
        ("CLR_Pr", ratio(s.precision)),
        ("MTR", ratio(s.mostly_tracked_ratio)),
        ("PTR", ratio(s.partially_tracked_ratio)),
        ("MLR", PyValue::Float(s.mostly_lost_ratio)),
        ("sMOTA", ratio(s.smota)),
        ("CLR_F1", ratio(s.f1)),
        ("FP_per_frame", ratio(s.false_positives_per_frame)),
        ("MOTAL", ratio(s.motal)),
        ("MOTP_sum", motp_sum),
        ("CLR_TP", int(c.true_positives)),
        ("CLR_FN", int(c.false_negatives)),
        ("CLR_FP", int(c.false_positives)),
        ("IDSW", int(c.id_switches)),
        ("MT", int(c.mostly_tracked)),
        ("PT", int(c.partially_tracked)),
        ("ML", int(c.mostly_lost)),
        ("Frag", frag),
        ("CLR_Frames", int(c.frames)),
    ];
    fields.into_iter().map(|(name, value)| (name, value.into())).collect()
}

fn identity_values(c: &IdentityCounts) -> MetricValues {
    let s = c.finalize();
    let ratio = |x: f64| {
        if c.early_return { PyValue::Int(0) } else { PyValue::Float(x) }
    };
    [
        ("IDF1", ratio(s.idf1)),
        ("IDR", ratio(s.recall)),
        ("IDP", ratio(s.precision)),
        ("IDTP", int(c.true_positives)),
        ("IDFN", int(c.false_negatives)),
        ("IDFP", int(c.false_positives)),
    ]
    .into_iter()
    .map(|(name, value)| (name, value.into()))
    .collect()
}

/// TrackEval's results of `metrics` (one sequence or COMBINED) per metric computed, in
/// TrackEval's order: `("HOTA" | "CLEAR" | "Identity" | "Count", fields)`, each metric's
/// fields in its detailed-CSV order, HOTA's per-alpha fields as whole arrays.
pub fn results(metrics: &Metrics) -> Vec<(&'static str, MetricValues)> {
    let mut out = Vec::with_capacity(4);
    if let Some(h) = &metrics.hota {
        out.push(("HOTA", hota_values(h)));
    }
    if let Some(c) = &metrics.clear {
        out.push(("CLEAR", clear_values(c)));
    }
    if let Some(i) = &metrics.identity {
        out.push(("Identity", identity_values(i)));
    }
    let c = &metrics.count;
    let counts = [("Dets", c.tracker_dets), ("GT_Dets", c.gt_dets), ("IDs", c.tracker_ids), ("GT_IDs", c.gt_ids)];
    out.push(("Count", counts.into_iter().map(|(name, value)| (name, int(value).into())).collect()));
    out
}

/// Every detailed-CSV column of `metrics` (HOTA, CLEAR, Identity, Count), with its value:
/// [`results`] with each array as one column per alpha and its mean (`___AUC`).
fn detailed_fields(metrics: &Metrics) -> Vec<(String, PyValue)> {
    let mut out = Vec::new();
    for (_, values) in results(metrics) {
        for (name, value) in values {
            match value {
                TrackEvalValue::Int(i) => out.push((name.to_string(), PyValue::Int(i))),
                TrackEvalValue::Float(x) => out.push((name.to_string(), PyValue::Float(x))),
                TrackEvalValue::Alphas(values) => {
                    for (label, &value) in hota::alpha_labels().iter().zip(&values) {
                        out.push((format!("{name}___{label}"), PyValue::Float(value)));
                    }
                    out.push((format!("{name}___AUC"), PyValue::Float(hota::mean(&values))));
                }
            }
        }
    }
    out
}

/// TrackEval's `default_order` of the summary fields.
const SUMMARY_ORDER: [&str; 39] = [
    "HOTA",
    "DetA",
    "AssA",
    "DetRe",
    "DetPr",
    "AssRe",
    "AssPr",
    "LocA",
    "OWTA",
    "HOTA(0)",
    "LocA(0)",
    "HOTALocA(0)",
    "MOTA",
    "MOTP",
    "MODA",
    "CLR_Re",
    "CLR_Pr",
    "MTR",
    "PTR",
    "MLR",
    "CLR_TP",
    "CLR_FN",
    "CLR_FP",
    "IDSW",
    "MT",
    "PT",
    "ML",
    "Frag",
    "sMOTA",
    "IDF1",
    "IDR",
    "IDP",
    "IDTP",
    "IDFN",
    "IDFP",
    "Dets",
    "GT_Dets",
    "IDs",
    "GT_IDs",
];

/// The fields `names` of `metrics` (those computed), with the values of [`fields`], the
/// one place that maps TrackEval's field names to values.
fn summary(metrics: &Metrics, names: &[&'static str]) -> Vec<(&'static str, Summary)> {
    let all = fields(metrics);
    names
        .iter()
        .filter_map(|name| all.iter().find(|(n, _)| n == name))
        .map(|&(name, value)| {
            let value = match value {
                FieldValue::Float(x) => Summary::Percent(x),
                FieldValue::Integer(i) => Summary::Integer(i as i64),
            };
            (name, value)
        })
        .collect()
}

/// The summary fields of `metrics` as TrackEval prints them, in `default_order`.
fn summary_fields(metrics: &Metrics) -> Vec<(&'static str, String)> {
    summary(metrics, &SUMMARY_ORDER).into_iter().map(|(name, value)| (name, value.text())).collect()
}

use mottrack_core::names::{csv_field, csv_name};

/// A row as Python's `csv.writer` writes it (fields quoted only when they must be), the
/// first field a name when `named` (formulas neutralised: [`csv_name`]).
fn csv_row<'a>(out: &mut String, fields: impl IntoIterator<Item = &'a str>, delimiter: char, named: bool) {
    for (i, field) in fields.into_iter().enumerate() {
        if i > 0 {
            out.push(delimiter);
        }
        let text = if i == 0 && named { csv_name(field, delimiter) } else { csv_field(field, delimiter) };
        out.push_str(&text);
    }
    out.push_str("\r\n");
}

/// `pedestrian_summary.txt` of one tracker.
fn summary_txt(tracker: &TrackerResult) -> String {
    let fields = summary_fields(&tracker.combined);
    let mut out = String::new();
    csv_row(&mut out, fields.iter().map(|(name, _)| *name), ' ', false);
    csv_row(&mut out, fields.iter().map(|(_, value)| value.as_str()), ' ', false);
    out
}

/// `pedestrian_detailed.csv` of one tracker.
fn detailed_csv(tracker: &TrackerResult) -> String {
    let combined = detailed_fields(&tracker.combined);
    let mut out = String::new();
    csv_row(&mut out, std::iter::once("seq").chain(combined.iter().map(|(name, _)| name.as_str())), ',', false);
    let mut row = |name: &str, fields: &[(String, PyValue)]| {
        let values: Vec<String> = fields.iter().map(|(_, v)| v.to_python_string()).collect();
        csv_row(&mut out, std::iter::once(name).chain(values.iter().map(String::as_str)), ',', true);
    };
    for sequence in &tracker.sequences {
        row(&sequence.name, &detailed_fields(&sequence.metrics));
    }
    row("COMBINED", &combined);
    out
}

/// Writes `DIR/<tracker>/pedestrian_summary.txt` and `pedestrian_detailed.csv` for every
/// tracker whose sequences were all evaluated (both files hold COMBINED), each file
/// atomically. For a tracker that was not (a sequence failed), those two files of an earlier
/// evaluation are removed (regular files only), so that none is left to pass for this one's.
pub fn write(dir: &Path, evaluation: &Evaluation) -> Result<(), EvalError> {
    for tracker in evaluation.trackers.iter().filter(|t| !t.is_complete()) {
        for name in [SUMMARY_FILE, DETAILED_FILE] {
            let path = dir.join(&tracker.name).join(name);
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file()) {
                let _ = std::fs::remove_file(&path);
            }
        }
    }
    let files: Vec<(std::path::PathBuf, String)> = evaluation
        .trackers
        .iter()
        .filter(|t| t.is_complete())
        .flat_map(|t| {
            [
                (dir.join(&t.name).join(SUMMARY_FILE), summary_txt(t)),
                (dir.join(&t.name).join(DETAILED_FILE), detailed_csv(t)),
            ]
        })
        .collect();
    for (path, text) in files {
        mottrack_data::io::atomic::write_atomic(&path, text.as_bytes()).map_err(EvalError::Write)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quoting_is_minimal() {
        assert_eq!(csv_field("MOT16-02", ','), "MOT16-02");
        assert_eq!(csv_field("a,b", ','), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\"", ','), "\"say \"\"hi\"\"\"");
        let mut out = String::new();
        csv_row(&mut out, ["a", "b c"], ' ', false);
        assert_eq!(out, "a \"b c\"\r\n");
        let mut out = String::new();
        csv_row(&mut out, ["=1+1", "-1"], ',', true);
        assert_eq!(out, "\"'=1+1\",-1\r\n");
    }

    #[test]
    fn python_values_print_as_python_does() {
        assert_eq!(PyValue::Float(7.0).to_python_string(), "7.0");
        assert_eq!(PyValue::Int(7).to_python_string(), "7");
        assert_eq!(Summary::Percent(0.001012317975673132).text(), "0.10123");
        assert_eq!(Summary::Percent(1.0).text(), "100");
    }
}

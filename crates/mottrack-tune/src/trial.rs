//! One (config, sequence) job of a search: track the sequence, and score exactly the rows
//! `mottrack run` would write (the same formatting, read back by the evaluator's parser in
//! memory), so a trial's numbers are those of `mottrack run` + `mottrack eval`.

use crate::data::TuneSequence;
use crate::error::{Result, TuneError};
use crate::journal::{Fields, Scores};
use mottrack_eval::{MetricSet, Metrics, Workspace, evaluate_text};
use mottrack_track::config::TrackerConfig;
use mottrack_track::postprocess::result_text;
use mottrack_track::track_sequence;
use std::path::Path;

/// Tracks `sequence` with `config` and evaluates the result (all metric families).
pub fn score(sequence: &TuneSequence, config: &TrackerConfig, work: &mut Workspace) -> Result<Metrics> {
    let output = track_sequence(&sequence.detections, config, |_| {})
        .map_err(|e| trial_error(config, sequence, format!("{e:#}")))?;
    let (text, _) = result_text(&output.rows, config);
    let origin = Path::new(&sequence.name);
    evaluate_text(&sequence.gt, text.as_bytes(), origin, MetricSet::ALL, work)
        .map_err(|e| trial_error(config, sequence, e.to_string()))
}

fn trial_error(config: &TrackerConfig, sequence: &TuneSequence, reason: String) -> TuneError {
    TuneError::Trial { config: config.name.clone(), sequence: sequence.name.clone(), reason }
}

/// Every TrackEval field of `metrics` (counts as integers).
pub fn fields(metrics: &Metrics) -> Fields {
    mottrack_eval::report::fields(metrics)
        .into_iter()
        .map(|(name, value)| {
            let value = match value {
                mottrack_eval::report::FieldValue::Float(x) => serde_json::Value::from(x),
                mottrack_eval::report::FieldValue::Integer(n) => serde_json::Value::from(n),
            };
            (name.to_string(), value)
        })
        .collect()
}

/// Per-sequence metrics (in `names` order, which is sorted) and their COMBINED value.
pub fn scores(names: &[&str], per_sequence: &[Metrics]) -> Scores {
    let combined = Metrics::combine(per_sequence.iter());
    Scores {
        combined: fields(&combined),
        sequences: names.iter().zip(per_sequence).map(|(name, m)| (name.to_string(), fields(m))).collect(),
    }
}

/// A field as a number (`null`, TrackEval's NaN, is NaN).
pub fn value(fields: &Fields, name: &str) -> f64 {
    fields.get(name).and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN)
}

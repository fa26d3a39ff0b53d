//! One (config, sequence) job of a search: track the sequence, and score exactly the rows
//! `mottrack run` would write, as the evaluator would read them back (numbers rounded as
//! written, without the text), so a trial's numbers are those of `mottrack run` +
//! `mottrack eval`.

use crate::data::TuneSequence;
use crate::error::{Result, TrialFailure, TuneError};
use crate::journal::{Fields, Scores};
use mottrack_data::mot::parse::Row;
use mottrack_data::mot::rows::ResultRow;
use mottrack_eval::{MetricSet, Metrics, Workspace, evaluate_rows, evaluate_text};
use mottrack_track::config::TrackerConfig;
use mottrack_track::postprocess::{result_rows, result_text};
use mottrack_track::track_sequence_with_camera;
use std::path::Path;

/// Tracks `sequence` with `config` and evaluates the result (all metric families).
pub fn score(sequence: &TuneSequence, config: &TrackerConfig, work: &mut Workspace) -> Result<Metrics> {
    let output = track_sequence_with_camera(&sequence.detections, config, sequence.camera.clone(), |_| {})
        .map_err(|e| trial_error(config, sequence, TrialFailure::Track(e)))?;
    let origin = Path::new(&sequence.name);
    let scored = match as_read(&result_rows(&output.rows, config), sequence.gt.num_frames()) {
        Some(rows) => evaluate_rows(&sequence.gt, &rows, origin, MetricSet::ALL, work),
        // A row the reader would refuse: its error, from the text as `run` writes it.
        None => {
            let (text, _) = result_text(&output.rows, config);
            evaluate_text(&sequence.gt, text.as_bytes(), origin, MetricSet::ALL, work)
        }
    };
    scored.map_err(|e| trial_error(config, sequence, TrialFailure::Eval(e)))
}

/// The rows as the evaluator's reader returns `frame,id,x,y,w,h,1,-1,-1,-1` lines (class
/// `-1` from column 8, line numbers from 1), or `None` when it would refuse one (a frame
/// outside `1..=frames`, a non-finite box, an id it calls too large).
fn as_read(rows: &[ResultRow], frames: usize) -> Option<Vec<Row>> {
    rows.iter()
        .enumerate()
        .map(|(index, row)| {
            let b = row.tlwh;
            let fine = (1..=frames).contains(&(row.frame as usize))
                && (row.id as f64) < 9.0e15
                && [b.x, b.y, b.w, b.h].iter().all(|v| v.is_finite());
            fine.then(|| Row {
                frame: row.frame,
                id: row.id as i64,
                tlwh: b,
                class: -1,
                line: index as u32 + 1,
                considered: true,
            })
        })
        .collect()
}

fn trial_error(config: &TrackerConfig, sequence: &TuneSequence, reason: TrialFailure) -> TuneError {
    TuneError::Trial { config: config.name.clone(), sequence: sequence.name.clone(), reason: Box::new(reason) }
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

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_track::config::{BUILT_IN, VariantConfig};

    /// Every built-in, with and without interpolation, scores the same in memory as its
    /// result text read back by the evaluator's parser.
    #[test]
    fn rows_in_memory_score_as_the_written_text() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/synth");
        let work = &mut Workspace::new();
        for (name, _) in BUILT_IN {
            let variant = VariantConfig::built_in(name).unwrap();
            // The bundled identity camera motion, for the configs that compensate it.
            let cmc = root.join("../cmc");
            let found = mottrack_data::mot::sequences::with_gt(&root.join("train"), &[], None).unwrap();
            let npy =
                |s: &mottrack_data::mot::catalog::Sequence| root.join("detections").join(format!("{}.npy", s.name));
            let camera =
                |s: &mottrack_data::mot::catalog::Sequence| cmc.join(mottrack_data::mot::cmc::file_name(&s.name));
            let sequences = crate::data::load(&found, &npy, 128, variant.features(), Some(&camera), None).unwrap();
            let base = variant.config;
            for gap in [0, 20] {
                let mut config = base.clone();
                config.postprocess.interpolate_max_gap = gap;
                config.postprocess.interpolate_min_track_len = 2;
                for sequence in &sequences {
                    let output =
                        track_sequence_with_camera(&sequence.detections, &config, sequence.camera.clone(), |_| {})
                            .unwrap();
                    let (text, _) = result_text(&output.rows, &config);
                    let origin = Path::new(&sequence.name);
                    let from_text = evaluate_text(&sequence.gt, text.as_bytes(), origin, MetricSet::ALL, work).unwrap();
                    assert_eq!(
                        score(sequence, &config, work).unwrap(),
                        from_text,
                        "{name} gap {gap} {}",
                        sequence.name
                    );
                }
            }
        }
    }
}

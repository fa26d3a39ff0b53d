//! Detection scores that do not fit a config's confidence gate: the strictest score
//! threshold a detection must pass to start or extend a track (`detections.min_confidence`,
//! `detections.score_above`, a ByteTrack stage's high band `stages.N.track_thresh`), and per
//! (config, input) how many detections pass it, seen while the plan checks each input.

use mottrack_data::io::detections::DetectionRow;
use mottrack_track::config::{ScoreBand, StageConfig, TrackerConfig};

/// A config's confidence gate: `score >= threshold` (inclusive) or `score > threshold`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gate {
    /// The config key that sets it.
    pub(crate) key: String,
    pub(crate) threshold: f64,
    pub(crate) inclusive: bool,
}

impl Gate {
    /// The strictest gate of `config`, if it has one.
    pub(crate) fn of(config: &TrackerConfig) -> Option<Gate> {
        let detections = &config.detections;
        let mut gates = Vec::new();
        if detections.min_confidence.is_finite() {
            gates.push(Gate {
                key: "detections.min_confidence".into(),
                threshold: detections.min_confidence,
                inclusive: true,
            });
        }
        if let Some(above) = detections.score_above.0 {
            gates.push(Gate { key: "detections.score_above".into(), threshold: above, inclusive: false });
        }
        for (k, stage) in config.stages.iter().enumerate() {
            if let StageConfig::Byte { scores: ScoreBand::High, track_thresh, .. } = stage {
                gates.push(Gate {
                    key: format!("stages.{k}.track_thresh"),
                    threshold: *track_thresh,
                    inclusive: false,
                });
                break;
            }
        }
        gates.into_iter().reduce(|a, b| if b.threshold > a.threshold { b } else { a })
    }

    fn keeps(&self, score: f64) -> bool {
        if self.inclusive { score >= self.threshold } else { score > self.threshold }
    }
}

/// The scores of one input against one gate.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GateCount {
    pub(crate) kept: usize,
    pub(crate) total: usize,
    pub(crate) lowest: f64,
    pub(crate) highest: f64,
}

impl GateCount {
    pub(crate) fn new() -> Self {
        Self { kept: 0, total: 0, lowest: f64::INFINITY, highest: f64::NEG_INFINITY }
    }

    pub(crate) fn add(&mut self, gate: &Gate, row: &DetectionRow) {
        self.total += 1;
        self.kept += usize::from(gate.keeps(row.confidence));
        self.lowest = self.lowest.min(row.confidence);
        self.highest = self.highest.max(row.confidence);
    }

    /// Whether the gate keeps less than half of the detections, or (for a built-in config,
    /// whose gates are made for scores in [0, 1]) the scores leave [0, 1].
    pub(crate) fn misfits(&self, built_in: bool) -> bool {
        let outside = self.lowest < 0.0 || self.highest > 1.0;
        self.total > 0 && (2 * self.kept < self.total || (built_in && outside))
    }
}

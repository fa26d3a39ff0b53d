//! What a journal holds, in memory: the header describing a search, and its finished trials
//! with their scores (the `journal` module reads and writes them).

use serde::Serialize;
use std::collections::BTreeMap;

/// TrackEval field name to value (counts are JSON integers).
pub type Fields = serde_json::Map<String, serde_json::Value>;

/// Metrics of one configuration: COMBINED and per sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scores {
    /// Every field of the combined result.
    pub combined: Fields,
    /// Every field per sequence.
    pub sequences: BTreeMap<String, Fields>,
}

/// What a search is: two journals can be merged (or resumed) only when these agree.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// The journal's format: 2 (the one written), or 1 for a journal written by an older mottrack.
    pub mottrack_tune: u32,
    /// Where the space was read from.
    pub space_origin: String,
    /// The space file's text.
    pub space: String,
    /// The base config's text.
    pub base_config: String,
    /// `grid`, `random` or `tpe`.
    pub sampler: String,
    pub seed: u64,
    /// The tpe batch size.
    pub tpe_batch: u64,
    /// Objective labels (`HOTA`, `-IDSW`).
    pub objectives: Vec<String>,
    /// The tuning sequences, sorted.
    pub sequences: Vec<String>,
    /// This journal's shard `[index, count]`.
    pub shard: [u64; 2],
    /// The space's parameters (dotted paths) in the order of a trial's values (empty in a
    /// format-1 journal, whose trials name them).
    pub params: Vec<String>,
    /// The base config's scores on the tuning sequences (a check that the data are the same).
    pub base_scores: Scores,
}

impl Header {
    /// The first field in which `self` and `other` describe different searches (the shard
    /// index excepted when `ignore_shard_index`). The format is none: journals of one search
    /// in formats 1 and 2 resume and merge together (the parameters follow from the space).
    pub fn difference(&self, other: &Header, ignore_shard_index: bool) -> Option<&'static str> {
        if self.space != other.space {
            Some("search space")
        } else if self.base_config != other.base_config {
            Some("base config")
        } else if self.sampler != other.sampler {
            Some("sampler")
        } else if self.seed != other.seed {
            Some("seed")
        } else if self.sampler == "tpe" && self.tpe_batch != other.tpe_batch {
            Some("tpe batch size")
        } else if self.objectives != other.objectives {
            Some("objectives")
        } else if self.sequences != other.sequences {
            Some("tuning sequences")
        } else if self.shard[1] != other.shard[1] || (!ignore_shard_index && self.shard[0] != other.shard[0]) {
            Some("shard")
        } else if self.base_scores != other.base_scores {
            Some("data (the base config scores differently)")
        } else {
            None
        }
    }
}

/// One finished trial (serialised as a format-1 record).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialRecord {
    /// Trial id (0-based over the whole search).
    pub trial: u64,
    /// Dotted path to value.
    pub params: serde_json::Map<String, serde_json::Value>,
    #[serde(flatten)]
    pub scores: Scores,
}

//! What a config breaks: a value outside its unit's range, a rule on how parts fit together
//! ([`Rule`]), or a dotted parameter path that leads nowhere ([`PathError`]).

use super::units::Unit;
use mottrack_core::error::{excerpt, quote_str};

/// The longest config name accepted, in bytes (it is a folder name).
pub(super) const MAX_NAME_BYTES: usize = 100;

/// A rule a parsed config breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Rule {
    /// A numeric value outside its unit's range; `key` as the reader wrote it
    /// (`stages.0.iou_threshold (sort-iou)`, or the key given to `--set`), `value` as written
    /// there (`--set`) or as read.
    #[error("{}", out_of_range(key, value, unit))]
    OutOfRange { key: String, value: String, unit: Box<Unit> },
    #[error(
        "name {} must be a plain folder name (no '/', '\\', leading '.', control characters; at most {MAX_NAME_BYTES} bytes)",
        quote_str(name)
    )]
    Name { name: String },
    #[error("no [[stages]]: a tracker needs at least one association stage")]
    NoStages,
    #[error("stage {stage} ({kind}) compares appearance, but appearance.kind is \"none\"")]
    NeedsAppearance { stage: usize, kind: &'static str },
    #[error("stage {stage} ({kind}) needs a Mahalanobis gate, which this motion model has not")]
    NeedsMahalanobis { stage: usize, kind: &'static str },
    #[error(
        "stages.{stage}.inertia ({kind}) needs the observation history of motion.kind = \"ocsort\" or \"deepocsort\""
    )]
    InertiaNeedsOcsort { stage: usize, kind: &'static str },
    #[error("stage {stage} (ocr) needs the last observations of motion.kind = \"ocsort\" or \"deepocsort\"")]
    OcrNeedsOcsort { stage: usize },
    #[error("stage {stage} (sort-iou-reid) needs the float64 feature of appearance.kind = \"ema-trust\"")]
    NeedsTrustFeature { stage: usize },
    #[error("stage {stage} ({kind}) needs the track states of lifecycle.kind = \"bytetrack\"")]
    NeedsByteLifecycle { stage: usize, kind: &'static str },
    #[error("stage {stage} (byte-reid) needs a float64 EMA feature: appearance.kind = \"ema\" or \"ema-above\"")]
    NeedsEmaFeature { stage: usize },
    #[error("at most one memory stage")]
    SeveralMemoryStages,
    #[error("lifecycle.kind = \"bytetrack\" needs motion.kind = \"bytetrack\" or \"botsort\"")]
    ByteLifecycleMotion,
    #[error("output.tracks.activated and output.tracks.tracked need lifecycle.kind = \"bytetrack\"")]
    OutputTracksLifecycle,
    #[error("output.box = \"last-observation\" needs motion.kind = \"ocsort\" or \"deepocsort\"")]
    LastObservationMotion,
}

fn out_of_range(key: &str, value: &str, unit: &Unit) -> String {
    if unit.frames {
        format!("{key} = {value} must be from {} to {} frames", unit.range.low, unit.range.high)
    } else {
        format!("{key} = {value} is outside {} ({})", unit.range.describe(), unit.measures)
    }
}

/// A dotted parameter path (`--set`, tune spaces) that names no parameter of a config.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    #[error(
        "{} is not a parameter path (expected e.g. lifecycle.max_age or stages.overlap.max_distance)",
        quote_str(path)
    )]
    Malformed { path: String },
    #[error("unknown key {}: no {} {place} (keys there: {})", excerpt(path), quote_str(part), keys.join(", "))]
    UnknownKey { path: String, part: String, place: String, keys: Vec<String> },
    #[error("{} is an array of tables; name an entry by its kind or 0-based index, then a key", excerpt(path))]
    NoEntryNamed { path: String },
    #[error("{}: there is no {part} entry {index} (indices 0 to {})", excerpt(path), len.saturating_sub(1))]
    NoIndex { path: String, part: String, index: usize, len: usize },
    #[error("{}: no {part} entry has kind {} (kinds: {})", excerpt(path), quote_str(kind), kinds.join(", "))]
    NoKind { path: String, part: String, kind: String, kinds: Vec<String> },
    #[error("{}: several {part} entries have kind {}; use the index", excerpt(path), quote_str(kind))]
    SeveralKinds { path: String, part: String, kind: String },
    #[error("{} is a table; name one of its keys", excerpt(path))]
    Table { path: String },
    #[error("{}: nested lists are not parameters", excerpt(path))]
    NestedList { path: String },
    #[error("unknown key {}: {} is a value, not a table", excerpt(path), excerpt(prefix))]
    NotATable { path: String, prefix: String },
    #[error("empty parameter path")]
    Empty,
    /// A resolved path that no longer fits the document (a bug).
    #[error("{}: inconsistent path", excerpt(path))]
    Inconsistent { path: String },
}

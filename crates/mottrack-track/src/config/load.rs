//! Reading configs: TOML text (strictly, then validated), config files and the built-in
//! configs, each kept with the exact text it was read from; and why reading failed.

use super::ranges::{self, OutOfRange, Step};
use super::rules::{PathError, Rule};
use super::schema::TrackerConfig;
use super::units::Range;
use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_core::error::quote_str;
use mottrack_data::io::detections::Features;
use mottrack_data::mot::text::read_string;
use std::path::Path;

/// The built-in variants, (name, TOML text) of the files in `configs/`: the Deep SORT
/// family, then the peers in publication order (SORT, ByteTrack, OC-SORT, BoT-SORT, Deep
/// OC-SORT).
pub const BUILT_IN: [(&str, &str); 10] = [
    ("baseline", include_str!("../../../../configs/baseline.toml")),
    ("dice", include_str!("../../../../configs/dice.toml")),
    ("dice-memory", include_str!("../../../../configs/dice-memory.toml")),
    ("strongsort", include_str!("../../../../configs/strongsort.toml")),
    ("sort", include_str!("../../../../configs/sort.toml")),
    ("bytetrack", include_str!("../../../../configs/bytetrack.toml")),
    ("ocsort", include_str!("../../../../configs/ocsort.toml")),
    ("botsort", include_str!("../../../../configs/botsort.toml")),
    ("botsort-reid", include_str!("../../../../configs/botsort-reid.toml")),
    ("deepocsort", include_str!("../../../../configs/deepocsort.toml")),
];

/// The names of the built-in variants, in [`BUILT_IN`] order.
pub fn built_in_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(name, _)| *name).collect()
}

/// Why a config, or a parameter path into one, is invalid: one line naming the source and,
/// for TOML syntax and type errors, the line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A TOML syntax or type error at a place in the text (1-based line and column).
    #[error("{origin}:{line}:{column}: invalid tracker config: {message}")]
    Syntax { origin: String, line: usize, column: usize, message: String },
    /// A TOML error the parser gave no place for.
    #[error("{origin}: invalid tracker config: {message}")]
    Unplaced { origin: String, message: String },
    /// The text holds a NUL byte.
    #[error("invalid tracker config {origin}: binary data (a NUL byte), not a TOML file")]
    Binary { origin: String },
    /// A value outside its unit's range, at a place in the text.
    #[error("{origin}:{line}:{column}: invalid tracker config: {rule}")]
    OutOfRange { origin: String, line: usize, column: usize, rule: Rule },
    /// The config parsed but breaks one of [`TrackerConfig::validate`]'s rules.
    #[error("invalid tracker config {origin}: {rule}")]
    Invalid { origin: String, rule: Rule },
    /// A rule of [`TrackerConfig::validate`] (a value outside its range, parts that do not
    /// fit together).
    #[error(transparent)]
    Rule(Rule),
    /// A dotted parameter path that names no parameter of the document.
    #[error(transparent)]
    Path(PathError),
    /// No built-in config of that name.
    #[error("unknown variant {}; built-in variants are {}", quote_str(name), built_in_names().join(", "))]
    UnknownBuiltIn { name: String },
    /// The config file could not be read.
    #[error(transparent)]
    Read(#[from] InputError),
}

/// Why [`TrackerConfig::validate_located`] refused a config.
pub(super) enum Failure {
    Range(OutOfRange),
    Rule(Rule),
}

/// A config together with the exact text it was read from (copied into results folders):
/// a variant to run. Every tracker, Deep SORT's family and the peers SORT, ByteTrack and
/// OC-SORT alike, is such a config.
#[derive(Debug, Clone)]
pub struct VariantConfig {
    pub config: TrackerConfig,
    /// The TOML text as read.
    pub text: String,
}

impl TrackerConfig {
    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        if text.contains('\0') {
            return Err(ConfigError::Binary { origin: origin.to_string() });
        }
        let config: TrackerConfig = toml::from_str(text).map_err(|e| toml_error(&e, text, origin))?;
        config.validate_located().map_err(|failure| match failure {
            Failure::Range(range) => match place(text, &range.steps) {
                Some((line, column)) => {
                    ConfigError::OutOfRange { origin: origin.to_string(), line, column, rule: range.rule }
                }
                None => ConfigError::Invalid { origin: origin.to_string(), rule: range.rule },
            },
            Failure::Rule(rule) => ConfigError::Invalid { origin: origin.to_string(), rule },
        })?;
        Ok(config)
    }
}

/// The 1-based line and column of the value at `steps` in the TOML `text`.
fn place(text: &str, steps: &[Step]) -> Option<(usize, usize)> {
    let document = toml::de::DeTable::parse(text).ok()?;
    let mut table = document.get_ref();
    let mut span = None;
    let mut steps = steps.iter().peekable();
    while let Some(step) = steps.next() {
        let Step::Key(key) = step else { return None };
        let value = table.get(*key)?;
        let value = match (value.get_ref(), steps.peek()) {
            (toml::de::DeValue::Array(items), Some(Step::Index(index))) => {
                steps.next();
                items.get(*index)?
            }
            _ => value,
        };
        span = Some(value.span());
        match value.get_ref() {
            toml::de::DeValue::Table(inner) => table = inner,
            _ if steps.peek().is_none() => break,
            _ => return None,
        }
    }
    span.map(|span| line_column(text, span.start))
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    (line, String::from_utf8_lossy(&before[line_start..]).chars().count() + 1)
}

impl ConfigError {
    /// The message without the place: what was wrong, for callers that made the text
    /// themselves (`--set`, tune spaces) and name the place their own way.
    pub fn rule(&self) -> String {
        match self {
            Self::Syntax { message, .. } | Self::Unplaced { message, .. } => message.clone(),
            Self::Invalid { rule, .. } | Self::OutOfRange { rule, .. } => rule.to_string(),
            other => other.to_string(),
        }
    }
}

impl VariantConfig {
    /// The variant name (its results folder).
    pub fn name(&self) -> &str {
        &self.config.name
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether the tracker reads appearance features.
    pub fn needs_features(&self) -> bool {
        self.config.needs_features()
    }

    /// What the tracker reads of each detection's appearance feature.
    pub fn features(&self) -> Features {
        if self.config.needs_float64_features() {
            Features::Float64
        } else if self.needs_features() {
            Features::Float32
        } else {
            Features::None
        }
    }

    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let config = TrackerConfig::from_toml(text, origin)?;
        Ok(Self { config, text: text.to_string() })
    }

    /// The built-in variant called `name`.
    pub fn built_in(name: &str) -> Result<Self, ConfigError> {
        let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) else {
            return Err(ConfigError::UnknownBuiltIn { name: name.to_string() });
        };
        Self::from_toml(text, &format!("configs/{name}.toml (built in)"))
    }

    /// Whether this is a built-in config as shipped (its name and text are the built-in's):
    /// a config file that takes a built-in's name is not one.
    pub fn is_built_in(&self) -> bool {
        BUILT_IN.iter().any(|(name, text)| *name == self.name() && *text == self.text)
    }

    /// Reads a config file (binary data and lines over 1 MiB are refused as they are read,
    /// see [`mottrack_data::mot::text`]).
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let text = read_string(path, |e| format!("cannot read config: {e}"))?;
        Self::from_toml(&text, &path.shown())
    }
}

/// A TOML error as one line: `origin:line:col: message` (the 1-based position of the error's
/// span in `text`), the message cut to its first line and quoting at most a short excerpt.
fn toml_error(error: &toml::de::Error, text: &str, origin: &str) -> ConfigError {
    let message = error.message().lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join(" ");
    let message = if message.chars().count() > 200 {
        let head: String = message.chars().take(200).collect();
        format!("{head}...")
    } else {
        message
    };
    match error.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            ConfigError::Syntax { origin: origin.to_string(), line, column, message }
        }
        None => ConfigError::Unplaced { origin: origin.to_string(), message },
    }
}

/// One documented numeric key: its path (a stage key is `stages.<kind>.<key>`), range and
/// what it measures, with `(or "off")` when the value may be `"off"`.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyRange {
    pub key: String,
    pub range: Range,
    pub unit: String,
}

/// Every numeric key of the built-in configs with its range, in schema order, each key once:
/// the table of `docs/trackers.md`.
pub fn documented_ranges() -> Vec<KeyRange> {
    let mut keys: Vec<KeyRange> = Vec::new();
    for (name, text) in BUILT_IN {
        let config: TrackerConfig = toml::from_str(text).unwrap_or_else(|e| panic!("built-in {name}: {e}"));
        ranges::walk(&config, &mut |steps, kind, unit, or_off, _| {
            let key = ranges::display_key(steps, kind, true);
            if !keys.iter().any(|k| k.key == key) {
                let measures =
                    if or_off { format!("{} (or \"off\")", unit.measures) } else { unit.measures.to_string() };
                let at = keys.iter().rposition(|k| section(&k.key) == section(&key)).map_or(keys.len(), |i| i + 1);
                keys.insert(at, KeyRange { key, range: unit.range, unit: measures });
            }
            true
        });
    }
    let sections = ranges::sections();
    keys.sort_by_key(|k| sections.iter().position(|s| *s == section(&k.key)));
    keys
}

fn section(key: &str) -> &str {
    key.split('.').next().unwrap_or(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LifecycleConfig, MotionConfig};

    #[test]
    fn built_in_bytetrack_carries_the_reference_parameters() {
        let byte = VariantConfig::built_in("bytetrack").unwrap();
        assert_eq!(byte.config.motion, MotionConfig::ByteTrack { cmc: crate::config::CameraMotionSource::Off });
        assert_eq!(
            byte.config.lifecycle,
            LifecycleConfig::ByteTrack { max_time_lost: 30, birth_score: 0.7, duplicate_distance: 0.15 }
        );
        assert_eq!(byte.config.stages.len(), 3);
        let error = VariantConfig::built_in("nope").unwrap_err().to_string();
        assert!(error.contains("sort") && error.contains("baseline"), "{error}");
    }

    #[test]
    fn the_peers_are_the_built_ins_that_need_no_features() {
        let featureless: Vec<&str> = built_in_names()
            .into_iter()
            .filter(|name| !VariantConfig::built_in(name).unwrap().needs_features())
            .collect();
        assert_eq!(featureless, ["sort", "bytetrack", "ocsort", "botsort"], "the peers, in publication order");
    }
}

//! Choosing the tracker configs of a run: built-in variant names (from
//! [`crate::config::built_in_names`]: the engine's configs and the peers; `all` for
//! every one), and `--set key=value` changes.
//!
//! A change works on the TOML value, not on the config struct, so it follows whatever the
//! config schema is: the config text is parsed, the dotted key is set through
//! [`crate::config::set_parameter`] (the one owner of dotted paths: `detections.min_confidence`,
//! `stages.memory.max_age` or `stages.2.max_age`, `lifecycle.max_time_lost`; the key must exist;
//! a whole number may replace a float), the result is parsed and validated as a
//! [`VariantConfig`] again, and the changed copy gets a new name, `<name>+<key>=<value>`
//! (last key segment), which its `config.toml` records.

use crate::config::{ConfigError, Rule, VariantConfig, built_in_names, parameter, set_parameter, unit_at};
use mottrack_core::error::{QUOTE_CHARS, excerpt, quote_str};
use mottrack_data::mot::suggest::{did_you_mean, nearest};

/// The word that means every built-in variant.
pub const ALL: &str = "all";

/// Why a variant could not be chosen or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariantError {
    /// No built-in variant of that name.
    #[error("unknown variant {}{}; built-in variants are {} (or all)", quote_str(name), did_you_mean(suggestions), built_in_names().join(", "))]
    Unknown { name: String, suggestions: Vec<String> },
    /// A `--set` argument without `=` (the argument).
    #[error("--set {}: expected KEY=VALUE, e.g. --set stages.memory.max_age=90", quote_str(assignment))]
    Syntax { assignment: String },
    /// The key does not exist in the config.
    #[error("--set {}: {config} has no such key: {reason}", excerpt(assignment))]
    NoSuchKey {
        assignment: String,
        config: String,
        /// What the path lookup said (the keys where it stopped).
        reason: Box<ConfigError>,
    },
    /// The value is outside the range of the key's unit in that config.
    #[error("--set {}: {config}: {rule}", excerpt(assignment))]
    OutOfRange { assignment: String, config: String, rule: Box<Rule> },
    /// The changed config does not deserialise or validate.
    #[error("--set {}: {}", excerpt(assignment), invalid_detail(assignment, key, config, expected, found, reason))]
    Invalid {
        assignment: String,
        key: String,
        config: String,
        /// The TOML type the key held and the type given.
        expected: &'static str,
        found: &'static str,
        /// What the config reader said.
        reason: Box<ConfigError>,
    },
    /// A value that is no number (`nan`), or no whole number (`inf`, `1.5`) for a key that
    /// holds one.
    #[error(
        "--set {}: {key} of {config} takes {wanted}; {} is not one",
        excerpt(assignment), excerpt(assignment.split_once('=').map_or("", |(_, raw)| raw.trim()))
    )]
    NotANumber {
        assignment: String,
        key: String,
        config: String,
        /// `a whole number in 0..=10000 (frames)`.
        wanted: String,
    },
    /// A `kind` changed by `--set`, whose section's other keys are the old kind's.
    #[error(
        "--set {}: {section} of {config} is of kind {old:?} with that kind's keys ({}), and kind {} takes other keys \
         ({}); --set changes one key: to change a kind, write the whole section in a config file \
         (mottrack config show {config} > my.toml, edit {section}, run --config my.toml)",
        excerpt(assignment), keys.join(", "), quote_str(kind_change(assignment).1), reason.rule(),
        section = excerpt(kind_change(assignment).0)
    )]
    KindChange {
        assignment: String,
        config: String,
        old: String,
        /// The section's keys besides `kind`.
        keys: Vec<String>,
        /// What the config reader said.
        reason: Box<ConfigError>,
    },
    /// A config could not be read or, changed, read back.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A config's TOML text could not be parsed.
    #[error("config {config}: {}", .reason.to_string().replace('\n', " "))]
    TomlRead { config: String, reason: toml::de::Error },
    /// A changed config could not be written as TOML.
    #[error("config {config}: {reason}")]
    TomlWrite { config: String, reason: toml::ser::Error },
}

/// `KEY of CONFIG: RULE`, with the types when the reader refused the value's type or form.
/// The reader's words may repeat the value (`invalid type: string "..."`): a long value is
/// shortened there as [`excerpt`] shortens it.
fn invalid_detail(
    assignment: &str,
    key: &str,
    config: &str,
    expected: &str,
    found: &str,
    reason: &ConfigError,
) -> String {
    let detail = match reason {
        ConfigError::Invalid { rule, .. } | ConfigError::OutOfRange { rule, .. } => {
            format!("{key} of {config}: {rule}")
        }
        other => format!("{key} of {config} {}: {}", type_note(expected, found), other.rule()),
    };
    let raw = assignment.split_once('=').map_or("", |(_, raw)| raw.trim());
    if raw.chars().count() > QUOTE_CHARS { detail.replace(raw, &excerpt(raw)) } else { detail }
}

fn type_note(expected: &str, found: &str) -> String {
    let article = |t: &str| if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    if expected == found {
        format!("cannot be that {found}")
    } else {
        format!("holds {} {expected}, not {} {found}", article(expected), article(found))
    }
}

/// The section (`stages.0`) and the new kind of a `SECTION.kind=KIND` assignment.
fn kind_change(assignment: &str) -> (&str, &str) {
    let (key, kind) = assignment.split_once('=').unwrap_or((assignment, ""));
    // `kind="memory"` is the TOML string memory, as `kind=memory` is.
    let kind = kind.trim();
    let unquoted = ['"', '\''].iter().find_map(|&q| kind.strip_prefix(q).and_then(|k| k.strip_suffix(q)));
    (key.trim().strip_suffix(".kind").unwrap_or(key), unquoted.unwrap_or(kind))
}

/// What a number key takes when `value` (a float) is no number, or no whole number for an
/// integer key (`a whole number in 0..=10000 (frames)`), or a whole number in its range
/// written as a float (`1e3`); `None` when `value` is fine there, or is out of the key's range
/// (told by the range check).
fn not_a_number(old: &toml::Value, value: &toml::Value, unit: Option<&crate::config::Unit>) -> Option<String> {
    let number = value.as_float()?;
    let whole = old.is_integer();
    let range = unit.map(|u| format!(" in {} ({})", u.range.describe(), u.measures)).unwrap_or_default();
    if whole && number.is_finite() && number.fract() == 0.0 {
        return unit.is_none_or(|u| u.range.contains(number)).then(|| {
            format!("a whole number{range} written as an integer, without a fraction or exponent ({number})")
        });
    }
    if !number.is_nan() && !(whole && (!number.is_finite() || number.fract() != 0.0)) {
        return None;
    }
    Some(format!("{}{range}", if whole { "a whole number" } else { "a number" }))
}

/// The value of `raw`, an integer that TOML refuses only for being too long for its 64 bits
/// (`99999999999999999999`), as a float: an optional sign, no leading zero, an underscore
/// only between two digits (`05`, `_5`, `1_0_`, `1__0` are no TOML integers, whatever size).
fn long_integer(raw: &str) -> Option<f64> {
    let digits = raw.strip_prefix(['-', '+']).unwrap_or(raw);
    let groups_ok = digits.split('_').all(|group| !group.is_empty() && group.bytes().all(|b| b.is_ascii_digit()));
    let leading_zero = digits.len() > 1 && digits.starts_with('0');
    (groups_ok && !leading_zero).then(|| raw.replace('_', "").parse::<f64>().ok()).flatten()
}

/// The keys besides `kind` of the section that `key` (ending in `kind`) is in: a table, or an
/// entry of an array of tables named by index or kind (`stages.0`, `stages.cascade`).
fn other_keys(root: &toml::Table, key: &[String]) -> Option<Vec<String>> {
    let mut table = root;
    let mut parts = key[..key.len().checked_sub(1)?].iter();
    while let Some(part) = parts.next() {
        table = match table.get(part)? {
            toml::Value::Table(inner) => inner,
            toml::Value::Array(items) => {
                let selector = parts.next()?;
                let found = match selector.parse::<usize>() {
                    Ok(index) => items.get(index),
                    Err(_) => items.iter().find(|item| item.get("kind").and_then(|k| k.as_str()) == Some(selector)),
                };
                found?.as_table()?
            }
            _ => return None,
        };
    }
    Some(table.keys().filter(|k| *k != "kind").cloned().collect())
}

/// The built-in configs named in `names` (`all` = every one), in order, without repeats.
pub fn built_in(names: &[String]) -> Result<Vec<VariantConfig>, VariantError> {
    let mut chosen: Vec<&str> = Vec::new();
    for name in names {
        let expanded: Vec<&str> = if name.eq_ignore_ascii_case(ALL) {
            built_in_names()
        } else if let Some(known) = built_in_names().into_iter().find(|n| n == name) {
            vec![known]
        } else {
            return Err(VariantError::Unknown { name: name.clone(), suggestions: nearest(name, built_in_names()) });
        };
        for name in expanded {
            if !chosen.contains(&name) {
                chosen.push(name);
            }
        }
    }
    chosen.into_iter().map(|name| VariantConfig::built_in(name).map_err(VariantError::Config)).collect()
}

/// One `--set KEY=VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The argument as given.
    pub text: String,
    /// The dotted key, split.
    pub key: Vec<String>,
    /// The value as written.
    pub raw: String,
    /// The value as TOML (a bare word that is not TOML is a string: `off`).
    pub value: toml::Value,
}

impl Assignment {
    /// Parses `KEY=VALUE`.
    pub fn parse(text: &str) -> Result<Self, VariantError> {
        let Some((key, raw)) = text.split_once('=') else {
            return Err(VariantError::Syntax { assignment: text.to_string() });
        };
        let (key, raw) = (key.trim(), raw.trim());
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(VariantError::Syntax { assignment: text.to_string() });
        }
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut table| table.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        Ok(Self {
            text: text.to_string(),
            key: key.split('.').map(str::to_string).collect(),
            raw: raw.to_string(),
            value,
        })
    }

    /// The dotted key.
    pub fn dotted(&self) -> String {
        self.key.join(".")
    }
}

/// `variant` with every assignment applied, renamed `<name>+<key>=<value>+...`.
pub fn apply(variant: &VariantConfig, assignments: &[Assignment]) -> Result<VariantConfig, VariantError> {
    if assignments.is_empty() {
        return Ok(variant.clone());
    }
    let config_name = variant.name().to_string();
    let mut root: toml::Table = toml::from_str(variant.text())
        .map_err(|reason| VariantError::TomlRead { config: config_name.clone(), reason })?;
    let mut name = config_name.clone();
    // The config as the assignments so far left it (units are looked up there).
    let mut current = variant.config.clone();
    for assignment in assignments {
        let dotted = assignment.dotted();
        let old = parameter(&root, &dotted).map_err(|reason| VariantError::NoSuchKey {
            assignment: assignment.text.clone(),
            config: config_name.clone(),
            reason: Box::new(reason),
        })?;
        let mut value = assignment.value.clone();
        if let (toml::Value::Float(_), toml::Value::Integer(i)) = (old, &value) {
            value = toml::Value::Float(*i as f64);
        }
        // An integer over 64 bits is no TOML (so taken as a bare word), but a number: its
        // range is told below. A quoted string of digits stays a string.
        if let (toml::Value::Integer(_) | toml::Value::Float(_), toml::Value::String(word)) = (old, &value)
            && *word == assignment.raw
            && let Some(number) = long_integer(word)
        {
            value = toml::Value::Float(number);
        }
        let unit = unit_at(&current, &dotted);
        if let (toml::Value::Integer(_), toml::Value::Float(_)) | (toml::Value::Float(_), toml::Value::Float(_)) =
            (old, &value)
            && let Some(wanted) = not_a_number(old, &value, unit.as_ref())
        {
            return Err(VariantError::NotANumber {
                assignment: assignment.text.clone(),
                key: dotted,
                config: config_name.clone(),
                wanted,
            });
        }
        // The section's kind and its other keys, before the change.
        let old_kind = (assignment.key.last().map(String::as_str) == Some("kind"))
            .then(|| old.as_str().map(str::to_string).zip(other_keys(&root, &assignment.key)))
            .flatten();
        let (expected, found) = (old.type_str(), value.type_str());
        let number = match value {
            toml::Value::Integer(i) => Some(i as f64),
            toml::Value::Float(f) => Some(f),
            _ => None,
        };
        if let (Some(number), Some(unit)) = (number, unit)
            && !unit.range.contains(number)
        {
            return Err(VariantError::OutOfRange {
                assignment: assignment.text.clone(),
                config: config_name.clone(),
                rule: Box::new(Rule::OutOfRange { key: dotted, value: excerpt(&assignment.raw), unit: Box::new(unit) }),
            });
        }
        set_parameter(&mut root, &dotted, value).map_err(|reason| VariantError::NoSuchKey {
            assignment: assignment.text.clone(),
            config: config_name.clone(),
            reason: Box::new(reason),
        })?;
        let text =
            toml::to_string(&root).map_err(|reason| VariantError::TomlWrite { config: config_name.clone(), reason })?;
        match VariantConfig::from_toml(&text, &config_name) {
            Ok(changed) => current = changed.config,
            // The text is ours: its line numbers mean nothing to the user (`rule()` drops them).
            Err(reason) => {
                if let (Some((old, keys)), Some(new)) = (&old_kind, assignment.value.as_str())
                    && old != new
                    && matches!(reason, ConfigError::Syntax { .. } | ConfigError::Unplaced { .. })
                    && !reason.rule().contains("unknown variant")
                {
                    return Err(VariantError::KindChange {
                        assignment: assignment.text.clone(),
                        config: config_name.clone(),
                        old: old.clone(),
                        keys: keys.clone(),
                        reason: Box::new(reason),
                    });
                }
                return Err(VariantError::Invalid {
                    assignment: assignment.text.clone(),
                    key: dotted,
                    config: config_name.clone(),
                    expected,
                    found,
                    reason: Box::new(reason),
                });
            }
        }
        let last = assignment.key.last().map_or("", String::as_str);
        name = format!("{name}+{last}={}", assignment.raw);
    }
    root.insert("name".to_string(), toml::Value::String(name.clone()));
    let body =
        toml::to_string(&root).map_err(|reason| VariantError::TomlWrite { config: config_name.clone(), reason })?;
    let changes: Vec<&str> = assignments.iter().map(|a| a.text.as_str()).collect();
    let mut text = format!("# {config_name} with --set {}\n{body}", changes.join(" --set "));
    if !text.ends_with('\n') {
        text.push('\n');
    }
    VariantConfig::from_toml(&text, &name).map_err(VariantError::Config)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(variant: &VariantConfig) -> &crate::config::TrackerConfig {
        &variant.config
    }

    #[test]
    fn all_expands_to_every_built_in_variant() {
        let chosen = built_in(&["all".into(), "dice".into()]).unwrap();
        let names: Vec<&str> = chosen.iter().map(VariantConfig::name).collect();
        assert_eq!(names, built_in_names());
        assert!(names.contains(&"sort") && names.contains(&"strongsort"), "{names:?}");
        let error = built_in(&["basline".into()]).unwrap_err().to_string();
        assert!(error.contains("did you mean baseline"), "{error}");
    }

    #[test]
    fn set_changes_a_copy_under_a_new_name() {
        let memory = VariantConfig::built_in("dice-memory").unwrap();
        let set = Assignment::parse("stages.memory.max_age=90").unwrap();
        let changed = apply(&memory, &[set]).unwrap();
        assert_eq!(changed.name(), "dice-memory+max_age=90");
        assert!(changed.text().contains("max_age = 90"), "{}", changed.text());
        let reread = VariantConfig::from_toml(changed.text(), "x").unwrap();
        assert_eq!(engine(&reread), engine(&changed));
        let text = changed.text().to_string();
        let table: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(parameter(&table, "stages.memory.max_age").unwrap().as_integer(), Some(90));
        assert_eq!(parameter(&table, "lifecycle.max_age").unwrap().as_integer(), Some(30), "only the memory's");
        let set = Assignment::parse("stages.2.max_cosine_distance=0.3").unwrap();
        assert!(apply(&memory, &[set]).is_ok());
        let set = Assignment::parse("stages.memory.max_cosine_distance=off").unwrap();
        assert!(apply(&memory, &[set]).is_ok());
        let set = Assignment::parse("stages.overlap.max_distance=1").unwrap();
        let changed = apply(&memory, &[set]).unwrap();
        let table: toml::Table = toml::from_str(changed.text()).unwrap();
        assert_eq!(parameter(&table, "stages.overlap.max_distance").unwrap().as_float(), Some(1.0));
    }

    #[test]
    fn set_works_on_peer_configs() {
        let byte = VariantConfig::built_in("bytetrack").unwrap();
        let changed = apply(&byte, &[Assignment::parse("stages.0.match_thresh=0.8").unwrap()]).unwrap();
        assert_eq!(changed.name(), "bytetrack+match_thresh=0.8");
        let crate::config::StageConfig::Byte { match_thresh, .. } = &changed.config.stages[0] else {
            panic!("a byte stage")
        };
        assert_eq!(*match_thresh, 0.8);
        let error = apply(&byte, &[Assignment::parse("stages.0.match_threshh=5").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("bytetrack has no such key") && error.contains("match_thresh"), "{error}");
        // SORT is an engine config: its keys are the engine's.
        let sort = VariantConfig::built_in("sort").unwrap();
        let changed = apply(&sort, &[Assignment::parse("lifecycle.max_age=5").unwrap()]).unwrap();
        assert_eq!(changed.name(), "sort+max_age=5");
        assert_eq!(changed.config.lifecycle, crate::config::LifecycleConfig::Sort { max_age: 5, min_hits: 3 });
    }

    fn set_error(variant: &str, assignment: &str) -> String {
        let variant = VariantConfig::built_in(variant).unwrap();
        apply(&variant, &[Assignment::parse(assignment).unwrap()]).unwrap_err().to_string()
    }

    #[test]
    fn set_of_nan_or_a_fraction_says_the_key_takes_a_number() {
        assert_eq!(
            set_error("baseline", "lifecycle.max_age=nan"),
            "--set lifecycle.max_age=nan: lifecycle.max_age of baseline takes a whole number in 0..=10000 (frames); \
             nan is not one"
        );
        for value in ["inf", "-inf", "1.5"] {
            let error = set_error("baseline", &format!("lifecycle.n_init={value}"));
            assert!(
                error.ends_with(&format!("takes a whole number in 1..=10000 (hits); {value} is not one")),
                "{error}"
            );
        }
        let error = set_error("baseline", "detections.min_confidence=nan");
        assert!(error.ends_with("takes a number in -1e9..=1e9 (or -inf: off) (score); nan is not one"), "{error}");
        // A whole number written as a float, or an integer over 64 bits, is told by the rule it breaks.
        assert_eq!(
            set_error("baseline", "lifecycle.max_age=1e3"),
            "--set lifecycle.max_age=1e3: lifecycle.max_age of baseline takes a whole number in 0..=10000 (frames) \
             written as an integer, without a fraction or exponent (1000); 1e3 is not one"
        );
        assert!(set_error("baseline", "lifecycle.max_age=30.0").contains("(frames) written as an integer"));
        for value in ["99999999999999999999", "-99999999999999999999", "1e30"] {
            let error = set_error("baseline", &format!("lifecycle.max_age={value}"));
            assert!(error.starts_with(&format!("--set lifecycle.max_age={value}: baseline: lifecycle.max_age = ")));
            assert!(error.ends_with(" must be from 0 to 10000 frames"), "{error}");
        }
        let quoted = set_error("baseline", "lifecycle.max_age=\"99999999999999999999\"");
        assert!(quoted.contains("holds an integer, not a string"), "{quoted}");
        let error = set_error("dice-memory", "stages.memory.max_age=99999999999999999999");
        assert!(
            error.ends_with("stages.memory.max_age = 99999999999999999999 must be from 0 to 10000 frames"),
            "{error}"
        );
        let error = set_error("baseline", "detections.min_confidence=99_999_999_999_999_999_999");
        assert!(error.contains("detections.min_confidence = 99_999_999_999_999_999_999 is outside"), "{error}");
        // Only an integer TOML refuses for its size alone is a number: these are bare words.
        for value in ["05", "_5", "1_0_", "1__0", "007", "-05", "+_5", "0_5"] {
            for (key, kind) in [("lifecycle.max_age", "an integer"), ("detections.min_confidence", "a float")] {
                let error = set_error("baseline", &format!("{key}={value}"));
                assert!(error.contains(&format!("holds {kind}, not a string")), "{value}: {error}");
            }
        }
        let baseline = VariantConfig::built_in("baseline").unwrap();
        assert!(apply(&baseline, &[Assignment::parse("detections.min_confidence=-inf").unwrap()]).is_ok());
        assert!(apply(&baseline, &[Assignment::parse("lifecycle.max_age=5").unwrap()]).is_ok());
    }

    #[test]
    fn set_of_a_kind_says_the_other_keys_are_the_old_kinds() {
        let fix = "--set changes one key: to change a kind, write the whole section in a config file \
                   (mottrack config show baseline > my.toml, edit";
        assert_eq!(
            set_error("baseline", "stages.0.kind=overlap"),
            format!(
                "--set stages.0.kind=overlap: stages.0 of baseline is of kind \"cascade\" with that kind's keys \
                 (cascade_depth, gating_threshold, max_cosine_distance, solver), and kind \"overlap\" takes other keys \
                 (unknown field `cascade_depth`, expected one of `metric`, `max_distance`, `solver`); {fix} stages.0, \
                 run --config my.toml)"
            )
        );
        let error = set_error("baseline", "stages.cascade.kind=overlap");
        assert!(
            error.contains("stages.cascade of baseline is of kind \"cascade\" with that kind's keys (cascade_depth")
        );
        let error = set_error("baseline", "motion.kind=ocsort");
        assert!(error.contains("and kind \"ocsort\" takes other keys (missing field `ratio_epsilon`)"), "{error}");
        let quoted = set_error("baseline", "motion.kind=\"ocsort\"");
        assert!(quoted.contains("and kind \"ocsort\" takes other keys"), "{quoted}");
        assert!(error.contains(&format!("{fix} motion, run --config my.toml)")), "{error}");
        let error = set_error("baseline", "lifecycle.kind=bytetrack");
        assert!(
            error.contains("lifecycle of baseline is of kind \"deepsort\" with that kind's keys (max_age, n_init)")
        );
        // An unknown kind, or one that breaks a rule, is told as before.
        let error = set_error("baseline", "motion.kind=xyz");
        assert!(error.contains("unknown variant `xyz`") && !error.contains("to change a kind"), "{error}");
        let error = set_error("baseline", "motion.kind=botsort");
        assert!(error.contains("needs a Mahalanobis gate") && !error.contains("to change a kind"), "{error}");
    }

    #[test]
    fn set_names_a_missing_key_or_a_wrong_type() {
        let memory = VariantConfig::built_in("dice-memory").unwrap();
        let error = apply(&memory, &[Assignment::parse("stages.memory.max_agee=90").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("dice-memory has no such key") && error.contains("max_age"), "{error}");
        let error = apply(&memory, &[Assignment::parse("nope.x=1").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("at the top"), "{error}");
        let error = apply(&memory, &[Assignment::parse("stages.tracking.x=1").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("kinds: cascade, overlap, memory"), "{error}");
        let error =
            apply(&memory, &[Assignment::parse("stages.memory.max_age=soon").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("stages.memory.max_age of dice-memory holds an integer, not a string"), "{error}");
        assert!(Assignment::parse("novalue").is_err());
    }
}

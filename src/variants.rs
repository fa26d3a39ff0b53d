//! Choosing the tracker configs of a run: built-in variant names (from
//! [`crate::track::config::BUILT_IN`], `all` for every one), and `--set key=value` changes.
//!
//! A change works on the TOML value, not on the config struct, so it follows whatever the
//! config schema is: the config text is parsed, the dotted key is set (it must exist; a whole
//! number may replace a float), the result is deserialised and validated as a
//! [`TrackerConfig`] again, and the changed copy gets a new name, `<name>+<key>=<value>`
//! (last key segment), which its `config.toml` records.

use crate::mot::suggest::{did_you_mean, nearest};
use crate::track::config::{BUILT_IN, LoadedConfig, TrackerConfig};

/// The word that means every built-in variant.
pub const ALL: &str = "all";

/// Why a variant could not be chosen or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariantError {
    /// No built-in variant of that name.
    #[error("unknown variant {name:?}{}; built-in variants are {} (or all)", did_you_mean(suggestions), built_in_names().join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
        /// Nearest names.
        suggestions: Vec<String>,
    },
    /// A `--set` argument without `=`.
    #[error("--set {0:?}: expected KEY=VALUE, e.g. --set memory.memory_max_age=90")]
    Syntax(String),
    /// The key does not exist in the config.
    #[error("--set {assignment}: {config} has no key {key}{}", keys_hint(section, keys))]
    NoSuchKey {
        /// The whole argument.
        assignment: String,
        /// The config's name.
        config: String,
        /// The dotted key.
        key: String,
        /// The table where the lookup stopped (`memory`, or empty for the top level).
        section: String,
        /// The keys that table has.
        keys: Vec<String>,
    },
    /// The changed config does not deserialise or validate.
    #[error("--set {assignment}: {detail}")]
    Invalid {
        /// The whole argument.
        assignment: String,
        /// The key, the config, the type it held and the type given, and what the config
        /// reader said.
        detail: String,
    },
    /// A config file could not be read (the reader's message).
    #[error("{0}")]
    Config(String),
}

fn keys_hint(section: &str, keys: &[String]) -> String {
    let place = if section.is_empty() { "the top level".to_string() } else { format!("[{section}]") };
    format!(" (the keys of {place} are {})", keys.join(", "))
}

fn type_note(expected: &str, found: &str) -> String {
    let article = |t: &str| if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    if expected == found {
        format!("cannot be that {found}")
    } else {
        format!("holds {} {expected}, not {} {found}", article(expected), article(found))
    }
}

/// The built-in variant names, in `BUILT_IN` order.
pub fn built_in_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(name, _)| *name).collect()
}

/// The built-in configs named in `names` (`all` = every one), in order, without repeats.
pub fn built_in(names: &[String]) -> Result<Vec<LoadedConfig>, VariantError> {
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
    chosen
        .into_iter()
        .map(|name| TrackerConfig::built_in(name).map_err(|e| VariantError::Config(format!("{e:#}"))))
        .collect()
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
        let Some((key, raw)) = text.split_once('=') else { return Err(VariantError::Syntax(text.to_string())) };
        let (key, raw) = (key.trim(), raw.trim());
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(VariantError::Syntax(text.to_string()));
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

/// `loaded` with every assignment applied, renamed `<name>+<key>=<value>+...`.
pub fn apply(loaded: &LoadedConfig, assignments: &[Assignment]) -> Result<LoadedConfig, VariantError> {
    if assignments.is_empty() {
        return Ok(loaded.clone());
    }
    let config_name = loaded.config.name.clone();
    let mut root: toml::Table =
        toml::from_str(&loaded.text).map_err(|e| VariantError::Config(format!("config {config_name}: {e}")))?;
    let mut name = config_name.clone();
    for assignment in assignments {
        let (last, parents) = assignment.key.split_last().expect("a key has at least one segment");
        let mut table = &mut root;
        let mut section = Vec::new();
        for part in parents {
            let keys: Vec<String> = table.keys().cloned().collect();
            match table.get_mut(part) {
                Some(toml::Value::Table(inner)) => table = inner,
                _ => {
                    return Err(no_such_key(assignment, &config_name, &section, keys));
                }
            }
            section.push(part.clone());
        }
        let Some(old) = table.get(last) else {
            return Err(no_such_key(assignment, &config_name, &section, table.keys().cloned().collect()));
        };
        let mut value = assignment.value.clone();
        if let (toml::Value::Float(_), toml::Value::Integer(i)) = (old, &value) {
            value = toml::Value::Float(*i as f64);
        }
        let expected = old.type_str().to_string();
        let found = value.type_str().to_string();
        table.insert(last.clone(), value);
        let text = toml::to_string(&root).map_err(|e| VariantError::Config(e.to_string()))?;
        if let Err(error) = TrackerConfig::from_toml(&text, &config_name) {
            let message = format!("{:#}", error).replace(&format!("invalid tracker config {config_name}: "), "");
            return Err(VariantError::Invalid {
                assignment: assignment.text.clone(),
                detail: format!("{} of {config_name} {}: {message}", assignment.dotted(), type_note(&expected, &found)),
            });
        }
        name = format!("{name}+{last}={}", assignment.raw);
    }
    root.insert("name".to_string(), toml::Value::String(name.clone()));
    let body = toml::to_string(&root).map_err(|e| VariantError::Config(e.to_string()))?;
    let changes: Vec<&str> = assignments.iter().map(|a| a.text.as_str()).collect();
    let mut text = format!("# {config_name} with --set {}\n{body}", changes.join(" --set "));
    if !text.ends_with('\n') {
        text.push('\n');
    }
    let config = TrackerConfig::from_toml(&text, &name).map_err(|e| VariantError::Config(format!("{e:#}")))?;
    Ok(LoadedConfig { config, text })
}

fn no_such_key(assignment: &Assignment, config: &str, section: &[String], keys: Vec<String>) -> VariantError {
    let mut keys = keys;
    let wanted = assignment.key.get(section.len()).cloned().unwrap_or_default();
    let close = nearest(&wanted, keys.iter().map(String::as_str));
    if !close.is_empty() {
        keys = close.into_iter().chain(keys).collect();
        keys.dedup();
    }
    VariantError::NoSuchKey {
        assignment: assignment.text.clone(),
        config: config.to_string(),
        key: assignment.dotted(),
        section: section.join("."),
        keys,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_expands_to_every_built_in_variant() {
        let chosen = built_in(&["all".into(), "dice".into()]).unwrap();
        let names: Vec<&str> = chosen.iter().map(|c| c.config.name.as_str()).collect();
        assert_eq!(names, built_in_names());
        let error = built_in(&["basline".into()]).unwrap_err().to_string();
        assert!(error.contains("did you mean baseline"), "{error}");
    }

    #[test]
    fn set_changes_a_copy_under_a_new_name() {
        let memory = TrackerConfig::built_in("dice-memory").unwrap();
        let set = Assignment::parse("memory.memory_max_age=90").unwrap();
        let changed = apply(&memory, &[set]).unwrap();
        assert_eq!(changed.config.name, "dice-memory+memory_max_age=90");
        assert!(changed.text.contains("memory_max_age = 90"), "{}", changed.text);
        assert_eq!(TrackerConfig::from_toml(&changed.text, "x").unwrap(), changed.config);
        let set = Assignment::parse("memory.memory_max_cosine_distance=0.3").unwrap();
        assert!(apply(&memory, &[set]).is_ok());
        let set = Assignment::parse("memory.memory_max_cosine_distance=off").unwrap();
        assert!(apply(&memory, &[set]).is_ok());
        let set = Assignment::parse("overlap.max_distance=1").unwrap();
        assert_eq!(apply(&memory, &[set]).unwrap().config.overlap.max_distance, 1.0);
    }

    #[test]
    fn set_names_a_missing_key_or_a_wrong_type() {
        let memory = TrackerConfig::built_in("dice-memory").unwrap();
        let error = apply(&memory, &[Assignment::parse("memory.memory_max_agee=90").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("has no key memory.memory_max_agee") && error.contains("memory_max_age"), "{error}");
        let error = apply(&memory, &[Assignment::parse("nope.x=1").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("the top level"), "{error}");
        let error =
            apply(&memory, &[Assignment::parse("memory.memory_max_age=soon").unwrap()]).unwrap_err().to_string();
        assert!(error.contains("memory.memory_max_age of dice-memory holds an integer, not a string"), "{error}");
        assert!(Assignment::parse("novalue").is_err());
    }
}

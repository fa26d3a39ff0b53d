//! Dotted parameter paths into a parsed config document (see the module doc of
//! [`crate::config`]): every reader and writer of them (`--set`, `mottrack tune`) goes
//! through here, so a path means the same everywhere.

use super::ConfigError;

/// `return Err(ConfigError::Path(format!(...)))`.
macro_rules! fail {
    ($($arg:tt)*) => {
        return Err(ConfigError::Path(format!($($arg)*)))
    };
}

/// One step of a resolved parameter path: a table key or an array position.
enum Step {
    Key(String),
    Index(usize),
}

/// Resolves a dotted `path` (see the module doc) against a parsed config document into the
/// steps that reach an existing leaf value. Errors say which segment is missing and what is
/// there instead. Every reader and writer of parameter paths (`--set`, `mottrack tune`) goes
/// through here, so a path means the same everywhere.
fn route(document: &toml::Table, path: &str) -> Result<Vec<Step>, ConfigError> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        fail!("{path:?} is not a parameter path (expected e.g. lifecycle.max_age or stages.overlap.max_distance)");
    }
    let mut steps = Vec::new();
    let mut table = document;
    let mut i = 0;
    while i < parts.len() {
        let part = parts[i];
        let here = parts[..i].join(".");
        let Some(entry) = table.get(part) else {
            let place = if here.is_empty() { "at the top".to_string() } else { format!("in {here}") };
            let keys: Vec<&str> = table.keys().map(String::as_str).collect();
            fail!("unknown key {path}: no {part:?} {place} (keys there: {})", keys.join(", "));
        };
        steps.push(Step::Key(part.to_string()));
        i += 1;
        let value = match entry {
            toml::Value::Array(items) => {
                let Some(selector) = parts.get(i) else {
                    fail!("{path} is an array of tables; name an entry by its kind or 0-based index, then a key");
                };
                i += 1;
                let index = match selector.parse::<usize>() {
                    Ok(index) if index < items.len() => index,
                    Ok(index) => {
                        fail!(
                            "{path}: there is no {part} entry {index} (indices 0 to {})",
                            items.len().saturating_sub(1)
                        )
                    }
                    Err(_) => {
                        let found: Vec<usize> = (0..items.len())
                            .filter(|&k| items[k].get("kind").and_then(|v| v.as_str()) == Some(*selector))
                            .collect();
                        match found[..] {
                            [index] => index,
                            [] => {
                                let kinds: Vec<&str> =
                                    items.iter().filter_map(|item| item.get("kind").and_then(|v| v.as_str())).collect();
                                fail!("{path}: no {part} entry has kind {selector:?} (kinds: {})", kinds.join(", "))
                            }
                            _ => fail!("{path}: several {part} entries have kind {selector:?}; use the index"),
                        }
                    }
                };
                steps.push(Step::Index(index));
                &items[index]
            }
            other => other,
        };
        match value {
            toml::Value::Table(inner) => {
                if i == parts.len() {
                    fail!("{path} is a table; name one of its keys");
                }
                table = inner;
            }
            toml::Value::Array(_) => fail!("{path}: nested lists are not parameters"),
            _ if i == parts.len() => return Ok(steps),
            _ => fail!("unknown key {path}: {} is a value, not a table", parts[..i].join(".")),
        }
    }
    fail!("empty parameter path")
}

/// The parameter at a dotted `path` (see the module doc) of a parsed config document.
pub fn parameter<'a>(document: &'a toml::Table, path: &str) -> Result<&'a toml::Value, ConfigError> {
    let steps = route(document, path)?;
    let mut value: Option<&toml::Value> = None;
    for step in &steps {
        value = Some(match (value, step) {
            (None, Step::Key(key)) => &document[key.as_str()],
            (Some(toml::Value::Table(table)), Step::Key(key)) => &table[key.as_str()],
            (Some(toml::Value::Array(items)), Step::Index(index)) => &items[*index],
            _ => fail!("{path}: inconsistent path"),
        });
    }
    value.ok_or_else(|| ConfigError::Path("empty parameter path".into()))
}

/// Sets the parameter at a dotted `path` (see the module doc) in a parsed config document,
/// e.g. `set_parameter(&mut table, "stages.cascade.max_cosine_distance", 0.3.into())`. The
/// key must already exist (so a typo cannot add a new one); parse the result with
/// `TrackerConfig::deserialize` / [`TrackerConfig::from_toml`] to validate it.
pub fn set_parameter(document: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), ConfigError> {
    let steps = route(document, path)?;
    let (Some(Step::Key(first)), rest) = (steps.first(), &steps[1..]) else { fail!("empty parameter path") };
    let resolved = || ConfigError::Path(format!("{path}: inconsistent path"));
    let mut slot = document.get_mut(first.as_str()).ok_or_else(resolved)?;
    for step in rest {
        slot = match (slot, step) {
            (toml::Value::Table(table), Step::Key(key)) => table.get_mut(key.as_str()).ok_or_else(resolved)?,
            (toml::Value::Array(items), Step::Index(index)) => items.get_mut(*index).ok_or_else(resolved)?,
            _ => fail!("{path}: inconsistent path"),
        };
    }
    *slot = value;
    Ok(())
}

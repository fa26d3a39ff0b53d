//! Dotted parameter paths into a parsed config document (see the module doc of
//! [`crate::config`]): every reader and writer of them (`--set`, `mottrack tune`) goes
//! through here, so a path means the same everywhere.

use super::ConfigError;
use super::ranges;
use super::rules::PathError;
use super::schema::TrackerConfig;
use super::units::Unit;

/// `return Err(ConfigError::Path(PathError::...))`.
macro_rules! fail {
    ($error:expr) => {
        return Err(ConfigError::Path($error))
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
        fail!(PathError::Malformed { path: path.to_string() });
    }
    let mut steps = Vec::new();
    let mut table = document;
    let mut i = 0;
    while i < parts.len() {
        let part = parts[i];
        let here = parts[..i].join(".");
        let Some(entry) = table.get(part) else {
            let place = if here.is_empty() { "at the top".to_string() } else { format!("in {here}") };
            let keys = table.keys().cloned().collect();
            fail!(PathError::UnknownKey { path: path.to_string(), part: part.to_string(), place, keys });
        };
        steps.push(Step::Key(part.to_string()));
        i += 1;
        let value = match entry {
            toml::Value::Array(items) => {
                let Some(selector) = parts.get(i) else {
                    fail!(PathError::NoEntryNamed { path: path.to_string() });
                };
                i += 1;
                let index = match selector.parse::<usize>() {
                    Ok(index) if index < items.len() => index,
                    Ok(index) => {
                        fail!(PathError::NoIndex {
                            path: path.to_string(),
                            part: part.to_string(),
                            index,
                            len: items.len()
                        })
                    }
                    Err(_) => {
                        let found: Vec<usize> = (0..items.len())
                            .filter(|&k| items[k].get("kind").and_then(|v| v.as_str()) == Some(*selector))
                            .collect();
                        match found[..] {
                            [index] => index,
                            [] => {
                                let kinds = items
                                    .iter()
                                    .filter_map(|item| item.get("kind").and_then(|v| v.as_str()))
                                    .map(str::to_string)
                                    .collect();
                                fail!(PathError::NoKind {
                                    path: path.to_string(),
                                    part: part.to_string(),
                                    kind: selector.to_string(),
                                    kinds
                                })
                            }
                            _ => fail!(PathError::SeveralKinds {
                                path: path.to_string(),
                                part: part.to_string(),
                                kind: selector.to_string()
                            }),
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
                    fail!(PathError::Table { path: path.to_string() });
                }
                table = inner;
            }
            toml::Value::Array(_) => fail!(PathError::NestedList { path: path.to_string() }),
            _ if i == parts.len() => return Ok(steps),
            _ => fail!(PathError::NotATable { path: path.to_string(), prefix: parts[..i].join(".") }),
        }
    }
    fail!(PathError::Empty)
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
            _ => fail!(PathError::Inconsistent { path: path.to_string() }),
        });
    }
    value.ok_or(ConfigError::Path(PathError::Empty))
}

/// Sets the parameter at a dotted `path` (see the module doc) in a parsed config document,
/// e.g. `set_parameter(&mut table, "stages.cascade.max_cosine_distance", 0.3.into())`. The
/// key must already exist (so a typo cannot add a new one); parse the result with
/// `TrackerConfig::deserialize` / [`TrackerConfig::from_toml`] to validate it.
pub fn set_parameter(document: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), ConfigError> {
    let steps = route(document, path)?;
    let (Some(Step::Key(first)), rest) = (steps.first(), &steps[1..]) else { fail!(PathError::Empty) };
    let resolved = || ConfigError::Path(PathError::Inconsistent { path: path.to_string() });
    let mut slot = document.get_mut(first.as_str()).ok_or_else(resolved)?;
    for step in rest {
        slot = match (slot, step) {
            (toml::Value::Table(table), Step::Key(key)) => table.get_mut(key.as_str()).ok_or_else(resolved)?,
            (toml::Value::Array(items), Step::Index(index)) => items.get_mut(*index).ok_or_else(resolved)?,
            _ => fail!(PathError::Inconsistent { path: path.to_string() }),
        };
    }
    *slot = value;
    Ok(())
}

/// The unit of the numeric parameter at a dotted `path` of `config` (`None` when the path
/// names no unit-carrying value), for checking a new value before it is written.
pub fn unit_at(config: &TrackerConfig, path: &str) -> Option<Unit> {
    let document = toml::Table::try_from(config).ok()?;
    let steps = route(&document, path).ok()?;
    let mut found = None;
    ranges::walk(config, &mut |at, _, unit, _, _| {
        let same = at.len() == steps.len()
            && at.iter().zip(&steps).all(|(a, b)| match (a, b) {
                (ranges::Step::Key(a), Step::Key(b)) => a == b,
                (ranges::Step::Index(a), Step::Index(b)) => a == b,
                _ => false,
            });
        if same {
            found = Some(unit);
        }
        !same
    });
    found
}

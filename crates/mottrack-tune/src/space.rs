//! A search space file: a base config (a built-in variant or a config file) and ranges for
//! config keys named by their dotted path.
//!
//! ```toml
//! base = "dice-memory"                                  # or "my-config.toml" (relative to this file)
//! lifecycle.max_age = { int = [10, 120] }               # every integer from 10 to 120
//! lifecycle.n_init = { int = [1, 5], step = 2 }         # 1, 3, 5 (grid needs a step)
//! stages.cascade.max_cosine_distance = { float = [0.05, 0.5] }
//! stages.memory.max_age = { int = [31, 300], log = true }
//! stages.overlap.metric = { choice = ["iou", "dice"] }
//! ```
//!
//! The tuner knows nothing of the config schema: a parameter is applied to the base config's
//! TOML value at its dotted path, which must already exist there with a value of the same
//! type, and the result is deserialised into a [`TrackerConfig`] and validated. Both ends of
//! every range and every choice are checked that way when the space is read, so a mistake is
//! an error naming the space file's line before any trial runs.

use crate::error::one_line;
use crate::error::{Result, TuneError};
use mottrack_core::error::InputError;
use mottrack_core::error::ShowPath as _;
use mottrack_track::config::{BUILT_IN, TrackerConfig};
use std::path::{Path, PathBuf};

/// One tunable key.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Dotted path into the config, e.g. `lifecycle.max_age`.
    pub path: String,
    /// 1-based line of the space file where the range is given.
    pub line: usize,
    pub kind: ParamKind,
}

/// The values a parameter can take.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamKind {
    /// Integers `low, low + step, ...` up to `high` (inclusive); `log` samples log-uniformly.
    Int {
        low: i64,
        /// Highest value (inclusive).
        high: i64,
        /// Spacing (1 when not given).
        step: i64,
        /// Whether a step was given (a grid needs one).
        stepped: bool,
        /// Log-uniform sampling.
        log: bool,
    },
    /// Reals in `[low, high]`; `log` samples log-uniformly.
    Float {
        low: f64,
        high: f64,
        /// Log-uniform sampling.
        log: bool,
    },
    /// One of a list of TOML values.
    Choice(Vec<toml::Value>),
}

impl ParamKind {
    /// The number of values of an int range (with its step) or a choice; `None` for floats.
    /// (A range of all 2^64 integers counts `u64::MAX`; no config key accepts one.)
    pub fn count(&self) -> Option<u64> {
        match self {
            Self::Int { low, high, step, .. } => {
                let steps = (i128::from(*high) - i128::from(*low)) / i128::from(*step);
                Some(u64::try_from(steps + 1).unwrap_or(u64::MAX))
            }
            Self::Float { .. } => None,
            Self::Choice(values) => Some(values.len() as u64),
        }
    }

    /// The `index`-th value of an int range or a choice (`index < count`).
    pub(crate) fn value_at(&self, index: u64) -> toml::Value {
        match self {
            Self::Int { low, high, step, .. } => {
                let value = i128::from(*low) + i128::from(index) * i128::from(*step);
                toml::Value::Integer(i64::try_from(value).unwrap_or(*high).min(*high))
            }
            Self::Float { low, .. } => toml::Value::Float(*low),
            Self::Choice(values) => values[index as usize].clone(),
        }
    }
}

/// A parsed and checked search space.
#[derive(Debug, Clone)]
pub struct Space {
    /// Where the space was read from (for messages).
    pub origin: String,
    pub text: String,
    /// What `base` said (a variant name or a path as written).
    pub base: String,
    pub base_text: String,
    /// The base config's `name`.
    pub base_name: String,
    /// The base config as a TOML table.
    base_table: toml::Table,
    /// The parameters, in dotted-path order.
    pub params: Vec<Param>,
}

/// The fields a range table may have.
const SPEC_FIELDS: [&str; 5] = ["int", "float", "choice", "step", "log"];

/// The built-in search spaces, (name, TOML text) of the files in `configs/tune/`: one per
/// built-in variant, named after it (`mottrack tune --space bytetrack`).
pub const BUILT_IN_SPACES: [(&str, &str); 10] = [
    ("baseline", include_str!("../../../configs/tune/baseline.toml")),
    ("dice", include_str!("../../../configs/tune/dice.toml")),
    ("dice-memory", include_str!("../../../configs/tune/dice-memory.toml")),
    ("strongsort", include_str!("../../../configs/tune/strongsort.toml")),
    ("sort", include_str!("../../../configs/tune/sort.toml")),
    ("bytetrack", include_str!("../../../configs/tune/bytetrack.toml")),
    ("ocsort", include_str!("../../../configs/tune/ocsort.toml")),
    ("botsort", include_str!("../../../configs/tune/botsort.toml")),
    ("botsort-reid", include_str!("../../../configs/tune/botsort-reid.toml")),
    ("deepocsort", include_str!("../../../configs/tune/deepocsort.toml")),
];

impl Space {
    /// True when some trial may compensate camera motion (so it must be loaded): the base
    /// has `motion.cmc = "file"`, or the space chooses it among values including `"file"`.
    pub fn may_use_camera_motion(&self) -> bool {
        let file = |value: &toml::Value| value.as_str() == Some("file");
        let base = self.base_table.get("motion").and_then(|motion| motion.get("cmc")).is_some_and(file);
        base || self.params.iter().any(|param| {
            param.path == "motion.cmc" && matches!(&param.kind, ParamKind::Choice(values) if values.iter().any(file))
        })
    }

    /// The built-in space `name` ([`BUILT_IN_SPACES`]), if there is one.
    pub fn built_in(name: &str) -> Option<Result<Self>> {
        let (_, text) = BUILT_IN_SPACES.iter().find(|(n, _)| *n == name)?;
        Some(Self::parse(text, &format!("the built-in space {name}"), Path::new("")))
    }

    /// Reads a space file; a relative config-file `base` is resolved beside it.
    pub fn read(path: &Path) -> Result<Self> {
        let text = mottrack_data::mot::text::read_string(path, |e| format!("cannot read search space: {e}"))
            .map_err(TuneError::Space)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, &path.shown(), &dir)
    }

    /// Parses space text; `origin` names it in errors, `dir` resolves a relative base file.
    pub fn parse(text: &str, origin: &str, dir: &Path) -> Result<Self> {
        Self::parse_with_base(text, origin, dir, None)
    }

    /// [`Space::parse`], with the base config's text given (as a journal stores it) instead
    /// of read from the file that `base` names.
    pub fn parse_with_base(text: &str, origin: &str, dir: &Path, base_text: Option<&str>) -> Result<Self> {
        let line_of =
            |offset: usize| text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1;
        let syntax = |e: toml::de::Error| {
            let line = e.span().map_or(1, |span| line_of(span.start));
            space_error(origin, line, one_line(e.message()))
        };
        let table: toml::Table = toml::from_str(text).map_err(syntax)?;
        let spans = toml::de::DeTable::parse(text).map_err(syntax)?;
        let mut lines = Vec::new();
        collect_lines(spans.get_ref(), "", &mut lines, &line_of);
        let line = |path: &str| lines.iter().find(|(p, _)| p == path).map(|(_, l)| *l).unwrap_or(1);

        let base = match table.get("base") {
            Some(toml::Value::String(base)) => base.clone(),
            Some(other) => {
                return Err(space_error(
                    origin,
                    line("base"),
                    format!("base must be a string (a built-in variant or a config file), found {other}"),
                ));
            }
            None => {
                return Err(space_file_error(
                    origin,
                    format!(
                        "no `base = ...` line: name the config to tune, a built-in variant ({}) or a config file",
                        built_in_names()
                    ),
                ));
            }
        };
        let (base_text, base_origin) = if let Some(text) = base_text {
            (text.to_string(), format!("the base config {base} stored in the journal"))
        } else if let Some((_, text)) = BUILT_IN.iter().find(|(name, _)| *name == base) {
            (text.to_string(), format!("configs/{base}.toml (built in)"))
        } else {
            let file = if Path::new(&base).is_absolute() { PathBuf::from(&base) } else { dir.join(&base) };
            if !file.is_file() {
                return Err(space_error(
                    origin,
                    line("base"),
                    format!(
                        "base {base:?} is neither a built-in variant ({}) nor a config file ({} does not exist)",
                        built_in_names(),
                        file.shown()
                    ),
                ));
            }
            let text = mottrack_data::mot::text::read_string(&file, |e| format!("cannot read base config: {e}"))
                .map_err(TuneError::BaseConfig)?;
            (text, file.shown())
        };
        let base_config = TrackerConfig::from_toml(&base_text, &base_origin).map_err(|e| {
            TuneError::BaseConfig(InputError::line(
                Path::new(origin),
                line("base"),
                format!("the base config is invalid: {e:#}"),
            ))
        })?;
        let base_table: toml::Table = toml::from_str(&base_text)
            .map_err(|reason| TuneError::ConfigToml { origin: base_origin.clone(), reason })?;

        let mut params = Vec::new();
        for (key, value) in &table {
            if key == "base" {
                continue;
            }
            collect_params(key, value, &line, origin, &mut params)?;
        }
        if params.is_empty() {
            return Err(space_file_error(
                origin,
                "no parameters: add ranges such as `lifecycle.max_age = { int = [10, 120] }`".to_string(),
            ));
        }
        params.sort_by(|a, b| a.path.cmp(&b.path));
        let space = Self {
            origin: origin.to_string(),
            text: text.to_string(),
            base,
            base_text,
            base_name: base_config.name.clone(),
            base_table,
            params,
        };
        for param in &space.params {
            space.check_param(param)?;
        }
        Ok(space)
    }

    /// Checks that `param`'s path exists in the base config with a value of its type, and that
    /// each end of its range (each choice) gives a valid config.
    fn check_param(&self, param: &Param) -> Result<()> {
        let bad = |message: String| space_error(&self.origin, param.line, message);
        let existing = lookup(&self.base_table, &param.path).map_err(|e| bad(e.to_string()))?;
        let probes: Vec<toml::Value> = match &param.kind {
            ParamKind::Int { low, high, step, .. } => {
                if !existing.is_integer() {
                    return Err(bad(format!(
                        "{} is {} in the base config, not an integer: an int range does not fit",
                        param.path,
                        describe(existing)
                    )));
                }
                let steps = (i128::from(*high) - i128::from(*low)) / i128::from(*step);
                let last = i64::try_from(i128::from(*low) + steps * i128::from(*step)).unwrap_or(*high);
                vec![toml::Value::Integer(*low), toml::Value::Integer(last)]
            }
            ParamKind::Float { low, high, .. } => {
                if !existing.is_float() {
                    return Err(bad(format!(
                        "{} is {} in the base config, not a float: a float range does not fit",
                        param.path,
                        describe(existing)
                    )));
                }
                vec![toml::Value::Float(*low), toml::Value::Float(*high)]
            }
            // A choice may switch a value's type only where the schema accepts it (a gate that
            // is "off" or a number): each value is checked below.
            ParamKind::Choice(values) => values.clone(),
        };
        for probe in probes {
            let mut table = self.base_table.clone();
            set(&mut table, &param.path, probe.clone()).map_err(|e| bad(e.to_string()))?;
            to_config(table)
                .map_err(|e| bad(format!("{} = {probe} does not give a valid config: {e:#}", param.path)))?;
        }
        Ok(())
    }

    /// The base config with `values` (one per parameter, in [`Space::params`] order) applied
    /// and `name` as its name, deserialised and validated.
    pub fn apply(&self, values: &[toml::Value], name: &str) -> Result<TrackerConfig> {
        let mut table = self.base_table.clone();
        for (param, value) in self.params.iter().zip(values) {
            set(&mut table, &param.path, value.clone())?;
        }
        if table.contains_key("name") {
            table.insert("name".into(), toml::Value::String(name.to_string()));
        }
        to_config(table)
    }

    /// The number of grid points (`u128::MAX` if there are more), or an error naming the
    /// first line that a grid cannot search. Nothing is enumerated: trial k is decoded from
    /// k alone ([`crate::sampler::grid_values`]).
    pub fn grid_size(&self) -> Result<u128> {
        let mut size: u128 = 1;
        for param in &self.params {
            match &param.kind {
                ParamKind::Int { stepped: false, .. } => {
                    return Err(space_error(
                        &self.origin,
                        param.line,
                        format!(
                            "a grid search needs `step` on int ranges ({}), e.g. {{ int = [10, 120], step = 10 }}",
                            param.path
                        ),
                    ));
                }
                ParamKind::Float { .. } => {
                    return Err(space_error(
                        &self.origin,
                        param.line,
                        format!(
                            "a grid search cannot search the float range of {}; use a choice, or --sampler random or tpe",
                            param.path
                        ),
                    ));
                }
                kind => {
                    size = size.saturating_mul(u128::from(kind.count().unwrap_or(1)));
                }
            }
        }
        Ok(size)
    }
}

/// Serialises a config back to TOML, checking that the text reads back to the same config.
pub fn config_text(config: &TrackerConfig) -> Result<String> {
    let text = toml::to_string(config).map_err(TuneError::ConfigWrite)?;
    let back = TrackerConfig::from_toml(&text, "the written config").map_err(TuneError::config)?;
    if &back != config {
        return Err(TuneError::NotRoundTrip);
    }
    Ok(text)
}

fn to_config(table: toml::Table) -> Result<TrackerConfig> {
    let config: TrackerConfig = toml::Value::Table(table)
        .try_into()
        .map_err(|reason| TuneError::ConfigToml { origin: "the config".to_string(), reason })?;
    config.validate().map_err(TuneError::config)?;
    Ok(config)
}

/// A [`TuneError::Space`] on line `line` of the space file `origin`.
fn space_error(origin: &str, line: usize, message: impl Into<String>) -> TuneError {
    TuneError::Space(InputError::line(Path::new(origin), line, message))
}

/// A [`TuneError::Space`] about the space file `origin` as a whole.
fn space_file_error(origin: &str, message: impl Into<String>) -> TuneError {
    TuneError::Space(InputError::file(Path::new(origin), message))
}

fn built_in_names() -> String {
    BUILT_IN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

fn describe(value: &toml::Value) -> String {
    match value {
        toml::Value::String(_) => format!("a string ({value})"),
        toml::Value::Integer(_) => format!("an integer ({value})"),
        toml::Value::Float(_) => format!("a float ({value})"),
        toml::Value::Boolean(_) => format!("a boolean ({value})"),
        toml::Value::Table(_) => "a table".to_string(),
        toml::Value::Array(_) => "an array".to_string(),
        toml::Value::Datetime(_) => "a date".to_string(),
    }
}

/// Records the line of every key (dotted paths) of a span-carrying table.
fn collect_lines(
    table: &toml::de::DeTable<'_>,
    prefix: &str,
    out: &mut Vec<(String, usize)>,
    line_of: &dyn Fn(usize) -> usize,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() { key.get_ref().to_string() } else { format!("{prefix}.{}", key.get_ref()) };
        out.push((path.clone(), line_of(key.span().start)));
        if let toml::de::DeValue::Table(inner) = value.get_ref() {
            collect_lines(inner, &path, out, line_of);
        }
    }
}

/// Walks the space's tables: a table with an `int`, `float` or `choice` key is a range,
/// any other table holds more keys.
fn collect_params(
    path: &str,
    value: &toml::Value,
    line: &dyn Fn(&str) -> usize,
    origin: &str,
    out: &mut Vec<Param>,
) -> Result<()> {
    let bad = |message: String| space_error(origin, line(path), message);
    let toml::Value::Table(table) = value else {
        return Err(bad(format!(
            "{path} = {value}: expected a range such as {{ int = [10, 120] }}, {{ float = [0.05, 0.5] }} or {{ choice = [\"iou\", \"dice\"] }}"
        )));
    };
    let is_range = ["int", "float", "choice"].iter().any(|k| table.contains_key(*k));
    if !is_range {
        if table.is_empty() {
            return Err(bad(format!("{path} is empty: expected a range such as {{ int = [10, 120] }}")));
        }
        for (key, inner) in table {
            collect_params(&format!("{path}.{key}"), inner, line, origin, out)?;
        }
        return Ok(());
    }
    if let Some(unknown) = table.keys().find(|k| !SPEC_FIELDS.contains(&k.as_str())) {
        return Err(bad(format!(
            "unknown field `{unknown}` in the range of {path} (expected {})",
            SPEC_FIELDS.join(", ")
        )));
    }
    let kinds: Vec<&str> = ["int", "float", "choice"].into_iter().filter(|k| table.contains_key(*k)).collect();
    if kinds.len() > 1 {
        return Err(bad(format!("the range of {path} has both {} and {}: give one", kinds[0], kinds[1])));
    }
    let log = match table.get("log") {
        None => false,
        Some(toml::Value::Boolean(b)) => *b,
        Some(other) => return Err(bad(format!("log must be true or false, found {other}"))),
    };
    let step = match table.get("step") {
        None => None,
        Some(toml::Value::Integer(s)) if *s >= 1 => Some(*s),
        Some(other) => return Err(bad(format!("step must be an integer of at least 1, found {other}"))),
    };
    let kind = match kinds[0] {
        "int" => {
            let [low, high] = pair(table, "int", &bad)?;
            let (Some(low), Some(high)) = (low.as_integer(), high.as_integer()) else {
                return Err(bad(format!("int = [{low}, {high}]: both ends must be integers")));
            };
            if low > high {
                return Err(bad(format!("int = [{low}, {high}] is an empty range (low > high)")));
            }
            if log && low < 1 {
                return Err(bad(format!("a log range needs a low end of at least 1, found {low}")));
            }
            if log && step.is_some() {
                return Err(bad("give either log or step, not both".to_string()));
            }
            ParamKind::Int { low, high, step: step.unwrap_or(1), stepped: step.is_some(), log }
        }
        "float" => {
            let [low, high] = pair(table, "float", &bad)?;
            let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
            let (Some(low), Some(high)) = (number(&low), number(&high)) else {
                return Err(bad(format!("float = [{low}, {high}]: both ends must be numbers")));
            };
            if !low.is_finite() || !high.is_finite() {
                return Err(bad(format!("float = [{low}, {high}]: both ends must be finite")));
            }
            if low >= high {
                return Err(bad(format!("float = [{low}, {high}] is an empty range (low >= high)")));
            }
            if log && low <= 0.0 {
                return Err(bad(format!("a log range needs a positive low end, found {low}")));
            }
            if step.is_some() {
                return Err(bad("step applies to int ranges only".to_string()));
            }
            ParamKind::Float { low, high, log }
        }
        _ => {
            let Some(toml::Value::Array(values)) = table.get("choice") else {
                return Err(bad("choice must be a list, e.g. choice = [\"iou\", \"dice\"]".to_string()));
            };
            if values.is_empty() {
                return Err(bad("choice = [] is empty: give at least one value".to_string()));
            }
            if let Some(fault) = crate::choice::fault(values) {
                return Err(bad(fault));
            }
            if log || step.is_some() {
                return Err(bad("log and step apply to int and float ranges, not to a choice".to_string()));
            }
            ParamKind::Choice(values.clone())
        }
    };
    out.push(Param { path: path.to_string(), line: line(path), kind });
    Ok(())
}

fn pair(table: &toml::Table, key: &str, bad: &dyn Fn(String) -> TuneError) -> Result<[toml::Value; 2]> {
    match table.get(key) {
        Some(toml::Value::Array(values)) if values.len() == 2 => Ok([values[0].clone(), values[1].clone()]),
        Some(other) => Err(bad(format!("{key} must be a list of two numbers [low, high], found {other}"))),
        None => unreachable!("checked by the caller"),
    }
}

/// The value at a dotted path of the base config: the config module owns what a path means
/// (`section.key`, `stages.<kind or index>.key`).
fn lookup<'a>(table: &'a toml::Table, path: &str) -> Result<&'a toml::Value> {
    mottrack_track::config::parameter(table, path).map_err(TuneError::config)
}

/// Sets an existing key at a dotted path.
fn set(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<()> {
    mottrack_track::config::set_parameter(table, path, value).map_err(TuneError::config)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Space> {
        Space::parse(text, "s.toml", Path::new("."))
    }

    fn error(text: &str) -> String {
        format!("{:#}", parse(text).unwrap_err())
    }

    #[test]
    fn parses_ranges_in_path_order_with_their_lines() {
        let space = parse(
            "base = \"dice-memory\"\nlifecycle.max_age = { int = [10, 120] }\n[stages.overlap]\nmetric = { choice = [\"iou\", \"dice\"] }\n",
        )
        .unwrap();
        assert_eq!(space.params.len(), 2);
        assert_eq!((space.params[0].path.as_str(), space.params[0].line), ("lifecycle.max_age", 2));
        assert_eq!((space.params[1].path.as_str(), space.params[1].line), ("stages.overlap.metric", 4));
        let config = space.apply(&[toml::Value::Integer(77), toml::Value::String("iou".into())], "x").unwrap();
        assert_eq!(config.lifecycle, mottrack_track::config::LifecycleConfig::DeepSort { max_age: 77, n_init: 3 });
        assert_eq!(config.name, "x");
        assert!(matches!(
            config.stages[1],
            mottrack_track::config::StageConfig::Overlap { metric: mottrack_track::config::OverlapMetric::Iou, .. }
        ));
    }

    #[test]
    fn bad_spaces_name_the_line() {
        let base = "base = \"baseline\"\n";
        assert!(
            error(&format!("{base}\nlifecycle.max_agee = {{ int = [1, 2] }}")).starts_with("s.toml:3: unknown key")
        );
        assert!(error(&format!("{base}lifecycle.max_age = {{ float = [1.0, 2.0] }}")).starts_with("s.toml:2:"));
        assert!(
            error(&format!("{base}lifecycle.max_age = {{ int = [5, 2] }}"))
                .contains("s.toml:2: int = [5, 2] is an empty range")
        );
        assert!(error(&format!("{base}stages.overlap.metric = {{ choice = [] }}")).contains("s.toml:2:"));
        assert!(
            error(&format!("{base}stages.overlap.metric = {{ choice = [\"iou\", \"cosine\"] }}")).contains("s.toml:2:")
        );
        assert!(error(&format!("{base}lifecycle.n_init = {{ int = [0, 3] }}")).contains("s.toml:2:"));
        assert!(
            error(&format!("{base}lifecycle.max_age = {{ int = [1, 3], stp = 1 }}")).contains("unknown field `stp`")
        );
        assert!(
            error(&format!("{base}lifecycle.max_age = 30"))
                .contains("s.toml:2: lifecycle.max_age = 30: expected a range")
        );
        assert!(error(&format!("{base}lifecycle = {{ int = [1, 3] }}")).contains("is a table"));
        assert!(error("lifecycle.max_age = { int = [1, 3] }").contains("no `base"));
        assert!(error("base = \"nope\"\nlifecycle.max_age = { int = [1, 3] }").contains("s.toml:1:"));
    }

    #[test]
    fn number_segments_index_arrays_of_tables() {
        let mut table: toml::Table = toml::from_str("[[stages]]\nx = 1\n[[stages]]\nx = 2\n").unwrap();
        assert_eq!(lookup(&table, "stages.1.x").unwrap(), &toml::Value::Integer(2));
        set(&mut table, "stages.0.x", toml::Value::Integer(5)).unwrap();
        assert_eq!(lookup(&table, "stages.0.x").unwrap(), &toml::Value::Integer(5));
        assert!(format!("{:#}", lookup(&table, "stages.2.x").unwrap_err()).contains("indices 0 to 1"));
        assert!(lookup(&table, "stages").unwrap_err().to_string().contains("an array"));
    }

    #[test]
    fn grid_needs_steps_and_choices() {
        let space = parse("base = \"baseline\"\nlifecycle.max_age = { int = [10, 40], step = 10 }\nstages.overlap.metric = { choice = [\"iou\", \"dice\"] }\n").unwrap();
        assert_eq!(space.grid_size().unwrap(), 8);
        let space = parse("base = \"baseline\"\nlifecycle.max_age = { int = [10, 40] }\n").unwrap();
        assert!(format!("{:#}", space.grid_size().unwrap_err()).starts_with("s.toml:2: a grid search needs `step`"));
    }
}

//! Finding a value among a `choice`'s values by an ordered key, in O(log n) instead of a scan:
//! reading a space checks for duplicates with it, and tpe maps every observed value to its
//! index with it.

use std::collections::BTreeMap;

/// A plain TOML value as an ordered key: two values have equal keys exactly when they are
/// equal (`==`). Tables, arrays and NaN (equal to nothing) have none.
#[derive(Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Key<'a> {
    Boolean(bool),
    Integer(i64),
    /// The bits of a float that is not NaN, with -0.0 as 0.0 (they are equal).
    Float(u64),
    String(&'a str),
    Datetime(&'a toml::value::Datetime),
}

fn key(value: &toml::Value) -> Option<Key<'_>> {
    Some(match value {
        toml::Value::Boolean(b) => Key::Boolean(*b),
        toml::Value::Integer(i) => Key::Integer(*i),
        toml::Value::Float(f) if f.is_nan() => return None,
        toml::Value::Float(f) => Key::Float(if *f == 0.0 { 0 } else { f.to_bits() }),
        toml::Value::String(s) => Key::String(s),
        toml::Value::Datetime(d) => Key::Datetime(d),
        toml::Value::Array(_) | toml::Value::Table(_) => return None,
    })
}

/// The index of each value of a choice (the first, if one is listed twice).
#[derive(Debug)]
pub(crate) struct ChoiceIndex<'a>(BTreeMap<Key<'a>, usize>);

impl<'a> ChoiceIndex<'a> {
    /// Indexes `values`.
    pub(crate) fn new(values: &'a [toml::Value]) -> Self {
        let mut index = BTreeMap::new();
        for (i, value) in values.iter().enumerate() {
            if let Some(key) = key(value) {
                index.entry(key).or_insert(i);
            }
        }
        Self(index)
    }

    /// The index of the first of the values equal to `value`, as `values.iter().position`.
    pub(crate) fn position(&self, value: &toml::Value) -> Option<usize> {
        self.0.get(&key(value)?).copied()
    }
}

/// The first value of `values` equal to an earlier one.
fn first_repeated(values: &[toml::Value]) -> Option<(usize, &toml::Value)> {
    let mut seen = std::collections::BTreeSet::new();
    values.iter().enumerate().find(|(_, value)| key(value).is_some_and(|key| !seen.insert(key)))
}

/// What is wrong with a choice's values, at the first fault in list order: a value listed
/// twice, or one that is not plain (a table or an array).
pub(crate) fn fault(values: &[toml::Value]) -> Option<String> {
    let compound = values.iter().position(|value| value.is_table() || value.is_array());
    match (first_repeated(values), compound) {
        (Some((repeated, value)), compound) if compound.is_none_or(|c| repeated < c) => {
            Some(format!("choice lists {value} twice"))
        }
        (_, Some(c)) => {
            Some(format!("a choice must be a plain value (string, number or boolean), found {}", values[c]))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_equal_exactly_when_values_are() {
        let date: toml::Value = toml::from_str::<toml::Table>("d = 1979-05-27").unwrap()["d"].clone();
        let values = [
            toml::Value::Integer(1),
            toml::Value::Float(1.0),
            toml::Value::String("1".into()),
            toml::Value::Boolean(true),
            toml::Value::Float(0.0),
            toml::Value::Float(-0.0),
            toml::Value::Float(f64::NAN),
            toml::Value::Float(0.1),
            toml::Value::Float(0.1 + 1e-17),
            toml::Value::Float(0.30000000000000004),
            toml::Value::Float(0.1 + 0.2),
            date,
            toml::Value::Array(vec![]),
        ];
        let index = ChoiceIndex::new(&values);
        for (i, a) in values.iter().enumerate() {
            if !a.is_array() {
                // (A choice never holds a table or an array.)
                assert_eq!(index.position(a), values.iter().position(|v| v == a), "{a}");
            }
            for (j, b) in values.iter().enumerate() {
                let same = key(a).is_some() && key(a) == key(b);
                assert_eq!(same, a == b && !a.is_array(), "{i} {a} / {j} {b}");
            }
        }
        assert_eq!(first_repeated(&values).map(|(i, _)| i), Some(5));
        assert_eq!(first_repeated(&values[6..]).map(|(i, _)| i), Some(4));
        assert_eq!(first_repeated(&values[..4]), None);
        let plain = |v: i64| toml::Value::Integer(v);
        let table = toml::Value::Table(toml::Table::new());
        assert_eq!(fault(&[plain(1), plain(2)]), None);
        assert_eq!(fault(&[plain(1), plain(1), table.clone()]).unwrap(), "choice lists 1 twice");
        assert!(fault(&[plain(1), table, plain(1)]).unwrap().contains("must be a plain value"));
    }
}

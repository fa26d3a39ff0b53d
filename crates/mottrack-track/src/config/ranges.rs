//! Walking a config's unit-carrying values (see `units.rs`) by their dotted paths: the
//! range check of every value, and the list of documented keys.

use super::rules::Rule;
use super::schema::TrackerConfig;
use super::units::{TAG, TAG_OR_OFF, Unit, unit_named};
use serde::Serialize;
use serde::ser::{self, Serializer};

/// One step of a value's dotted path.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Step {
    Key(&'static str),
    Index(usize),
}

/// A numeric config value outside its unit's range.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct OutOfRange {
    /// The path of the value in the config document.
    pub steps: Vec<Step>,
    /// The rule: `stages.0.iou_threshold (sort-iou) = 1.5 is outside 0..=1 (IoU)`.
    pub rule: Rule,
}

/// What [`walk`] hands over for each unit-carrying value: its path, its stage kind (inside a
/// stage), its unit, whether it may be `"off"`, and the value (`None` when off). Returning
/// `false` stops the walk.
pub(super) type Visit<'a> = dyn FnMut(&[Step], Option<&str>, Unit, bool, Option<f64>) -> bool + 'a;

/// Every unit-carrying value of `config`, in schema order.
pub(super) fn walk(config: &TrackerConfig, visit: &mut Visit<'_>) {
    walk_value(config, visit);
}

fn walk_value<T: Serialize>(value: &T, visit: &mut Visit<'_>) {
    let mut walker = Walk { steps: Vec::new(), kind: None, unit: None, visit };
    // The walker fails only to stop early.
    let _ = value.serialize(&mut walker);
}

/// Checks every unit-carrying value of `config` against its unit's range, in schema order.
pub(super) fn check(config: &TrackerConfig) -> Result<(), OutOfRange> {
    let mut failure = None;
    walk(config, &mut |steps, kind, unit, _, value| {
        let Some(value) = value else { return true };
        if unit.range.contains(value) {
            return true;
        }
        let rule =
            Rule::OutOfRange { key: display_key(steps, kind, false), value: value.to_string(), unit: Box::new(unit) };
        failure = Some(OutOfRange { steps: steps.to_vec(), rule });
        false
    });
    failure.map_or(Ok(()), Err)
}

/// The dotted key of a value: `lifecycle.max_age`, `stages.0.iou_threshold (sort-iou)`, or
/// in the docs' general form `stages.sort-iou.iou_threshold`.
pub(super) fn display_key(steps: &[Step], kind: Option<&str>, general: bool) -> String {
    let mut key = String::new();
    for step in steps {
        if !key.is_empty() {
            key.push('.');
        }
        match step {
            Step::Key(name) => key.push_str(name),
            Step::Index(_) if general => key.push_str(kind.unwrap_or("?")),
            Step::Index(index) => key.push_str(&index.to_string()),
        }
    }
    match kind {
        Some(kind) if !general => format!("{key} ({kind})"),
        _ => key,
    }
}

/// The tables of a config in schema order: the field names serde's derive hands to
/// `deserialize_struct`, captured by a deserializer that reads nothing.
pub(super) fn sections() -> &'static [&'static str] {
    struct Fields(Option<&'static [&'static str]>);
    #[derive(Debug)]
    struct Captured;
    impl std::fmt::Display for Captured {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("captured")
        }
    }
    impl std::error::Error for Captured {}
    impl serde::de::Error for Captured {
        fn custom<T: std::fmt::Display>(_: T) -> Self {
            Captured
        }
    }
    impl<'de> serde::Deserializer<'de> for &mut Fields {
        type Error = Captured;
        fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Captured> {
            Err(Captured)
        }
        fn deserialize_struct<V: serde::de::Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Captured> {
            self.0 = Some(fields);
            Err(Captured)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 u8 u16 u32 u64 f32 f64 char str string bytes byte_buf option unit
            unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
        }
    }
    let mut fields = Fields(None);
    let _ = <TrackerConfig as serde::Deserialize>::deserialize(&mut fields);
    fields.0.unwrap_or(&[])
}

/// A serializer that only walks: it tracks the path and hands each unit value to `visit`.
struct Walk<'a> {
    steps: Vec<Step>,
    /// The `kind` of the array entry being walked.
    kind: Option<String>,
    /// The unit of the value about to be serialized, and whether it may be off.
    unit: Option<(Unit, bool)>,
    visit: &'a mut Visit<'a>,
}

#[derive(Debug)]
struct Stop;

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("walk stopped")
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl Walk<'_> {
    fn number(&mut self, value: Option<f64>) -> Result<(), Stop> {
        if let Some((unit, or_off)) = self.unit.take() {
            let kind = if self.steps.iter().any(|s| matches!(s, Step::Index(_))) { self.kind.as_deref() } else { None };
            if !(self.visit)(&self.steps, kind, unit, or_off, value) {
                return Err(Stop);
            }
        }
        Ok(())
    }
}

macro_rules! numbers {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, value: $ty) -> Result<(), Stop> {
            self.number(Some(value as f64))
        })*
    };
}

impl<'w, 'a> Serializer for &'w mut Walk<'a> {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    numbers!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64, serialize_u8: u8,
        serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_f32: f32, serialize_f64: f64);

    fn serialize_bool(self, _: bool) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_str(self, value: &str) -> Result<(), Stop> {
        if matches!(self.steps.last(), Some(Step::Key("kind")))
            && matches!(self.steps.get(self.steps.len().wrapping_sub(2)), Some(Step::Index(_)))
        {
            self.kind = Some(value.to_string());
        }
        // `"off"` in a unit's place.
        self.number(None)
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Stop> {
        self.number(None)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, name: &'static str, value: &T) -> Result<(), Stop> {
        if let Some(unit) = name.strip_prefix(TAG) {
            self.unit = unit_named(unit).map(|u| (u, false));
        } else if let Some(unit) = name.strip_prefix(TAG_OR_OFF) {
            self.unit = unit_named(unit).map(|u| (u, true));
        }
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Stop> {
        self.steps.push(Step::Index(0));
        Ok(self)
    }
    // Tuples are walked as lists; a map's values are walked under the key `*` (its keys are
    // data, not schema), so that nothing after them is skipped.
    fn serialize_tuple(self, len: usize) -> Result<Self, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Self, Stop> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, variant: &'static str, len: usize) -> Result<Self, Stop> {
        self.steps.push(Step::Key(variant));
        self.serialize_seq(Some(len))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, variant: &'static str, _: usize) -> Result<Self, Stop> {
        self.steps.push(Step::Key(variant));
        Ok(self)
    }
}

impl ser::SerializeSeq for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.kind = None;
        value.serialize(&mut **self)?;
        if let Some(Step::Index(index)) = self.steps.last_mut() {
            *index += 1;
        }
        Ok(())
    }
    fn end(self) -> Result<(), Stop> {
        self.steps.pop();
        self.kind = None;
        Ok(())
    }
}

impl ser::SerializeTuple for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<(), Stop> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeTupleStruct for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<(), Stop> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeTupleVariant for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<(), Stop> {
        self.steps.pop();
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeMap for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.steps.push(Step::Key("*"));
        let result = value.serialize(&mut **self);
        self.steps.pop();
        result
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        self.steps.push(Step::Key(key));
        let result = value.serialize(&mut **self);
        self.steps.pop();
        result
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for &mut Walk<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        ser::SerializeStruct::serialize_field(self, key, value)
    }
    fn end(self) -> Result<(), Stop> {
        self.steps.pop();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::units::Iou;

    #[derive(Serialize)]
    struct Later {
        pair: (u32, u32),
        table: std::collections::BTreeMap<String, u32>,
        #[serde(serialize_with = "Iou::serialize")]
        after: f64,
    }

    #[test]
    fn values_after_a_tuple_or_a_map_are_walked() {
        let later = Later { pair: (1, 2), table: [("a".to_string(), 3)].into(), after: 0.5 };
        let mut seen = Vec::new();
        walk_value(&later, &mut |steps, _, unit, _, value| {
            seen.push((steps.to_vec(), unit.measures, value));
            true
        });
        assert_eq!(seen, [(vec![Step::Key("after")], "IoU", Some(0.5))]);
    }
}

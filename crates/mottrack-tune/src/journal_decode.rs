//! Trial records decoded against their header: a list or object longer than the header's
//! parameters, fields or sequences, or a value that is not plain, is refused as soon as its
//! first surplus element is seen, so the parsed values of a record never outgrow what its
//! header describes (a hostile record of one long list is never materialised).

use crate::journal_records::{Fields, Scores, TrialRecord};
use serde::de::{DeserializeSeed, Error as _, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::Value;
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::fmt;

/// What a record may hold: the header's counts and whether values are named (format 1).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub named: bool,
    /// Parameters (in format 1, at most this many).
    pub params: usize,
    pub fields: usize,
    pub sequences: usize,
}

/// Elements (list items and object entries, nested ones included) one parameter value may
/// hold: a parameter is a plain value, or a TOML datetime (one entry); this is spare room.
const PARAM_ROOM: usize = 16;

/// Decodes one trial record within [`Bounds`]; the first fault found is kept, worded for the
/// user (serde's own errors carry a position inside the record instead).
pub(crate) struct RecordSeed {
    bounds: Bounds,
    fault: RefCell<Option<String>>,
}

/// A record as read: values in the header's orders (format 2) or named (format 1).
pub(crate) enum Decoded {
    Ordered { trial: u64, params: Vec<Value>, combined: Vec<Value>, sequences: Vec<Vec<Value>> },
    Named(TrialRecord),
}

impl RecordSeed {
    pub(crate) fn new(bounds: Bounds) -> Self {
        Self { bounds, fault: RefCell::new(None) }
    }

    /// The error of `message`, kept as the fault.
    fn fail<E: serde::de::Error>(&self, message: String) -> E {
        let error = E::custom(&message);
        self.fault.borrow_mut().get_or_insert(message);
        error
    }

    /// Why `error` (from decoding with this seed) happened.
    pub(crate) fn why(&self, error: &serde_json::Error) -> String {
        match self.fault.borrow_mut().take() {
            Some(fault) => fault,
            None => format!("not a trial record: {error}"),
        }
    }

    fn shape_fault(&self) -> String {
        if self.bounds.named {
            "not a trial record: values without names in a format-1 journal".into()
        } else {
            "not a trial record: names in a format-2 journal".into()
        }
    }
}

impl<'de> DeserializeSeed<'de> for &RecordSeed {
    type Value = Decoded;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Decoded, D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for &RecordSeed {
    type Value = Decoded;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a trial record")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Decoded, M::Error> {
        let b = self.bounds;
        let (mut trial, mut params, mut combined, mut sequences) = (None, None, None, None);
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "trial" => trial = Some(map.next_value::<u64>()?),
                "params" => params = Some(map.next_value_seed(Part { seed: self, what: Some(Kind::Param) })?),
                "combined" => combined = Some(map.next_value_seed(Part { seed: self, what: Some(Kind::Field) })?),
                "sequences" => sequences = Some(map.next_value_seed(Part { seed: self, what: None })?),
                _ => drop(map.next_value::<IgnoredAny>()?),
            }
        }
        let missing = |name: &'static str| M::Error::missing_field(name);
        let trial = trial.ok_or_else(|| missing("trial"))?;
        let (params, combined, sequences) = (
            params.ok_or_else(|| missing("params"))?,
            combined.ok_or_else(|| missing("combined"))?,
            sequences.ok_or_else(|| missing("sequences"))?,
        );
        Ok(match (params, combined, sequences) {
            (Got::List(params), Got::List(combined), Got::Lists(sequences)) => {
                Decoded::Ordered { trial, params, combined, sequences }
            }
            (Got::Object(params), Got::Object(combined), Got::Objects(sequences)) if b.named => {
                Decoded::Named(TrialRecord { trial, params, scores: Scores { combined, sequences } })
            }
            _ => return Err(self.fail(self.shape_fault())),
        })
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Param,
    Field,
}

/// One of `params`, `combined` (`what` names it) or `sequences` (`what` is `None`).
struct Part<'s> {
    seed: &'s RecordSeed,
    what: Option<Kind>,
}

/// What a [`Part`] holds.
enum Got {
    List(Vec<Value>),
    Object(Fields),
    Lists(Vec<Vec<Value>>),
    Objects(BTreeMap<String, Fields>),
}

impl Part<'_> {
    /// How many elements the header allows, and what they are.
    fn most(&self) -> (usize, &'static str) {
        let b = self.seed.bounds;
        match self.what {
            Some(Kind::Param) => (b.params, "parameter"),
            Some(Kind::Field) => (b.fields, "field"),
            None => (b.sequences, "sequence"),
        }
    }

    /// Refuses a list's next element, if it has one, before reading it.
    fn no_more<'de, S: SeqAccess<'de>>(&self, seq: &mut S) -> Result<(), S::Error> {
        match seq.next_element_seed(Surplus(self))? {
            None => Ok(()),
            Some(never) => match never {},
        }
    }

    fn too_many<E: serde::de::Error>(&self) -> E {
        let (most, what) = self.most();
        if self.seed.bounds.named && self.what == Some(Kind::Param) {
            // A format-1 header lists no parameters: the bound is the space's key count.
            return self.seed.fail(format!("more parameters than the search space can name (at most {most})"));
        }
        self.seed.fail(format!("more than {most} {what} values where the header lists {most} {what}s"))
    }
}

impl<'de> DeserializeSeed<'de> for Part<'_> {
    type Value = Got;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Got, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Part<'_> {
    type Value = Got;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.seed.bounds.named { "an object" } else { "a list" })
    }

    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<Got, S::Error> {
        if self.seed.bounds.named {
            return Err(self.seed.fail(self.seed.shape_fault()));
        }
        let (most, what) = self.most();
        match self.what {
            Some(kind) => {
                let mut values = Vec::new();
                while values.len() < most {
                    match seq.next_element_seed(Plain::of(kind, self.seed))? {
                        Some(value) => values.push(value),
                        None => break,
                    }
                }
                self.no_more(&mut seq)?;
                if values.len() != most {
                    return Err(self
                        .seed
                        .fail(format!("{} {what} values where the header lists {most} {what}s", values.len())));
                }
                Ok(Got::List(values))
            }
            None => {
                let mut lists = Vec::new();
                while lists.len() < most {
                    match seq.next_element_seed(Part { seed: self.seed, what: Some(Kind::Field) })? {
                        Some(Got::List(list)) => lists.push(list),
                        Some(_) => return Err(self.seed.fail(self.seed.shape_fault())),
                        None => break,
                    }
                }
                self.no_more(&mut seq)?;
                if lists.len() != most {
                    return Err(self
                        .seed
                        .fail(format!("scores of {} sequences where the header lists {most}", lists.len())));
                }
                Ok(Got::Lists(lists))
            }
        }
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Got, M::Error> {
        if !self.seed.bounds.named {
            return Err(self.seed.fail(self.seed.shape_fault()));
        }
        let (most, _) = self.most();
        let mut entries = 0;
        match self.what {
            Some(kind) => {
                let mut object = Fields::new();
                while let Some(key) = map.next_key::<String>()? {
                    entries += 1;
                    if entries > most {
                        return Err(self.too_many());
                    }
                    object.insert(key, map.next_value_seed(Plain::of(kind, self.seed))?);
                }
                Ok(Got::Object(object))
            }
            None => {
                let mut objects = BTreeMap::new();
                while let Some(key) = map.next_key::<String>()? {
                    entries += 1;
                    if entries > most {
                        return Err(self.too_many());
                    }
                    let Got::Object(fields) = map.next_value_seed(Part { seed: self.seed, what: Some(Kind::Field) })?
                    else {
                        return Err(self.seed.fail(self.seed.shape_fault()));
                    };
                    objects.insert(key, fields);
                }
                Ok(Got::Objects(objects))
            }
        }
    }
}

/// An element past a [`Part`]'s bound: refused without reading it.
struct Surplus<'p, 's>(&'p Part<'s>);

impl<'de> DeserializeSeed<'de> for Surplus<'_, '_> {
    type Value = std::convert::Infallible;
    fn deserialize<D: serde::Deserializer<'de>>(self, _: D) -> Result<Self::Value, D::Error> {
        Err(self.0.too_many())
    }
}

/// A plain JSON value (number, string, boolean or null), or a list or object holding at most
/// `room` elements in all, nested ones included (a parameter's value; a field's value has no
/// room, so no list or object, not even an empty one).
struct Plain<'r> {
    room: &'r Cell<usize>,
    kind: Kind,
    seed: &'r RecordSeed,
}

impl Plain<'_> {
    fn of(kind: Kind, seed: &RecordSeed) -> PlainRoot<'_> {
        // One unit more than the elements: the end of the innermost list is taken before it is seen.
        let room = match kind {
            Kind::Param => PARAM_ROOM + 1,
            Kind::Field => 0,
        };
        PlainRoot { room: Cell::new(room), kind, seed }
    }

    /// Spends one unit of room before the next element, or the end, of a list or object is
    /// read (the end's unit is given back), so at most one element past the room is read.
    fn take<E: serde::de::Error>(&self) -> Result<(), E> {
        match self.room.get().checked_sub(1) {
            Some(left) => {
                self.room.set(left);
                Ok(())
            }
            None => Err(self.seed.fail(match self.kind {
                Kind::Field => "a list or object where a plain value (a number, string, boolean or null) belongs".into(),
                Kind::Param => format!(
                    "a parameter value of more than {PARAM_ROOM} list items or object entries (a parameter is a plain value)"
                ),
            })),
        }
    }
}

/// A [`Plain`] with its own room.
struct PlainRoot<'s> {
    room: Cell<usize>,
    kind: Kind,
    seed: &'s RecordSeed,
}

impl<'de> DeserializeSeed<'de> for PlainRoot<'_> {
    type Value = Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(Plain { room: &self.room, kind: self.kind, seed: self.seed })
    }
}

impl<'de> DeserializeSeed<'de> for Plain<'_> {
    type Value = Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Plain<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a plain value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<Value, S::Error> {
        let mut values = Vec::new();
        loop {
            self.take::<S::Error>()?;
            match seq.next_element_seed(Plain { ..self })? {
                Some(value) => values.push(value),
                None => {
                    self.room.set(self.room.get() + 1);
                    return Ok(Value::Array(values));
                }
            }
        }
    }
    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Value, M::Error> {
        let mut object = serde_json::Map::new();
        loop {
            self.take::<M::Error>()?;
            match map.next_key::<String>()? {
                Some(key) => {
                    let value = map.next_value_seed(Plain { ..self })?;
                    object.insert(key, value);
                }
                None => {
                    self.room.set(self.room.get() + 1);
                    return Ok(Value::Object(object));
                }
            }
        }
    }
}

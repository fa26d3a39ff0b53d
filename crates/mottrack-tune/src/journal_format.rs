//! The journal's JSON texts. Format 2 lists the search's parameters, TrackEval fields and
//! sequences once, in the header; a trial carries only values, in those orders:
//! `{"trial":3,"params":[..],"combined":[..],"sequences":[[..],..]}` (the base config's scores
//! in the header likewise). Format 1, where every record names its parameters, fields and
//! sequences, is still read; a search resuming a format-1 journal appends format-1 records,
//! so a file holds one format.

use crate::journal_decode::{Bounds, Decoded, RecordSeed};
use crate::journal_records::{Fields, Header, Scores, TrialRecord};
use serde::de::{DeserializeOwned, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// The format written.
pub(crate) const FORMAT: u32 = 2;

/// The first format, still read (and appended to when resumed).
pub(crate) const FORMAT_1: u32 = 1;

/// How records are written and read: with names (format 1) or in the header's orders.
#[derive(Debug, Clone)]
pub(crate) enum Layout {
    /// Format 1, with the header's counts of fields and sequences, and the most parameters a
    /// trial may name: a parameter is a `key = ...` of the space, so its `=` signs bound them.
    Named {
        params: usize,
        fields: usize,
        sequences: usize,
    },
    Ordered {
        params: Vec<String>,
        fields: Vec<String>,
        sequences: Vec<String>,
    },
}

impl Layout {
    /// The layout of a journal with `header`.
    pub(crate) fn of(header: &Header) -> Self {
        if header.mottrack_tune == FORMAT_1 {
            return Layout::Named {
                params: header.space.matches('=').count(),
                fields: header.base_scores.combined.len(),
                sequences: header.sequences.len(),
            };
        }
        Layout::Ordered {
            params: header.params.clone(),
            fields: header.base_scores.combined.keys().cloned().collect(),
            sequences: header.sequences.clone(),
        }
    }

    /// The JSON of `record`.
    pub(crate) fn encode(&self, record: &TrialRecord) -> Result<String, String> {
        match self {
            Layout::Named { .. } => serde_json::to_string(record).map_err(|e| e.to_string()),
            Layout::Ordered { params, fields, sequences } => {
                let record = OrderedRecord {
                    trial: record.trial,
                    params: ordered(&record.params, params, "parameter")?,
                    scores: pack(&record.scores, fields, sequences)?,
                };
                serde_json::to_string(&record).map_err(|e| e.to_string())
            }
        }
    }

    /// How a trial record of this layout is decoded ([`Layout::decode`]).
    pub(crate) fn seed(&self) -> RecordSeed {
        RecordSeed::new(match self {
            Layout::Named { params, fields, sequences } => {
                Bounds { named: true, params: *params, fields: *fields, sequences: *sequences }
            }
            Layout::Ordered { params, fields, sequences } => {
                Bounds { named: false, params: params.len(), fields: fields.len(), sequences: sequences.len() }
            }
        })
    }

    /// The record parsed as `json` with `seed` (this layout's [`Layout::seed`]), or why not.
    pub(crate) fn decode(&self, seed: &RecordSeed, json: serde_json::Result<Decoded>) -> Result<TrialRecord, String> {
        match (self, json.map_err(|e| seed.why(&e))?) {
            (Layout::Named { .. }, Decoded::Named(record)) => Ok(record),
            (
                Layout::Ordered { params, fields, sequences },
                Decoded::Ordered { trial, params: values, combined, sequences: per },
            ) => Ok(TrialRecord {
                trial,
                params: named(values, params, "parameter")?,
                scores: unpack(Ordered { combined, sequences: per }, fields, sequences)?,
            }),
            _ => Err("not a trial record of this journal's format".into()),
        }
    }
}

/// Scores as values in the header's orders.
#[derive(Debug, Serialize)]
pub(crate) struct Ordered<V> {
    combined: Vec<V>,
    /// One list per sequence.
    sequences: Vec<Vec<V>>,
}

/// A format-2 trial record.
#[derive(Debug, Serialize)]
pub(crate) struct OrderedRecord<V> {
    trial: u64,
    params: Vec<V>,
    #[serde(flatten)]
    scores: Ordered<V>,
}

/// A JSON object or list.
enum Shape<O, L> {
    Object(O),
    List(L),
}

impl<'de, O: DeserializeOwned, L: DeserializeOwned> Deserialize<'de> for Shape<O, L> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Either<O, L>(std::marker::PhantomData<(O, L)>);
        impl<'de, O: DeserializeOwned, L: DeserializeOwned> Visitor<'de> for Either<O, L> {
            type Value = Shape<O, L>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object or a list")
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<Self::Value, M::Error> {
                O::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(Shape::Object)
            }
            fn visit_seq<S: SeqAccess<'de>>(self, seq: S) -> Result<Self::Value, S::Error> {
                L::deserialize(serde::de::value::SeqAccessDeserializer::new(seq)).map(Shape::List)
            }
        }
        deserializer.deserialize_any(Either(std::marker::PhantomData))
    }
}

/// The header line of either format, as read.
#[derive(Deserialize)]
pub(crate) struct HeaderLine {
    header: HeaderIn,
}

#[derive(Deserialize)]
struct HeaderIn {
    mottrack_tune: u32,
    space_origin: String,
    space: String,
    base_config: String,
    sampler: String,
    seed: u64,
    tpe_batch: u64,
    objectives: Vec<String>,
    sequences: Vec<String>,
    shard: [u64; 2],
    #[serde(default)]
    params: Option<Vec<String>>,
    #[serde(default)]
    fields: Option<Vec<String>>,
    base_scores: ScoresIn,
}

#[derive(Deserialize)]
struct ScoresIn {
    combined: Shape<Fields, Vec<Value>>,
    sequences: Shape<BTreeMap<String, Fields>, Vec<Vec<Value>>>,
}

impl HeaderLine {
    /// The header, checked against its format's rules.
    pub(crate) fn header(self) -> Result<Header, String> {
        let h = self.header;
        let [index, count] = h.shard;
        if count == 0 || index >= count {
            return Err(format!(
                "the header's shard [{index}, {count}] is no shard: a shard is [index, count] with index < count (--shard 0/2 is [0, 2])"
            ));
        }
        if h.sequences.is_empty() {
            return Err("the header lists no sequences: a search tunes on at least one".into());
        }
        if h.objectives.is_empty() {
            return Err("the header lists no objectives: a search has at least one".into());
        }
        let (params, base_scores) = match (h.mottrack_tune, h.params, h.fields, h.base_scores) {
            (
                FORMAT_1,
                None,
                None,
                ScoresIn { combined: Shape::Object(combined), sequences: Shape::Object(sequences) },
            ) => (Vec::new(), Scores { combined, sequences }),
            (
                FORMAT,
                Some(params),
                Some(fields),
                ScoresIn { combined: Shape::List(combined), sequences: Shape::List(sequences) },
            ) => {
                for (what, names) in [("parameter", &params), ("field", &fields), ("sequence", &h.sequences)] {
                    let mut sorted: Vec<&String> = names.iter().collect();
                    sorted.sort_unstable();
                    if let Some(twice) = sorted.windows(2).find(|pair| pair[0] == pair[1]) {
                        return Err(format!("the header lists the {what} {:?} twice", twice[0]));
                    }
                }
                // Trials are read in the fields' sorted order, the order mottrack writes.
                if fields.windows(2).any(|pair| pair[0] > pair[1]) {
                    return Err("the header's fields are not in ascending order, the order mottrack writes them".into());
                }
                (params, unpack(Ordered { combined, sequences }, &fields, &h.sequences)?)
            }
            (version @ (FORMAT_1 | FORMAT), ..) => {
                return Err(format!(
                    "not a format-{version} header (its lists and objects are those of another format)"
                ));
            }
            (version, ..) => {
                return Err(format!(
                    "journal format {version}, but this mottrack reads formats {FORMAT_1} and {FORMAT}: use the mottrack that wrote it"
                ));
            }
        };
        Ok(Header {
            mottrack_tune: h.mottrack_tune,
            space_origin: h.space_origin,
            space: h.space,
            base_config: h.base_config,
            sampler: h.sampler,
            seed: h.seed,
            tpe_batch: h.tpe_batch,
            objectives: h.objectives,
            sequences: h.sequences,
            shard: h.shard,
            params,
            base_scores,
        })
    }
}

/// The JSON of the header line of `header`, in the format of its `mottrack_tune`.
pub(crate) fn header_json(header: &Header) -> Result<String, String> {
    #[derive(Serialize)]
    struct Line<'a, S> {
        header: Out<'a, S>,
    }
    /// `mottrack_tune` first: a torn header is told by its start.
    #[derive(Serialize)]
    struct Out<'a, S> {
        mottrack_tune: u32,
        space_origin: &'a str,
        space: &'a str,
        base_config: &'a str,
        sampler: &'a str,
        seed: u64,
        tpe_batch: u64,
        objectives: &'a [String],
        sequences: &'a [String],
        shard: [u64; 2],
        #[serde(skip_serializing_if = "Option::is_none")]
        params: Option<&'a [String]>,
        #[serde(skip_serializing_if = "Option::is_none")]
        fields: Option<&'a [String]>,
        base_scores: S,
    }
    fn out<'a, S>(
        header: &'a Header,
        params: Option<&'a [String]>,
        fields: Option<&'a [String]>,
        base_scores: S,
    ) -> Out<'a, S> {
        Out {
            mottrack_tune: header.mottrack_tune,
            space_origin: &header.space_origin,
            space: &header.space,
            base_config: &header.base_config,
            sampler: &header.sampler,
            seed: header.seed,
            tpe_batch: header.tpe_batch,
            objectives: &header.objectives,
            sequences: &header.sequences,
            shard: header.shard,
            params,
            fields,
            base_scores,
        }
    }
    let json = match Layout::of(header) {
        Layout::Named { .. } => serde_json::to_string(&Line { header: out(header, None, None, &header.base_scores) }),
        Layout::Ordered { params, fields, sequences } => {
            let scores = pack(&header.base_scores, &fields, &sequences)?;
            serde_json::to_string(&Line { header: out(header, Some(&params), Some(&fields), scores) })
        }
    };
    json.map_err(|e| e.to_string())
}

/// The values of `map` in `names` order (every name once, no other).
fn ordered<'a>(
    map: &'a serde_json::Map<String, Value>,
    names: &[String],
    what: &str,
) -> Result<Vec<&'a Value>, String> {
    if map.len() != names.len() {
        return Err(format!("{} {what}s where the header lists {}", map.len(), names.len()));
    }
    names.iter().map(|name| map.get(name).ok_or_else(|| format!("no {what} {name:?}"))).collect()
}

/// `values` named by `names` (as many).
fn named(values: Vec<Value>, names: &[String], what: &str) -> Result<serde_json::Map<String, Value>, String> {
    if values.len() != names.len() {
        return Err(format!("{} {what} values where the header lists {} {what}s", values.len(), names.len()));
    }
    Ok(names.iter().cloned().zip(values).collect())
}

fn pack<'a>(scores: &'a Scores, fields: &[String], sequences: &[String]) -> Result<Ordered<&'a Value>, String> {
    if scores.sequences.len() != sequences.len() {
        return Err(format!(
            "scores of {} sequences where the header lists {}",
            scores.sequences.len(),
            sequences.len()
        ));
    }
    let per = sequences.iter().map(|name| {
        let fields_of = scores.sequences.get(name).ok_or_else(|| format!("no scores of sequence {name:?}"))?;
        ordered(fields_of, fields, "field")
    });
    Ok(Ordered { combined: ordered(&scores.combined, fields, "field")?, sequences: per.collect::<Result<_, _>>()? })
}

fn unpack(ordered: Ordered<Value>, fields: &[String], sequences: &[String]) -> Result<Scores, String> {
    if ordered.sequences.len() != sequences.len() {
        let count = ordered.sequences.len();
        return Err(format!("scores of {count} sequences where the header lists {}", sequences.len()));
    }
    let per = sequences
        .iter()
        .zip(ordered.sequences)
        .map(|(name, values)| Ok((name.clone(), named(values, fields, "field")?)));
    Ok(Scores { combined: named(ordered.combined, fields, "field")?, sequences: per.collect::<Result<_, String>>()? })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn fields(hota: f64, idsw: u64) -> Fields {
        [("HOTA".to_string(), json!(hota)), ("IDSW".to_string(), json!(idsw))].into_iter().collect()
    }

    fn scores(base: f64) -> Scores {
        let sequences = [("S2".to_string(), fields(base / 2.0, 1)), ("S1".to_string(), fields(base, 2))];
        Scores { combined: fields(base * 3.0 / 4.0, 3), sequences: sequences.into_iter().collect() }
    }

    fn header() -> Header {
        Header {
            mottrack_tune: FORMAT,
            space_origin: "space.toml".into(),
            space: "base = \"sort\"\n".into(),
            base_config: "name = \"sort\"\n".into(),
            sampler: "random".into(),
            seed: 7,
            tpe_batch: 1,
            objectives: vec!["HOTA".into()],
            sequences: vec!["S1".into(), "S2".into()],
            shard: [0, 1],
            params: vec!["b.x".into(), "a.y".into()],
            base_scores: scores(0.5),
        }
    }

    fn decode(layout: &Layout, line: &str) -> Result<TrialRecord, String> {
        let seed = layout.seed();
        let parsed = serde::de::DeserializeSeed::deserialize(&seed, &mut serde_json::Deserializer::from_str(line));
        layout.decode(&seed, parsed)
    }

    /// An endless record (`{"trial":0,"params":[1,1,1,...`, or a list inside a parameter) as a
    /// stream that fails once 64 KiB were read.
    struct Endless {
        start: &'static [u8],
        sent: usize,
    }

    impl std::io::Read for Endless {
        fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
            if self.sent > 64 << 10 {
                return Err(std::io::Error::other("read 64 KiB of an endless record"));
            }
            for (i, byte) in buffer.iter_mut().enumerate() {
                let at = self.sent + i;
                *byte = match at.checked_sub(self.start.len()) {
                    None => self.start[at],
                    Some(after) if after.is_multiple_of(2) => b'1',
                    Some(_) => b',',
                };
            }
            self.sent += buffer.len();
            Ok(buffer.len())
        }
    }

    #[test]
    fn a_list_longer_than_the_header_describes_is_refused_as_soon_as_it_is_seen() {
        let header = header();
        let space = "base = \"sort\"\nb.x = { int = [1, 5] }\na.y = { choice = [\"iou\"] }\n".into();
        let format_1 = Header { mottrack_tune: FORMAT_1, space, ..header.clone() };
        let starts: [(&Header, &[u8], &str); 5] = [
            (&header, b"{\"trial\":0,\"params\":[", "more than 2 parameter values where the header lists 2"),
            (&header, b"{\"trial\":0,\"params\":[[", "a parameter value of more than 16 list items"),
            (&header, b"{\"trial\":0,\"combined\":[", "more than 2 field values where the header lists 2"),
            (&header, b"{\"trial\":0,\"sequences\":[[1,1],[1,1],[", "more than 2 sequence values"),
            (&format_1, b"{\"trial\":0,\"params\":{\"a\":[", "a parameter value of more than 16 list items"),
        ];
        for (header, start, why) in starts {
            let layout = Layout::of(header);
            let seed = layout.seed();
            let mut stream = Endless { start, sent: 0 };
            let parsed =
                serde::de::DeserializeSeed::deserialize(&seed, &mut serde_json::Deserializer::from_reader(&mut stream));
            let error = layout.decode(&seed, parsed).unwrap_err();
            assert!(error.contains(why), "{error}");
            assert!(stream.sent < 16 << 10, "{} bytes read", stream.sent);
        }
        // Format 1 names at most as many parameters as the space has keys (`=` signs).
        let layout = Layout::of(&format_1);
        let too_many = "{\"trial\":1,\"params\":{\"a\":1,\"b\":2,\"c\":3,\"d\":4,\"e\":5,\"f\":6},\"combined\":{},\"sequences\":{}}";
        assert!(decode(&layout, too_many).unwrap_err() == "more parameters than the search space can name (at most 5)");
        // A parameter value holds at most 16 elements, nested ones included, and the message
        // is the decoder's own (no serde position inside it).
        let layout = Layout::of(&header);
        let with = |value: &str| {
            format!(
                "{{\"trial\":1,\"params\":[{value},\"iou\"],\"combined\":[0.1,3],\"sequences\":[[0.25,2],[0.1,1]]}}"
            )
        };
        let ones = |n: usize| format!("[{}]", vec!["1"; n].join(","));
        for fits in [ones(16), format!("[{}]", ones(15)), "{\"$__toml_private_datetime\":\"1979-05-27\"}".into()] {
            assert!(decode(&layout, &with(&fits)).is_ok(), "{fits}");
        }
        for over in [ones(17), format!("[{}]", ones(16)), format!("[{},[]]", ones(16))] {
            let error = decode(&layout, &with(&over)).unwrap_err();
            let expected =
                "a parameter value of more than 16 list items or object entries (a parameter is a plain value)";
            assert_eq!(error, expected, "{over}");
        }
    }

    fn read_header(json: &str) -> Result<Header, String> {
        serde_json::from_str::<HeaderLine>(json).map_err(|e| e.to_string())?.header()
    }

    #[test]
    fn headers_and_records_hold_names_once_and_read_back_equal() {
        let header = header();
        let json = header_json(&header).unwrap();
        assert!(json.starts_with("{\"header\":{\"mottrack_tune\":2,"), "{json}");
        assert_eq!(read_header(&json).unwrap(), header);
        let layout = Layout::of(&header);
        let params = [("a.y".to_string(), json!("iou")), ("b.x".to_string(), json!(3))].into_iter().collect();
        let record = TrialRecord { trial: 4, params, scores: scores(0.25) };
        let line = layout.encode(&record).unwrap();
        let expected =
            "{\"trial\":4,\"params\":[3,\"iou\"],\"combined\":[0.1875,3],\"sequences\":[[0.25,2],[0.125,1]]}";
        assert_eq!(line, expected);
        assert_eq!(decode(&layout, &line).unwrap(), record);
        // A format-1 record reads back in a format-1 journal only.
        let named = serde_json::to_string(&record).unwrap();
        let space = "base = \"sort\"\nb.x = { int = [1, 5] }\na.y = { choice = [\"iou\"] }\n".into();
        let format_1 = Header { mottrack_tune: FORMAT_1, space, ..header.clone() };
        assert_eq!(decode(&Layout::of(&format_1), &named).unwrap(), record);
        assert!(decode(&layout, &named).unwrap_err().contains("names in a format-2 journal"));
    }

    #[test]
    fn records_and_headers_that_do_not_fit_their_lists_are_refused_saying_why() {
        let layout = Layout::of(&header());
        let decode = |line: &str| decode(&layout, line).unwrap_err();
        let wrong_count =
            "{\"trial\":1,\"params\":[3,\"iou\"],\"combined\":[0.1,3,4],\"sequences\":[[0.25,2],[0.125,1]]}";
        assert!(decode(wrong_count).contains("more than 2 field values where the header lists 2 fields"));
        let short = "{\"trial\":1,\"params\":[3],\"combined\":[0.1,3],\"sequences\":[[0.25,2],[0.125,1]]}";
        assert_eq!(decode(short), "1 parameter values where the header lists 2 parameters");
        let nested = "{\"trial\":1,\"params\":[3,\"iou\"],\"combined\":[[0.1],3],\"sequences\":[[0.25,2],[0.1,1]]}";
        assert!(decode(nested).contains("a list or object where a plain value"), "{}", decode(nested));
        let one_sequence = "{\"trial\":1,\"params\":[3,\"iou\"],\"combined\":[0.1,3],\"sequences\":[[0.25,2]]}";
        assert!(decode(one_sequence).contains("scores of 1 sequences where the header lists 2"));
        let mixed = "{\"trial\":1,\"params\":{\"a.y\":3},\"combined\":[0.1,3],\"sequences\":[[0.25,2],[0.1,1]]}";
        assert!(decode(mixed).contains("names in a format-2 journal"));
        let json = header_json(&header()).unwrap();
        let future = json.replacen("\"mottrack_tune\":2", "\"mottrack_tune\":3", 1);
        assert!(
            read_header(&future).unwrap_err().contains("journal format 3, but this mottrack reads formats 1 and 2")
        );
        let twice = json.replacen("\"sequences\":[\"S1\",\"S2\"]", "\"sequences\":[\"S1\",\"S1\"]", 1);
        assert!(read_header(&twice).unwrap_err().contains("lists the sequence \"S1\" twice"));
        // Fields are read in sorted order; another order would put values on the wrong fields.
        assert!(json.contains("\"fields\":[\"HOTA\",\"IDSW\"]"), "{json}");
        let reversed = json.replacen("\"fields\":[\"HOTA\",\"IDSW\"]", "\"fields\":[\"IDSW\",\"HOTA\"]", 1);
        assert!(read_header(&reversed).unwrap_err().contains("fields are not in ascending order"));
        let old = json.replacen("\"mottrack_tune\":2", "\"mottrack_tune\":1", 1);
        assert!(read_header(&old).unwrap_err().contains("not a format-1 header"));
    }
}

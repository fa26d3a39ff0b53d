//! The units of numeric config values: one type per kind of quantity (frames, IoU, cosine
//! distance, ...) owning its accepted range. A schema field names its unit once, with
//! `#[serde(serialize_with = "Iou::serialize")]`; the field's key is written nowhere else.
//! `ranges.rs` walks a config and checks every such value against its unit.

use serde::{Serialize, Serializer};

/// The largest frame count a config may name (ages, depths, gaps, `delta_t`).
pub(super) const MAX_FRAMES: u32 = 10_000;
const F: f64 = MAX_FRAMES as f64;

/// The accepted values of a numeric config key: `low..=high`, optionally also `-inf` (a
/// filter switched off); integers are checked the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub low: f64,
    pub high: f64,
    /// Whether the low end is exclusive (`(0, high]`: must be positive).
    pub low_exclusive: bool,
    /// Whether the high end is exclusive (`low..high`: must be below it).
    pub high_exclusive: bool,
    /// Whether `-inf` (no filter) is accepted too.
    pub minus_infinity: bool,
}

impl Range {
    const fn closed(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, high_exclusive: false, minus_infinity: false }
    }

    const fn below(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, high_exclusive: true, minus_infinity: false }
    }

    const fn positive(high: f64) -> Self {
        Self { low: 0.0, high, low_exclusive: true, high_exclusive: false, minus_infinity: false }
    }

    const fn or_off(low: f64, high: f64) -> Self {
        Self { low, high, low_exclusive: false, high_exclusive: false, minus_infinity: true }
    }

    /// Whether `value` is accepted (NaN never is).
    pub fn contains(&self, value: f64) -> bool {
        (self.minus_infinity && value == f64::NEG_INFINITY)
            || ((value < self.high || (!self.high_exclusive && value == self.high))
                && (value > self.low || (!self.low_exclusive && value == self.low)))
    }

    /// The range as the error messages and the docs write it, e.g. `0..=1`, `0..1` (below 1),
    /// `(0, 1e6]`.
    pub fn describe(&self) -> String {
        let number = |v: f64| if v.abs() >= 1e5 { format!("{v:e}") } else { format!("{v}") };
        let mut text = if self.low_exclusive {
            format!("({}, {}]", number(self.low), number(self.high))
        } else {
            let dots = if self.high_exclusive { ".." } else { "..=" };
            format!("{}{dots}{}", number(self.low), number(self.high))
        };
        if self.minus_infinity {
            text.push_str(" (or -inf: off)");
        }
        text
    }
}

/// A unit: its range and what it measures (for messages and the docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub range: Range,
    pub measures: &'static str,
    /// Frame counts say "must be from 0 to 10000 frames".
    pub(super) frames: bool,
}

/// The prefix of the names a unit's values serialize under (`serialize_newtype_struct`,
/// which plain serializers such as TOML's ignore and `ranges.rs` recognises).
pub(super) const TAG: &str = "mottrack-unit:";
/// The same for a value that may also be `"off"` ([`super::OptionalGate`]).
pub(super) const TAG_OR_OFF: &str = "mottrack-unit-or-off:";

macro_rules! units {
    ($($(#[$doc:meta])* $name:ident = $range:expr, $measures:literal, $frames:literal;)*) => {
        $(
            $(#[$doc])*
            pub struct $name;

            impl $name {
                pub const UNIT: Unit = Unit { range: $range, measures: $measures, frames: $frames };

                /// `serialize_with` for a field of this unit.
                #[allow(dead_code)]
                pub fn serialize<T: Serialize + ?Sized, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
                    serializer.serialize_newtype_struct(concat!("mottrack-unit:", stringify!($name)), value)
                }

                /// `serialize_with` for an [`super::OptionalGate`] field of this unit.
                #[allow(dead_code)]
                pub fn serialize_or_off<T: Serialize + ?Sized, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
                    serializer.serialize_newtype_struct(concat!("mottrack-unit-or-off:", stringify!($name)), value)
                }
            }
        )*

        /// Every unit by its name.
        pub(super) fn unit_named(name: &str) -> Option<Unit> {
            match name {
                $(stringify!($name) => Some($name::UNIT),)*
                _ => None,
            }
        }
    };
}

units! {
    /// A frame count: ages, depths, gaps.
    Frames = Range::closed(0.0, F), "frames", true;
    /// A frame count of at least one.
    FramesFromOne = Range::closed(1.0, F), "frames", true;
    /// A count of matched frames.
    Hits = Range::closed(0.0, F), "hits", false;
    /// A count of matched frames, at least one.
    HitsFromOne = Range::closed(1.0, F), "hits", false;
    /// A count of result rows.
    Rows = Range::closed(0.0, 1e6), "rows", false;
    /// Stored features per track.
    FeatureBudget = Range::closed(1.0, 1000.0), "features per track", false;
    /// A detector score threshold of any scale, or `-inf`.
    AnyScoreOrOff = Range::or_off(-1e9, 1e9), "score", false;
    /// A detector score threshold of any scale.
    AnyScore = Range::closed(-1e9, 1e9), "score", false;
    /// A score threshold on ByteTrack's scale.
    Score = Range::closed(0.0, 2.0), "score", false;
    /// A pixel threshold, or `-inf`.
    PixelsOrOff = Range::or_off(-1e9, 1e9), "pixels", false;
    /// A small pixel epsilon.
    Epsilon = Range::closed(0.0, 1.0), "pixels", false;
    /// A box overlap.
    Overlap = Range::closed(0.0, 1.0), "overlap", false;
    /// `1 - overlap`.
    OverlapDistance = Range::closed(0.0, 1.0), "1 - overlap", false;
    /// An IoU.
    Iou = Range::closed(0.0, 1.0), "IoU", false;
    /// `1 - IoU`.
    IouDistance = Range::closed(0.0, 1.0), "1 - IoU", false;
    /// A cosine distance.
    CosineDistance = Range::closed(0.0, 2.0), "cosine distance", false;
    /// Half a cosine distance (BoT-SORT's ReID gate).
    HalfCosineDistance = Range::closed(0.0, 1.0), "cosine distance / 2", false;
    /// A fused appearance cost.
    AppearanceCost = Range::closed(0.0, 2.0), "cost", false;
    /// ByteTrack's fused matching cost.
    MatchCost = Range::closed(0.0, 2.0), "cost", false;
    /// A squared Mahalanobis gate.
    Mahalanobis = Range::positive(1e6), "squared Mahalanobis", false;
    /// A mixing weight.
    Weight = Range::closed(0.0, 1.0), "weight", false;
    /// OC-SORT's direction-consistency weight.
    Inertia = Range::closed(0.0, 10.0), "weight", false;
    /// GSI's length-scale parameter tau.
    LengthScale = Range::closed(1.0, 1000.0), "frames", false;
    /// A confidence below 1 (Deep OC-SORT's trust divides by `1 - ` it).
    TrustScore = Range::below(0.0, 1.0), "score", false;
    /// A box area.
    Area = Range::closed(0.0, 1e12), "square pixels", false;
    /// A width-to-height ratio.
    AspectRatio = Range::positive(1e6), "w / h", false;
}

//! The benchmark whose rules apply (evaluation.md §1): MOT15 evaluates every non-zero-marked
//! gt row without preprocessing; MOT16/MOT17 remove tracker boxes matched to distractors and
//! score class-1 gt only; MOT20 adds `non_mot_vehicle` to the distractors.

use std::fmt;

/// A MOTChallenge benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, clap::ValueEnum)]
pub enum Benchmark {
    /// 2D MOT 2015: no distractor preprocessing, no class filter.
    #[value(name = "MOT15")]
    #[serde(rename = "MOT15")]
    Mot15,
    /// MOT16: distractor removal, pedestrians (class 1) only.
    #[value(name = "MOT16")]
    #[serde(rename = "MOT16")]
    Mot16,
    /// MOT17: same rules as MOT16.
    #[value(name = "MOT17")]
    #[serde(rename = "MOT17")]
    Mot17,
    /// MOT20: as MOT17, with class 6 (non_mot_vehicle) also a distractor.
    #[value(name = "MOT20")]
    #[serde(rename = "MOT20")]
    Mot20,
}

/// gt class 1: the only class that is scored.
pub const PEDESTRIAN: i32 = 1;
/// gt classes TrackEval knows (`pedestrian` .. `crowd`); others are rejected under preprocessing.
pub const VALID_CLASSES: std::ops::RangeInclusive<i32> = 1..=13;
/// person_on_vehicle, static_person, distractor, reflection.
const DISTRACTORS: [i32; 4] = [2, 7, 8, 12];
/// non_mot_vehicle, a distractor in MOT20 only.
const NON_MOT_VEHICLE: i32 = 6;

/// MOT15 sequence names (train and test), which carry no `MOT15-` prefix.
const MOT15_SEQUENCES: [&str; 22] = [
    "ADL-Rundle-1",
    "ADL-Rundle-3",
    "ADL-Rundle-6",
    "ADL-Rundle-8",
    "AVG-TownCentre",
    "ETH-Bahnhof",
    "ETH-Crossing",
    "ETH-Jelmoli",
    "ETH-Linthescher",
    "ETH-Pedcross2",
    "ETH-Sunnyday",
    "KITTI-13",
    "KITTI-16",
    "KITTI-17",
    "KITTI-19",
    "PETS09-S2L1",
    "PETS09-S2L2",
    "TUD-Campus",
    "TUD-Crossing",
    "TUD-Stadtmitte",
    "Venice-1",
    "Venice-2",
];

impl Benchmark {
    /// Whether TrackEval's preprocessing (distractor removal, class filter) applies.
    pub fn preprocesses(self) -> bool {
        self != Self::Mot15
    }

    /// Whether a tracker box matched to a gt row of `class` is removed.
    pub fn is_distractor(self, class: i32) -> bool {
        DISTRACTORS.contains(&class) || (self == Self::Mot20 && class == NON_MOT_VEHICLE)
    }

    /// The benchmark a sequence name belongs to, if it can be told from the name.
    pub fn of_sequence(name: &str) -> Option<Self> {
        let prefixes =
            [("MOT15-", Self::Mot15), ("MOT16-", Self::Mot16), ("MOT17-", Self::Mot17), ("MOT20-", Self::Mot20)];
        if let Some((_, benchmark)) = prefixes.iter().find(|(prefix, _)| name.starts_with(prefix)) {
            return Some(*benchmark);
        }
        MOT15_SEQUENCES.contains(&name).then_some(Self::Mot15)
    }

    /// The benchmark of a set of sequences: `Ok(Some(b))` when every name belongs to `b`,
    /// `Ok(None)` when no name tells, an error naming two sequences of different benchmarks.
    pub fn infer<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<Option<Self>, String> {
        let mut found: Option<(Self, &str)> = None;
        let mut unknown: Option<&str> = None;
        for name in names {
            match (Self::of_sequence(name), found) {
                (Some(b), None) => found = Some((b, name)),
                (Some(b), Some((first, first_name))) if b != first => {
                    return Err(format!(
                        "sequences of different benchmarks: {first_name} is {first}, {name} is {b}; choose the rules with --benchmark"
                    ));
                }
                (None, _) => unknown = unknown.or(Some(name)),
                _ => {}
            }
        }
        match (found, unknown) {
            (Some((b, name)), Some(other)) => Err(format!(
                "{name} is a {b} sequence but {other} belongs to no known benchmark; choose the rules with --benchmark"
            )),
            (found, _) => Ok(found.map(|(b, _)| b)),
        }
    }
}

impl fmt::Display for Benchmark {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Mot15 => "MOT15",
            Self::Mot16 => "MOT16",
            Self::Mot17 => "MOT17",
            Self::Mot20 => "MOT20",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inferred_from_names() {
        assert_eq!(Benchmark::infer(["MOT16-02", "MOT16-04"]), Ok(Some(Benchmark::Mot16)));
        assert_eq!(Benchmark::infer(["TUD-Campus", "TUD-Stadtmitte"]), Ok(Some(Benchmark::Mot15)));
        assert_eq!(Benchmark::infer(["MOT20-01"]), Ok(Some(Benchmark::Mot20)));
        assert_eq!(Benchmark::infer(["SYN-01", "SYN-02"]), Ok(None));
        assert!(Benchmark::infer(["MOT16-02", "MOT17-02-DPM"]).is_err());
        assert!(Benchmark::infer(["MOT16-02", "SYN-01"]).is_err());
    }

    #[test]
    fn distractor_classes() {
        assert!(Benchmark::Mot17.is_distractor(7));
        assert!(!Benchmark::Mot17.is_distractor(6));
        assert!(Benchmark::Mot20.is_distractor(6));
        assert!(!Benchmark::Mot17.is_distractor(PEDESTRIAN));
        assert!(!Benchmark::Mot15.preprocesses());
    }
}

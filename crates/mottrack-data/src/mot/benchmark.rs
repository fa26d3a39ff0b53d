//! The MOTChallenge benchmarks: their evaluation rules (evaluation.md §1: MOT15 evaluates
//! every non-zero-marked gt row without preprocessing; MOT16/MOT17 remove tracker boxes matched
//! to distractors and score class-1 gt only; MOT20 adds `non_mot_vehicle` to the distractors),
//! their gt class sets, and their train and test sequence lists (what a submission holds and
//! where a sequence name belongs). `eval`, `submit` and `run` all use this one type.

use std::fmt;
use std::str::FromStr;

/// A MOTChallenge benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Benchmark {
    /// 2D MOT 2015: no distractor preprocessing, no class filter.
    #[serde(rename = "MOT15")]
    Mot15,
    /// MOT16: distractor removal, pedestrians (class 1) only.
    #[serde(rename = "MOT16")]
    Mot16,
    /// MOT17: same rules as MOT16.
    #[serde(rename = "MOT17")]
    Mot17,
    /// MOT20: as MOT17, with class 6 (non_mot_vehicle) also a distractor.
    #[serde(rename = "MOT20")]
    Mot20,
}

impl mottrack_core::named::Named for Benchmark {
    const NAMES: &'static [(Self, &'static str)] = &[
        (Benchmark::Mot15, "MOT15"),
        (Benchmark::Mot16, "MOT16"),
        (Benchmark::Mot17, "MOT17"),
        (Benchmark::Mot20, "MOT20"),
    ];
}

/// gt class 1: the only class that is scored.
pub const PEDESTRIAN: i32 = 1;
/// gt classes TrackEval knows (`pedestrian` .. `crowd`); others are rejected under preprocessing.
pub const VALID_CLASSES: std::ops::RangeInclusive<i32> = 1..=13;
/// person_on_vehicle, static_person, distractor, reflection.
const DISTRACTORS: [i32; 4] = [2, 7, 8, 12];
/// non_mot_vehicle, a distractor in MOT20 only.
const NON_MOT_VEHICLE: i32 = 6;

/// The MOT15 (2D MOT 2015) train sequences, which carry no `MOT15-` prefix.
const MOT15_TRAIN: [&str; 11] = [
    "ADL-Rundle-6",
    "ADL-Rundle-8",
    "ETH-Bahnhof",
    "ETH-Pedcross2",
    "ETH-Sunnyday",
    "KITTI-13",
    "KITTI-17",
    "PETS09-S2L1",
    "TUD-Campus",
    "TUD-Stadtmitte",
    "Venice-2",
];
/// The MOT15 test sequences.
const MOT15_TEST: [&str; 11] = [
    "ADL-Rundle-1",
    "ADL-Rundle-3",
    "AVG-TownCentre",
    "ETH-Crossing",
    "ETH-Jelmoli",
    "ETH-Linthescher",
    "KITTI-16",
    "KITTI-19",
    "PETS09-S2L2",
    "TUD-Crossing",
    "Venice-1",
];
/// The video numbers of the MOT16/MOT17 train split.
const MOT16_TRAIN_VIDEOS: [&str; 7] = ["02", "04", "05", "09", "10", "11", "13"];
/// The video numbers of the MOT16/MOT17 test split.
const MOT16_TEST_VIDEOS: [&str; 7] = ["01", "03", "06", "07", "08", "12", "14"];
/// The public detection sets of MOT17; every video is one sequence per set.
const MOT17_DETECTORS: [&str; 3] = ["DPM", "FRCNN", "SDP"];
/// The video numbers of the MOT20 train split.
const MOT20_TRAIN_VIDEOS: [&str; 4] = ["01", "02", "03", "05"];
/// The video numbers of the MOT20 test split.
const MOT20_TEST_VIDEOS: [&str; 4] = ["04", "06", "07", "08"];

/// A split of a benchmark: the folder `<BENCH>/train`, `<BENCH>/val` (DanceTrack, SportsMOT)
/// or `<BENCH>/test`, or the second half of every train sequence (`val-half`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Split {
    /// Sequences with public ground truth.
    Train,
    /// Validation sequences with public ground truth (DanceTrack, SportsMOT).
    Val,
    /// Sequences evaluated by the benchmark's server only.
    Test,
    /// The train folder's sequences, second half of each: frames `seqLength / 2 + 2` to
    /// `seqLength`, numbered from 1 (ByteTrack's and BoT-SORT's ablation split, whose 0-based
    /// frame indices start at `seqLength / 2 + 1`).
    ValHalf,
}

impl mottrack_core::named::Named for Split {
    const NAMES: &'static [(Self, &'static str)] =
        &[(Split::Train, "train"), (Split::Val, "val"), (Split::Test, "test"), (Split::ValHalf, "val-half")];
}

/// The frames of a sequence that a split uses: `first..=last` (1-based) of its `seqLength`,
/// renumbered from 1 when read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FrameWindow {
    /// The first frame used (1-based).
    pub first: u32,
    /// The last frame used.
    pub last: u32,
}

impl FrameWindow {
    /// Every frame of a sequence of `length` frames.
    pub fn all(length: u32) -> Self {
        Self { first: 1, last: length }
    }

    /// Frames used, renumbered `1..=len()`.
    pub fn len(self) -> u32 {
        (self.last + 1).saturating_sub(self.first)
    }

    /// Whether no frame is used.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// Whether every frame of a sequence of `length` frames is used.
    pub fn is_whole(self, length: u32) -> bool {
        self == Self::all(length)
    }
}

impl Split {
    /// The splits that are folders of a benchmark folder, in listing order.
    pub const ALL: [Split; 3] = [Split::Train, Split::Val, Split::Test];

    /// The folder its sequences are in: `train`, `val` or `test` (`val-half`: `train`).
    pub fn folder(self) -> &'static str {
        match self {
            Self::Train | Self::ValHalf => "train",
            Self::Val => "val",
            Self::Test => "test",
        }
    }

    /// Its name (`--split`): the folder's, or `val-half`.
    pub fn name(self) -> &'static str {
        match self {
            Self::ValHalf => "val-half",
            other => other.folder(),
        }
    }

    /// The frames of a sequence of `length` frames that it uses.
    pub fn frames(self, length: u32) -> FrameWindow {
        match self {
            Self::ValHalf => FrameWindow { first: length / 2 + 2, last: length },
            _ => FrameWindow::all(length),
        }
    }
}

impl fmt::Display for Split {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Split {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        match text.to_ascii_lowercase().as_str() {
            "train" => Ok(Self::Train),
            "val" => Ok(Self::Val),
            "test" => Ok(Self::Test),
            "val-half" => Ok(Self::ValHalf),
            _ => Err(format!(
                "unknown split {}: expected train, val, test or val-half",
                mottrack_core::error::quote_str(text)
            )),
        }
    }
}

/// Why [`Benchmark::infer`] cannot choose the rules for a set of sequence names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum InferError {
    /// Two names of different benchmarks.
    #[error(
        "sequences of different benchmarks: {first_name} is {first}, {name} is {other}; choose the rules with --benchmark"
    )]
    Mixed {
        /// The first name of a known benchmark.
        first_name: String,
        /// Its benchmark.
        first: Benchmark,
        /// A name of another benchmark.
        name: String,
        /// That benchmark.
        other: Benchmark,
    },
    /// A name of a known benchmark beside one of none.
    #[error(
        "{name} is a {benchmark} sequence but {unknown} belongs to no known benchmark; choose the rules with --benchmark"
    )]
    Unknown {
        /// The name of a known benchmark.
        name: String,
        /// Its benchmark.
        benchmark: Benchmark,
        /// The name of no known benchmark.
        unknown: String,
    },
}

impl Benchmark {
    /// Every benchmark, oldest first.
    pub const ALL: [Benchmark; 4] = [Self::Mot15, Self::Mot16, Self::Mot17, Self::Mot20];

    /// The name, which is also the folder the MOTChallenge download unpacks to (`MOT16`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Mot15 => "MOT15",
            Self::Mot16 => "MOT16",
            Self::Mot17 => "MOT17",
            Self::Mot20 => "MOT20",
        }
    }

    /// The benchmark called `name`, ignoring case (`mot16`, `MOT16`).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name().eq_ignore_ascii_case(name))
    }

    /// The sequence names of a split, sorted.
    pub fn sequences(self, split: Split) -> Vec<String> {
        let mut names: Vec<String> = match (self, split) {
            (Self::Mot15, Split::Train) => MOT15_TRAIN.iter().map(|s| s.to_string()).collect(),
            (Self::Mot15, Split::Test) => MOT15_TEST.iter().map(|s| s.to_string()).collect(),
            (Self::Mot16, Split::Train) => videos("MOT16", &MOT16_TRAIN_VIDEOS, &[]),
            (Self::Mot16, Split::Test) => videos("MOT16", &MOT16_TEST_VIDEOS, &[]),
            (Self::Mot17, Split::Train) => videos("MOT17", &MOT16_TRAIN_VIDEOS, &MOT17_DETECTORS),
            (Self::Mot17, Split::Test) => videos("MOT17", &MOT16_TEST_VIDEOS, &MOT17_DETECTORS),
            (Self::Mot20, Split::Train) => videos("MOT20", &MOT20_TRAIN_VIDEOS, &[]),
            (Self::Mot20, Split::Test) => videos("MOT20", &MOT20_TEST_VIDEOS, &[]),
            (_, Split::Val) => Vec::new(),
            (_, Split::ValHalf) => self.sequences(Split::Train),
        };
        names.sort();
        names
    }

    /// The test sequence names, sorted (what a submission holds).
    pub fn test_sequences(self) -> Vec<String> {
        self.sequences(Split::Test)
    }

    /// The train sequence names, sorted.
    pub fn train_sequences(self) -> Vec<String> {
        self.sequences(Split::Train)
    }

    /// The split a sequence of this benchmark belongs to, if it is one of its sequences.
    pub(crate) fn split_of(self, sequence: &str) -> Option<Split> {
        Split::ALL.into_iter().find(|&split| self.sequences(split).iter().any(|s| s == sequence))
    }

    /// Deep SORT's folder names for the detection files of a split, preferred first:
    /// `MOT16_train`, then `MOT16_POI_train` (the name of the files Deep SORT published).
    pub(crate) fn detection_folders(self, split: Split) -> Vec<String> {
        let split = split.folder();
        let mut folders = vec![format!("{}_{split}", self.name())];
        if matches!(self, Self::Mot16 | Self::Mot17) {
            folders.push(format!("{}_POI_{split}", self.name()));
        }
        folders
    }

    /// Whether TrackEval's preprocessing (distractor removal, class filter) applies.
    pub fn preprocesses(self) -> bool {
        self != Self::Mot15
    }

    /// Whether a tracker box matched to a gt row of `class` is removed.
    pub fn is_distractor(self, class: i32) -> bool {
        DISTRACTORS.contains(&class) || (self == Self::Mot20 && class == NON_MOT_VEHICLE)
    }

    /// The benchmark a sequence name belongs to, if it can be told from the name.
    pub(crate) fn of_sequence(name: &str) -> Option<Self> {
        let prefixes =
            [("MOT15-", Self::Mot15), ("MOT16-", Self::Mot16), ("MOT17-", Self::Mot17), ("MOT20-", Self::Mot20)];
        if let Some((_, benchmark)) = prefixes.iter().find(|(prefix, _)| name.starts_with(prefix)) {
            return Some(*benchmark);
        }
        (MOT15_TRAIN.contains(&name) || MOT15_TEST.contains(&name)).then_some(Self::Mot15)
    }

    /// The benchmark of a set of sequences: `Ok(Some(b))` when every name belongs to `b`,
    /// `Ok(None)` when no name tells, an error naming two sequences of different benchmarks.
    pub fn infer<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<Option<Self>, InferError> {
        let mut found: Option<(Self, &str)> = None;
        let mut unknown: Option<&str> = None;
        for name in names {
            match (Self::of_sequence(name), found) {
                (Some(b), None) => found = Some((b, name)),
                (Some(b), Some((first, first_name))) if b != first => {
                    return Err(InferError::Mixed {
                        first_name: first_name.to_string(),
                        first,
                        name: name.to_string(),
                        other: b,
                    });
                }
                (None, _) => unknown = unknown.or(Some(name)),
                _ => {}
            }
        }
        match (found, unknown) {
            (Some((benchmark, name)), Some(unknown)) => {
                Err(InferError::Unknown { name: name.to_string(), benchmark, unknown: unknown.to_string() })
            }
            (found, _) => Ok(found.map(|(b, _)| b)),
        }
    }
}

/// `<prefix>-<video>` or, with detectors, `<prefix>-<video>-<detector>` for each.
fn videos(prefix: &str, videos: &[&str], detectors: &[&str]) -> Vec<String> {
    let mut names = Vec::new();
    for video in videos {
        if detectors.is_empty() {
            names.push(format!("{prefix}-{video}"));
        }
        for detector in detectors {
            names.push(format!("{prefix}-{video}-{detector}"));
        }
    }
    names
}

impl fmt::Display for Benchmark {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Benchmark {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Self::from_name(text).ok_or_else(|| {
            format!(
                "unknown benchmark {}: expected MOT15, MOT16, MOT17 or MOT20",
                mottrack_core::error::quote_str(text)
            )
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
    fn split_lists() {
        assert_eq!(
            Benchmark::Mot16.test_sequences(),
            ["MOT16-01", "MOT16-03", "MOT16-06", "MOT16-07", "MOT16-08", "MOT16-12", "MOT16-14"]
        );
        let test = Benchmark::Mot17.test_sequences();
        assert_eq!(test.len(), 21);
        assert_eq!(&test[..3], ["MOT17-01-DPM", "MOT17-01-FRCNN", "MOT17-01-SDP"]);
        assert_eq!(Benchmark::Mot17.train_sequences()[20], "MOT17-13-SDP");
        assert_eq!(Benchmark::Mot20.train_sequences(), ["MOT20-01", "MOT20-02", "MOT20-03", "MOT20-05"]);
        assert_eq!(Benchmark::Mot15.sequences(Split::Train).len() + Benchmark::Mot15.sequences(Split::Test).len(), 22);
        assert_eq!(Benchmark::Mot16.split_of("MOT16-02"), Some(Split::Train));
        assert_eq!(Benchmark::Mot15.split_of("Venice-1"), Some(Split::Test));
        assert_eq!("mot20".parse::<Benchmark>(), Ok(Benchmark::Mot20));
        assert_eq!(Benchmark::Mot16.detection_folders(Split::Test), ["MOT16_test", "MOT16_POI_test"]);
        for benchmark in Benchmark::ALL {
            for name in benchmark.sequences(Split::Train).iter().chain(&benchmark.sequences(Split::Test)) {
                assert_eq!(Benchmark::of_sequence(name), Some(benchmark), "{name}");
            }
        }
    }

    #[test]
    fn distractor_classes() {
        assert!(Benchmark::Mot17.is_distractor(7));
        assert!(!Benchmark::Mot17.is_distractor(6));
        assert!(Benchmark::Mot20.is_distractor(6));
        assert!(!Benchmark::Mot17.is_distractor(PEDESTRIAN));
        assert!(!Benchmark::Mot15.preprocesses());
    }

    #[test]
    fn val_half_is_the_second_half_of_the_train_folder() {
        // MOT17-02: 600 frames; the ablation half has 299 (frames 302..=600).
        let window = Split::ValHalf.frames(600);
        assert_eq!((window.first, window.last, window.len()), (302, 600, 299));
        assert_eq!(Split::ValHalf.folder(), "train");
        assert_eq!("VAL-HALF".parse::<Split>(), Ok(Split::ValHalf));
        assert!(Split::Val.frames(5).is_whole(5));
        assert_eq!(Benchmark::Mot17.sequences(Split::ValHalf).len(), 21);
    }
}

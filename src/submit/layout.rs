//! Which result files a MOTChallenge submission holds: the benchmark, its test and train
//! sequence names, and the zip entry name of each (`<SEQ>.txt` at the zip root).

use std::fmt;

/// The benchmark a submission is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Benchmark {
    /// The 7 test sequences `MOT16-{01,03,06,07,08,12,14}`.
    #[value(name = "MOT16")]
    Mot16,
    /// The 7 test videos times the detection sets DPM, FRCNN and SDP (21 files).
    #[value(name = "MOT17")]
    Mot17,
}

/// The video numbers of the MOT16/MOT17 test split.
const TEST_VIDEOS: [&str; 7] = ["01", "03", "06", "07", "08", "12", "14"];
/// The video numbers of the MOT16/MOT17 train split.
const TRAIN_VIDEOS: [&str; 7] = ["02", "04", "05", "09", "10", "11", "13"];
/// The public detection sets of MOT17; every video is one sequence per set.
const MOT17_DETECTORS: [&str; 3] = ["DPM", "FRCNN", "SDP"];

impl Benchmark {
    /// The test sequence names, sorted.
    pub fn test_sequences(self) -> Vec<String> {
        self.sequences(&TEST_VIDEOS)
    }

    /// The train sequence names, sorted.
    pub fn train_sequences(self) -> Vec<String> {
        self.sequences(&TRAIN_VIDEOS)
    }

    fn sequences(self, videos: &[&str]) -> Vec<String> {
        let mut names = Vec::new();
        for video in videos {
            match self {
                Benchmark::Mot16 => names.push(format!("MOT16-{video}")),
                Benchmark::Mot17 => {
                    for detector in MOT17_DETECTORS {
                        names.push(format!("MOT17-{video}-{detector}"));
                    }
                }
            }
        }
        names.sort();
        names
    }
}

impl fmt::Display for Benchmark {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Benchmark::Mot16 => "MOT16",
            Benchmark::Mot17 => "MOT17",
        })
    }
}

/// The file name of a sequence's results, in a results folder and in the zip.
pub fn entry_name(sequence: &str) -> String {
    format!("{sequence}.txt")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mot16_has_seven_test_sequences() {
        let names = Benchmark::Mot16.test_sequences();
        assert_eq!(names, ["MOT16-01", "MOT16-03", "MOT16-06", "MOT16-07", "MOT16-08", "MOT16-12", "MOT16-14"]);
    }

    #[test]
    fn mot17_has_21_test_and_21_train_sequences() {
        let test = Benchmark::Mot17.test_sequences();
        assert_eq!(test.len(), 21);
        assert_eq!(&test[..3], ["MOT17-01-DPM", "MOT17-01-FRCNN", "MOT17-01-SDP"]);
        let train = Benchmark::Mot17.train_sequences();
        assert_eq!(train.len(), 21);
        assert_eq!(train[20], "MOT17-13-SDP");
        assert!(test.iter().all(|name| !train.contains(name)));
    }
}

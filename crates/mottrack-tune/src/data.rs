//! The tuning data, read once for the whole search: each sequence's Deep SORT detections
//! and its ground truth, parsed and prepared under the benchmark's rules.

use crate::error::{Result, TuneError};
use mottrack_core::error::InputError;
use mottrack_data::io::detections::DetectionFile;
use mottrack_data::io::detections::Features;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::catalog::Sequence;
use mottrack_eval::GroundTruth;
use rayon::prelude::*;
use std::path::PathBuf;

/// One sequence ready to be tracked and scored many times.
#[derive(Debug)]
pub struct TuneSequence {
    pub name: String,
    pub detections: DetectionFile,
    pub gt: GroundTruth,
    /// The camera motion, when the tuned tracker compensates it.
    pub camera: Option<std::sync::Arc<mottrack_data::mot::cmc::CameraMotion>>,
}

/// Reads `sequences` (the data layer's, as `mottrack eval` finds them) with detections
/// `detection_file(sequence)` (a `.npy`, or a `det/det.txt` for trackers without appearance)
/// decoded as `features` (what the tuned tracker reads: float64
/// ones for StrongSORT), on the current rayon pool. The benchmark rules are `rules`, else
/// inferred from the names as `eval` does. With `camera_file`, each sequence's camera motion is read from the
/// file it names (a missing or short file is an error naming it).
pub fn load(
    sequences: &[Sequence],
    detection_file: &(dyn Fn(&Sequence) -> PathBuf + Sync),
    feature_dim: usize,
    features: Features,
    camera_file: Option<&(dyn Fn(&Sequence) -> PathBuf + Sync)>,
    rules: Option<Benchmark>,
) -> Result<Vec<TuneSequence>> {
    let benchmark = match rules {
        Some(rules) => rules,
        None => Benchmark::infer(sequences.iter().map(|s| s.name.as_str()))
            .map_err(|e| TuneError::Benchmark(Box::new(e)))?
            .unwrap_or(Benchmark::Mot17),
    };
    let loaded: Vec<Result<TuneSequence, InputError>> = sequences
        .par_iter()
        .map(|sequence| {
            let path = detection_file(sequence);
            let length = sequence.info.length;
            // Features are validated (and float32 ones kept) even for trackers without appearance.
            let features = features.max(Features::Float32);
            let detections = if path.extension().is_some_and(|e| e == "txt") {
                mottrack_data::mot::det_txt::read(&path, length)
            } else {
                DetectionFile::read_as(&path, length, feature_dim, features)
            }?;
            let gt = GroundTruth::read(&sequence.gt_path(), &sequence.name, length, benchmark)?;
            let camera = match camera_file {
                Some(camera_file) => {
                    let path = camera_file(sequence);
                    let camera = mottrack_data::mot::cmc::read(&path)
                        .and_then(|camera| camera.check_covers(length).map(|()| camera))?;
                    Some(std::sync::Arc::new(camera))
                }
                None => None,
            };
            Ok(TuneSequence { name: sequence.name.clone(), detections, gt, camera })
        })
        .collect();
    let mut sequences = Vec::with_capacity(loaded.len());
    let mut errors = Vec::new();
    for result in loaded {
        match result {
            Ok(sequence) => sequences.push(sequence),
            Err(error) => errors.push(error),
        }
    }
    if !errors.is_empty() {
        return Err(TuneError::Data(errors));
    }
    Ok(sequences)
}

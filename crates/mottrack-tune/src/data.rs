//! The tuning data, read once for the whole search: each sequence's Deep SORT detections
//! and its ground truth, parsed and prepared under the benchmark's rules.

use crate::error::{Result, TuneError};
use mottrack_data::io::detections::DetectionFile;
use mottrack_data::io::detections::Features;
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_eval::GroundTruth;
use rayon::prelude::*;
use std::path::Path;

/// One sequence ready to be tracked and scored many times.
#[derive(Debug)]
pub struct TuneSequence {
    pub name: String,
    pub detections: DetectionFile,
    pub gt: GroundTruth,
    /// The camera motion, when the tuned tracker compensates it.
    pub camera: Option<std::sync::Arc<mottrack_data::mot::cmc::CameraMotion>>,
}

/// Reads `names` (sorted and deduplicated, as `mottrack eval` orders them; empty = every
/// sequence with gt) of `mot_dir` with detections `<detections_dir>/<SEQ>.npy` decoded as
/// `features` (what the tuned tracker reads: float64 ones for StrongSORT), on the current
/// rayon pool. The benchmark rules are inferred from the names as `eval` does. With
/// `camera_dir`, each sequence's camera motion `<camera_dir>/GMC-<VIDEO>.txt` is read too
/// (a missing or short file is an error naming it).
pub fn load(
    mot_dir: &Path,
    detections_dir: &Path,
    names: &[String],
    feature_dim: usize,
    features: Features,
    camera_dir: Option<&Path>,
) -> Result<Vec<TuneSequence>> {
    let inputs =
        mottrack_eval::layout::find_sequences(mot_dir, names).map_err(|e| TuneError::Data(vec![format!("{e:#}")]))?;
    let benchmark = Benchmark::infer(inputs.iter().map(|s| s.name.as_str()))
        .map_err(|e| TuneError::Data(vec![e.to_string()]))?
        .unwrap_or(Benchmark::Mot17);
    let loaded: Vec<Result<TuneSequence, String>> = inputs
        .par_iter()
        .map(|input| {
            let path = detections_dir.join(format!("{}.npy", input.name));
            // Features are validated (and float32 ones kept) even for trackers without appearance.
            let features = features.max(Features::Float32);
            let detections =
                DetectionFile::read_as(&path, input.length, feature_dim, features).map_err(|e| e.to_string())?;
            let gt =
                GroundTruth::read(&input.gt_path, &input.name, input.length, benchmark).map_err(|e| e.to_string())?;
            let camera = match camera_dir {
                Some(dir) => {
                    let path = dir.join(mottrack_data::mot::cmc::file_name(&input.name));
                    let camera = mottrack_data::mot::cmc::read(&path)
                        .and_then(|camera| camera.check_covers(input.length).map(|()| camera))
                        .map_err(|e| e.to_string())?;
                    Some(std::sync::Arc::new(camera))
                }
                None => None,
            };
            Ok(TuneSequence { name: input.name.clone(), detections, gt, camera })
        })
        .collect();
    let errors: Vec<String> = loaded.iter().filter_map(|r| r.as_ref().err().cloned()).collect();
    if !errors.is_empty() {
        return Err(TuneError::Data(errors));
    }
    Ok(loaded.into_iter().flatten().collect())
}

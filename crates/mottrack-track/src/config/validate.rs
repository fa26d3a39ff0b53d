//! Validation of a parsed config: every numeric value against its unit's range
//! ([`super::units`]), and the rules on which parts fit together.

use super::ConfigError;
use super::load::Failure;
use super::ranges;
use super::schema::{
    AppearanceConfig, LifecycleConfig, MotionConfig, OptionalGate, OutputBox, OutputTracks, StageConfig, TrackerConfig,
};

/// The longest config name accepted, in bytes (it is a folder name).
const MAX_NAME_BYTES: usize = 100;

impl TrackerConfig {
    /// Checks value ranges (each value's unit, [`super::units`]) and that the parts fit
    /// together.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_located().map_err(|failure| match failure {
            Failure::Range(range) => ConfigError::Rule(range.message),
            Failure::Rule(error) => error,
        })
    }

    /// [`Self::validate`], keeping the path of a value out of range.
    pub(super) fn validate_located(&self) -> Result<(), Failure> {
        ranges::check(self).map_err(Failure::Range)?;
        self.validate_parts().map_err(Failure::Rule)
    }

    /// The rules on names and on which parts fit together.
    fn validate_parts(&self) -> Result<(), ConfigError> {
        if self.name.is_empty()
            || self.name.contains(['/', '\\'])
            || self.name.starts_with('.')
            || self.name.chars().any(char::is_control)
            || self.name.len() > MAX_NAME_BYTES
        {
            bail!(
                "name {} must be a plain folder name (no '/', '\\', leading '.', control characters; at most {MAX_NAME_BYTES} bytes)",
                mottrack_core::error::quote_str(&self.name)
            );
        }
        if self.stages.is_empty() {
            bail!("no [[stages]]: a tracker needs at least one association stage");
        }
        let kalman = self.motion.is_xyah();
        for (index, stage) in self.stages.iter().enumerate() {
            if stage.uses_appearance() && self.appearance == (AppearanceConfig::None {}) {
                bail!("stage {index} ({}) compares appearance, but appearance.kind is \"none\"", stage.kind());
            }
            if stage.uses_mahalanobis() && !kalman {
                bail!("stage {index} ({}) needs a Mahalanobis gate, which this motion model has not", stage.kind());
            }
            let ocsort = matches!(self.motion, MotionConfig::OcSort { .. });
            match stage {
                StageConfig::SortIou { inertia: OptionalGate(Some(_)), .. } if !ocsort => {
                    bail!("stages.{index}.inertia (sort-iou) needs the observation history of motion.kind = \"ocsort\"")
                }
                StageConfig::Ocr { .. } if !ocsort => {
                    bail!("stage {index} (ocr) needs the last observations of motion.kind = \"ocsort\"")
                }
                StageConfig::Byte { .. } | StageConfig::ByteReid { .. }
                    if !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) =>
                {
                    bail!("stage {index} ({}) needs the track states of lifecycle.kind = \"bytetrack\"", stage.kind())
                }
                StageConfig::ByteReid { .. }
                    if !matches!(self.appearance, AppearanceConfig::Ema { .. } | AppearanceConfig::EmaAbove { .. }) =>
                {
                    bail!(
                        "stage {index} (byte-reid) needs a float64 EMA feature: appearance.kind = \"ema\" or \"ema-above\""
                    )
                }
                _ => {}
            }
        }
        if self.stages.iter().filter(|s| matches!(s, StageConfig::Memory { .. })).count() > 1 {
            bail!("at most one memory stage");
        }
        if matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
            && !matches!(self.motion, MotionConfig::ByteTrack { .. } | MotionConfig::BotSort { .. })
        {
            bail!("lifecycle.kind = \"bytetrack\" needs motion.kind = \"bytetrack\" or \"botsort\"");
        }
        if matches!(self.output.tracks, OutputTracks::Activated { .. } | OutputTracks::Tracked { .. })
            && !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
        {
            bail!("output.tracks.activated and output.tracks.tracked need lifecycle.kind = \"bytetrack\"");
        }
        if self.output.box_ == OutputBox::LastObservation && !matches!(self.motion, MotionConfig::OcSort { .. }) {
            bail!("output.box = \"last-observation\" needs motion.kind = \"ocsort\"");
        }
        Ok(())
    }
}

//! Validation of a parsed config: every numeric value against its unit's range
//! ([`super::units`]), and the rules on which parts fit together.

use super::ConfigError;
use super::load::Failure;
use super::ranges;
use super::rules::{MAX_NAME_BYTES, Rule};
use super::schema::{AppearanceConfig, LifecycleConfig, MotionConfig, OutputBox, OutputTracks, TrackerConfig};
use super::stage::{OptionalGate, StageConfig};

/// `return Err(Rule::...)`.
macro_rules! bail {
    ($rule:expr) => {
        return Err($rule)
    };
}

impl TrackerConfig {
    /// Checks value ranges (each value's unit, [`super::units`]) and that the parts fit
    /// together.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_located().map_err(|failure| match failure {
            Failure::Range(range) => ConfigError::Rule(range.rule),
            Failure::Rule(rule) => ConfigError::Rule(rule),
        })
    }

    /// [`Self::validate`], keeping the path of a value out of range.
    pub(super) fn validate_located(&self) -> Result<(), Failure> {
        ranges::check(self).map_err(Failure::Range)?;
        self.validate_parts().map_err(Failure::Rule)
    }

    /// The rules on names and on which parts fit together.
    fn validate_parts(&self) -> Result<(), Rule> {
        if self.name.is_empty()
            || self.name.contains(['/', '\\'])
            || self.name.starts_with('.')
            || self.name.chars().any(char::is_control)
            || self.name.len() > MAX_NAME_BYTES
        {
            bail!(Rule::Name { name: self.name.clone() });
        }
        if self.stages.is_empty() {
            bail!(Rule::NoStages);
        }
        let kalman = self.motion.is_xyah();
        for (index, stage) in self.stages.iter().enumerate() {
            if stage.uses_appearance() && self.appearance == (AppearanceConfig::None {}) {
                bail!(Rule::NeedsAppearance { stage: index, kind: stage.kind() });
            }
            if stage.uses_mahalanobis() && !kalman {
                bail!(Rule::NeedsMahalanobis { stage: index, kind: stage.kind() });
            }
            let ocsort = self.motion.has_observations();
            match stage {
                StageConfig::SortIou { inertia: OptionalGate(Some(_)), .. }
                | StageConfig::SortIouReid { inertia: OptionalGate(Some(_)), .. }
                    if !ocsort =>
                {
                    bail!(Rule::InertiaNeedsOcsort { stage: index, kind: stage.kind() })
                }
                StageConfig::SortIouReid { .. } if !matches!(self.appearance, AppearanceConfig::EmaTrust { .. }) => {
                    bail!(Rule::NeedsTrustFeature { stage: index })
                }
                StageConfig::Ocr { .. } if !ocsort => {
                    bail!(Rule::OcrNeedsOcsort { stage: index })
                }
                StageConfig::Byte { .. } | StageConfig::ByteReid { .. }
                    if !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. }) =>
                {
                    bail!(Rule::NeedsByteLifecycle { stage: index, kind: stage.kind() })
                }
                StageConfig::ByteReid { .. }
                    if !matches!(self.appearance, AppearanceConfig::Ema { .. } | AppearanceConfig::EmaAbove { .. }) =>
                {
                    bail!(Rule::NeedsEmaFeature { stage: index })
                }
                _ => {}
            }
        }
        if self.stages.iter().filter(|s| matches!(s, StageConfig::Memory { .. })).count() > 1 {
            bail!(Rule::SeveralMemoryStages);
        }
        if matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
            && !matches!(self.motion, MotionConfig::ByteTrack { .. } | MotionConfig::BotSort { .. })
        {
            bail!(Rule::ByteLifecycleMotion);
        }
        if matches!(self.output.tracks, OutputTracks::Activated { .. } | OutputTracks::Tracked { .. })
            && !matches!(self.lifecycle, LifecycleConfig::ByteTrack { .. })
        {
            bail!(Rule::OutputTracksLifecycle);
        }
        if self.output.box_ == OutputBox::LastObservation && !self.motion.has_observations() {
            bail!(Rule::LastObservationMotion);
        }
        Ok(())
    }
}

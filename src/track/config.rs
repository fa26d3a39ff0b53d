//! Tracker configuration as data: one struct of small strategy enums that carry their
//! thresholds. A variant is a config file (`configs/*.toml`); every key is required, so a
//! config records everything that ran and a results folder can be reproduced from it.

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A complete tracker configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerConfig {
    /// The variant name; results go to `<out>/<name>/`.
    pub name: String,
    /// Which detections enter the tracker.
    pub detections: DetectionConfig,
    /// The appearance (matching cascade) stage.
    pub appearance: AppearanceConfig,
    /// The overlap stage that follows the cascade.
    pub overlap: OverlapConfig,
    /// Track birth and death.
    pub lifecycle: LifecycleConfig,
    /// The occlusion memory, or `mode = "off"`.
    pub memory: MemoryConfig,
}

/// Detection filtering (deep_sort_app's command-line options).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Keep detections with `confidence >= min_confidence`.
    pub min_confidence: f64,
    /// Non-maximum suppression: drop a box whose overlap with a higher-scored box, over
    /// its own "+1" pixel area, exceeds this (1.0 keeps everything, but still sorts).
    pub nms_max_overlap: f64,
    /// Drop boxes with height `< min_height` pixels.
    pub min_height: f64,
}

/// The appearance stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AppearanceConfig {
    /// Cosine-distance gate of the cascade.
    pub max_cosine_distance: f64,
    /// Samples kept per track (the gallery budget).
    pub nn_budget: usize,
    /// Squared-Mahalanobis gate (chi-square 95 % quantile, 4 dof).
    pub gating_threshold: f64,
}

/// The box-overlap measure of the second stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OverlapMetric {
    /// Intersection over union (Deep SORT).
    Iou,
    /// Sørensen–Dice coefficient (the thesis).
    Dice,
}

/// The overlap stage: cost `1 - overlap(predicted track box, detection box)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OverlapConfig {
    /// IoU or Dice.
    pub metric: OverlapMetric,
    /// Pairs with cost above this are not matched.
    pub max_distance: f64,
}

/// Track birth and death.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LifecycleConfig {
    /// A track is deleted when it has not been updated for more than this many frames.
    pub max_age: u32,
    /// A tentative track is confirmed once it has this many hits.
    pub n_init: u32,
}

/// The occlusion memory of `dice-memory`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "lowercase", deny_unknown_fields)]
pub enum MemoryConfig {
    /// No memory (Deep SORT).
    Off {},
    /// Re-identify unmatched detections against remembered tracks by Dice overlap.
    Dice {
        /// An entry leaves when `frame - last_seen > memory_max_age`.
        memory_max_age: u32,
        /// Pairs with cost `1 - dice` above this are not matched.
        memory_max_distance: f64,
        /// `"off"`, or a cosine-distance gate against the remembered appearance samples.
        memory_max_cosine_distance: OptionalGate,
        /// Also apply the cascade's Mahalanobis gate to memory candidates.
        memory_gate_mahalanobis: bool,
    },
}

/// A threshold that can be switched off: the string `"off"` or a number in a config file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptionalGate(pub Option<f64>);

impl Serialize for OptionalGate {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Some(value) => serializer.serialize_f64(value),
            None => serializer.serialize_str("off"),
        }
    }
}

impl<'de> Deserialize<'de> for OptionalGate {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(deserializer)? {
            Raw::Number(value) => Ok(Self(Some(value))),
            Raw::Text(text) if text == "off" => Ok(Self(None)),
            Raw::Text(text) => Err(serde::de::Error::custom(format!("expected a number or \"off\", found {text:?}"))),
        }
    }
}

/// The built-in variants: (name, TOML text), the files in `configs/`.
pub const BUILT_IN: [(&str, &str); 3] = [
    ("baseline", include_str!("../../configs/baseline.toml")),
    ("dice", include_str!("../../configs/dice.toml")),
    ("dice-memory", include_str!("../../configs/dice-memory.toml")),
];

/// A config together with the exact text it was read from (copied into results folders).
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    /// The parsed config.
    pub config: TrackerConfig,
    /// The TOML text as read.
    pub text: String,
}

impl TrackerConfig {
    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let config: TrackerConfig = toml::from_str(text).with_context(|| format!("invalid tracker config {origin}"))?;
        config.validate().with_context(|| format!("invalid tracker config {origin}"))?;
        Ok(config)
    }

    /// Checks value ranges.
    pub fn validate(&self) -> Result<()> {
        if self.name.is_empty() || self.name.contains(['/', '\\']) || self.name.starts_with('.') {
            bail!("name {:?} must be a plain folder name", self.name);
        }
        let unit = |key: &str, value: f64| -> Result<()> {
            if !(0.0..=2.0).contains(&value) {
                bail!("{key} = {value} is outside 0..=2");
            }
            Ok(())
        };
        unit("detections.nms_max_overlap", self.detections.nms_max_overlap)?;
        unit("appearance.max_cosine_distance", self.appearance.max_cosine_distance)?;
        unit("overlap.max_distance", self.overlap.max_distance)?;
        if !self.detections.min_confidence.is_finite() || !self.detections.min_height.is_finite() {
            bail!("detections.min_confidence and min_height must be finite");
        }
        if self.appearance.nn_budget == 0 {
            bail!("appearance.nn_budget must be at least 1");
        }
        if self.appearance.gating_threshold.is_nan() || self.appearance.gating_threshold <= 0.0 {
            bail!("appearance.gating_threshold must be positive");
        }
        if self.lifecycle.n_init == 0 {
            bail!("lifecycle.n_init must be at least 1");
        }
        if let MemoryConfig::Dice { memory_max_distance, memory_max_cosine_distance, .. } = &self.memory {
            unit("memory.memory_max_distance", *memory_max_distance)?;
            if let Some(value) = memory_max_cosine_distance.0 {
                unit("memory.memory_max_cosine_distance", value)?;
            }
        }
        Ok(())
    }

    /// Whether this config needs appearance features (a Deep SORT `.npy` file); configs
    /// that need none run from a sequence's own `det/det.txt`. Every config needs them
    /// today (all three variants run the appearance cascade).
    pub fn needs_features(&self) -> bool {
        true
    }

    /// The built-in config called `name`.
    pub fn built_in(name: &str) -> Result<LoadedConfig> {
        let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name) else {
            let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
            bail!("unknown variant {name:?}; built-in variants are {}", names.join(", "));
        };
        let config = Self::from_toml(text, &format!("configs/{name}.toml (built in)"))?;
        Ok(LoadedConfig { config, text: text.to_string() })
    }

    /// Reads a config file.
    pub fn read(path: &Path) -> Result<LoadedConfig> {
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read config {}", path.display()))?;
        let config = Self::from_toml(&text, &path.display().to_string())?;
        Ok(LoadedConfig { config, text })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_configs_parse_and_carry_the_spec_values() {
        let baseline = TrackerConfig::built_in("baseline").unwrap().config;
        assert_eq!(baseline.detections.min_confidence, 0.3);
        assert_eq!(baseline.detections.nms_max_overlap, 1.0);
        assert_eq!(baseline.appearance.max_cosine_distance, 0.2);
        assert_eq!(baseline.appearance.nn_budget, 100);
        assert_eq!(baseline.appearance.gating_threshold, 9.4877);
        assert_eq!(baseline.overlap, OverlapConfig { metric: OverlapMetric::Iou, max_distance: 0.7 });
        assert_eq!(baseline.lifecycle, LifecycleConfig { max_age: 30, n_init: 3 });
        assert_eq!(baseline.memory, MemoryConfig::Off {});
        let dice = TrackerConfig::built_in("dice").unwrap().config;
        assert_eq!(dice.overlap.metric, OverlapMetric::Dice);
        assert_eq!(dice.memory, MemoryConfig::Off {});
        let memory = TrackerConfig::built_in("dice-memory").unwrap().config;
        assert_eq!(
            memory.memory,
            MemoryConfig::Dice {
                memory_max_age: 60,
                memory_max_distance: 0.7,
                memory_max_cosine_distance: OptionalGate(None),
                memory_gate_mahalanobis: false
            }
        );
        for (name, _) in BUILT_IN {
            assert_eq!(TrackerConfig::built_in(name).unwrap().config.name, name);
        }
    }

    #[test]
    fn missing_and_unknown_keys_are_errors() {
        let text: String =
            BUILT_IN[0].1.lines().filter(|l| !l.starts_with("n_init")).map(|l| format!("{l}\n")).collect();
        let error = format!("{:#}", TrackerConfig::from_toml(&text, "x.toml").unwrap_err());
        assert!(error.contains("n_init"), "{error}");
        let text = format!("extra = 1\n{}", BUILT_IN[0].1);
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
        // An unknown key in the memory table of a variant without memory is an error too.
        let text = format!("{}memory_max_age = 60\n", BUILT_IN[0].1);
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
        let text = BUILT_IN[2].1.replace("memory_max_cosine_distance = \"off\"", "memory_max_cosine_distance = 0.3 ");
        let config = TrackerConfig::from_toml(&text, "x.toml").unwrap();
        assert!(
            matches!(config.memory, MemoryConfig::Dice { memory_max_cosine_distance: OptionalGate(Some(v)), .. } if v == 0.3)
        );
        let text = BUILT_IN[2].1.replace("memory_max_cosine_distance = \"off\"", "memory_max_cosine_distance = \"of\"");
        assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
    }
}

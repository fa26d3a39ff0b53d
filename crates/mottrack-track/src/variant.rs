//! A variant to run: an engine config ([`crate::config::TrackerConfig`]) with the
//! exact text it was read from. Every tracker, Deep SORT's family and the peers SORT,
//! ByteTrack and OC-SORT alike, is such a config.

use crate::config::{ConfigError, LoadedConfig, Result, TrackerConfig};
use std::path::Path;

/// The built-in peer variants: (name, TOML text), the files in `configs/` (also in
/// [`crate::config::BUILT_IN`]). These are the built-in trackers that need no
/// appearance features, in publication order.
pub const PEER_BUILT_IN: [(&str, &str); 3] = [
    ("sort", include_str!("../../../configs/sort.toml")),
    ("bytetrack", include_str!("../../../configs/bytetrack.toml")),
    ("ocsort", include_str!("../../../configs/ocsort.toml")),
];

/// The names of every built-in variant: the Deep SORT family, then the peers in
/// publication order (SORT, ByteTrack, OC-SORT).
pub fn built_in_names() -> Vec<&'static str> {
    let peers: Vec<&'static str> = PEER_BUILT_IN.iter().map(|(name, _)| *name).collect();
    let family = crate::config::BUILT_IN.iter().map(|(name, _)| *name).filter(|n| !peers.contains(n));
    family.chain(peers.iter().copied()).collect()
}

/// A loaded variant: the parsed config and the exact text it was read from.
pub type VariantConfig = LoadedConfig;

impl LoadedConfig {
    /// The variant name (its results folder).
    pub fn name(&self) -> &str {
        &self.config.name
    }

    /// The TOML text it was read from.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether the tracker reads appearance features.
    pub fn needs_features(&self) -> bool {
        self.config.needs_features()
    }

    /// Whether the tracker reads float64 appearance features (StrongSORT's EMA).
    pub fn needs_float64_features(&self) -> bool {
        self.config.needs_float64_features()
    }

    /// What the tracker reads of each detection's appearance feature.
    pub fn features(&self) -> mottrack_data::io::detections::Features {
        use mottrack_data::io::detections::Features;
        if self.needs_float64_features() {
            Features::Float64
        } else if self.needs_features() {
            Features::Float32
        } else {
            Features::None
        }
    }

    /// Parses and validates TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let config = TrackerConfig::from_toml(text, origin)?;
        Ok(Self { config, text: text.to_string() })
    }

    /// The built-in variant called `name`.
    pub fn built_in(name: &str) -> Result<Self> {
        TrackerConfig::built_in(name).map_err(|_| {
            ConfigError(format!(
                "unknown variant {}; built-in variants are {}",
                mottrack_core::error::quote_str(name),
                built_in_names().join(", ")
            ))
        })
    }

    /// Reads a config file.
    pub fn read(path: &Path) -> Result<Self> {
        TrackerConfig::read(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LifecycleConfig, MotionConfig};

    #[test]
    fn built_in_bytetrack_carries_the_reference_parameters() {
        let byte = VariantConfig::built_in("bytetrack").unwrap();
        assert_eq!(byte.config.motion, MotionConfig::ByteTrack {});
        assert_eq!(
            byte.config.lifecycle,
            LifecycleConfig::ByteTrack { max_time_lost: 30, birth_score: 0.7, duplicate_distance: 0.15 }
        );
        assert_eq!(byte.config.stages.len(), 3);
        let error = VariantConfig::built_in("nope").unwrap_err().to_string();
        assert!(error.contains("sort") && error.contains("baseline"), "{error}");
    }

    #[test]
    fn the_peers_are_the_built_ins_that_need_no_features() {
        let featureless: Vec<&str> = crate::config::BUILT_IN
            .iter()
            .filter(|(name, _)| !VariantConfig::built_in(name).unwrap().needs_features())
            .map(|(name, _)| *name)
            .collect();
        let mut peers: Vec<&str> = PEER_BUILT_IN.iter().map(|(name, _)| *name).collect();
        peers.sort();
        let mut featureless = featureless;
        featureless.sort();
        assert_eq!(peers, featureless);
    }
}

//! A variant to run: a config of the Deep SORT family ([`TrackerConfig`]) or of a peer
//! tracker (SORT, ByteTrack, OC-SORT: [`PeerVariant`], a file with a `[peer]` table).

use crate::track::config::{LoadedConfig, TrackerConfig};
use crate::track::peers::run::PeerVariant;
use anyhow::{Context, Result, bail};
use std::path::Path;

/// The built-in peer variants: (name, TOML text), the files in `configs/`.
/// SORT and OC-SORT are engine configs (also in [`crate::track::config::BUILT_IN`]);
/// ByteTrack is still a `[peer]` config. These are the built-in trackers that need no
/// appearance features, in publication order.
pub const PEER_BUILT_IN: [(&str, &str); 3] = [
    ("sort", include_str!("../../configs/sort.toml")),
    ("bytetrack", include_str!("../../configs/bytetrack.toml")),
    ("ocsort", include_str!("../../configs/ocsort.toml")),
];

/// The names of every built-in variant: the Deep SORT family, then the peers in
/// publication order (SORT, ByteTrack, OC-SORT).
pub fn built_in_names() -> Vec<&'static str> {
    let peers: Vec<&'static str> = PEER_BUILT_IN.iter().map(|(name, _)| *name).collect();
    let family = crate::track::config::BUILT_IN.iter().map(|(name, _)| *name).filter(|n| !peers.contains(n));
    family.chain(peers.iter().copied()).collect()
}

/// A loaded variant and the exact text it was read from.
#[derive(Debug, Clone)]
pub enum VariantConfig {
    /// Deep SORT and its variants.
    DeepSort(LoadedConfig),
    /// A peer tracker.
    Peer {
        /// The parsed config.
        variant: PeerVariant,
        /// The TOML text as read.
        text: String,
    },
}

impl VariantConfig {
    /// The variant name (its results folder).
    pub fn name(&self) -> &str {
        match self {
            Self::DeepSort(loaded) => &loaded.config.name,
            Self::Peer { variant, .. } => &variant.name,
        }
    }

    /// The TOML text it was read from.
    pub fn text(&self) -> &str {
        match self {
            Self::DeepSort(loaded) => &loaded.text,
            Self::Peer { text, .. } => text,
        }
    }

    /// Whether the tracker reads appearance features.
    pub fn needs_features(&self) -> bool {
        match self {
            Self::DeepSort(loaded) => loaded.config.needs_features(),
            Self::Peer { .. } => false,
        }
    }

    /// Whether the tracker reads float64 appearance features (StrongSORT's EMA).
    pub fn needs_float64_features(&self) -> bool {
        match self {
            Self::DeepSort(loaded) => loaded.config.needs_float64_features(),
            Self::Peer { .. } => false,
        }
    }

    /// Parses TOML text: a file with a `[peer]` table is a peer tracker.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let table: toml::Table = toml::from_str(text).with_context(|| format!("invalid tracker config {origin}"))?;
        if !table.contains_key("peer") {
            let config = TrackerConfig::from_toml(text, origin)?;
            return Ok(Self::DeepSort(LoadedConfig { config, text: text.to_string() }));
        }
        let variant: PeerVariant = toml::from_str(text).with_context(|| format!("invalid tracker config {origin}"))?;
        variant.validate().with_context(|| format!("invalid tracker config {origin}"))?;
        Ok(Self::Peer { variant, text: text.to_string() })
    }

    /// The built-in variant called `name`.
    pub fn built_in(name: &str) -> Result<Self> {
        if let Some((_, text)) = PEER_BUILT_IN.iter().find(|(n, _)| *n == name) {
            return Self::from_toml(text, &format!("configs/{name}.toml (built in)"));
        }
        TrackerConfig::built_in(name).map(Self::DeepSort).map_err(|_| {
            anyhow::anyhow!("unknown variant {name:?}; built-in variants are {}", built_in_names().join(", "))
        })
    }

    /// Reads a config file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read config {}", path.display()))?;
        Self::from_toml(&text, &path.display().to_string())
    }
}

impl PeerVariant {
    /// Checks names and value ranges.
    pub fn validate(&self) -> Result<()> {
        use crate::track::peers::run::PeerTracker;
        if self.name.is_empty() || self.name.contains(['/', '\\']) || self.name.starts_with('.') {
            bail!("name {:?} must be a plain folder name", self.name);
        }
        let finite = |key: &str, value: f64| -> Result<()> {
            if !value.is_finite() {
                bail!("peer.tracker.{key} = {value} must be a finite number");
            }
            Ok(())
        };
        match &self.peer.tracker {
            PeerTracker::ByteTrack(c) => {
                for (key, value) in [
                    ("track_thresh", c.track_thresh),
                    ("low_thresh", c.low_thresh),
                    ("birth_margin", c.birth_margin),
                    ("match_thresh", c.match_thresh),
                    ("second_match_thresh", c.second_match_thresh),
                    ("unconfirmed_match_thresh", c.unconfirmed_match_thresh),
                    ("track_buffer", c.track_buffer),
                    ("frame_rate", c.frame_rate),
                    ("duplicate_distance", c.duplicate_distance),
                    ("min_box_area", c.min_box_area),
                    ("max_aspect_ratio", c.max_aspect_ratio),
                ] {
                    finite(key, value)?;
                }
                if c.track_buffer < 0.0 || c.frame_rate <= 0.0 {
                    bail!("peer.tracker.track_buffer must be >= 0 and frame_rate > 0");
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::peers::run::PeerTracker;

    #[test]
    fn built_in_peer_configs_carry_the_reference_parameters() {
        let VariantConfig::Peer { variant, .. } = VariantConfig::built_in("bytetrack").unwrap() else { panic!() };
        let PeerTracker::ByteTrack(c) = variant.peer.tracker;
        assert_eq!((c.track_thresh, c.match_thresh, c.track_buffer, c.frame_rate), (0.6, 0.9, 30.0, 30.0));
        assert_eq!(c.track_thresh + c.birth_margin, 0.7);
        assert!(matches!(VariantConfig::built_in("sort").unwrap(), VariantConfig::DeepSort(_)));
        assert!(matches!(VariantConfig::built_in("ocsort").unwrap(), VariantConfig::DeepSort(_)));
        assert!(matches!(VariantConfig::built_in("baseline").unwrap(), VariantConfig::DeepSort(_)));
        let error = VariantConfig::built_in("nope").unwrap_err().to_string();
        assert!(error.contains("sort") && error.contains("baseline"), "{error}");
    }

    #[test]
    fn missing_and_unknown_peer_keys_are_errors() {
        let text = PEER_BUILT_IN[1].1;
        let without: String =
            text.lines().filter(|l| !l.starts_with("match_thresh")).map(|l| format!("{l}\n")).collect();
        let error = format!("{:#}", VariantConfig::from_toml(&without, "x.toml").unwrap_err());
        assert!(error.contains("match_thresh"), "{error}");
        let extra = text.replace("[peer.tracker]", "[peer.tracker]\nbogus = 1");
        assert!(VariantConfig::from_toml(&extra, "x.toml").is_err());
        let nan = text.replace("match_thresh = 0.9", "match_thresh = nan");
        assert!(VariantConfig::from_toml(&nan, "x.toml").is_err());
    }
}

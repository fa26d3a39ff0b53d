//! The samplers that decide each trial's parameters: `grid` (every combination, in a fixed
//! order), `random` (seeded, each trial from its own stream) and `tpe` ([`super::tpe`]).
//!
//! A grid or random trial's parameters depend only on the space, the seed and the trial's
//! id, never on the order in which trials run: that makes resuming, thread counts and
//! shards irrelevant to what is tried.

use crate::space::{ParamKind, Space};
use mottrack_core::random::Random;

/// How trial parameters are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SamplerKind {
    /// Every combination of choices and stepped int ranges, first parameter slowest.
    Grid,
    /// Independent uniform (or log-uniform) draws, one seeded stream per trial.
    Random,
    /// Tree-structured Parzen Estimator (the `tpe` crate): random start-up trials, then
    /// batches of trials drawn from the history.
    Tpe,
}

impl mottrack_core::named::Named for SamplerKind {
    const NAMES: &'static [(Self, &'static str)] =
        &[(SamplerKind::Grid, "grid"), (SamplerKind::Random, "random"), (SamplerKind::Tpe, "tpe")];
}

impl SamplerKind {
    /// The name used on the command line and in journals.
    pub fn name(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Random => "random",
            Self::Tpe => "tpe",
        }
    }
}

/// The grid point `index` (0-based, `< space.grid_size()`): mixed radix, last parameter fastest.
pub fn grid_values(space: &Space, mut index: u64) -> Vec<toml::Value> {
    let mut values = vec![toml::Value::Boolean(false); space.params.len()];
    for (slot, param) in space.params.iter().enumerate().rev() {
        let count = param.kind.count().unwrap_or(1);
        values[slot] = param.kind.value_at(index % count);
        index /= count;
    }
    values
}

/// The parameters of random trial `trial` for `seed`.
pub fn random_values(space: &Space, seed: u64, trial: u64) -> Vec<toml::Value> {
    let mut random = Random::derived(seed, trial);
    space.params.iter().map(|param| draw(&param.kind, &mut random)).collect()
}

/// One uniform (or log-uniform) draw from a range.
pub(crate) fn draw(kind: &ParamKind, random: &mut Random) -> toml::Value {
    match kind {
        ParamKind::Int { low, high, log: true, .. } => {
            let (a, b) = ((*low as f64).ln(), (*high as f64 + 1.0).ln());
            let value = random.range(a, b).exp().floor() as i64;
            toml::Value::Integer(value.clamp(*low, *high))
        }
        ParamKind::Float { low, high, log } => {
            let value = if *log { random.range(low.ln(), high.ln()).exp() } else { random.range(*low, *high) };
            toml::Value::Float(value.clamp(*low, *high))
        }
        other => {
            let count = other.count().unwrap_or(1);
            other.value_at(random.index(count as usize) as u64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn grid_is_mixed_radix_and_random_is_a_function_of_the_trial() {
        let space = Space::parse(
            "base = \"baseline\"\nlifecycle.max_age = { int = [10, 30], step = 10 }\nstages.overlap.metric = { choice = [\"iou\", \"dice\"] }\n",
            "s",
            Path::new("."),
        )
        .unwrap();
        let points: Vec<String> = (0..6).map(|k| format!("{:?}", grid_values(&space, k))).collect();
        assert!(points[0].contains("10") && points[0].contains("iou"));
        assert!(points[1].contains("10") && points[1].contains("dice"));
        assert!(points[5].contains("30") && points[5].contains("dice"));
        assert_eq!(random_values(&space, 7, 3), random_values(&space, 7, 3));
        let draws: std::collections::BTreeSet<String> =
            (0..50).map(|k| format!("{:?}", random_values(&space, 7, k))).collect();
        assert!(draws.len() > 3);
    }
}

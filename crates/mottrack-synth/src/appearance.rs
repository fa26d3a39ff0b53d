//! Appearance features: each identity has a random unit base vector in 128 dimensions
//! (look-alikes and reflections a base close to another's), and every detection's feature
//! is that base plus Gaussian noise that grows as the person is hidden, normalised to unit
//! length, as the Deep SORT feature extractor's outputs are.

use super::scene::{Look, Scene};
use mottrack_core::random::Random;
use std::collections::BTreeMap;

/// Feature length of the Deep SORT appearance descriptor.
pub const FEATURE_DIM: usize = 128;
/// Per-component noise of a fully visible person's feature.
const BASE_NOISE: f64 = 0.02;
/// Extra per-component noise of a fully hidden person (scaled by the hidden fraction).
const OCCLUSION_NOISE: f64 = 0.06;
/// How far a look-alike's base is from its model's (relative length of the offset).
const LOOK_ALIKE_OFFSET: f64 = 0.45;

/// A feature vector in f64 before it is stored as f32.
pub type Feature = [f64; FEATURE_DIM];

/// A random unit vector.
pub fn random_unit(random: &mut Random) -> Feature {
    let mut vector = [0.0; FEATURE_DIM];
    for value in &mut vector {
        *value = random.normal();
    }
    normalised(vector)
}

fn normalised(mut vector: Feature) -> Feature {
    let norm = vector.iter().map(|v| v * v).sum::<f64>().sqrt();
    for value in &mut vector {
        *value /= norm;
    }
    vector
}

/// The base vector of every actor of `scene`, by id.
pub fn base_vectors(scene: &Scene, random: &mut Random) -> BTreeMap<u32, Feature> {
    let mut bases = BTreeMap::new();
    for actor in scene.actors.iter().filter(|a| a.look == Look::Own) {
        bases.insert(actor.id, random_unit(random));
    }
    for actor in &scene.actors {
        if let Look::Like(model) = actor.look {
            let model = bases.get(&model).copied().unwrap_or_else(|| random_unit(random));
            let offset = random_unit(random);
            let mut base = [0.0; FEATURE_DIM];
            for (index, value) in base.iter_mut().enumerate() {
                *value = model[index] + LOOK_ALIKE_OFFSET * offset[index];
            }
            bases.insert(actor.id, normalised(base));
        }
    }
    bases
}

/// One observed feature of a person with `base`, `visibility` in [0, 1] visible.
pub fn observe(base: &Feature, visibility: f64, extra_noise: f64, random: &mut Random) -> Feature {
    let sigma = BASE_NOISE + OCCLUSION_NOISE * (1.0 - visibility) + extra_noise;
    let mut vector = [0.0; FEATURE_DIM];
    for (index, value) in vector.iter_mut().enumerate() {
        *value = base[index] + sigma * random.normal();
    }
    normalised(vector)
}

/// Cosine distance of two unit vectors.
#[cfg(test)]
pub(crate) fn cosine_distance(a: &Feature, b: &Feature) -> f64 {
    1.0 - a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::scenes;

    #[test]
    fn same_identity_is_within_the_cosine_gate_and_others_are_not() {
        let scene = &scenes()[0];
        let mut random = Random::new(5);
        let bases = base_vectors(scene, &mut random);
        let a1 = observe(&bases[&1], 1.0, 0.0, &mut random);
        let a2 = observe(&bases[&1], 1.0, 0.0, &mut random);
        let other = observe(&bases[&2], 1.0, 0.0, &mut random);
        assert!(cosine_distance(&a1, &a2) < 0.1, "{}", cosine_distance(&a1, &a2));
        assert!(cosine_distance(&a1, &other) > 0.6);
        // 6 looks like 5: within Deep SORT's 0.2 gate, so appearance alone cannot tell them apart.
        let look_alike = observe(&bases[&6], 1.0, 0.0, &mut random);
        let model = observe(&bases[&5], 1.0, 0.0, &mut random);
        assert!(cosine_distance(&look_alike, &model) < 0.2, "{}", cosine_distance(&look_alike, &model));
        let norm: f64 = a1.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12);
    }
}

//! Appearance: L2-normalised float32 embeddings, the per-track gallery of recent samples
//! (budget 100) and the nearest-neighbour cosine distance of Deep SORT's metric.
//!
//! The reference computes `1 - a @ b.T` in float32 on row-normalised features and takes
//! the minimum over a track's samples. Normalising is done once per detection here (the
//! reference repeats it on every call, with the same result), so the hot loop is a plain
//! float32 dot product that the compiler vectorises.

/// numpy's pairwise summation of a float32 slice (`np.add.reduce`), used for the
/// squared norm so that the normalised feature is bit-identical to the reference.
fn pairwise_sum(values: &[f32]) -> f32 {
    let n = values.len();
    if n < 8 {
        values.iter().fold(0.0_f32, |acc, &v| acc + v)
    } else if n <= 128 {
        let mut r = [0.0_f32; 8];
        r.copy_from_slice(&values[..8]);
        let mut i = 8;
        while i + 8 <= n {
            for (j, slot) in r.iter_mut().enumerate() {
                *slot += values[i + j];
            }
            i += 8;
        }
        let mut result = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &v in &values[i..] {
            result += v;
        }
        result
    } else {
        let half = n / 2;
        let split = half - half % 8;
        pairwise_sum(&values[..split]) + pairwise_sum(&values[split..])
    }
}

/// Divides a float32 feature by its float32 L2 norm, as `x / np.linalg.norm(x)` does.
pub fn normalize(feature: &[f32]) -> Vec<f32> {
    let squares: Vec<f32> = feature.iter().map(|&v| v * v).collect();
    let norm = pairwise_sum(&squares).sqrt();
    feature.iter().map(|&v| v / norm).collect()
}

/// Float32 dot product with eight independent accumulators (vectorisable).
#[inline]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    debug_assert_eq!(a.len(), b.len());
    let mut lanes = [0.0_f32; 8];
    let mut chunks_a = a.chunks_exact(8);
    let mut chunks_b = b.chunks_exact(8);
    for (x, y) in (&mut chunks_a).zip(&mut chunks_b) {
        for j in 0..8 {
            lanes[j] += x[j] * y[j];
        }
    }
    let mut total = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
    for (x, y) in chunks_a.remainder().iter().zip(chunks_b.remainder()) {
        total += x * y;
    }
    total
}

/// The recent normalised appearance samples of one track, oldest first, at most
/// `budget` of them (Deep SORT's `nn_budget`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Gallery {
    dimension: usize,
    samples: Vec<f32>,
}

impl Gallery {
    /// An empty gallery for features of `dimension` values.
    pub fn new(dimension: usize) -> Self {
        Self { dimension, samples: Vec::new() }
    }

    /// Number of samples held.
    pub fn len(&self) -> usize {
        if self.dimension == 0 { 0 } else { self.samples.len() / self.dimension }
    }

    /// True when no sample is held.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Appends samples (each of `dimension` values) and drops the oldest beyond `budget`.
    pub fn extend(&mut self, features: &[f32], budget: usize) {
        self.samples.extend_from_slice(features);
        let keep = budget.saturating_mul(self.dimension);
        if self.samples.len() > keep {
            let drop = self.samples.len() - keep;
            self.samples.drain(..drop);
        }
    }

    /// The smallest cosine distance `1 - a.b` (float32) between `feature` and any sample,
    /// widened to f64; `None` for an empty gallery.
    pub fn min_cosine_distance(&self, feature: &[f32]) -> Option<f64> {
        if self.samples.is_empty() {
            return None;
        }
        let mut best = f32::INFINITY;
        for sample in self.samples.chunks_exact(self.dimension) {
            let distance = 1.0_f32 - dot(sample, feature);
            if distance < best {
                best = distance;
            }
        }
        Some(f64::from(best))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairwise_sum_matches_numpy_blocking() {
        let values: Vec<f32> = (0..128).map(|i| i as f32 * 0.1).collect();
        let mut r = [0.0_f32; 8];
        for (i, v) in values.iter().enumerate() {
            r[i % 8] += v;
        }
        let expected = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        assert_eq!(pairwise_sum(&values), expected);
        assert_eq!(pairwise_sum(&[1.0, 2.0, 3.0]), 6.0);
    }

    #[test]
    fn normalized_features_have_unit_length() {
        let v = normalize(&[3.0, 4.0]);
        assert_eq!(v, vec![0.6, 0.8]);
        let long: Vec<f32> = (0..128).map(|i| (i as f32).sin()).collect();
        let n = normalize(&long);
        assert!((dot(&n, &n) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn gallery_keeps_the_last_budget_samples_and_takes_the_minimum() {
        let mut gallery = Gallery::new(2);
        assert_eq!(gallery.min_cosine_distance(&[1.0, 0.0]), None);
        gallery.extend(&[1.0, 0.0, 0.0, 1.0, 0.6, 0.8], 2);
        assert_eq!(gallery.len(), 2, "the oldest sample is dropped");
        assert_eq!(gallery.min_cosine_distance(&[1.0, 0.0]), Some(f64::from(1.0_f32 - 0.6)));
        assert_eq!(gallery.min_cosine_distance(&[0.0, 1.0]), Some(0.0));
    }
}

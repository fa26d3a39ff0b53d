//! Appearance: L2-normalised float32 embeddings, the per-track gallery of recent samples
//! (budget 100) and the nearest-neighbour cosine distance of Deep SORT's metric; and
//! StrongSORT's float64 EMA feature. [`TrackAppearance`] is what a track holds, chosen by
//! the config's `[appearance]` table.
//!
//! The reference computes `1 - a @ b.T` in float32 on row-normalised features and takes
//! the minimum over a track's samples. Normalising is done once per detection here (the
//! reference repeats it on every call, with the same result), so the hot loop is a plain
//! float32 dot product that the compiler vectorises.

use mottrack_core::numeric::{normalize, normalize_in_place};

/// Float32 dot product with eight independent accumulators: lane `j` sums the products
/// of elements `j, j+8, j+16, ...` in order, then the lanes are combined pairwise. The
/// lane arithmetic is the same whether it runs on SSE or AVX registers (no fused
/// multiply-add), so the result does not depend on the CPU.
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    debug_assert_eq!(a.len(), b.len());
    let mut lanes = [0.0_f32; 8];
    let mut chunks_a = a.chunks_exact(8);
    let mut chunks_b = b.chunks_exact(8);
    for (x, y) in (&mut chunks_a).zip(&mut chunks_b) {
        let x: &[f32; 8] = x.try_into().unwrap_or(&[0.0; 8]);
        let y: &[f32; 8] = y.try_into().unwrap_or(&[0.0; 8]);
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

/// The smallest `1 - sample.feature` over the rows of `samples` (each `feature.len()` long).
#[inline(always)]
fn min_distance(samples: &[f32], feature: &[f32]) -> f32 {
    let mut best = f32::INFINITY;
    for sample in samples.chunks_exact(feature.len().max(1)) {
        let distance = 1.0_f32 - dot(sample, feature);
        if distance < best {
            best = distance;
        }
    }
    best
}

/// AVX version of [`min_distance`] for dimensions that are a multiple of 8: one 256-bit
/// register holds the eight lanes of one sample, four samples at a time. Lane `j` adds
/// `x[j] * y[j]` (separate multiply and add, no FMA) exactly as the portable code does.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn min_distance_avx(samples: &[f32], feature: &[f32]) -> f32 {
    use std::arch::x86_64::{
        __m256, _mm_add_ps, _mm_storeu_ps, _mm256_add_ps, _mm256_castps256_ps128, _mm256_extractf128_ps,
        _mm256_hadd_ps, _mm256_loadu_ps, _mm256_mul_ps, _mm256_setzero_ps, _mm256_storeu_ps,
    };
    let dimension = feature.len();
    debug_assert!(dimension.is_multiple_of(8) && dimension > 0 && samples.len().is_multiple_of(dimension));
    let count = samples.len() / dimension;
    let mut best = f32::INFINITY;
    let x = samples.as_ptr();
    let y = feature.as_ptr();
    let mut sample = 0;
    // SAFETY (all loads): sample + 3 < count and k + 8 <= dimension keep every pointer
    // inside `samples` and `feature`.
    while sample + 4 <= count {
        let base = sample * dimension;
        let (mut a0, mut a1, mut a2, mut a3) =
            (_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps());
        let mut k = 0;
        while k < dimension {
            unsafe {
                let yk = _mm256_loadu_ps(y.add(k));
                a0 = _mm256_add_ps(a0, _mm256_mul_ps(_mm256_loadu_ps(x.add(base + k)), yk));
                a1 = _mm256_add_ps(a1, _mm256_mul_ps(_mm256_loadu_ps(x.add(base + dimension + k)), yk));
                a2 = _mm256_add_ps(a2, _mm256_mul_ps(_mm256_loadu_ps(x.add(base + 2 * dimension + k)), yk));
                a3 = _mm256_add_ps(a3, _mm256_mul_ps(_mm256_loadu_ps(x.add(base + 3 * dimension + k)), yk));
            }
            k += 8;
        }
        // The four lane sums in registers, in the scalar order: hadd pairs (l0+l1, l2+l3)
        // and (l4+l5, l6+l7) within each 128-bit half, the second hadd adds those pairs,
        // and the halves add last: ((l0+l1)+(l2+l3)) + ((l4+l5)+(l6+l7)) for each sample.
        let mut sums = [0.0_f32; 4];
        unsafe {
            let pairs = _mm256_hadd_ps(_mm256_hadd_ps(a0, a1), _mm256_hadd_ps(a2, a3));
            let total = _mm_add_ps(_mm256_castps256_ps128(pairs), _mm256_extractf128_ps::<1>(pairs));
            // SAFETY: `sums` has room for four f32.
            _mm_storeu_ps(sums.as_mut_ptr(), total);
        }
        for sum in sums {
            let distance = 1.0_f32 - sum;
            if distance < best {
                best = distance;
            }
        }
        sample += 4;
    }
    let mut keep = |register: __m256| {
        let mut l = [0.0_f32; 8];
        // SAFETY: `l` has room for eight f32.
        unsafe { _mm256_storeu_ps(l.as_mut_ptr(), register) };
        let distance = 1.0_f32 - (((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7])));
        if distance < best {
            best = distance;
        }
    };
    while sample < count {
        let base = sample * dimension;
        let mut a0 = _mm256_setzero_ps();
        let mut k = 0;
        while k < dimension {
            unsafe {
                a0 = _mm256_add_ps(a0, _mm256_mul_ps(_mm256_loadu_ps(x.add(base + k)), _mm256_loadu_ps(y.add(k))));
            }
            k += 8;
        }
        keep(a0);
        sample += 1;
    }
    best
}

/// Dispatches to the widest vector unit the CPU has; every path gives identical bits.
fn min_distance_dispatch(samples: &[f32], feature: &[f32]) -> f32 {
    #[cfg(target_arch = "x86_64")]
    {
        let dimension = feature.len();
        if dimension.is_multiple_of(8) && dimension > 0 && std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above).
            return unsafe { min_distance_avx(samples, feature) };
        }
    }
    min_distance(samples, feature)
}

/// The recent normalised appearance samples of one track, at most `budget` of them
/// (Deep SORT's `nn_budget`): a ring buffer, since only the minimum distance over the
/// samples is ever used and it does not depend on their order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Gallery {
    dimension: usize,
    samples: Vec<f32>,
    /// Slot the next sample overwrites once the buffer is full.
    next: usize,
}

impl Gallery {
    /// An empty gallery for features of `dimension` values.
    pub fn new(dimension: usize) -> Self {
        Self { dimension, samples: Vec::new(), next: 0 }
    }

    pub fn len(&self) -> usize {
        self.samples.len().checked_div(self.dimension).unwrap_or(0)
    }

    /// True when no sample is held.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Appends samples (each of `dimension` values), replacing the oldest beyond `budget`.
    pub fn extend(&mut self, features: &[f32], budget: usize) {
        if self.dimension == 0 {
            return;
        }
        if self.samples.capacity() == 0 && !features.is_empty() {
            // The gallery fills up to its budget in the track's first `budget` frames: one
            // allocation instead of a series of growing copies.
            self.samples.reserve_exact(budget.saturating_mul(self.dimension).min(1 << 20));
        }
        for feature in features.chunks_exact(self.dimension) {
            if self.len() < budget {
                self.samples.extend_from_slice(feature);
            } else {
                let start = self.next * self.dimension;
                self.samples[start..start + self.dimension].copy_from_slice(feature);
                self.next = (self.next + 1) % budget;
            }
        }
    }

    /// The smallest cosine distance `1 - a.b` (float32) between `feature` and any sample,
    /// widened to f64; `None` for an empty gallery.
    pub fn min_cosine_distance(&self, feature: &[f32]) -> Option<f64> {
        if self.samples.is_empty() || feature.len() != self.dimension {
            return None;
        }
        Some(f64::from(min_distance_dispatch(&self.samples, feature)))
    }
}

/// Plain float64 dot product.
#[inline]
pub fn dot64(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |acc, (x, y)| acc + x * y)
}

/// [`dot64`] of `a` with each of `b` (each as long as `a`): every sum in [`dot64`]'s order,
/// so the same bits, as four independent chains that the processor overlaps.
#[inline]
pub fn dot64_x4(a: &[f64], b: [&[f64]; 4]) -> [f64; 4] {
    let n = a.len();
    let (b0, b1, b2, b3) = (&b[0][..n], &b[1][..n], &b[2][..n], &b[3][..n]);
    let mut acc = [0.0; 4];
    for k in 0..n {
        let x = a[k];
        acc[0] += x * b0[k];
        acc[1] += x * b1[k];
        acc[2] += x * b2[k];
        acc[3] += x * b3[k];
    }
    acc
}

/// The appearance state of one track.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackAppearance {
    /// No appearance (the config has no stage that uses it).
    None,
    /// Deep SORT: the gallery of confirmed samples plus the features gathered since the
    /// last end of frame (flattened).
    Nearest {
        /// Samples kept (`nn_budget`).
        budget: usize,
        /// The samples the distance compares against.
        gallery: Gallery,
        /// Features associated since the gallery was last updated.
        pending: Vec<f32>,
    },
    /// StrongSORT's EMA feature (float64).
    Ema {
        /// Weight of the old feature.
        alpha: f64,
        /// The smoothed, renormalised feature.
        feature: Vec<f64>,
        /// `feature` normalised once more, as the reference's distance does.
        unit: Vec<f64>,
    },
    /// Deep OC-SORT's dynamic EMA feature (float64): the weight of the old feature grows
    /// from `alpha` to 1 as the detection's confidence falls to `trust_from`.
    Trust {
        /// Weight of the old feature at confidence 1.
        alpha: f64,
        /// The confidence of zero trust.
        trust_from: f64,
        /// The first detection's feature, then the smoothed, renormalised one.
        feature: Vec<f64>,
    },
}

impl TrackAppearance {
    /// The appearance of a track started by a detection with feature `feature` (float32,
    /// normalised) / `feature64` (float64, normalised).
    pub fn new(config: &crate::config::AppearanceConfig, feature: &[f32], feature64: &[f64]) -> Self {
        use crate::config::AppearanceConfig;
        match *config {
            AppearanceConfig::None {} => Self::None,
            AppearanceConfig::Nearest { nn_budget } => {
                Self::Nearest { budget: nn_budget, gallery: Gallery::new(feature.len()), pending: feature.to_vec() }
            }
            AppearanceConfig::Ema { alpha } | AppearanceConfig::EmaAbove { alpha, .. } => {
                Self::Ema { alpha, feature: feature64.to_vec(), unit: normalize(feature64) }
            }
            AppearanceConfig::EmaTrust { alpha, trust_from } => {
                Self::Trust { alpha, trust_from, feature: feature64.to_vec() }
            }
        }
    }

    /// Takes in the feature of a matched detection of confidence `confidence`.
    pub fn update(&mut self, feature: &[f32], feature64: &[f64], confidence: f64) {
        match self {
            Self::None => {}
            Self::Nearest { pending, .. } => pending.extend_from_slice(feature),
            Self::Ema { alpha, feature: smooth, unit } => {
                if smooth.len() != feature64.len() {
                    return;
                }
                let alpha = *alpha;
                for (s, &f) in smooth.iter_mut().zip(feature64) {
                    *s = alpha * *s + (1.0 - alpha) * f;
                }
                normalize_in_place(smooth);
                unit.clear();
                unit.extend_from_slice(smooth);
                normalize_in_place(unit);
            }
            Self::Trust { alpha, trust_from, feature: smooth } => {
                if smooth.len() != feature64.len() {
                    return;
                }
                // ocsort.py: trust = (score - det_thresh) / (1 - det_thresh),
                // dets_alpha = af + (1 - af) * (1 - trust).
                let trust = (confidence - *trust_from) / (1.0 - *trust_from);
                let alpha = *alpha + (1.0 - *alpha) * (1.0 - trust);
                for (s, &f) in smooth.iter_mut().zip(feature64) {
                    *s = alpha * *s + (1.0 - alpha) * f;
                }
                normalize_in_place(smooth);
            }
        }
    }

    /// The float64 feature of the dynamic EMA (Deep OC-SORT's embedding), if kept.
    #[inline]
    pub fn embedding(&self) -> Option<&[f64]> {
        match self {
            Self::Trust { feature, .. } if !feature.is_empty() => Some(feature),
            _ => None,
        }
    }

    /// The end of a frame for a confirmed track: Deep SORT moves the pending features into
    /// the gallery (at most `budget` kept).
    pub fn end_frame(&mut self) {
        if let Self::Nearest { budget, gallery, pending } = self {
            gallery.extend(pending, *budget);
            pending.clear();
        }
    }

    /// The appearance distance of a detection to this track: Deep SORT's smallest float32
    /// cosine distance to the gallery, or `1 - unit . feature64` for the EMA; `None` when
    /// there is nothing to compare.
    #[inline]
    pub fn distance(&self, feature: &[f32], feature64: &[f64]) -> Option<f64> {
        match self {
            Self::None | Self::Trust { .. } => None,
            Self::Nearest { gallery, .. } => gallery.min_cosine_distance(feature),
            Self::Ema { unit, .. } => {
                if unit.len() != feature64.len() || unit.is_empty() {
                    return None;
                }
                Some(1.0 - dot64(unit, feature64))
            }
        }
    }

    /// [`Self::distance`] of four detections' features: the same values, the EMA's four dot
    /// products computed together ([`dot64_x4`]).
    #[inline]
    pub fn distances4(&self, features: [(&[f32], &[f64]); 4]) -> [Option<f64>; 4] {
        if let Self::Ema { unit, .. } = self
            && !unit.is_empty()
            && features.iter().all(|(_, f)| f.len() == unit.len())
        {
            let d = dot64_x4(unit, [features[0].1, features[1].1, features[2].1, features[3].1]);
            return [Some(1.0 - d[0]), Some(1.0 - d[1]), Some(1.0 - d[2]), Some(1.0 - d[3])];
        }
        let [a, b, c, d] = features;
        [self.distance(a.0, a.1), self.distance(b.0, b.1), self.distance(c.0, c.1), self.distance(d.0, d.1)]
    }

    /// Deep SORT's gallery, for the `nearest` kind.
    #[cfg(test)]
    pub fn gallery(&self) -> Option<&Gallery> {
        match self {
            Self::Nearest { gallery, .. } => Some(gallery),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::numeric::{normalize, pairwise_sum};

    #[test]
    fn ema_smooths_renormalises_and_measures_cosine_distance() {
        let config = crate::config::AppearanceConfig::Ema { alpha: 0.9 };
        let mut appearance = TrackAppearance::new(&config, &[], &[1.0, 0.0]);
        assert!(appearance.distance(&[], &[1.0, 0.0]).unwrap().abs() < 1e-15);
        appearance.update(&[], &[0.0, 1.0], 1.0);
        let TrackAppearance::Ema { feature, .. } = &appearance else { panic!() };
        let norm = (0.81_f64 + 0.01).sqrt();
        assert!((feature[0] - 0.9 / norm).abs() < 1e-15 && (feature[1] - 0.1 / norm).abs() < 1e-15);
        let d = appearance.distance(&[], &[0.0, 1.0]).unwrap();
        assert!((d - (1.0 - 0.1 / norm)).abs() < 1e-12);
        assert_eq!(appearance.distance(&[], &[]), None);
    }

    #[test]
    fn four_dot_products_at_once_give_the_bits_of_one_at_a_time() {
        // Values whose sums round differently in another order.
        let v = |seed: usize| (0..128).map(|i| (((i * 7919 + seed * 104_729) % 1009) as f64 - 504.5) / 7.3).collect();
        let (a, b): (Vec<f64>, Vec<Vec<f64>>) = (v(0), (1..=4).map(v).collect());
        let quad = dot64_x4(&a, [&b[0], &b[1], &b[2], &b[3]]);
        for (k, x) in b.iter().enumerate() {
            assert_eq!(quad[k].to_bits(), dot64(&a, x).to_bits(), "lane {k}");
        }
        let reversed: f64 = a.iter().zip(&b[0]).rev().fold(0.0, |acc, (x, y)| acc + x * y);
        assert_ne!(reversed.to_bits(), quad[0].to_bits(), "the test values are order sensitive");
        // The EMA's distances, and a length mismatch falls back to one at a time (None).
        let config = crate::config::AppearanceConfig::Ema { alpha: 0.9 };
        let appearance = TrackAppearance::new(&config, &[], &a);
        let short = [1.0, 2.0];
        let four = appearance.distances4([(&[], &b[0]), (&[], &b[1]), (&[], &short), (&[], &b[3])]);
        assert_eq!(four[2], None);
        for (k, distance) in [(0, four[0]), (1, four[1]), (3, four[3])] {
            assert_eq!(distance.map(f64::to_bits), appearance.distance(&[], &b[k]).map(f64::to_bits), "{k}");
        }
        let all = appearance.distances4([(&[], &b[0]), (&[], &b[1]), (&[], &b[2]), (&[], &b[3])]);
        for (k, distance) in all.iter().enumerate() {
            assert_eq!(distance.map(f64::to_bits), appearance.distance(&[], &b[k]).map(f64::to_bits), "{k}");
        }
    }

    #[test]
    fn vector_paths_give_identical_bits() {
        let a: Vec<f32> = normalize(&(0..128).map(|i| ((i * 7919) % 113) as f32 - 50.0).collect::<Vec<_>>());
        let samples: Vec<f32> = (0..10 * 128).map(|i| ((i * 31) % 97) as f32 / 97.0 - 0.5).collect();
        let portable = min_distance(&samples, &a);
        assert_eq!(min_distance_dispatch(&samples, &a).to_bits(), portable.to_bits());
        // Every sample count (groups of four and the remainder) and per-sample minimum.
        for count in 1..=10 {
            let part = &samples[..count * 128];
            let plain = part.chunks_exact(128).map(|x| 1.0_f32 - dot(x, &a)).fold(f32::INFINITY, f32::min);
            assert_eq!(min_distance_dispatch(part, &a).to_bits(), plain.to_bits(), "{count} samples");
            for (i, x) in part.chunks_exact(128).enumerate() {
                let single = min_distance_dispatch(x, &a);
                assert_eq!(single.to_bits(), (1.0_f32 - dot(x, &a)).to_bits(), "sample {i}");
            }
        }
        // Dimensions that are not a multiple of 8 take the portable path.
        let odd: Vec<f32> = samples[..3 * 12].to_vec();
        let plain = odd.chunks_exact(12).map(|x| 1.0_f32 - dot(x, &a[..12])).fold(f32::INFINITY, f32::min);
        assert_eq!(min_distance_dispatch(&odd, &a[..12]).to_bits(), plain.to_bits());
    }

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
        let v = normalize(&[3.0_f32, 4.0]);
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
        gallery.extend(&[1.0, 0.0], 2);
        assert_eq!(gallery.len(), 2);
        assert_eq!(gallery.min_cosine_distance(&[1.0, 0.0]), Some(0.0), "the newest replaced the oldest");
        gallery.extend(&[0.6, 0.8, 0.6, 0.8], 2);
        assert_eq!(gallery.min_cosine_distance(&[1.0, 0.0]), Some(f64::from(1.0_f32 - 0.6)));
        assert_eq!(gallery.min_cosine_distance(&[0.0, 1.0]), Some(f64::from(1.0_f32 - 0.8)));
    }
}

//! The constant-velocity Kalman filter of Deep SORT (and StrongSORT's NSA variant of its
//! update) in `(cx, cy, a, h)` measurement space,
//! state `[cx, cy, a, h, vcx, vcy, va, vh]`, dt = 1, noise scaled by the box height.
//!
//! The covariance only ever has non-zeros at `(i,i), (i,i+4), (i+4,i), (i+4,i+4)` for
//! `i < 4`, so the filter is four independent 2-state filters and the innovation
//! covariance is diagonal. The arithmetic below follows the exact operation order that
//! numpy/scipy on OpenBLAS execute (deepsort.md §4.5), which makes every mean, covariance
//! and gating distance bit-identical to the reference implementation.

use mottrack_core::geometry::Xyah;
use nalgebra::{SMatrix, SVector};

/// The state mean `[cx, cy, a, h, vcx, vcy, va, vh]`.
pub type StateVector = SVector<f64, 8>;
/// The 8x8 state covariance.
pub type StateCovariance = SMatrix<f64, 8, 8>;

/// Weight of the position noise, relative to the box height.
pub const STD_WEIGHT_POSITION: f64 = 1. / 20.;
/// Weight of the velocity noise, relative to the box height.
pub const STD_WEIGHT_VELOCITY: f64 = 1. / 160.;
/// The 0.95 quantile of the chi-square distribution with 4 degrees of freedom, the
/// Mahalanobis gate of the matching cascade.
#[cfg(test)]
pub const CHI2_INV_95_4DOF: f64 = 9.4877;

/// A Gaussian track state: mean and covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanState {
    pub mean: StateVector,
    pub covariance: StateCovariance,
}

/// Squares a vector of standard deviations element-wise (`np.square`).
fn squared<const N: usize>(std: [f64; N]) -> [f64; N] {
    std.map(|s| s * s)
}

impl KalmanState {
    /// A new state from an unassociated measurement: zero velocity, height-scaled
    /// uncertainty `std = [2wp h, 2wp h, 1e-2, 2wp h, 10wv h, 10wv h, 1e-5, 10wv h]`.
    pub fn initiate(measurement: &Xyah) -> Self {
        let h = measurement.h;
        let mut mean = StateVector::zeros();
        mean[0] = measurement.cx;
        mean[1] = measurement.cy;
        mean[2] = measurement.a;
        mean[3] = h;
        // Evaluated left to right, as the reference does: (2 * wp) * h.
        let position = 2. * STD_WEIGHT_POSITION * h;
        let velocity = 10. * STD_WEIGHT_VELOCITY * h;
        let variances = squared([position, position, 1e-2, position, velocity, velocity, 1e-5, velocity]);
        let covariance = StateCovariance::from_diagonal(&SVector::from(variances));
        Self { mean, covariance }
    }

    /// The prediction step: `m' = F m`, `P' = F P F^T + Q`, with Q from the
    /// pre-prediction height.
    pub fn predict(&mut self) {
        let h = self.mean[3];
        let position = STD_WEIGHT_POSITION * h;
        let velocity = STD_WEIGHT_VELOCITY * h;
        let q = squared([position, position, 1e-2, position, velocity, velocity, 1e-5, velocity]);
        let p = &mut self.covariance;
        for i in 0..4 {
            let (a, b, c, d) = (p[(i, i)], p[(i, i + 4)], p[(i + 4, i)], p[(i + 4, i + 4)]);
            // F (P F^T) + Q in the summation order of the BLAS products.
            p[(i, i)] = ((a + b) + (c + d)) + q[i];
            p[(i, i + 4)] = b + d;
            p[(i + 4, i)] = c + d;
            p[(i + 4, i + 4)] = d + q[i + 4];
            self.mean[i] += self.mean[i + 4];
        }
    }

    /// Measurement noise `R = diag([wp h, wp h, 1e-1, wp h]^2)` with h of the current mean.
    fn measurement_noise(&self) -> [f64; 4] {
        let position = STD_WEIGHT_POSITION * self.mean[3];
        squared([position, position, 1e-1, position])
    }

    /// The diagonal of the innovation covariance `S = H P H^T + R`.
    fn innovation_variances(&self) -> [f64; 4] {
        let r = self.measurement_noise();
        std::array::from_fn(|i| self.covariance[(i, i)] + r[i])
    }

    /// The diagonal of `S` with StrongSORT's NSA noise: every standard deviation of R
    /// multiplied by `scale = 1 - confidence` before squaring (`R = 0` at confidence 1).
    fn scaled_innovation_variances(&self, scale: f64) -> [f64; 4] {
        let position = STD_WEIGHT_POSITION * self.mean[3];
        let r = squared([position, position, 1e-1, position].map(|std| scale * std));
        std::array::from_fn(|i| self.covariance[(i, i)] + r[i])
    }

    /// The correction step with a measurement `(cx, cy, a, h)`.
    pub fn update(&mut self, measurement: &Xyah) {
        let s = self.innovation_variances();
        self.correct(measurement, s);
    }

    /// StrongSORT's NSA correction step: the measurement noise is scaled by
    /// `(1 - confidence)^2` (kalman_filter.py `project` with the detection's confidence).
    pub fn update_nsa(&mut self, measurement: &Xyah, confidence: f64) {
        let s = self.scaled_innovation_variances(1.0 - confidence);
        self.correct(measurement, s);
    }

    /// The correction with the innovation variances `s`.
    fn correct(&mut self, measurement: &Xyah, s: [f64; 4]) {
        let z = [measurement.cx, measurement.cy, measurement.a, measurement.h];
        let p = &mut self.covariance;
        for i in 0..4 {
            // cho_solve on OpenBLAS multiplies by the reciprocal of the Cholesky diagonal.
            let inverse_root = 1.0 / s[i].sqrt();
            let rows = [i, i + 4];
            let gain = rows.map(|row| (p[(row, i)] * inverse_root) * inverse_root);
            let innovation = z[i] - self.mean[i];
            for (k, &row) in rows.iter().enumerate() {
                self.mean[row] += innovation * gain[k];
            }
            // P' = P - K (S K^T), S diagonal.
            for (k, &row) in rows.iter().enumerate() {
                for (l, &col) in rows.iter().enumerate() {
                    p[(row, col)] -= gain[k] * (s[i] * gain[l]);
                }
            }
        }
    }

    /// Squared Mahalanobis distance of a measurement to the projected state (4 dof).
    pub fn gating_distance(&self, measurement: &Xyah) -> f64 {
        self.gate().distance(measurement)
    }

    /// The projected state's part of [`KalmanState::gating_distance`], computed once per
    /// track and frame (the square roots and reciprocals do not depend on the detection).
    pub fn gate(&self) -> Gate {
        let s = self.innovation_variances();
        Gate {
            mean: [self.mean[0], self.mean[1], self.mean[2], self.mean[3]],
            inverse_root: std::array::from_fn(|i| 1.0 / s[i].sqrt()),
        }
    }

    /// The mean as a measurement-space box `(cx, cy, a, h)`.
    pub fn xyah(&self) -> Xyah {
        Xyah { cx: self.mean[0], cy: self.mean[1], a: self.mean[2], h: self.mean[3] }
    }
}

/// The projected mean and the reciprocal square roots of the innovation variances of one
/// track state: everything [`KalmanState::gating_distance`] needs besides the measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    mean: [f64; 4],
    inverse_root: [f64; 4],
}

impl Gate {
    /// The scaled innovation `t_i = (z_i - mean_i) * (1 / sqrt(s_i))`.
    #[inline(always)]
    fn term(&self, z: f64, i: usize) -> f64 {
        (z - self.mean[i]) * self.inverse_root[i]
    }

    /// The squared Mahalanobis distance, bit-identical to [`KalmanState::gating_distance`]
    /// (`((t0² + t1²) + t2²) + t3²`, the reference's summation order).
    #[inline]
    pub fn distance(&self, measurement: &Xyah) -> f64 {
        let t = [
            self.term(measurement.cx, 0),
            self.term(measurement.cy, 1),
            self.term(measurement.a, 2),
            self.term(measurement.h, 3),
        ];
        ((t[0] * t[0] + t[1] * t[1]) + t[2] * t[2]) + t[3] * t[3]
    }

    /// An interval `[lo, hi]` of measurement centres `cx` outside of which
    /// [`Gate::within`]`(·, threshold)` is false whatever the other coordinates (a NaN `cx`
    /// is never within either); `None` when no finite interval can be given.
    ///
    /// `within` needs `t0² <= threshold`, so `|t0| <= sqrt(threshold) (1 + ε)`, while
    /// `|t0| >= |cx - mean0| inverse_root0 (1 - ε)²` after rounding: the half-width
    /// `sqrt(threshold) / inverse_root0` widened by a relative 1e-9, plus an absolute margin
    /// for the rounding of `mean0 ± half-width`, is a strict superset.
    pub fn cx_window(&self, threshold: f64) -> Option<(f64, f64)> {
        let inverse_root = self.inverse_root[0];
        let centre = self.mean[0];
        if !(threshold.is_finite() && threshold >= 0.0 && inverse_root.is_finite() && inverse_root > 0.0) {
            return None;
        }
        let half = threshold.sqrt() / inverse_root * (1.0 + 1e-9) + 1e-9 * (centre.abs() + 1.0);
        let (lo, hi) = (centre - half, centre + half);
        (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// `distance(measurement) <= threshold` (false for NaN), deciding early where it can:
    /// the terms are squares (never negative), and a rounded sum of non-negative numbers is
    /// never below any of its partial sums (round-to-nearest is monotone), so once a partial
    /// sum exceeds the threshold the full sum does too, or is NaN; both are gated.
    #[inline]
    pub fn within(&self, measurement: &Xyah, threshold: f64) -> bool {
        let t0 = self.term(measurement.cx, 0);
        let partial = t0 * t0;
        if partial > threshold {
            return false;
        }
        let t1 = self.term(measurement.cy, 1);
        let partial = partial + t1 * t1;
        if partial > threshold {
            return false;
        }
        let t2 = self.term(measurement.a, 2);
        let t3 = self.term(measurement.h, 3);
        (partial + t2 * t2) + t3 * t3 <= threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> KalmanState {
        KalmanState::initiate(&Xyah { cx: 100.0, cy: 200.0, a: 0.5, h: 80.0 })
    }

    #[test]
    fn initiate_sets_height_scaled_variances() {
        let s = state();
        assert_eq!(s.mean.as_slice(), &[100.0, 200.0, 0.5, 80.0, 0.0, 0.0, 0.0, 0.0]);
        let position = 2. * STD_WEIGHT_POSITION * 80.0;
        assert_eq!(s.covariance[(0, 0)], position * position);
        assert_eq!(s.covariance[(2, 2)], 1e-2 * 1e-2);
        assert_eq!(s.covariance[(0, 4)], 0.0);
    }

    #[test]
    fn predict_matches_the_dense_formula() {
        // F P F^T + Q computed with nalgebra agrees with the scalar recipe (to rounding).
        let mut s = state();
        s.mean[4] = 3.0;
        s.update(&Xyah { cx: 103.0, cy: 201.0, a: 0.5, h: 81.0 });
        let before = s.clone();
        s.predict();
        let mut f = StateCovariance::identity();
        for i in 0..4 {
            f[(i, i + 4)] = 1.0;
        }
        let h = before.mean[3];
        let q = squared([
            STD_WEIGHT_POSITION * h,
            STD_WEIGHT_POSITION * h,
            1e-2,
            STD_WEIGHT_POSITION * h,
            STD_WEIGHT_VELOCITY * h,
            STD_WEIGHT_VELOCITY * h,
            1e-5,
            STD_WEIGHT_VELOCITY * h,
        ]);
        let dense = f * before.covariance * f.transpose() + StateCovariance::from_diagonal(&SVector::from(q));
        assert!((dense - s.covariance).abs().max() < 1e-9);
        assert_eq!(s.mean, f * before.mean);
    }

    #[test]
    fn update_moves_towards_the_measurement_and_shrinks_variance() {
        let mut s = state();
        s.predict();
        let before = s.clone();
        s.update(&Xyah { cx: 110.0, cy: 200.0, a: 0.5, h: 80.0 });
        assert!(s.mean[0] > 100.0 && s.mean[0] < 110.0);
        assert!(s.mean[4] > 0.0, "velocity picks up the innovation");
        assert!(s.covariance[(0, 0)] < before.covariance[(0, 0)]);
    }

    #[test]
    fn nsa_update_snaps_onto_a_confident_detection_and_equals_the_plain_update_at_zero() {
        let z = Xyah { cx: 110.0, cy: 205.0, a: 0.45, h: 84.0 };
        let mut s = state();
        s.predict();
        let mut plain = s.clone();
        let mut zero = s.clone();
        plain.update(&z);
        zero.update_nsa(&z, 0.0);
        assert_eq!(plain, zero, "(1 - 0) * std is std exactly");
        s.update_nsa(&z, 1.0);
        assert!((s.mean[0] - 110.0).abs() < 1e-9 && (s.mean[3] - 84.0).abs() < 1e-9);
    }

    #[test]
    fn gating_distance_is_zero_at_the_mean_and_grows() {
        let s = state();
        assert_eq!(s.gating_distance(&s.xyah()), 0.0);
        let near = s.gating_distance(&Xyah { cx: 101.0, cy: 200.0, a: 0.5, h: 80.0 });
        let far = s.gating_distance(&Xyah { cx: 150.0, cy: 200.0, a: 0.5, h: 80.0 });
        assert!(near < CHI2_INV_95_4DOF && far > CHI2_INV_95_4DOF);
    }

    #[test]
    fn the_early_rejecting_gate_decides_as_the_full_distance() {
        let mut s = state();
        s.predict();
        let gate = s.gate();
        let mut checked = 0;
        for dx in -40..=40 {
            for dy in [-30.0, -8.0, -2.0, 0.0, 3.0, 9.0, 31.0] {
                for (da, dh) in [(0.0, 0.0), (0.02, -3.0), (-0.3, 12.0), (f64::NAN, 0.0), (0.0, f64::INFINITY)] {
                    let z = Xyah { cx: 100.0 + f64::from(dx) * 0.75, cy: 200.0 + dy, a: 0.5 + da, h: 80.0 + dh };
                    let full = s.gating_distance(&z);
                    assert_eq!(full.to_bits(), gate.distance(&z).to_bits());
                    for threshold in [0.5, CHI2_INV_95_4DOF, 30.0, full] {
                        assert_eq!(gate.within(&z, threshold), full <= threshold, "{z:?} {threshold}");
                        let window = gate.cx_window(threshold);
                        assert_eq!(window.is_some(), threshold.is_finite(), "{threshold}");
                        if let Some((lo, hi)) = window
                            && gate.within(&z, threshold)
                        {
                            assert!(lo <= z.cx && z.cx <= hi, "{z:?} {threshold}");
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 10_000);
    }
}

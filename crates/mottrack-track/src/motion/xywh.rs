//! BoT-SORT's constant-velocity Kalman filter (`tracker/kalman_filter.py`) in
//! `(cx, cy, w, h)`, state `[cx, cy, w, h, vcx, vcy, vw, vh]`, dt = 1, position noise
//! `w / 20` or `h / 20` and velocity noise `w / 160` or `h / 160` per coordinate, and its
//! camera-motion step (`STrack.multi_gmc`): `mean = R8 mean`, `mean[:2] += t`,
//! `P = R8 P R8^T` with `R8 = kron(I4, R)`.
//!
//! The camera-motion step couples x with y (and w with h), so the covariance is a dense
//! 8x8 matrix here and the update solves the full 4x4 innovation covariance by Cholesky, as
//! `scipy.linalg.cho_solve` does. Results agree with the reference to rounding (the order of
//! the BLAS sums is not reproduced), far below the printed two decimals.

use crate::camera::Warp;
use nalgebra::{SMatrix, SVector};

type Vector8 = SVector<f64, 8>;
type Matrix8 = SMatrix<f64, 8, 8>;
type Matrix4 = SMatrix<f64, 4, 4>;

const POSITION: f64 = 1. / 20.;
const VELOCITY: f64 = 1. / 160.;

/// A measurement `(cx, cy, w, h)`.
pub type Xywh = [f64; 4];

/// A Gaussian track state: mean and dense covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct XywhFilter {
    pub mean: Vector8,
    pub covariance: Matrix8,
}

fn squares(std: [f64; 8]) -> Matrix8 {
    Matrix8::from_diagonal(&Vector8::from(std.map(|s| s * s)))
}

impl XywhFilter {
    /// `KalmanFilter.initiate`: zero velocity, `std = [2wp w, 2wp h, 2wp w, 2wp h,
    /// 10wv w, 10wv h, 10wv w, 10wv h]`.
    pub fn initiate(z: &Xywh) -> Self {
        let mut mean = Vector8::zeros();
        mean.fixed_rows_mut::<4>(0).copy_from_slice(z);
        let (w, h) = (z[2], z[3]);
        let (pw, ph) = (2. * POSITION * w, 2. * POSITION * h);
        let (vw, vh) = (10. * VELOCITY * w, 10. * VELOCITY * h);
        Self { mean, covariance: squares([pw, ph, pw, ph, vw, vh, vw, vh]) }
    }

    /// `multi_predict`: `mean = F mean`, `P = F P F^T + Q` with Q from the pre-prediction
    /// width and height.
    pub fn predict(&mut self) {
        let (w, h) = (self.mean[2], self.mean[3]);
        let (pw, ph, vw, vh) = (POSITION * w, POSITION * h, VELOCITY * w, VELOCITY * h);
        let q = [pw, ph, pw, ph, vw, vh, vw, vh].map(|s| s * s);
        // F P: rows i < 4 gain row i + 4; then (F P) F^T: columns j < 4 gain column j + 4.
        let p = &mut self.covariance;
        for i in 0..4 {
            for j in 0..8 {
                p[(i, j)] += p[(i + 4, j)];
            }
        }
        for j in 0..4 {
            for i in 0..8 {
                p[(i, j)] += p[(i, j + 4)];
            }
        }
        for (i, q) in q.iter().enumerate() {
            p[(i, i)] += q;
        }
        for i in 0..4 {
            self.mean[i] += self.mean[i + 4];
        }
    }

    /// `KalmanFilter.update` with a measurement `(cx, cy, w, h)`.
    pub fn update(&mut self, z: &Xywh) {
        let (w, h) = (self.mean[2], self.mean[3]);
        let (pw, ph) = (POSITION * w, POSITION * h);
        let r = [pw, ph, pw, ph].map(|s| s * s);
        let mut s: Matrix4 = self.covariance.fixed_view::<4, 4>(0, 0).into_owned();
        for (i, r) in r.iter().enumerate() {
            s[(i, i)] += r;
        }
        // K = P H^T S^-1 (S symmetric): solve S K^T = H P^T = P[:4, :].
        let Some(cholesky) = s.cholesky() else {
            // Not positive definite (a degenerate box): the reference's cho_factor raises;
            // the state is kept.
            return;
        };
        // np.dot(covariance, H.T).T: the first four columns of P, transposed.
        let pht: SMatrix<f64, 4, 8> = self.covariance.fixed_view::<8, 4>(0, 0).transpose();
        let gain_t = cholesky.solve(&pht);
        let gain: SMatrix<f64, 8, 4> = gain_t.transpose();
        let innovation = SVector::<f64, 4>::from(*z) - self.mean.fixed_rows::<4>(0);
        self.mean += gain * innovation;
        self.covariance -= gain * s * gain_t;
    }

    /// `STrack.multi_gmc` with the warp `[H00, H01, H02, H10, H11, H12]`.
    pub fn warp(&mut self, warp: &Warp) {
        crate::camera::warp_kron8_columns(&mut self.mean.data.0[0], &mut self.covariance.data.0, warp);
    }

    /// BoT-SORT's `mean_state[6] = mean_state[7] = 0` for tracks not tracked.
    pub fn stop_size_velocity(&mut self) {
        self.mean[6] = 0.0;
        self.mean[7] = 0.0;
    }

    /// `STrack.tlwh`: `[cx - w / 2, cy - h / 2, w, h]`.
    pub fn tlwh(&self) -> mottrack_core::geometry::Tlwh {
        let (w, h) = (self.mean[2], self.mean[3]);
        mottrack_core::geometry::Tlwh::new(self.mean[0] - w / 2., self.mean[1] - h / 2., w, h)
    }
}

/// `tlwh_to_xywh` of a box: `[x + w / 2, y + h / 2, w, h]`.
pub fn measurement(b: &mottrack_core::geometry::Tlwh) -> Xywh {
    [b.x + b.w / 2., b.y + b.h / 2., b.w, b.h]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::IDENTITY;

    #[test]
    fn predict_matches_the_dense_formula() {
        let mut s = XywhFilter::initiate(&[100.0, 200.0, 40.0, 80.0]);
        s.update(&[103.0, 201.0, 41.0, 82.0]);
        s.warp(&[1.01, -0.003, 2.5, 0.003, 1.01, -2.0]);
        let before = s.clone();
        s.predict();
        let mut f = Matrix8::identity();
        for i in 0..4 {
            f[(i, i + 4)] = 1.0;
        }
        let (w, h) = (before.mean[2], before.mean[3]);
        let q = squares([
            POSITION * w,
            POSITION * h,
            POSITION * w,
            POSITION * h,
            VELOCITY * w,
            VELOCITY * h,
            VELOCITY * w,
            VELOCITY * h,
        ]);
        let dense = f * before.covariance * f.transpose() + q;
        assert!((dense - s.covariance).abs().max() < 1e-9);
        assert_eq!(s.mean, f * before.mean);
    }

    #[test]
    fn warp_gives_the_dense_products() {
        // Values with exact zeros, negative zeros, cancelling terms and products that overflow
        // (where the dense sum meets 0 * inf), as well as ordinary ones.
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            match seed % 15 {
                0 | 1 => 0.0,
                2 | 3 => -0.0,
                4 | 5 => 1.0,
                6 | 7 => -1.0,
                8 => 1e200,
                _ => (seed >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0,
            }
        };
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()));
        for _ in 0..2000 {
            let warp: Warp = std::array::from_fn(|_| next());
            let mut s =
                XywhFilter { mean: Vector8::from_fn(|_, _| next()), covariance: Matrix8::from_fn(|_, _| next()) };
            let mut r8 = Matrix8::zeros();
            for k in (0..8).step_by(2) {
                r8[(k, k)] = warp[0];
                r8[(k, k + 1)] = warp[1];
                r8[(k + 1, k)] = warp[3];
                r8[(k + 1, k + 1)] = warp[4];
            }
            let mut mean = r8 * s.mean;
            mean[0] += warp[2];
            mean[1] += warp[5];
            let covariance = r8 * s.covariance * r8.transpose();
            s.warp(&warp);
            // Equal values (NaN where the dense sum has one); only the sign of a zero may differ.
            assert!(same(s.mean.as_slice(), mean.as_slice()), "{warp:?}");
            assert!(same(s.covariance.as_slice(), covariance.as_slice()), "{warp:?}");
        }
    }

    #[test]
    fn update_moves_towards_the_measurement_and_the_identity_warp_changes_nothing() {
        let mut s = XywhFilter::initiate(&[100.0, 200.0, 40.0, 80.0]);
        s.predict();
        let before = s.clone();
        s.update(&[110.0, 200.0, 40.0, 80.0]);
        assert!(s.mean[0] > 100.0 && s.mean[0] < 110.0 && s.mean[4] > 0.0);
        assert!(s.covariance[(0, 0)] < before.covariance[(0, 0)]);
        let mut warped = s.clone();
        warped.warp(&IDENTITY);
        assert_eq!(warped, s);
        warped.warp(&[1.0, 0.0, 5.0, 0.0, 1.0, -3.0]);
        assert_eq!(warped.mean[0], s.mean[0] + 5.0);
        assert_eq!(warped.mean[1], s.mean[1] - 3.0);
        assert_eq!(warped.covariance, s.covariance);
        let b = s.tlwh();
        assert_eq!(b.w, s.mean[2]);
        assert_eq!(b.x, s.mean[0] - s.mean[2] / 2.0);
    }
}

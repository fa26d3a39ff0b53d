//! SORT's constant-velocity Kalman filter in `[x, y, s, r]` measurement space (centre,
//! area, aspect ratio), state `[x, y, s, r, vx, vy, vs]`: the set-up of `sort.py`
//! (abewley/sort) on filterpy 1.4.5's `KalmanFilter`, which OC-SORT copies.
//!
//! `R = diag(1, 1, 10, 10)`, `P0 = diag(10, 10, 10, 10, 1e4, 1e4, 1e4)`,
//! `Q = diag(1, 1, 1, 1, 0.01, 0.01, 1e-4)`. The update uses `inv(S)` and the Joseph form
//! `P = (I - KH) P (I - KH)^T + K R K^T`. Every matrix product is written as the plain
//! dense sum over the inner index in ascending order, in filterpy's operation order, so
//! the arithmetic is the reference's.

use crate::corners::Corners;

const N: usize = 7;
const M: usize = 4;

/// A measurement `[x, y, s, r]`: centre, area `w h`, aspect ratio `w / h`.
pub type Measurement = [f64; 4];

/// A row-major matrix.
pub(super) type Mat<const R: usize, const C: usize> = [[f64; C]; R];

/// `a b` with the inner sum in ascending order.
pub(super) fn mul<const R: usize, const K: usize, const C: usize>(a: &Mat<R, K>, b: &Mat<K, C>) -> Mat<R, C> {
    let mut out = [[0.0; C]; R];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            let mut sum = a[i][0] * b[0][j];
            for k in 1..K {
                sum += a[i][k] * b[k][j];
            }
            *cell = sum;
        }
    }
    out
}

pub(super) fn transpose<const R: usize, const C: usize>(a: &Mat<R, C>) -> Mat<C, R> {
    let mut out = [[0.0; R]; C];
    for (i, row) in a.iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            out[j][i] = value;
        }
    }
    out
}

pub(super) fn add<const R: usize, const C: usize>(a: &Mat<R, C>, b: &Mat<R, C>) -> Mat<R, C> {
    let mut out = *a;
    for (row, brow) in out.iter_mut().zip(b) {
        for (cell, &value) in row.iter_mut().zip(brow) {
            *cell += value;
        }
    }
    out
}

pub(super) fn diagonal<const D: usize>(values: [f64; D]) -> Mat<D, D> {
    let mut out = [[0.0; D]; D];
    for (i, value) in values.into_iter().enumerate() {
        out[i][i] = value;
    }
    out
}

/// The transition matrix F (constant velocity for x, y, s; r constant).
fn transition() -> Mat<N, N> {
    let mut f = diagonal([1.0; N]);
    f[0][4] = 1.0;
    f[1][5] = 1.0;
    f[2][6] = 1.0;
    f
}

/// The observation matrix H (the first four state components).
fn observation() -> Mat<M, N> {
    let mut h = [[0.0; N]; M];
    for (i, row) in h.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    h
}

/// Measurement noise R.
const R_DIAG: [f64; M] = [1.0, 1.0, 10.0, 10.0];
/// Process noise Q: `Q[4:,4:] *= 0.01` after `Q[-1,-1] *= 0.01`.
const Q_DIAG: [f64; N] = [1.0, 1.0, 1.0, 1.0, 0.01, 0.01, 0.01 * 0.01];
/// Initial covariance: `P[4:,4:] *= 1000` then `P *= 10`.
const P0_DIAG: [f64; N] = [10.0, 10.0, 10.0, 10.0, 1000.0 * 10.0, 1000.0 * 10.0, 1000.0 * 10.0];

#[allow(clippy::needless_range_loop)] // the LAPACK loop structure, index by index
/// Inverse of a 4x4 matrix by Gaussian elimination with partial pivoting, solving
/// `S X = I` (LAPACK `gesv`, which `numpy.linalg.inv` calls). On the diagonal innovation
/// covariances of this filter it gives the exact reciprocals, as LAPACK does.
pub(super) fn inverse(s: &Mat<M, M>) -> Mat<M, M> {
    let mut a = *s;
    let mut x = diagonal([1.0; M]);
    for col in 0..M {
        let mut pivot = col;
        for row in col + 1..M {
            if a[row][col].abs() > a[pivot][col].abs() {
                pivot = row;
            }
        }
        a.swap(col, pivot);
        x.swap(col, pivot);
        for row in col + 1..M {
            let factor = a[row][col] / a[col][col];
            if factor != 0.0 {
                for k in col..M {
                    a[row][k] -= factor * a[col][k];
                }
                for k in 0..M {
                    x[row][k] -= factor * x[col][k];
                }
            }
        }
    }
    for col in (0..M).rev() {
        for k in 0..M {
            let mut value = x[col][k];
            for j in col + 1..M {
                value -= a[col][j] * x[j][k];
            }
            x[col][k] = value / a[col][col];
        }
    }
    x
}

/// `[x1, y1, x2, y2]` to `[x, y, s, r]` as `convert_bbox_to_z`: `w = x2 - x1`,
/// `x = x1 + w/2`, `s = w h`, `r = w / (h + ratio_epsilon)` (SORT 0, OC-SORT 1e-6).
pub fn measurement(corners: &Corners, ratio_epsilon: f64) -> Measurement {
    let w = corners[2] - corners[0];
    let h = corners[3] - corners[1];
    [corners[0] + w / 2.0, corners[1] + h / 2.0, w * h, w / (h + ratio_epsilon)]
}

/// The SORT Kalman filter of one track.
#[derive(Debug, Clone, PartialEq)]
pub struct XysrFilter {
    /// State `[x, y, s, r, vx, vy, vs]`.
    pub x: [f64; N],
    pub p: Mat<N, N>,
}

impl XysrFilter {
    /// A filter at measurement `z` with zero velocity and the initial covariance.
    pub fn new(z: &Measurement) -> Self {
        let mut x = [0.0; N];
        x[..M].copy_from_slice(z);
        Self { x, p: diagonal(P0_DIAG) }
    }

    /// SORT's guard before predicting: `vs := 0` when `vs + s <= 0` (the area would not
    /// stay positive).
    pub fn guard_area_velocity(&mut self) {
        if self.x[6] + self.x[2] <= 0.0 {
            self.x[6] *= 0.0;
        }
    }

    /// filterpy's `predict`: `x = F x`, `P = F P F^T + Q` (no guard; see
    /// [`XysrFilter::guard_area_velocity`]).
    pub fn predict(&mut self) {
        let f = transition();
        let column: Mat<N, 1> = self.x.map(|v| [v]);
        let x = mul(&f, &column);
        self.x = x.map(|[v]| v);
        let fp = mul(&f, &self.p);
        self.p = add(&mul(&fp, &transpose(&f)), &diagonal(Q_DIAG));
    }

    /// filterpy's `update` with measurement `z`.
    pub fn update(&mut self, z: &Measurement) {
        let h = observation();
        let r = diagonal(R_DIAG);
        let column: Mat<N, 1> = self.x.map(|v| [v]);
        let hx = mul(&h, &column);
        let y: Mat<M, 1> = std::array::from_fn(|i| [z[i] - hx[i][0]]);
        let ht = transpose(&h);
        let pht = mul(&self.p, &ht);
        let s = add(&mul(&h, &pht), &r);
        let si = inverse(&s);
        let k = mul(&pht, &si);
        let ky = mul(&k, &y);
        for (state, [delta]) in self.x.iter_mut().zip(ky) {
            *state += delta;
        }
        let kh = mul(&k, &h);
        let mut i_kh = diagonal([1.0; N]);
        for (row, khrow) in i_kh.iter_mut().zip(&kh) {
            for (cell, &value) in row.iter_mut().zip(khrow) {
                *cell -= value;
            }
        }
        let left = mul(&mul(&i_kh, &self.p), &transpose(&i_kh));
        let right = mul(&mul(&k, &r), &transpose(&k));
        self.p = add(&left, &right);
    }

    /// The state as `[x1, y1, x2, y2]` (`convert_x_to_bbox`): `w = sqrt(s r)`, `h = s / w`.
    pub fn corners(&self) -> Corners {
        state_corners(&self.x)
    }
}

/// `convert_x_to_bbox` of a state vector.
pub fn state_corners(x: &[f64; N]) -> Corners {
    let w = (x[2] * x[3]).sqrt();
    let h = x[2] / w;
    [x[0] - w / 2.0, x[1] - h / 2.0, x[0] + w / 2.0, x[1] + h / 2.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measurement_round_trips_through_the_state() {
        let corners = [10.0, 20.0, 40.0, 80.0];
        let z = measurement(&corners, 0.0);
        assert_eq!(z, [25.0, 50.0, 1800.0, 0.5]);
        let filter = XysrFilter::new(&z);
        assert_eq!(filter.corners(), corners);
        let z = measurement(&corners, 1e-6);
        assert_eq!(z[3], 30.0 / (60.0 + 1e-6));
    }

    #[test]
    fn predict_and_update_follow_the_filterpy_equations() {
        // Hand-computed first step: P0 = diag(10,..,1e4), predict adds the velocity
        // variances to the positions, the update gain on x is P/(P+R).
        let mut filter = XysrFilter::new(&[0.0, 0.0, 100.0, 1.0]);
        filter.predict();
        assert_eq!(filter.p[0][0], 10.0 + 10000.0 + 1.0);
        assert_eq!(filter.p[0][4], 10000.0);
        assert_eq!(filter.p[4][4], 10000.0 + 0.01);
        assert_eq!(filter.p[6][6], 10000.0 + 1e-4);
        assert_eq!(filter.p[3][3], 11.0, "r has no velocity");
        let p00 = filter.p[0][0];
        filter.update(&[1.0, 0.0, 100.0, 1.0]);
        let gain = p00 * (1.0 / (p00 + 1.0));
        assert_eq!(filter.x[0], gain);
        assert_eq!(filter.x[4], 10000.0 * (1.0 / (p00 + 1.0)));
        // The covariance stays symmetric and block-structured.
        for i in 0..N {
            for j in 0..N {
                assert!((filter.p[i][j] - filter.p[j][i]).abs() < 1e-9);
            }
        }
        assert_eq!(filter.p[0][1], 0.0);
        assert_eq!(filter.p[3][6], 0.0);
    }

    #[test]
    fn inverse_of_a_general_matrix() {
        let s = [[4.0, 1.0, 0.0, 2.0], [1.0, 3.0, 0.5, 0.0], [0.0, 0.5, 2.0, 0.1], [2.0, 0.0, 0.1, 5.0]];
        let product = mul(&s, &inverse(&s));
        for (i, row) in product.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                assert!((value - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        assert_eq!(inverse(&diagonal([3.0, 7.0, 11.0, 13.0]))[1][1], 1.0 / 7.0);
    }

    #[test]
    fn the_area_guard_zeroes_a_shrinking_velocity() {
        let mut filter = XysrFilter::new(&[0.0, 0.0, 10.0, 1.0]);
        filter.x[6] = -20.0;
        filter.guard_area_velocity();
        assert_eq!(filter.x[6], 0.0);
        filter.x[6] = -5.0;
        filter.guard_area_velocity();
        assert_eq!(filter.x[6], -5.0);
    }
}

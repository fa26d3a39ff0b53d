//! Camera-motion compensation (`motion.cmc = "file"`): after a step's prediction (before it
//! for `deepocsort`) every track's state is moved by the step's warp
//! `[H00, H01, H02, H10, H11, H12]` ([`mottrack_data::mot::cmc`], one line per tracker step),
//! each motion model as its reference does it:
//!
//! - `botsort` (xywh): BoT-SORT's `multi_gmc` on mean and covariance ([`crate::motion::xywh`]);
//! - the xyah filters (`deepsort`, `deepsort-nsa`, `bytetrack`): StrongSORT's
//!   `camera_update`: both corners of the mean box are warped and `mean[:4]` becomes the
//!   `(cx, cy, w / h, h)` of the warped box; velocities and covariance are kept;
//! - `xysr` and `ocsort`: Deep OC-SORT's `apply_affine_correction` for the original filter:
//!   the centre by `R c + t`, its velocity by `R v`, their 2x2 covariance blocks by
//!   `R P R^T`; for OC-SORT also the last observation and the observations within
//!   `delta_t` ages (corners by `R p + t`) and the state saved for the re-update;
//! - `deepocsort`: Deep OC-SORT's correction of its new filter, before the prediction, by the
//!   frame's line ([`crate::motion::deepocsort`]).

pub use mottrack_data::mot::cmc::{CameraMotion, IDENTITY, Warp};

/// `(x', y') = R (x, y) + t`.
#[inline]
pub fn point(warp: &Warp, x: f64, y: f64) -> (f64, f64) {
    (warp[0] * x + warp[1] * y + warp[2], warp[3] * x + warp[4] * y + warp[5])
}

/// `R (x, y)`, without the translation.
#[inline]
pub fn vector(warp: &Warp, x: f64, y: f64) -> (f64, f64) {
    (warp[0] * x + warp[1] * y, warp[3] * x + warp[4] * y)
}

/// StrongSORT's `camera_update` on an xyah Kalman mean.
pub fn warp_xyah(mean: &mut nalgebra::SVector<f64, 8>, warp: &Warp) {
    let (cx, cy, a, h) = (mean[0], mean[1], mean[2], mean[3]);
    let w = a * h;
    let (x1, y1) = (cx - w / 2., cy - h / 2.);
    let (x2, y2) = (x1 + w, y1 + h);
    let (x1, y1) = point(warp, x1, y1);
    let (x2, y2) = point(warp, x2, y2);
    let (w, h) = (x2 - x1, y2 - y1);
    mean[0] = x1 + w / 2.;
    mean[1] = y1 + h / 2.;
    mean[2] = w / h;
    mean[3] = h;
}

/// Deep OC-SORT's correction of the original xysr filter: `x[:2] = R x[:2] + t`,
/// `x[4:6] = R x[4:6]`, `P[:2, :2]` and `P[4:6, 4:6]` by `R P R^T`.
pub fn warp_xysr(x: &mut [f64], p: &mut [[f64; 7]; 7], warp: &Warp) {
    (x[0], x[1]) = point(warp, x[0], x[1]);
    (x[4], x[5]) = vector(warp, x[4], x[5]);
    for start in [0, 4] {
        let block = [[p[start][start], p[start][start + 1]], [p[start + 1][start], p[start + 1][start + 1]]];
        let r = [[warp[0], warp[1]], [warp[3], warp[4]]];
        // (R P) R^T
        let mut rp = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                rp[i][j] = r[i][0] * block[0][j] + r[i][1] * block[1][j];
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                p[start + i][start + j] = rp[i][0] * r[j][0] + rp[i][1] * r[j][1];
            }
        }
    }
}

/// BoT-SORT's `multi_gmc` and Deep OC-SORT's correction of an 8-state: `x = R8 x`,
/// `x[:2] += t`, `P = R8 P R8^T` with `R8 = kron(I4, R)`, each sum as the dense product adds it
/// (inner index ascending). R8 is zero outside its 2x2 blocks, and the zero terms cannot change
/// a sum of finite values (save a zero's sign), so only the block's two terms are computed;
/// where a factor or `R8 P` is not finite, every term is added (`0 * inf` is NaN).
pub fn warp_kron8(x: &mut [f64; 8], p: &mut [[f64; 8]; 8], warp: &Warp) {
    let r = [[warp[0], warp[1]], [warp[3], warp[4]]];
    // (R8 P)[i]: rows k and k + 1 of P (k = i rounded down to even) by row i % 2 of R.
    let rp: [[f64; 8]; 8] = std::array::from_fn(|i| {
        let (k, ri) = (i & !1, r[i & 1]);
        std::array::from_fn(|j| ri[0] * p[k][j] + ri[1] * p[k + 1][j])
    });
    if !sums_finite(warp, x, &rp) {
        return warp_kron8_dense(x, p, warp, &rp);
    }
    warp_mean(x, warp);
    for (out, rp) in p.iter_mut().zip(&rp) {
        *out = std::array::from_fn(|j| {
            let (k, rj) = (j & !1, r[j & 1]);
            rp[k] * rj[0] + rp[k + 1] * rj[1]
        });
    }
}

/// [`warp_kron8`] on a covariance stored by columns (`p[j][i]` is `P[i][j]`, nalgebra's
/// storage), with the same sums (a product's two factors commute exactly).
#[inline]
pub fn warp_kron8_columns(x: &mut [f64; 8], p: &mut [[f64; 8]; 8], warp: &Warp) {
    #[cfg(target_arch = "x86_64")]
    if blocks_sse2(x, p, warp) {
        return;
    }
    warp_kron8_columns_plain(x, p, warp);
}

/// [`warp_kron8_columns`] by 2x2 blocks in SSE2 registers (part of x86_64), block `B` of P
/// (rows `2K..`, columns `2J..`) becoming `(R B) R^T` by the plain loops' two-term sums, lane
/// for lane. Only when the warp and the mean are finite and R and P below `1e150` in
/// magnitude, so that `R8 P` is finite (its sums are below `2e300`); else `false`, nothing
/// changed, and the plain loops handle the rest.
#[cfg(target_arch = "x86_64")]
#[inline]
fn blocks_sse2(x: &mut [f64; 8], p: &mut [[f64; 8]; 8], warp: &Warp) -> bool {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_and_pd, _mm_castsi128_pd, _mm_cmplt_pd, _mm_loadu_pd, _mm_movemask_pd, _mm_mul_pd,
        _mm_set_pd, _mm_set1_epi64x, _mm_set1_pd, _mm_storeu_pd, _mm_unpackhi_pd, _mm_unpacklo_pd,
    };
    const BOUND: f64 = 1e150;
    let small = |v: f64| v.abs() < BOUND;
    if !(x.iter().all(|v| v.is_finite())
        && warp[2].is_finite()
        && warp[5].is_finite()
        && [warp[0], warp[1], warp[3], warp[4]].into_iter().all(small))
    {
        return false;
    }
    // SAFETY: every load and store is of two f64 at an even offset below 8 in a column of 8.
    unsafe {
        let (magnitude, bound) = (_mm_castsi128_pd(_mm_set1_epi64x(i64::MAX)), _mm_set1_pd(BOUND));
        let mut below = _mm_castsi128_pd(_mm_set1_epi64x(-1));
        for column in p.iter() {
            for kk in 0..4 {
                let v = _mm_loadu_pd(column.as_ptr().add(2 * kk));
                // NaN compares false.
                below = _mm_and_pd(below, _mm_cmplt_pd(_mm_and_pd(v, magnitude), bound));
            }
        }
        if _mm_movemask_pd(below) != 0b11 {
            return false;
        }
        // Columns of R (lane i is row i), and its entries.
        let (c0, c1) = (_mm_set_pd(warp[3], warp[0]), _mm_set_pd(warp[4], warp[1]));
        let (r00, r01, r10, r11) =
            (_mm_set1_pd(warp[0]), _mm_set1_pd(warp[1]), _mm_set1_pd(warp[3]), _mm_set1_pd(warp[4]));
        // The block's columns of R B: R (u0, u1) = c0 u0 + c1 u1.
        let by_r =
            |v: __m128d| _mm_add_pd(_mm_mul_pd(c0, _mm_unpacklo_pd(v, v)), _mm_mul_pd(c1, _mm_unpackhi_pd(v, v)));
        for jj in 0..4 {
            let (left, right) = p.split_at_mut(2 * jj + 1);
            let (u_column, w_column) = (&mut left[2 * jj], &mut right[0]);
            for kk in 0..4 {
                let (u, w) = (u_column.as_mut_ptr().add(2 * kk), w_column.as_mut_ptr().add(2 * kk));
                let (m0, m1) = (by_r(_mm_loadu_pd(u)), by_r(_mm_loadu_pd(w)));
                _mm_storeu_pd(u, _mm_add_pd(_mm_mul_pd(m0, r00), _mm_mul_pd(m1, r01)));
                _mm_storeu_pd(w, _mm_add_pd(_mm_mul_pd(m0, r10), _mm_mul_pd(m1, r11)));
            }
        }
    }
    warp_mean(x, warp);
    true
}

/// [`warp_kron8_columns`] in plain loops, for any values.
fn warp_kron8_columns_plain(x: &mut [f64; 8], p: &mut [[f64; 8]; 8], warp: &Warp) {
    let r = [[warp[0], warp[1]], [warp[3], warp[4]]];
    // rpt[j][i] = (R8 P)[i][j] = R[i % 2][0] P[k][j] + R[i % 2][1] P[k + 1][j].
    let mut rpt = [[0.0; 8]; 8];
    for (out, column) in rpt.iter_mut().zip(p.iter()) {
        for (out, pair) in out.chunks_exact_mut(2).zip(column.chunks_exact(2)) {
            out[0] = r[0][0] * pair[0] + r[0][1] * pair[1];
            out[1] = r[1][0] * pair[0] + r[1][1] * pair[1];
        }
    }
    if !sums_finite(warp, x, &rpt) {
        let mut rows: [[f64; 8]; 8] = std::array::from_fn(|i| std::array::from_fn(|j| p[j][i]));
        let rp: [[f64; 8]; 8] = std::array::from_fn(|i| std::array::from_fn(|j| rpt[j][i]));
        warp_kron8_dense(x, &mut rows, warp, &rp);
        *p = std::array::from_fn(|j| std::array::from_fn(|i| rows[i][j]));
        return;
    }
    warp_mean(x, warp);
    // Column j of R8 P R8^T: columns k and k + 1 of R8 P by row j % 2 of R.
    for (j, out) in p.iter_mut().enumerate() {
        let (k, rj) = (j & !1, r[j & 1]);
        for ((out, a), b) in out.iter_mut().zip(&rpt[k]).zip(&rpt[k + 1]) {
            *out = a * rj[0] + b * rj[1];
        }
    }
}

/// `x = R8 x`, `x[:2] += t` by the two-term sums.
fn warp_mean(x: &mut [f64; 8], warp: &Warp) {
    let x0 = *x;
    let r = [[warp[0], warp[1]], [warp[3], warp[4]]];
    *x = std::array::from_fn(|i| {
        let (k, ri) = (i & !1, r[i & 1]);
        ri[0] * x0[k] + ri[1] * x0[k + 1]
    });
    x[0] += warp[2];
    x[1] += warp[5];
}

/// True when the warp, the mean and `R8 P` (in either order) are finite: with a finite R,
/// `R8 P` is finite only where P is (a non-finite factor makes its terms non-finite), so
/// every sum is then of finite values. (`0 * v` is NaN for a `v` that is not finite; eight
/// lanes, so that it vectorises.)
#[inline]
fn sums_finite(warp: &Warp, x: &[f64; 8], rp: &[[f64; 8]; 8]) -> bool {
    let mut lanes = [0.0_f64; 8];
    for row in rp.iter().chain([x]) {
        for (lane, v) in lanes.iter_mut().zip(row) {
            *lane += v * 0.0;
        }
    }
    let lanes = lanes.iter().chain(warp).fold(0.0, |sum, v| sum + v * 0.0);
    !lanes.is_nan()
}

/// [`warp_kron8`] where a sum meets a value that is not finite: every term of the dense
/// products is added, except in `x` and `R8 P` (`sparse_rp`, its two-term sums) when the
/// warp, the mean and P are finite, whose sums are then of finite values.
#[cold]
fn warp_kron8_dense(x: &mut [f64; 8], p: &mut [[f64; 8]; 8], warp: &Warp, sparse_rp: &[[f64; 8]; 8]) {
    let r = [[warp[0], warp[1]], [warp[3], warp[4]]];
    let r8 = |i: usize, k: usize| if i / 2 == k / 2 { r[i % 2][k % 2] } else { 0.0 };
    let dense = |term: &dyn Fn(usize) -> f64| (1..8).fold(term(0), |sum, k| sum + term(k));
    let finite = |v: &[f64]| v.iter().all(|v| v.is_finite());
    let (x0, p0) = (*x, *p);
    let rp = if finite(warp) && finite(x) && p.iter().all(|row| finite(row)) {
        warp_mean(x, warp);
        *sparse_rp
    } else {
        *x = std::array::from_fn(|i| dense(&|k| r8(i, k) * x0[k]));
        x[0] += warp[2];
        x[1] += warp[5];
        std::array::from_fn(|i| std::array::from_fn(|j| dense(&|k| r8(i, k) * p0[k][j])))
    };
    *p = std::array::from_fn(|i| std::array::from_fn(|j| dense(&|k| rp[i][k] * r8(j, k))));
}

/// Both corners of `[x1, y1, x2, y2]` by `R p + t`.
pub fn warp_corners(corners: &mut [f64], warp: &Warp) {
    (corners[0], corners[1]) = point(warp, corners[0], corners[1]);
    (corners[2], corners[3]) = point(warp, corners[2], corners[3]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pure_translation_moves_the_xyah_box_and_keeps_its_shape() {
        let mut mean = nalgebra::SVector::<f64, 8>::from([100.0, 200.0, 0.5, 80.0, 1.0, 2.0, 0.0, 0.0]);
        warp_xyah(&mut mean, &[1.0, 0.0, 10.0, 0.0, 1.0, -4.0]);
        assert!((mean[0] - 110.0).abs() < 1e-9 && (mean[1] - 196.0).abs() < 1e-9);
        assert!((mean[2] - 0.5).abs() < 1e-12 && (mean[3] - 80.0).abs() < 1e-9);
        assert_eq!((mean[4], mean[5]), (1.0, 2.0));
        // A zoom by 2 about the origin doubles the box.
        warp_xyah(&mut mean, &[2.0, 0.0, 0.0, 0.0, 2.0, 0.0]);
        assert!((mean[3] - 160.0).abs() < 1e-9 && (mean[0] - 220.0).abs() < 1e-9);
    }

    #[test]
    fn the_sse2_blocks_give_the_plain_loops_bit_for_bit() {
        let mut random = mottrack_core::random::Random::new(68);
        let next = |random: &mut mottrack_core::random::Random| match random.index(13) {
            // Just inside the fast path's bound, where its products overflow to infinity.
            12 => random.range(1e148, 1e149) * if random.index(2) == 0 { 1.0 } else { -1.0 },
            0 => 0.0,
            1 => -0.0,
            2 => 1.0,
            3 => -1.0,
            4 => 1e300,
            5 => [f64::INFINITY, f64::NAN, f64::MIN_POSITIVE / 4.0][random.index(3)],
            _ => random.range(-100.0, 100.0),
        };
        let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let (mut fast_paths, mut slow_paths) = (0, 0);
        for round in 0..20_000 {
            // Mostly moderate inputs (the fast path), some with huge values, infinities or NaN.
            let value = |random: &mut mottrack_core::random::Random| {
                let v = next(random);
                let moderate = v.abs() < 1e150;
                if round % 4 != 0 && !moderate { 0.5 } else { v }
            };
            let warp: Warp = std::array::from_fn(|_| value(&mut random));
            let x: [f64; 8] = std::array::from_fn(|_| value(&mut random));
            let p: [[f64; 8]; 8] = std::array::from_fn(|_| std::array::from_fn(|_| value(&mut random)));
            let (mut x_plain, mut p_plain) = (x, p);
            warp_kron8_columns_plain(&mut x_plain, &mut p_plain, &warp);
            let (mut x_fast, mut p_fast) = (x, p);
            warp_kron8_columns(&mut x_fast, &mut p_fast, &warp);
            assert_eq!(bits(&x_fast), bits(&x_plain), "{warp:?}");
            assert_eq!(bits(p_fast.as_flattened()), bits(p_plain.as_flattened()), "{warp:?}");
            #[cfg(target_arch = "x86_64")]
            {
                let (mut x_sse2, mut p_sse2) = (x, p);
                if blocks_sse2(&mut x_sse2, &mut p_sse2, &warp) {
                    fast_paths += 1;
                    assert_eq!(bits(&x_sse2), bits(&x_plain), "{warp:?}");
                    assert_eq!(bits(p_sse2.as_flattened()), bits(p_plain.as_flattened()), "{warp:?}");
                } else {
                    slow_paths += 1;
                    assert_eq!(bits(&x_sse2), bits(&x), "refused blocks change nothing");
                    assert_eq!(bits(p_sse2.as_flattened()), bits(p.as_flattened()), "refused blocks change nothing");
                }
            }
        }
        #[cfg(target_arch = "x86_64")]
        assert!(fast_paths > 1000 && slow_paths > 1000, "{fast_paths} {slow_paths}");
        let _ = (fast_paths, slow_paths);
    }

    #[test]
    fn the_xysr_correction_rotates_centre_velocity_and_their_covariance() {
        let mut x = [10.0, 0.0, 100.0, 0.5, 1.0, 0.0, 0.0];
        let mut p = [[0.0; 7]; 7];
        p[0][0] = 4.0;
        p[1][1] = 1.0;
        // A quarter turn: (x, y) -> (-y, x).
        warp_xysr(&mut x, &mut p, &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(&x[..2], &[0.0, 10.0]);
        assert_eq!(&x[4..6], &[0.0, 1.0]);
        assert_eq!((p[0][0], p[1][1]), (1.0, 4.0));
        assert_eq!(x[2], 100.0);
    }
}

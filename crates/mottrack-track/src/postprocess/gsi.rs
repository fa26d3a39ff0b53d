//! StrongSORT's Gaussian-smoothed interpolation (`GSI.py`, dyhBUPT/StrongSORT @ fe70b42,
//! `GSInterpolation(interval, tau)`), as it runs on a written result file:
//!
//! 1. `LinearInterpolation`: per id, rows in frame order, every gap with
//!    `f_pre + 1 < f < f_pre + interval` is filled with `row_pre + (row - row_pre) / (f - f_pre) * i`;
//! 2. `GaussianSmooth`: per id, x, y, w and h are each fitted against the frame number by
//!    scikit-learn's `GaussianProcessRegressor(RBF(len_scale, "fixed"))` (alpha 1e-10, no
//!    target normalisation) and predicted at the same frames, with
//!    `len_scale = clip(tau * ln(tau^3 / n), 1 / tau, tau^2)` for a track of n rows. That is
//!    `K (K + 1e-10 I)^-1 y` with `K_ij = exp(-0.5 (t_i / l - t_j / l)^2)`, solved by
//!    Cholesky.
//!
//! The system is ill-conditioned for long tracks (the smoothing is the part of `y` below
//! the 1e-10 jitter): `K alpha` cancels terms many orders of magnitude larger than the
//! result, so the reference's own values carry rounding noise of up to about 1e-3 pixels
//! that depends on the order of its BLAS sums. The result here differs from the reference
//! by that much; printed to two decimals, a value close to a rounding boundary can print
//! one unit apart (see docs/trackers.md).

use mottrack_data::mot::rows::ResultRow;
use std::collections::BTreeMap;

/// GSI's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gsi {
    /// Gaps with `f_pre + 1 < f < f_pre + interval` are filled (at most `interval - 2`
    /// missing frames).
    pub interval: u32,
    /// The length-scale parameter.
    pub tau: f64,
}

/// The jitter scikit-learn adds to the kernel's diagonal (`alpha`).
const JITTER: f64 = 1e-10;

/// GSI of `rows`: every id's rows (in frame order, interpolated ones included), smoothed;
/// ids ascending, frames ascending within an id.
pub fn smooth(rows: &[ResultRow], params: Gsi) -> Vec<ResultRow> {
    let mut tracks: BTreeMap<u64, Vec<ResultRow>> = BTreeMap::new();
    for row in rows {
        tracks.entry(row.id).or_default().push(*row);
    }
    let mut out = Vec::with_capacity(rows.len());
    for (_, mut track) in tracks {
        track.sort_by_key(|r| r.frame);
        let filled = interpolate(&track, params.interval);
        out.extend(gaussian_smooth(&filled, params.tau));
    }
    out
}

/// `a . b` with four interleaved partial sums (the reference's BLAS sums in blocks too; the
/// order is not its).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let (chunks_a, chunks_b) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = chunks_a.remainder().iter().zip(chunks_b.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in chunks_a.zip(chunks_b) {
        for k in 0..4 {
            lanes[k] += x[k] * y[k];
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

/// `LinearInterpolation` of one id's rows (frame order).
fn interpolate(track: &[ResultRow], interval: u32) -> Vec<ResultRow> {
    let mut out = Vec::with_capacity(track.len());
    let mut previous: Option<&ResultRow> = None;
    for row in track {
        if let Some(p) = previous {
            let (f_pre, f) = (u64::from(p.frame), u64::from(row.frame));
            if f_pre + 1 < f && f < f_pre + u64::from(interval) {
                let gap = (f - f_pre) as f64;
                let a = [p.tlwh.x, p.tlwh.y, p.tlwh.w, p.tlwh.h];
                let b = [row.tlwh.x, row.tlwh.y, row.tlwh.w, row.tlwh.h];
                for (i, frame) in (f_pre + 1..f).enumerate() {
                    let i = (i + 1) as f64;
                    let v: [f64; 4] = std::array::from_fn(|k| a[k] + (b[k] - a[k]) / gap * i);
                    out.push(ResultRow {
                        frame: frame as u32,
                        id: row.id,
                        tlwh: mottrack_core::geometry::Tlwh::new(v[0], v[1], v[2], v[3]),
                    });
                }
            }
        }
        out.push(*row);
        previous = Some(row);
    }
    out
}

/// `GaussianSmooth` of one id's rows (frame order, gaps filled).
fn gaussian_smooth(track: &[ResultRow], tau: f64) -> Vec<ResultRow> {
    let n = track.len();
    let scale = (tau * (tau.powi(3) / n as f64).ln()).clamp(1.0 / tau, tau * tau);
    let t: Vec<f64> = track.iter().map(|r| f64::from(r.frame) / scale).collect();
    // K (symmetric, row-major) and the lower Cholesky factor of K + alpha I.
    let mut kernel = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let d = t[i] - t[j];
            let k = (-0.5 * (d * d)).exp();
            kernel[i * n + j] = k;
            kernel[j * n + i] = k;
        }
    }
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let (row_i, row_j) = (&l[i * n..i * n + j], &l[j * n..j * n + j]);
            let sum = kernel[i * n + j] + if i == j { JITTER } else { 0.0 } - dot(row_i, row_j);
            l[i * n + j] = if i == j { sum.max(0.0).sqrt() } else { sum / l[j * n + j] };
        }
    }
    let columns: [Vec<f64>; 4] = [
        track.iter().map(|r| r.tlwh.x).collect(),
        track.iter().map(|r| r.tlwh.y).collect(),
        track.iter().map(|r| r.tlwh.w).collect(),
        track.iter().map(|r| r.tlwh.h).collect(),
    ];
    let smoothed = columns.map(|y| {
        // alpha = (L L^T)^-1 y, then the mean K alpha.
        let mut z = y;
        for i in 0..n {
            let mut sum = z[i];
            for k in 0..i {
                sum -= l[i * n + k] * z[k];
            }
            z[i] = sum / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut sum = z[i];
            for k in i + 1..n {
                sum -= l[k * n + i] * z[k];
            }
            z[i] = sum / l[i * n + i];
        }
        kernel.chunks_exact(n).map(|row| row.iter().zip(&z).map(|(k, a)| k * a).sum::<f64>()).collect::<Vec<f64>>()
    });
    track
        .iter()
        .enumerate()
        .map(|(i, r)| ResultRow {
            frame: r.frame,
            id: r.id,
            tlwh: mottrack_core::geometry::Tlwh::new(smoothed[0][i], smoothed[1][i], smoothed[2][i], smoothed[3][i]),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use mottrack_core::geometry::Tlwh;

    fn row(frame: u32, id: u64, x: f64) -> ResultRow {
        ResultRow { frame, id, tlwh: Tlwh::new(x, 2.0 * x, 10.0, 20.0) }
    }

    #[test]
    fn gaps_shorter_than_the_interval_are_filled_linearly() {
        let track = [row(1, 1, 0.0), row(4, 1, 3.0), row(30, 1, 9.0)];
        let filled = interpolate(&track, 20);
        let frames: Vec<u32> = filled.iter().map(|r| r.frame).collect();
        assert_eq!(frames, [1, 2, 3, 4, 30], "a gap of 26 frames is not filled");
        assert_eq!(filled[1].tlwh.x, 1.0);
        assert_eq!(filled[2].tlwh.y, 4.0);
        // f_pre + interval itself is not filled: 1 -> 21 with interval 20.
        assert_eq!(interpolate(&[row(1, 1, 0.0), row(21, 1, 1.0)], 20).len(), 2);
        assert_eq!(interpolate(&[row(1, 1, 0.0), row(20, 1, 1.0)], 20).len(), 20);
    }

    #[test]
    fn a_straight_line_stays_straight_and_a_single_row_stays_put() {
        let track: Vec<ResultRow> = (1..=40).map(|f| row(f, 3, f64::from(f) * 2.5)).collect();
        let out = smooth(&track, Gsi { interval: 20, tau: 10.0 });
        assert_eq!(out.len(), 40);
        for (a, b) in out.iter().zip(&track) {
            assert!((a.tlwh.x - b.tlwh.x).abs() < 0.05, "{a:?} {b:?}");
        }
        let one = smooth(&[row(7, 1, 100.0)], Gsi { interval: 20, tau: 10.0 });
        assert!((one[0].tlwh.x - 100.0).abs() < 1e-6);
    }
}

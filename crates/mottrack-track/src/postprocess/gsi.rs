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
//!    Cholesky. The values are those of the dense solve ([`dense`]); [`banded`] gives them
//!    bit for bit while skipping the kernel's exact zeros, and declines where it cannot
//!    guarantee that.
//!
//! The system is ill-conditioned for long tracks (the smoothing is the part of `y` below
//! the 1e-10 jitter): `K alpha` cancels terms many orders of magnitude larger than the
//! result, so the reference's own values carry rounding noise of up to about 1e-3 pixels
//! that depends on the order of its BLAS sums. The result here differs from the reference
//! by that much; printed to two decimals, a value close to a rounding boundary can print
//! one unit apart (see docs/trackers.md).

use mottrack_data::mot::rows::ResultRow;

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
    // Each id's rows in frame order (stable: file order within a frame).
    let mut sorted = rows.to_vec();
    sorted.sort_by_key(|r| (r.id, r.frame));
    let filled: Vec<Vec<ResultRow>> =
        sorted.chunk_by(|a, b| a.id == b.id).map(|track| interpolate(track, params.interval)).collect();
    // The buffers sized once, for the longest track.
    let longest = filled.iter().map(Vec::len).max().unwrap_or(0);
    let mut scratch = Scratch { kernel: vec![0.0; packed(longest)], factor: vec![0.0; packed(longest)] };
    let mut out = Vec::with_capacity(filled.iter().map(Vec::len).sum());
    for track in &filled {
        out.extend(gaussian_smooth(track, params.tau, &mut scratch));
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
fn gaussian_smooth(track: &[ResultRow], tau: f64, scratch: &mut Scratch) -> Vec<ResultRow> {
    let (t, columns) = fit_inputs(track, tau);
    let smoothed = banded(&t, &columns, scratch).unwrap_or_else(|| dense(&t, &columns));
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

/// The scaled frames `t_i / l` and the x, y, w, h columns of one id's rows.
fn fit_inputs(track: &[ResultRow], tau: f64) -> (Vec<f64>, [Vec<f64>; 4]) {
    let n = track.len();
    let scale = (tau * (tau.powi(3) / n as f64).ln()).clamp(1.0 / tau, tau * tau);
    let t: Vec<f64> = track.iter().map(|r| f64::from(r.frame) / scale).collect();
    let columns: [Vec<f64>; 4] = [
        track.iter().map(|r| r.tlwh.x).collect(),
        track.iter().map(|r| r.tlwh.y).collect(),
        track.iter().map(|r| r.tlwh.w).collect(),
        track.iter().map(|r| r.tlwh.h).collect(),
    ];
    (t, columns)
}

/// The fitted means `K (K + alpha I)^-1 y` of each column against the scaled frames `t`,
/// over the whole matrix (the definition the banded solver must reproduce bit for bit).
fn dense(t: &[f64], columns: &[Vec<f64>; 4]) -> [Vec<f64>; 4] {
    let n = t.len();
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
    columns.clone().map(|y| {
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
    })
}

/// Beyond this squared scaled distance a kernel entry is exactly 0: `exp(-800)` is far below
/// the smallest subnormal double (`exp(-744.4)`).
const ZERO_KERNEL_SQUARED_DISTANCE: f64 = 1600.0;

/// Bits that no argument of exp has here (a NaN that arithmetic does not make).
const NO_ARGUMENT: u64 = u64::MAX;

/// [`dense`]'s values, bit for bit, computed only inside the kernel's band, or `None` where
/// that cannot be guaranteed (then [`dense`] runs).
///
/// Row `i` of K is exactly 0 left of its first nonzero entry, and so is row `i` of the
/// Cholesky factor (in floating point too: every skipped product is `+0 * finite`, and a
/// four-lane partial sum that starts at +0 stays +0 when it adds ±0). So `dot` starts at
/// the envelope's first column aligned down to a multiple of 4, which keeps every product
/// in its lane and leaves each lane's sum unchanged; the factor is identical. In the solves
/// and the mean, a skipped ±0 term leaves a running sum unchanged unless that sum is zero,
/// where only its sign can differ; the result is therefore identical unless it is exactly
/// zero. `None` when a value is not finite (0 * inf is NaN), a pivot is 0, or a mean is 0.
fn banded(t: &[f64], columns: &[Vec<f64>; 4], scratch: &mut Scratch) -> Option<[Vec<f64>; 4]> {
    banded_with(t, columns, scratch, fit_dispatch)
}

/// The kernel and factor buffers of [`banded`] (packed lower triangles), kept from track to track: every entry the
/// fit reads is written (or zeroed) for the current track first, so they are never cleared.
#[derive(Debug, Default)]
struct Scratch {
    kernel: Vec<f64>,
    factor: Vec<f64>,
}

/// The length of an n x n lower triangle stored packed, and where row `n` of one starts:
/// entry (i, j), j <= i, is at `packed(i) + j`.
#[inline(always)]
fn packed(n: usize) -> usize {
    n * (n + 1) / 2
}

/// The first `len` entries of `buffer`, grown with zeros when shorter.
fn sized(buffer: &mut Vec<f64>, len: usize) -> &mut [f64] {
    if buffer.len() < len {
        buffer.resize(len, 0.0);
    }
    &mut buffer[..len]
}

/// [`banded`] with the fit made by `fit_of(kernel, start, end, columns, factor buffer)`
/// ([`fit`]).
fn banded_with(
    t: &[f64],
    columns: &[Vec<f64>; 4],
    scratch: &mut Scratch,
    fit_of: impl Fn(&[f64], &[usize], &[usize], &[Vec<f64>; 4], &mut Vec<f64>) -> Option<[Vec<f64>; 4]>,
) -> Option<[Vec<f64>; 4]> {
    let n = t.len();
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !finite(t) || !columns.iter().all(|c| finite(c)) || t.windows(2).any(|w| w[0] > w[1]) {
        return None;
    }
    // The kernel inside the band, and each row's first nonzero column.
    // Entry (i, j) of the kernel is written for j in far..=i (its lower triangle, packed):
    // the fit reads no other.
    let Scratch { kernel, factor } = scratch;
    let kernel = sized(kernel, packed(n));
    let mut first = vec![0; n];
    let mut far = 0;
    // exp is a function of its argument's bits, and on consecutive frames an offset i - j
    // gives the same argument again and again: the last two of each offset are kept.
    let mut recent = vec![[(NO_ARGUMENT, 0.0); 2]; n];
    for i in 0..n {
        while (t[i] - t[far]) * (t[i] - t[far]) > ZERO_KERNEL_SQUARED_DISTANCE {
            far += 1;
        }
        first[i] = i;
        for j in far..=i {
            let d = t[i] - t[j];
            let argument = -0.5 * (d * d);
            let bits = argument.to_bits();
            let slots = &mut recent[i - j];
            let k = if slots[0].0 == bits {
                slots[0].1
            } else if slots[1].0 == bits {
                slots[1].1
            } else {
                let k = argument.exp();
                *slots = [(bits, k), slots[0]];
                k
            };
            kernel[packed(i) + j] = k;
            if k != 0.0 && first[i] == i {
                first[i] = j;
            }
        }
    }
    // The envelope: start[i] = min over rows k >= i of first[k] (nondecreasing), and
    // end[i] = the last row whose envelope reaches column i.
    let mut start = first;
    for i in (0..n.saturating_sub(1)).rev() {
        start[i] = start[i].min(start[i + 1]);
    }
    let mut end = vec![0; n];
    let mut last = 0;
    for (i, e) in end.iter_mut().enumerate() {
        while last + 1 < n && start[last + 1] <= i {
            last += 1;
        }
        *e = last;
    }
    fit_of(kernel, &start, &end, columns, factor)
}

/// The banded fit of the four `columns` on `kernel` with the envelope `start` / `end` (see
/// [`banded`]): the Cholesky factor ([`factor`], whose dot products `lanes` sums), the two
/// triangular solves and the mean, each column's arithmetic in the scalar order of [`dense`],
/// the four columns side by side.
#[inline(always)]
fn fit(
    kernel: &[f64],
    start: &[usize],
    end: &[usize],
    columns: &[Vec<f64>; 4],
    buffer: &mut Vec<f64>,
    lanes: impl Fn([&[f64]; LANE_ROWS], [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS],
) -> Option<[Vec<f64>; 4]> {
    let n = start.len();
    let l = sized(buffer, packed(n));
    factor(kernel, start, l, lanes)?;
    let l = &*l;
    // Row i of z holds row i of the four right-hand sides.
    let mut z: Vec<[f64; 4]> = (0..n).map(|i| std::array::from_fn(|c| columns[c][i])).collect();
    for i in 0..n {
        let mut sum = z[i];
        let row_i = packed(i);
        for (value, row) in l[row_i + start[i]..row_i + i].iter().zip(&z[start[i]..i]) {
            for c in 0..4 {
                sum[c] -= value * row[c];
            }
        }
        let pivot = l[row_i + i];
        z[i] = sum.map(|s| s / pivot);
    }
    for i in (0..n).rev() {
        let mut sum = z[i];
        // Column i below the diagonal: entry (k, i) is at packed(k) + i.
        let mut at = packed(i + 1) + i;
        for (k, z_k) in z.iter().enumerate().take(end[i] + 1).skip(i + 1) {
            let value = l[at];
            at += k + 1;
            for c in 0..4 {
                sum[c] -= value * z_k[c];
            }
        }
        let pivot = l[packed(i) + i];
        z[i] = sum.map(|s| s / pivot);
    }
    if !z.iter().flatten().all(|v| v.is_finite()) {
        return None;
    }
    // mean_i adds K_ik z_k in k order from `Iterator::sum`'s start (a different signed zero
    // could only change a zero mean): row i of the triangle (k <= i), then column i below
    // it. Row k is read once: it gives mean_k's first part, then adds its term to every
    // mean_i, i < k, whose first part is complete, in k order.
    let mut means = vec![[-0.0; 4]; n];
    for k in 0..n {
        let row = &kernel[packed(k) + start[k]..=packed(k) + k];
        let mut sum = [-0.0; 4];
        for (value, z_m) in row.iter().zip(&z[start[k]..=k]) {
            for c in 0..4 {
                sum[c] += value * z_m[c];
            }
        }
        means[k] = sum;
        let z_k = z[k];
        for (mean, value) in means[start[k]..k].iter_mut().zip(row) {
            for c in 0..4 {
                mean[c] += value * z_k[c];
            }
        }
    }
    if means.iter().any(|mean| mean.contains(&0.0)) {
        return None;
    }
    let out: [Vec<f64>; 4] = std::array::from_fn(|c| means.iter().map(|mean| mean[c]).collect());
    Some(out)
}

/// The lower Cholesky factor of `kernel + alpha I` (both n x n lower triangles, packed, see
/// [`packed`]) inside the envelope
/// `start` (row `i` is exactly 0 left of `start[i]`), `None` when a pivot is 0 or a value is
/// not finite. Each dot product starts at its row's `start` aligned down to a multiple of
/// 4, so that every product keeps its lane of [`dot`].
///
/// Every entry is computed as [`dot`] orders it; only the order of independent entries
/// changes: rows go in pairs (an entry's chain of sums and its division then overlap with
/// the other row's), and columns in aligned groups of four, whose whole chunks `lanes` sums
/// for all eight entries at once. A pair's second row starts its lanes at the first row's
/// column, over zeros written there: `+0 + (±0)` is `+0`, so its sums are unchanged.
#[inline(always)]
fn factor(
    kernel: &[f64],
    start: &[usize],
    l: &mut [f64],
    lanes: impl Fn([&[f64]; LANE_ROWS], [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS],
) -> Option<()> {
    let n = start.len();
    let mut first = 0;
    while first < n {
        let last = (first + ROWS - 1).min(n - 1);
        let from = start[first] / 4 * 4;
        for r in first..=last {
            l[packed(r) + from..packed(r) + start[r]].fill(0.0);
        }
        let mut chunk = from;
        while chunk <= last {
            // Rows past `last` and columns past the rows are stand-ins whose sums go unused.
            let columns: [&[f64]; 4] = std::array::from_fn(|k| {
                let c = (chunk + k).min(last);
                &l[packed(c) + from..packed(c) + chunk]
            });
            let mut sums = [[[0.0; 4]; 4]; ROWS];
            for (pair, sums) in sums.chunks_exact_mut(LANE_ROWS).enumerate() {
                if first + pair * LANE_ROWS > last {
                    break;
                }
                let rows: [&[f64]; LANE_ROWS] = std::array::from_fn(|k| {
                    let r = (first + pair * LANE_ROWS + k).min(last);
                    &l[packed(r) + from..packed(r) + chunk]
                });
                sums.copy_from_slice(&lanes(rows, columns));
            }
            if last == first + ROWS - 1 && chunk + 4 <= first && start[last] <= chunk {
                // Below the diagonal and inside every row's envelope: all sixteen entries.
                if !below_diagonal(kernel, l, first, chunk, &sums) {
                    return None;
                }
                chunk += 4;
                continue;
            }
            for (k, j) in (chunk..(chunk + 4).min(last + 1)).enumerate() {
                for (q, i) in (first..=last).enumerate() {
                    if j < start[i] || j > i {
                        continue;
                    }
                    let lane = sums[q][k];
                    let (at_i, at_j) = (packed(i), packed(j));
                    let (row_i, row_j) = (&l[at_i + chunk..at_i + j], &l[at_j + chunk..at_j + j]);
                    let tail: f64 = row_i.iter().zip(row_j).map(|(x, y)| x * y).sum();
                    let dot = (lane[0] + lane[1]) + (lane[2] + lane[3]) + tail;
                    let sum = kernel[at_i + j] + if i == j { JITTER } else { 0.0 } - dot;
                    let value = if i == j { sum.max(0.0).sqrt() } else { sum / l[at_j + j] };
                    if !value.is_finite() || (i == j && value == 0.0) {
                        return None;
                    }
                    l[at_i + j] = value;
                }
            }
            chunk += 4;
        }
        first = last + 1;
    }
    Some(())
}

/// [`factor`]'s entries (first + q, chunk + k) for q < ROWS, k < 4, all below the diagonal
/// and inside their rows' envelopes, from their lane sums `sums[q][k]`, in the same
/// arithmetic; whether every value is finite (checked once at the end: a decline discards
/// them all).
#[inline(always)]
fn below_diagonal(kernel: &[f64], l: &mut [f64], first: usize, chunk: usize, sums: &[[[f64; 4]; 4]; ROWS]) -> bool {
    let rows: [usize; ROWS] = std::array::from_fn(|q| packed(first + q));
    let mut finite = true;
    for (k, j) in (chunk..chunk + 4).enumerate() {
        let at_j = packed(j);
        let pivot = l[at_j + j];
        for q in 0..ROWS {
            let at_i = rows[q];
            let lane = sums[q][k];
            // `Iterator::sum` of the products from chunk to j, from its -0.
            let mut tail = -0.0;
            for m in chunk..j {
                tail += l[at_i + m] * l[at_j + m];
            }
            let dot = (lane[0] + lane[1]) + (lane[2] + lane[3]) + tail;
            let value = (kernel[at_i + j] + 0.0 - dot) / pivot;
            finite &= value.is_finite();
            l[at_i + j] = value;
        }
    }
    finite
}

/// The rows [`factor`] computes side by side.
const ROWS: usize = 4;

/// The rows whose lanes [`lanes_avx`] sums at once (eight AVX accumulators).
const LANE_ROWS: usize = 2;

/// [`dot`]'s four lane sums of each of `rows` with each of `columns` (lengths a multiple of
/// 4, every slice as long as the first row): lane `k` adds the products at indices `k mod
/// 4`, in order, from +0.
fn lanes_portable(rows: [&[f64]; LANE_ROWS], columns: [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS] {
    rows.map(|a| {
        columns.map(|b| {
            let mut lanes = [0.0; 4];
            for (x, y) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
                for k in 0..4 {
                    lanes[k] += x[k] * y[k];
                }
            }
            lanes
        })
    })
}

/// [`lanes_portable`] with one AVX register per (row, column) (separate multiply and add,
/// no FMA: the same bits), the eight sums interleaved.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn lanes_avx(rows: [&[f64]; LANE_ROWS], columns: [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS] {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let len = rows[0].len() / 4 * 4;
    assert!(rows.iter().chain(&columns).all(|s| s.len() >= len));
    let mut sums = [[_mm256_setzero_pd(); 4]; LANE_ROWS];
    for at in (0..len).step_by(4) {
        // SAFETY: every slice holds at least `len` doubles (asserted above).
        unsafe {
            let y: [_; 4] = std::array::from_fn(|k| _mm256_loadu_pd(columns[k].as_ptr().add(at)));
            for (row_sums, row) in sums.iter_mut().zip(&rows) {
                let x = _mm256_loadu_pd(row.as_ptr().add(at));
                for (sum, y) in row_sums.iter_mut().zip(&y) {
                    *sum = _mm256_add_pd(*sum, _mm256_mul_pd(x, *y));
                }
            }
        }
    }
    sums.map(|row_sums| {
        row_sums.map(|sum| {
            let mut lanes = [0.0; 4];
            // SAFETY: lanes holds 4 doubles.
            unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), sum) };
            lanes
        })
    })
}

/// [`fit`] compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn fit_avx(
    kernel: &[f64],
    start: &[usize],
    end: &[usize],
    columns: &[Vec<f64>; 4],
    buffer: &mut Vec<f64>,
) -> Option<[Vec<f64>; 4]> {
    fit(kernel, start, end, columns, buffer, |a, b| lanes_avx(a, b))
}

/// [`fit`] on the widest vector unit the CPU has; every path gives identical bits.
fn fit_dispatch(
    kernel: &[f64],
    start: &[usize],
    end: &[usize],
    columns: &[Vec<f64>; 4],
    buffer: &mut Vec<f64>,
) -> Option<[Vec<f64>; 4]> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU supports AVX (checked just above).
        return unsafe { fit_avx(kernel, start, end, columns, buffer) };
    }
    fit(kernel, start, end, columns, buffer, lanes_portable)
}

#[cfg(test)]
mod tests;

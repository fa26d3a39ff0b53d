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
//!    Cholesky. The kernel is cut off at [`CUTOFF_SQUARED_DISTANCE`]. The values are those
//!    of the dense solve ([`dense`]); [`banded`] gives them bit for bit while skipping the
//!    kernel's zeros, and declines where it cannot guarantee that.
//!
//! The system is ill-conditioned for long tracks (the smoothing is the part of `y` below
//! the 1e-10 jitter): `K alpha` cancels terms many orders of magnitude larger than the
//! result, so the reference's own values carry rounding noise of up to about 1e-3 pixels
//! that depends on the order of its BLAS sums. The result here differs from the reference
//! by that much; printed to two decimals, a value close to a rounding boundary can print
//! one unit apart (see docs/trackers.md).

use mottrack_core::geometry::Tlwh;
use mottrack_data::mot::rows::ResultRow;

mod banded;

use banded::{Band, banded};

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

/// Kernel entries whose squared scaled distance exceeds this are taken as 0: they are below
/// `exp(-45)`, about 2.9e-20. The mean `m = K (K + alpha I)^-1 y` is `y - alpha (K + alpha
/// I)^-1 y`, so dropping entries `E` moves it by at most `|E| |y - m| / alpha`: with the
/// dropped entries of a row summing to about 1e-19 times the length scale, that is below
/// 1e-8 times the residual `y - m`, far below the fit's own rounding noise (about 1e-3
/// pixels for long tracks, which the reference's values show across BLAS kernels). Measured
/// against the whole kernel, the means of MOT17-05-FRCNN's `strongsort` result moved by at
/// most 1.2e-4 pixels (that noise: the order of the sums changes). Without the cutoff the
/// band is the kernel's underflow to 0, about 4 times as wide (squared distance 1490), and a
/// long track's factor costs about 16 times as much.
const CUTOFF_SQUARED_DISTANCE: f64 = 90.0;

/// Whether the kernel entry at the scaled distance `d` is cut off (beyond the squared
/// distance `cutoff`: [`CUTOFF_SQUARED_DISTANCE`], or infinity for the whole kernel).
#[inline(always)]
fn cut_off(d: f64, cutoff: f64) -> bool {
    d * d > cutoff
}

/// Entry `(i, j)` of the kernel, at the scaled distance `d = t_i - t_j`, cut off beyond
/// the squared distance `cutoff`.
#[inline(always)]
fn kernel_entry(d: f64, cutoff: f64) -> f64 {
    if cut_off(d, cutoff) { 0.0 } else { (-0.5 * (d * d)).exp() }
}

/// GSI of `rows`: every id's rows (in frame order, interpolated ones included), smoothed;
/// ids ascending, frames ascending within an id.
pub fn smooth(rows: &[ResultRow], params: Gsi) -> Vec<ResultRow> {
    let mut out = Vec::new();
    smooth_into(rows, params, false, &mut out);
    out
}

/// [`smooth`] into `out` (cleared first); with `by_frame`, each row goes straight to its
/// place in frame order (a stable sort by frame of [`smooth`]'s rows) unless the frames are
/// too spread out for a count per frame. Whether `out` is in frame order. Every buffer is
/// sized once: `out` for every row, the fit's for the track that needs most. Inside a rayon
/// pool of several threads, groups of tracks are smoothed in parallel (the same values:
/// every track's fit is its own).
pub(crate) fn smooth_into(rows: &[ResultRow], params: Gsi, by_frame: bool, out: &mut Vec<ResultRow>) -> bool {
    out.clear();
    let order = track_order(rows);
    let tracks: Vec<&[usize]> = order.chunk_by(|&a, &b| rows[a].id == rows[b].id).collect();
    let sizes = sizes(rows, &tracks, params);
    let total: usize = sizes.iter().map(|s| s.rows).sum();
    let work = Tracks { rows, tracks: &tracks, sizes: &sizes, params };
    // Filled rows lie between rows of their id: no frame is past the last.
    let last_frame = rows.iter().map(|r| r.frame).max().unwrap_or(0);
    let placed = by_frame && countable(u64::from(last_frame), total);
    // starts[f]: where the next row of frame f goes.
    let mut starts = Vec::new();
    if placed {
        starts.resize(last_frame as usize + 2, 0_usize);
        for track in &tracks {
            filled_frames(track.iter().map(|&i| &rows[i]), params.interval, |frame| starts[frame as usize + 1] += 1);
        }
        for f in 1..starts.len() {
            starts[f] += starts[f - 1];
        }
    }
    let mut place = |out: &mut [ResultRow], row: ResultRow| {
        let start = &mut starts[row.frame as usize];
        out[*start] = row;
        *start += 1;
    };
    let workers = if rayon::current_thread_index().is_some() { rayon::current_num_threads() } else { 1 };
    if workers > 1 && work.cost() >= SPLIT_COST {
        let mut smoothed = vec![NO_ROW; total];
        work.smooth_parallel(workers, &mut smoothed);
        if !placed {
            *out = smoothed;
            return false;
        }
        out.resize(total, NO_ROW);
        smoothed.into_iter().for_each(|row| place(out, row));
    } else if placed {
        out.resize(total, NO_ROW);
        work.smooth(|row| place(out, row));
    } else {
        out.reserve_exact(total);
        work.smooth(|row| out.push(row));
    }
    placed
}

/// Each id's rows (indices into `rows`) in frame order, file order within a frame; ids
/// ascending.
fn track_order(rows: &[ResultRow]) -> Vec<usize> {
    counting_sorted(0..rows.len(), |&i| u64::from(rows[i].frame))
        .and_then(|by_frame| counting_sorted(by_frame.into_iter(), |&i| rows[i].id))
        .unwrap_or_else(|| sorted_order(rows.len(), |i| (rows[i].id, rows[i].frame)))
}

/// Each track's rows after filling and its band's entries (from the fit's input frames).
fn sizes(rows: &[ResultRow], tracks: &[&[usize]], params: Gsi) -> Vec<Size> {
    let (mut sizing, mut t) = (Band::default(), Vec::new());
    tracks
        .iter()
        .map(|track| {
            t.clear();
            filled_frames(track.iter().map(|&i| &rows[i]), params.interval, |frame| t.push(f64::from(frame)));
            scale_frames(&mut t, params.tau);
            Size { rows: t.len(), room: sizing.room(&t) }
        })
        .collect()
}

/// A placeholder row, overwritten before it is read.
const NO_ROW: ResultRow = ResultRow { frame: 0, id: 0, tlwh: Tlwh::new(0.0, 0.0, 0.0, 0.0) };

/// The cost (see [`Size::cost`]) below which tracks are smoothed on one thread: about 2 M
/// multiply-adds, of the order of a millisecond.
const SPLIT_COST: f64 = 2e6;

/// A track's rows after filling and the band's entries of its fit.
#[derive(Debug, Clone, Copy)]
struct Size {
    rows: usize,
    room: usize,
}

impl Size {
    /// About the number of multiply-adds of the fit: the factor's (entries times the band's
    /// mean width) and the solves'.
    fn cost(self) -> f64 {
        (self.room as f64).powi(2) / self.rows.max(1) as f64 + 12.0 * self.room as f64
    }
}

/// Tracks to smooth: each a slice of indices into `rows` (frame order), with its [`Size`].
#[derive(Clone, Copy)]
struct Tracks<'a> {
    rows: &'a [ResultRow],
    tracks: &'a [&'a [usize]],
    sizes: &'a [Size],
    params: Gsi,
}

impl Tracks<'_> {
    fn cost(&self) -> f64 {
        self.sizes.iter().map(|s| s.cost()).sum()
    }

    /// Every track's smoothed rows, in order, each given to `out`; the buffers sized once
    /// for the track that needs most.
    fn smooth(&self, mut out: impl FnMut(ResultRow)) {
        let longest = self.sizes.iter().map(|s| s.rows).max().unwrap_or(0);
        let room = self.sizes.iter().map(|s| s.room).max().unwrap_or(0);
        let mut scratch = Scratch { band: Band::for_rows(longest, room), ..Scratch::default() };
        let mut filled = Vec::with_capacity(longest);
        for track in self.tracks {
            filled.clear();
            interpolate_into(track.iter().map(|&i| &self.rows[i]), self.params.interval, &mut filled);
            gaussian_smooth(&filled, self.params.tau, &mut scratch, &mut out);
        }
    }

    /// [`Tracks::smooth`] into `out` (every track's rows in order), in up to `pieces`
    /// groups of consecutive tracks of about equal cost, smoothed in parallel.
    fn smooth_parallel(self, pieces: usize, out: &mut [ResultRow]) {
        if pieces < 2 || self.tracks.len() < 2 {
            let mut next = 0;
            self.smooth(|row| {
                out[next] = row;
                next += 1;
            });
            debug_assert_eq!(next, out.len(), "every row written");
            return;
        }
        // The split nearest the left side's share of the cost (its pieces' share), with a
        // track on each side.
        let share = self.cost() * (pieces / 2) as f64 / pieces as f64;
        let (mut before, mut rows) = (0.0, 0);
        let (mut best, mut split, mut split_rows) = (f64::INFINITY, 1, self.sizes[0].rows);
        for (k, size) in self.sizes[..self.sizes.len() - 1].iter().enumerate() {
            before += size.cost();
            rows += size.rows;
            if (before - share).abs() < best {
                (best, split, split_rows) = ((before - share).abs(), k + 1, rows);
            }
        }
        let (left, right) = (
            Tracks { tracks: &self.tracks[..split], sizes: &self.sizes[..split], ..self },
            Tracks { tracks: &self.tracks[split..], sizes: &self.sizes[split..], ..self },
        );
        let (out_left, out_right) = out.split_at_mut(split_rows);
        rayon::join(
            || left.smooth_parallel(pieces / 2, out_left),
            || right.smooth_parallel(pieces - pieces / 2, out_right),
        );
    }
}

/// Whether keys up to `max` are few enough for a count per key over `len` items: at most
/// `4 * len + 1024` (more counts would outgrow the items).
fn countable(max: u64, len: usize) -> bool {
    max <= 4 * len as u64 + 1024
}

/// `items` stably sorted by `key` (a counting sort), or `None` when a key is not
/// [`countable`].
pub(crate) fn counting_sorted<T: Copy>(
    items: impl ExactSizeIterator<Item = T> + Clone,
    key: impl Fn(&T) -> u64,
) -> Option<Vec<T>> {
    let len = items.len();
    let max = items.clone().map(|item| key(&item)).max().unwrap_or(0);
    if !countable(max, len) {
        return None;
    }
    // starts[k]: where the next item of key k goes.
    let mut starts = vec![0_usize; max as usize + 2];
    for item in items.clone() {
        starts[key(&item) as usize + 1] += 1;
    }
    for k in 1..starts.len() {
        starts[k] += starts[k - 1];
    }
    let Some(first) = items.clone().next() else { return Some(Vec::new()) };
    let mut sorted = vec![first; len];
    for item in items {
        let start = &mut starts[key(&item) as usize];
        sorted[*start] = item;
        *start += 1;
    }
    Some(sorted)
}

/// The indices `0..len` sorted by `key` and then by index (a stable sort's order): on packed
/// 128-bit keys, which sort fast, when the index fits in 32 bits.
pub(crate) fn sorted_order(len: usize, key: impl Fn(usize) -> (u64, u32)) -> Vec<usize> {
    if let Ok(len) = u32::try_from(len) {
        let mut packed: Vec<u128> = (0..len)
            .map(|i| {
                let (high, low) = key(i as usize);
                u128::from(high) << 64 | u128::from(low) << 32 | u128::from(i)
            })
            .collect();
        packed.sort_unstable();
        return packed.into_iter().map(|k| (k as u32) as usize).collect();
    }
    let mut order: Vec<usize> = (0..len).collect();
    order.sort_unstable_by_key(|&i| (key(i), i));
    order
}

/// The per-track buffers of [`smooth_into`]: the fit's inputs and [`Band`].
#[derive(Debug, Default)]
struct Scratch {
    t: Vec<f64>,
    y: Vec<[f64; 4]>,
    band: Band,
}

/// `a . b` with four interleaved partial sums (the reference's BLAS sums in blocks too; the
/// order is not its), each product fused into its sum, as every multiply-add of the fit.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let (chunks_a, chunks_b) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail = chunks_a.remainder().iter().zip(chunks_b.remainder()).fold(-0.0, |sum, (x, y)| x.mul_add(*y, sum));
    for (x, y) in chunks_a.zip(chunks_b) {
        for k in 0..4 {
            lanes[k] = x[k].mul_add(y[k], lanes[k]);
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

/// Whether `LinearInterpolation` fills the frames between `f_pre` and `f`.
fn fills(f_pre: u32, f: u32, interval: u32) -> bool {
    let (f_pre, f) = (u64::from(f_pre), u64::from(f));
    f_pre + 1 < f && f < f_pre + u64::from(interval)
}

/// The frame of each row [`interpolate_into`] gives for `track`, in order.
fn filled_frames<'a>(track: impl Iterator<Item = &'a ResultRow>, interval: u32, mut each: impl FnMut(u32)) {
    let mut previous: Option<u32> = None;
    for row in track {
        if let Some(p) = previous
            && fills(p, row.frame, interval)
        {
            (p + 1..row.frame).for_each(&mut each);
        }
        each(row.frame);
        previous = Some(row.frame);
    }
}

/// `LinearInterpolation` of one id's rows (frame order), appended to `out`.
fn interpolate_into<'a>(track: impl Iterator<Item = &'a ResultRow>, interval: u32, out: &mut Vec<ResultRow>) {
    let mut previous: Option<&ResultRow> = None;
    for row in track {
        if let Some(p) = previous
            && fills(p.frame, row.frame, interval)
        {
            let (f_pre, f) = (u64::from(p.frame), u64::from(row.frame));
            let gap = (f - f_pre) as f64;
            let a = [p.tlwh.x, p.tlwh.y, p.tlwh.w, p.tlwh.h];
            let b = [row.tlwh.x, row.tlwh.y, row.tlwh.w, row.tlwh.h];
            for (i, frame) in (f_pre + 1..f).enumerate() {
                let i = (i + 1) as f64;
                let v: [f64; 4] = std::array::from_fn(|k| a[k] + (b[k] - a[k]) / gap * i);
                out.push(ResultRow { frame: frame as u32, id: row.id, tlwh: Tlwh::new(v[0], v[1], v[2], v[3]) });
            }
        }
        out.push(*row);
        previous = Some(row);
    }
}

/// `GaussianSmooth` of one id's rows (frame order, gaps filled), each given to `out` in
/// order.
fn gaussian_smooth(track: &[ResultRow], tau: f64, scratch: &mut Scratch, mut out: impl FnMut(ResultRow)) {
    fit_inputs_into(track, tau, &mut scratch.t, &mut scratch.y);
    let Scratch { t, y, band } = scratch;
    let smoothed =
        |r: &ResultRow, m: [f64; 4]| ResultRow { frame: r.frame, id: r.id, tlwh: Tlwh::new(m[0], m[1], m[2], m[3]) };
    match banded(t, y, band) {
        Some(means) => track.iter().zip(means).for_each(|(r, m)| out(smoothed(r, *m))),
        None => {
            let means = dense(t, y);
            track.iter().enumerate().for_each(|(i, r)| out(smoothed(r, std::array::from_fn(|c| means[c][i]))));
        }
    }
}

/// The scaled frames `t_i / l` and the x, y, w, h of one id's rows, into `t` and `y`.
fn fit_inputs_into(track: &[ResultRow], tau: f64, t: &mut Vec<f64>, y: &mut Vec<[f64; 4]>) {
    t.clear();
    t.extend(track.iter().map(|r| f64::from(r.frame)));
    scale_frames(t, tau);
    y.clear();
    y.extend(track.iter().map(|r| [r.tlwh.x, r.tlwh.y, r.tlwh.w, r.tlwh.h]));
}

/// The frames of a track's rows (all of them) divided by GSI's length scale for that many
/// rows, in place.
fn scale_frames(frames: &mut [f64], tau: f64) {
    let n = frames.len();
    let scale = (tau * (tau.powi(3) / n as f64).ln()).clamp(1.0 / tau, tau * tau);
    frames.iter_mut().for_each(|frame| *frame /= scale);
}

/// The fitted means `K (K + alpha I)^-1 y` of each column against the scaled frames `t`,
/// over the whole matrix (the definition the banded solver must reproduce bit for bit):
/// every product fused into its sum (`mul_add`), the solve with L^T row by row of L.
fn dense(t: &[f64], y: &[[f64; 4]]) -> [Vec<f64>; 4] {
    dense_with_cutoff(t, y, CUTOFF_SQUARED_DISTANCE)
}

/// [`dense`] with the kernel cut off at `cutoff` (infinite: the whole kernel).
fn dense_with_cutoff(t: &[f64], y: &[[f64; 4]], cutoff: f64) -> [Vec<f64>; 4] {
    let n = t.len();
    // K (symmetric, row-major) and the lower Cholesky factor of K + alpha I.
    let mut kernel = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let d = t[i] - t[j];
            let k = kernel_entry(d, cutoff);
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
    let columns: [Vec<f64>; 4] = std::array::from_fn(|c| y.iter().map(|row| row[c]).collect());
    columns.map(|y| {
        // alpha = (L L^T)^-1 y, then the mean K alpha.
        let mut z = y;
        for i in 0..n {
            let mut sum = z[i];
            for k in 0..i {
                sum = (-l[i * n + k]).mul_add(z[k], sum);
            }
            z[i] = sum / l[i * n + i];
        }
        for i in (0..n).rev() {
            z[i] /= l[i * n + i];
            for k in 0..i {
                z[k] = (-l[i * n + k]).mul_add(z[i], z[k]);
            }
        }
        // A mean of exactly 0 is +0 (`+ 0.0`): the sign of a zero sum depends on which
        // zero terms it adds (see `banded`).
        kernel
            .chunks_exact(n)
            .map(|row| row.iter().zip(&z).fold(-0.0, |sum, (k, a)| k.mul_add(*a, sum)) + 0.0)
            .collect::<Vec<f64>>()
    })
}

#[cfg(test)]
mod tests;

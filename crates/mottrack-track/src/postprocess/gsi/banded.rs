//! The banded GSI solver: [`super::dense`]'s values, bit for bit, computed only inside the
//! kernel's band (its cutoff, [`CUTOFF_SQUARED_DISTANCE`]), in buffers kept from track to
//! track.

#[cfg(doc)]
use super::dot;
use super::{CUTOFF_SQUARED_DISTANCE, JITTER, cut_off};

/// Bits that no argument of exp has here (a NaN that arithmetic does not make).
const NO_ARGUMENT: u64 = u64::MAX;

/// [`super::dense`]'s values, bit for bit, computed only inside the kernel's band, or `None`
/// where that cannot be guaranteed (then the dense solve runs): the fitted means of the four
/// columns of `y`, row by row.
///
/// Row `i` of K is 0 left of its first column within the cutoff (its band, which starts no
/// earlier than the previous row's), and so is row `i` of the Cholesky factor (in floating
/// point too: every skipped product is `+0 * finite`, and a four-lane partial sum that
/// starts at +0 stays +0 when it adds ±0). So `dot` starts at the band's first column
/// aligned down to a multiple of 4, which keeps every product in its lane and leaves each
/// lane's sum unchanged; the factor is identical. In the solves
/// and the mean, a skipped ±0 term leaves a running sum unchanged unless that sum is zero,
/// where only its sign can differ: a value that is not exactly zero is identical, and a
/// mean that is (a row with no other row within the cutoff and a 0 to fit, say) is +0 in
/// both. `None` when a value is not finite (0 * inf is NaN) or a pivot is 0.
pub(super) fn banded<'b>(t: &[f64], y: &[[f64; 4]], band: &'b mut Band) -> Option<&'b [[f64; 4]]> {
    banded_with(t, y, band, fit_dispatch)
}

/// The buffers of [`banded`], kept from track to track: every entry the fit reads is
/// written (or zeroed) for the current track first, so they are never cleared.
#[derive(Debug, Default)]
pub(super) struct Band {
    /// The kernel's rows inside the band (see [`layout`]), factored in place, then a copy
    /// of the kernel for the mean when both fit in the length the buffer has (sized for
    /// the track that needs most): else the kernel's rows are made again for the mean (a
    /// fresh page costs more than making its rows again).
    entries: Vec<f64>,
    /// Two kernel rows, made again for the mean.
    rows: Vec<f64>,
    /// Each row's first column within the cutoff (nondecreasing).
    start: Vec<usize>,
    /// Where each row's entry of column 0 would be in `entries` (see [`layout`]).
    at: Vec<usize>,
    /// The last two exp arguments (bits) and values of each offset `i - j`.
    recent: Vec<[(u64, f64); 2]>,
    /// The right-hand sides, solved in place.
    z: Vec<[f64; 4]>,
    /// The fitted means.
    means: Vec<[f64; 4]>,
}

impl Band {
    /// Buffers for tracks of up to `rows` rows whose bands need at most `room` entries
    /// ([`Band::room`]), allocated once (untouched until used).
    pub(super) fn for_rows(rows: usize, room: usize) -> Self {
        Self {
            entries: vec![0.0; room],
            rows: vec![0.0; 2 * rows],
            start: Vec::with_capacity(rows),
            at: Vec::with_capacity(rows),
            recent: Vec::with_capacity(rows),
            z: Vec::with_capacity(rows),
            means: Vec::with_capacity(rows),
        }
    }

    /// The entries the band of a track with the scaled frames `t` (ascending) takes.
    pub(super) fn room(&mut self, t: &[f64]) -> usize {
        layout(t, &mut self.start, &mut self.at)
    }
}

/// The band of the kernel of the scaled frames `t` (ascending) and where its rows are
/// stored; the number of entries stored. `start[i]` is row i's first column within the
/// cutoff. Row i is stored from column `lo_i` (its group of [`ROWS`] rows' first `start`,
/// aligned down to a multiple of 4, which [`factor`] reads from) to its diagonal, after
/// row i - 1: entry (i, j), `lo_i <= j <= i`, is at `at[i] + j`.
fn layout(t: &[f64], start: &mut Vec<usize>, at: &mut Vec<usize>) -> usize {
    start.clear();
    let mut far = 0;
    for i in 0..t.len() {
        while outside(t[i], t[far]) {
            far += 1;
        }
        start.push(far);
    }
    at.clear();
    let mut stored = 0;
    for i in 0..t.len() {
        let lo = start[i / ROWS * ROWS] / 4 * 4;
        // stored >= i >= lo: every earlier row holds at least its diagonal.
        at.push(stored - lo);
        stored += i + 1 - lo;
    }
    stored
}

/// Whether the kernel entry of the scaled frames `t_i >= t_j` is cut off (as
/// [`super::dense`] decides it).
#[inline(always)]
fn outside(t_i: f64, t_j: f64) -> bool {
    cut_off(t_i - t_j, CUTOFF_SQUARED_DISTANCE)
}

/// The first `len` entries of `buffer`, grown with zeros when shorter.
fn sized(buffer: &mut Vec<f64>, len: usize) -> &mut [f64] {
    if buffer.len() < len {
        buffer.resize(len, 0.0);
    }
    &mut buffer[..len]
}

/// What [`fit`] works on: the kernel for the mean, its band `start`, where its rows are
/// stored (`at`, see [`layout`]), the kernel that it factors in place, two rows' buffer, the
/// right-hand sides `z` (solved in place) and the means it writes.
pub(super) struct Fit<'a> {
    kernel: Kernel<'a>,
    start: &'a [usize],
    at: &'a [usize],
    l: &'a mut [f64],
    rows: &'a mut [f64],
    z: &'a mut [[f64; 4]],
    means: &'a mut [[f64; 4]],
}

/// The kernel the mean reads.
enum Kernel<'a> {
    /// A copy (stored as the factor is).
    Kept(&'a [f64]),
    /// Its rows made again, each into a buffer.
    Remade(KernelRows<'a>),
}

/// The kernel's rows in ascending order, inside the band: exp is a function of its
/// argument's bits, and on consecutive frames an offset i - j gives the same argument again
/// and again: the last two of each offset are kept.
pub(super) struct KernelRows<'a> {
    t: &'a [f64],
    recent: &'a mut [[(u64, f64); 2]],
    /// The first column of the current row that may be nonzero.
    far: usize,
}

impl<'a> KernelRows<'a> {
    fn new(t: &'a [f64], recent: &'a mut [[(u64, f64); 2]]) -> Self {
        Self { t, recent, far: 0 }
    }

    /// Row `i` (each row after the previous one): entry (i, j) into `row[j]` for j in
    /// far..=i, and `far` (the entries left of it are 0: beyond the cutoff).
    #[inline(always)]
    fn row(&mut self, i: usize, row: &mut [f64]) -> usize {
        let t = self.t;
        while outside(t[i], t[self.far]) {
            self.far += 1;
        }
        let far = self.far;
        // Entry j of the row has the offset i - j: the offsets descend along it.
        let offsets = self.recent[..=i - far].iter_mut().rev();
        for ((entry, &t_j), slots) in row[far..=i].iter_mut().zip(&t[far..=i]).zip(offsets) {
            let d = t[i] - t_j;
            let argument = -0.5 * (d * d);
            let bits = argument.to_bits();
            *entry = if slots[0].0 == bits {
                slots[0].1
            } else if slots[1].0 == bits {
                slots[1].1
            } else {
                let k = argument.exp();
                *slots = [(bits, k), slots[0]];
                k
            };
        }
        far
    }
}

/// [`banded`] with the fit made by `fit_of` ([`fit`]).
pub(super) fn banded_with<'b>(
    t: &[f64],
    y: &[[f64; 4]],
    band: &'b mut Band,
    fit_of: impl Fn(Fit<'_>) -> Option<()>,
) -> Option<&'b [[f64; 4]]> {
    let n = t.len();
    if !t.iter().chain(y.iter().flatten()).all(|x| x.is_finite()) || t.windows(2).any(|w| w[0] > w[1]) {
        return None;
    }
    let Band { entries, rows, start, at, recent, z, means } = band;
    let stored = layout(t, start, at);
    let keep = entries.len() >= 2 * stored;
    let (l, copy) = sized(entries, if keep { 2 * stored } else { stored }).split_at_mut(stored);
    // The kernel inside the band: entry (i, j) of its lower triangle is written for j in
    // start[i]..=i, every entry within the cutoff (at least exp(-45): none is 0); the fit
    // reads no other.
    recent.clear();
    recent.resize(n, [(NO_ARGUMENT, 0.0); 2]);
    let mut kernel_rows = KernelRows::new(t, recent);
    for i in 0..n {
        // Row i indexed by column (the slice's first entries are earlier rows'): only its
        // columns from start[i] are written.
        let row = &mut l[at[i]..=at[i] + i];
        let far = kernel_rows.row(i, row);
        debug_assert_eq!(far, start[i]);
        if keep {
            copy[at[i] + far..=at[i] + i].copy_from_slice(&row[far..]);
        }
    }
    let (start, at) = (&start[..], &at[..]);
    z.clear();
    z.extend_from_slice(y);
    // Every mean is written before it is read (see `fit`).
    means.clear();
    means.resize(n, [0.0; 4]);
    let (kernel, rows) = if keep {
        (Kernel::Kept(copy), &mut rows[..0])
    } else {
        (Kernel::Remade(KernelRows::new(t, recent)), sized(rows, 2 * n))
    };
    fit_of(Fit { kernel, start, at, l, rows, z, means })?;
    Some(means)
}

/// The banded fit on `f` (see [`banded`]): the Cholesky factor ([`factor`], whose dot
/// products `lanes` sums), the two triangular solves and the mean, each column's arithmetic
/// in the scalar order of the dense solve, the four columns side by side.
#[inline(always)]
pub(super) fn fit(
    f: Fit<'_>,
    lanes: impl Fn([&[f64]; LANE_ROWS], [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS],
) -> Option<()> {
    let Fit { mut kernel, start, at, l, rows, z, means } = f;
    let n = start.len();
    factor(start, at, l, lanes)?;
    let l = &*l;
    // Row i of z holds row i of the four right-hand sides. L's solve: z_i subtracts its
    // terms in k order, then is divided by the pivot; rows go in pairs, whose sums overlap
    // over their common columns (the second row's last term waits for the first row).
    for i in (0..n).step_by(2) {
        let row_i = at[i];
        let j_start = start.get(i + 1).map_or(i, |&s| s.min(i));
        let mut sum_i = z[i];
        for (value, z_k) in l[row_i + start[i]..row_i + j_start].iter().zip(&z[start[i]..j_start]) {
            sum_i = fused(sum_i, -value, z_k);
        }
        if i + 1 == n {
            z[i] = divided(sum_i, l[row_i + i]);
            break;
        }
        let row_j = at[i + 1];
        let mut sum_j = z[i + 1];
        let pairs = l[row_i + j_start..row_i + i].iter().zip(&l[row_j + j_start..row_j + i]);
        for ((value_i, value_j), z_k) in pairs.zip(&z[j_start..i]) {
            sum_i = fused(sum_i, -value_i, z_k);
            sum_j = fused(sum_j, -value_j, z_k);
        }
        let z_i = divided(sum_i, l[row_i + i]);
        z[i] = z_i;
        if start[i + 1] <= i {
            sum_j = fused(sum_j, -l[row_j + i], &z_i);
        }
        z[i + 1] = divided(sum_j, l[row_j + i + 1]);
    }
    // L^T's solve row by row of L: z_i is final once rows i + 1.. have subtracted their
    // terms (in descending order), and row i then subtracts its own from z_k, k < i.
    for i in (0..n).rev() {
        let row_i = at[i];
        let pivot = l[row_i + i];
        let (before, rest) = z.split_at_mut(i);
        let z_i = divided(rest[0], pivot);
        rest[0] = z_i;
        for (value, z_k) in l[row_i + start[i]..row_i + i].iter().zip(&mut before[start[i]..]) {
            *z_k = fused(*z_k, -value, &z_i);
        }
    }
    if !z.iter().flatten().all(|v| v.is_finite()) {
        return None;
    }
    // mean_i adds K_ik z_k in k order from `Iterator::sum`'s start (a different signed zero
    // could only change a zero mean): row i of the triangle (k <= i), then column i below
    // it. Row k is read once: it gives mean_k's first part (written here, before any add
    // to it), then adds its term to every mean_i, i < k, whose first part is complete, in
    // k order. Rows go in pairs, whose first parts overlap over their common columns.
    let (row_k, row_next) = rows.split_at_mut(rows.len() / 2);
    for k in (0..n).step_by(2) {
        // Rows k and k + 1 (when there is one), indexed by column: only their columns from
        // `start` on are read (a kept row's slice begins with other rows' entries).
        let j = (k + 2).min(n) - 1;
        let (full_k, full_next): (&[f64], &[f64]) = match &mut kernel {
            Kernel::Kept(kept) => (&kept[at[k]..=at[k] + k], &kept[at[j]..=at[j] + j]),
            Kernel::Remade(rows) => {
                rows.row(k, row_k);
                if j > k {
                    rows.row(j, row_next);
                }
                (&row_k[..=k], &row_next[..=j])
            }
        };
        let row_k = &full_k[start[k]..];
        let next = (k + 1 < n).then(|| &full_next[start[k + 1]..]);
        let common = start.get(k + 1).map_or(k + 1, |&s| s.min(k + 1));
        let mut sum_k = [-0.0; 4];
        for (value, z_m) in row_k.iter().zip(&z[start[k]..common]) {
            sum_k = fused(sum_k, *value, z_m);
        }
        let mut sum_next = [-0.0; 4];
        if let Some(next) = next {
            let pairs = row_k[common - start[k]..].iter().zip(next);
            for ((value_k, value_next), z_m) in pairs.zip(&z[common..=k]) {
                sum_k = fused(sum_k, *value_k, z_m);
                sum_next = fused(sum_next, *value_next, z_m);
            }
            sum_next = fused(sum_next, next[next.len() - 1], &z[k + 1]);
        } else {
            for (value, z_m) in row_k[common - start[k]..].iter().zip(&z[common..=k]) {
                sum_k = fused(sum_k, *value, z_m);
            }
        }
        means[k] = sum_k;
        let z_k = z[k];
        for (mean, value) in means[start[k]..k].iter_mut().zip(row_k) {
            *mean = fused(*mean, *value, &z_k);
        }
        if let Some(next) = next {
            means[k + 1] = sum_next;
            let z_next = z[k + 1];
            for (mean, value) in means[start[k + 1]..=k].iter_mut().zip(next) {
                *mean = fused(*mean, *value, &z_next);
            }
        }
    }
    // A zero mean's sign is that of the sum's order (see `banded`): +0, as `dense` gives it.
    for mean in means.iter_mut() {
        *mean = mean.map(|m| m + 0.0);
    }
    Some(())
}

/// `sum + value * x`, each column fused.
#[inline(always)]
fn fused(sum: [f64; 4], value: f64, x: &[f64; 4]) -> [f64; 4] {
    [value.mul_add(x[0], sum[0]), value.mul_add(x[1], sum[1]), value.mul_add(x[2], sum[2]), value.mul_add(x[3], sum[3])]
}

/// `sum / pivot`, each column.
#[inline(always)]
fn divided(sum: [f64; 4], pivot: f64) -> [f64; 4] {
    [sum[0] / pivot, sum[1] / pivot, sum[2] / pivot, sum[3] / pivot]
}

/// The lower Cholesky factor of `kernel + alpha I` (n x n lower triangles stored as
/// [`layout`] says, rows from `at`), written over the kernel in `l` (entry (i, j) of the
/// kernel is read only for entry (i, j) of the factor), inside the band `start` (row `i` is
/// 0 left of `start[i]`), `None` when a pivot is 0 or a value is not finite. Each dot
/// product starts at its row's `start` aligned down to a multiple of 4, so that every
/// product keeps its lane of [`dot`].
///
/// Every entry is computed as [`dot`] orders it; only the order of independent entries
/// changes: rows go in pairs (an entry's chain of sums and its division then overlap with
/// the other row's), and columns in aligned groups of four, whose whole chunks `lanes` sums
/// for all eight entries at once. A pair's second row starts its lanes at the first row's
/// column, over zeros written there: `+0 + (±0)` is `+0`, so its sums are unchanged.
#[inline(always)]
fn factor(
    start: &[usize],
    at: &[usize],
    l: &mut [f64],
    lanes: impl Fn([&[f64]; LANE_ROWS], [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS],
) -> Option<()> {
    let n = start.len();
    let mut first = 0;
    while first < n {
        let last = (first + ROWS - 1).min(n - 1);
        let from = start[first] / 4 * 4;
        for r in first..=last {
            l[at[r] + from..at[r] + start[r]].fill(0.0);
        }
        let mut chunk = from;
        while chunk <= last {
            // Rows past `last` and columns past the rows are stand-ins whose sums go unused.
            let columns: [&[f64]; 4] = std::array::from_fn(|k| {
                let c = (chunk + k).min(last);
                &l[at[c] + from..at[c] + chunk]
            });
            let mut sums = [[[0.0; 4]; 4]; ROWS];
            for (pair, sums) in sums.chunks_exact_mut(LANE_ROWS).enumerate() {
                if first + pair * LANE_ROWS > last {
                    break;
                }
                let rows: [&[f64]; LANE_ROWS] = std::array::from_fn(|k| {
                    let r = (first + pair * LANE_ROWS + k).min(last);
                    &l[at[r] + from..at[r] + chunk]
                });
                sums.copy_from_slice(&lanes(rows, columns));
            }
            if last == first + ROWS - 1 && chunk + 4 <= first && start[last] <= chunk {
                // Below the diagonal and inside every row's band: all sixteen entries.
                if !below_diagonal(l, at, first, chunk, &sums) {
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
                    let (at_i, at_j) = (at[i], at[j]);
                    let (row_i, row_j) = (&l[at_i + chunk..at_i + j], &l[at_j + chunk..at_j + j]);
                    let tail = row_i.iter().zip(row_j).fold(-0.0, |sum, (x, y)| x.mul_add(*y, sum));
                    let dot = (lane[0] + lane[1]) + (lane[2] + lane[3]) + tail;
                    let sum = l[at_i + j] + if i == j { JITTER } else { 0.0 } - dot;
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
/// and inside their rows' bands, from their lane sums `sums[q][k]`, in the same
/// arithmetic; whether every value is finite (checked once at the end: a decline discards
/// them all).
#[inline(always)]
fn below_diagonal(l: &mut [f64], at: &[usize], first: usize, chunk: usize, sums: &[[[f64; 4]; 4]; ROWS]) -> bool {
    let rows: [usize; ROWS] = std::array::from_fn(|q| at[first + q]);
    // values[k][q]: entry (first + q, chunk + k), kept here until the block is done (no
    // other entry of the block reads it from `l`); the four rows side by side.
    let mut values = [[0.0_f64; ROWS]; 4];
    for k in 0..4 {
        let j = chunk + k;
        let at_j = at[j];
        let pivot = l[at_j + j];
        let column: [f64; 4] = std::array::from_fn(|m| if m < k { l[at_j + chunk + m] } else { 0.0 });
        // `Iterator::sum` of the products from chunk to j, from its -0.
        let mut tail = [-0.0; ROWS];
        for m in 0..k {
            for q in 0..ROWS {
                tail[q] = values[m][q].mul_add(column[m], tail[q]);
            }
        }
        for q in 0..ROWS {
            let lane = sums[q][k];
            let dot = (lane[0] + lane[1]) + (lane[2] + lane[3]) + tail[q];
            values[k][q] = (l[rows[q] + j] + 0.0 - dot) / pivot;
        }
    }
    let mut finite = true;
    for (q, &at_i) in rows.iter().enumerate() {
        let row: [f64; 4] = std::array::from_fn(|k| values[k][q]);
        finite &= row.iter().all(|v| v.is_finite());
        l[at_i + chunk..at_i + chunk + 4].copy_from_slice(&row);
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
pub(super) fn lanes_portable(rows: [&[f64]; LANE_ROWS], columns: [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS] {
    rows.map(|a| {
        columns.map(|b| {
            let mut lanes = [0.0; 4];
            for (x, y) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
                for k in 0..4 {
                    lanes[k] = x[k].mul_add(y[k], lanes[k]);
                }
            }
            lanes
        })
    })
}

/// [`lanes_portable`] with one AVX register per (row, column), the eight sums interleaved.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
fn lanes_avx(rows: [&[f64]; LANE_ROWS], columns: [&[f64]; 4]) -> [[[f64; 4]; 4]; LANE_ROWS] {
    use std::arch::x86_64::{_mm256_fmadd_pd, _mm256_loadu_pd, _mm256_setzero_pd, _mm256_storeu_pd};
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
                    *sum = _mm256_fmadd_pd(x, *y, *sum);
                }
            }
        }
    }
    // Plain loops (not `array::map`, whose closures the compiler may leave uninlined).
    let mut out = [[[0.0; 4]; 4]; LANE_ROWS];
    for (out, row_sums) in out.iter_mut().zip(&sums) {
        for (lanes, sum) in out.iter_mut().zip(row_sums) {
            // SAFETY: lanes holds 4 doubles.
            unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), *sum) };
        }
    }
    out
}

/// [`fit`] compiled for AVX and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
fn fit_avx(f: Fit<'_>) -> Option<()> {
    fit(f, |a, b| lanes_avx(a, b))
}

/// [`fit`] on the widest vector unit the CPU has; every path gives identical bits (each
/// multiply-add is fused: in hardware here, else by `f64::mul_add`).
fn fit_dispatch(f: Fit<'_>) -> Option<()> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX and FMA (checked just above).
        return unsafe { fit_avx(f) };
    }
    fit(f, lanes_portable)
}

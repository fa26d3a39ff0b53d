//! Exact port of `lap.lapjv` from lap 0.4.0 (gatagat/lap, BSD-2-Clause, Tomas Kazmar):
//! the Jonker-Volgenant dense solver of `lapjv.cpp` (`_ccrrt_dense` column reduction and
//! reduction transfer, two rounds of `_carr_dense` augmenting row reduction, then
//! `_ca_dense` augmentation with `find_path_dense` / `_find_dense` / `_scan_dense`) behind
//! the Cython wrapper `lapjv(cost, extend_cost=False, cost_limit=np.inf, return_cost=True)`.
//!
//! SORT and OC-SORT call `lapjv(-iou, extend_cost=True)`; ByteTrack calls
//! `lapjv(cost, extend_cost=True, cost_limit=thresh)`. Their ids depend on which of several
//! equal-cost assignments comes out, so everything that decides ties is kept as in the C code:
//!
//! - the constant `LARGE = 1000000` is the initial column minimum, the initial "second
//!   minimum" and the reduction-transfer start, so costs at or above 1e6 are *not* handled
//!   like smaller ones (a 2x2 matrix `[[2e6, 3e6], [3e6, 2e6]]` gives the non-optimal
//!   `x = [1, 0]`, as lap does);
//! - strict `<` versus `<=` in every comparison, the backwards column loop of the reduction
//!   transfer, the "last free column of the minimum set wins" in `find_path_dense`, the early
//!   return of `_scan_dense` (which leaves the scan bounds untouched), the `rr_cnt < current * n`
//!   guard;
//! - the wrapper's padding: a non-square matrix with `extend_cost` becomes N x N (N = max side)
//!   filled with `max(cost) + 1`; with a finite `cost_limit` it becomes 2N x 2N filled with
//!   `cost_limit`, its top-left N x N corner with `max(cost) + cost_limit + 1` (only when the
//!   input is not square), and the real costs on top. Columns/rows beyond the input become -1
//!   (`None` here), and the returned cost is numpy's pairwise `sum` of the chosen real entries.
//!
//! Where lap raises (`ValueError` for a non-square matrix without `extend_cost`, or for
//! `max()` of an empty matrix), or where its C code would read out of bounds or loop forever
//! (possible only with NaN or infinite costs), [`Lapjv::solve`] returns a [`LapjvError`].

use super::reset;
use crate::numeric::numpy_sum;

/// The `LARGE` constant of lap's `lapjv.h`.
const LARGE: f64 = 1_000_000.0;

/// Options of lap's `lapjv` wrapper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LapjvOptions {
    /// `extend_cost`: accept a non-square matrix by padding it to square.
    pub extend_cost: bool,
    /// `cost_limit`: when finite (`< inf`), solve the 2N x 2N extension in which leaving a row
    /// or column unassigned costs `cost_limit / 2` each. NaN behaves like infinity (as in lap,
    /// which tests `cost_limit < np.inf`).
    pub cost_limit: f64,
}

impl Default for LapjvOptions {
    /// lap's defaults: `extend_cost=False, cost_limit=np.inf`.
    fn default() -> Self {
        Self { extend_cost: false, cost_limit: f64::INFINITY }
    }
}

impl LapjvOptions {
    /// `extend_cost=True`, no cost limit (SORT, OC-SORT).
    pub fn extended() -> Self {
        Self { extend_cost: true, cost_limit: f64::INFINITY }
    }

    /// `extend_cost=True, cost_limit=limit` (ByteTrack).
    pub fn limited(limit: f64) -> Self {
        Self { extend_cost: true, cost_limit: limit }
    }
}

/// What lap's `lapjv(..., return_cost=True)` returns.
#[derive(Debug, Clone, PartialEq)]
pub struct LapjvSolution {
    /// `opt`: the sum (numpy pairwise summation, in row order) of the costs of the assigned
    /// pairs.
    pub cost: f64,
    /// `x`: for each row, its column, or `None` (lap: -1).
    pub x: Vec<Option<usize>>,
    /// `y`: for each column, its row, or `None` (lap: -1).
    pub y: Vec<Option<usize>>,
}

impl LapjvSolution {
    /// The assigned `(row, col)` pairs, ascending by row.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.x.iter().enumerate().filter_map(|(row, col)| col.map(|col| (row, col)))
    }
}

/// Why [`Lapjv::solve`] gave no assignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum LapjvError {
    /// lap: "Square cost array expected. If intentional, pass extend_cost=True."
    #[error("lapjv: square cost matrix expected, got {rows} x {cols} without extend_cost")]
    NotSquare {
        /// Rows of the input.
        rows: usize,
        /// Columns of the input.
        cols: usize,
    },
    /// lap: "zero-size array to reduction operation maximum which has no identity" (a
    /// non-square matrix with an empty side cannot be extended).
    #[error("lapjv: cannot extend a {rows} x {cols} cost matrix (max of an empty matrix)")]
    EmptyExtension {
        /// Rows of the input.
        rows: usize,
        /// Columns of the input.
        cols: usize,
    },
    /// The reference would read out of bounds or not terminate (NaN or infinite costs).
    #[error("lapjv: the solver does not converge on this cost matrix (NaN or infinite costs)")]
    NoConvergence,
    /// The padded matrix has more rows than lap's 32-bit indices allow.
    #[error("lapjv: cost matrix too large ({n} x {n} after padding)")]
    TooLarge {
        /// Side of the padded matrix.
        n: usize,
    },
}

/// Reusable buffers for [`Lapjv::solve`]: after the first calls no call allocates except
/// for the returned vectors.
#[derive(Debug, Default, Clone)]
pub struct Lapjv {
    extended: Vec<f64>,
    x: Vec<i32>,
    y: Vec<i32>,
    v: Vec<f64>,
    free_rows: Vec<i32>,
    unique: Vec<bool>,
    cols: Vec<i32>,
    d: Vec<f64>,
    pred: Vec<i32>,
    chosen: Vec<f64>,
}

/// One-shot convenience wrapper around [`Lapjv::solve`].
pub fn lapjv(rows: usize, cols: usize, cost: &[f64], options: LapjvOptions) -> Result<LapjvSolution, LapjvError> {
    Lapjv::new().solve(rows, cols, cost, options)
}

impl Lapjv {
    /// A solver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// `lap.lapjv(cost, extend_cost, cost_limit)` on the row-major `rows x cols` matrix `cost`
    /// (`cost.len()` must be `rows * cols`, else this is a programming error and panics).
    pub fn solve(
        &mut self,
        rows: usize,
        cols: usize,
        cost: &[f64],
        options: LapjvOptions,
    ) -> Result<LapjvSolution, LapjvError> {
        assert_eq!(cost.len(), rows * cols, "lapjv: cost has the wrong length");
        let big = rows.max(cols);
        let limited = options.cost_limit < f64::INFINITY;
        let padded = if rows != cols {
            if !options.extend_cost {
                return Err(LapjvError::NotSquare { rows, cols });
            }
            if rows == 0 || cols == 0 {
                return Err(LapjvError::EmptyExtension { rows, cols });
            }
            let max = numpy_max(cost);
            if limited {
                let n = 2 * big;
                reset(&mut self.extended, n * n, options.cost_limit);
                let corner = max + options.cost_limit + 1.0;
                for row in 0..big {
                    self.extended[row * n..row * n + big].fill(corner);
                }
            } else {
                reset(&mut self.extended, big * big, max + 1.0);
            }
            true
        } else if limited {
            let n = 2 * big;
            reset(&mut self.extended, n * n, options.cost_limit);
            true
        } else {
            false
        };
        let n = if padded { if limited { 2 * big } else { big } } else { rows };
        if n > i32::MAX as usize {
            return Err(LapjvError::TooLarge { n });
        }
        if padded {
            for row in 0..rows {
                self.extended[row * n..row * n + cols].copy_from_slice(&cost[row * cols..(row + 1) * cols]);
            }
        }
        let mut extended = std::mem::take(&mut self.extended);
        let matrix: &[f64] = if padded { &extended } else { cost };
        // The extension's rows and columns from `big` on hold `cost_limit` only.
        let constant = if limited { Some((big, options.cost_limit)) } else { None };
        let result = self.internal(n, matrix, constant);
        let solution = result.map(|()| self.wrap(rows, cols, n, matrix, options.extend_cost || limited));
        std::mem::swap(&mut self.extended, &mut extended);
        solution
    }

    /// The wrapper's post-processing of `x`/`y` and its cost sum.
    fn wrap(&mut self, rows: usize, cols: usize, n: usize, matrix: &[f64], trimmed: bool) -> LapjvSolution {
        self.chosen.clear();
        if trimmed {
            let x: Vec<Option<usize>> =
                self.x[..rows].iter().map(|&c| if c as usize >= cols { None } else { Some(c as usize) }).collect();
            let y: Vec<Option<usize>> =
                self.y[..cols].iter().map(|&r| if r as usize >= rows { None } else { Some(r as usize) }).collect();
            for (row, col) in x.iter().enumerate() {
                if let Some(col) = col {
                    self.chosen.push(matrix[row * n + col]);
                }
            }
            LapjvSolution { cost: numpy_sum(&self.chosen), x, y }
        } else {
            for row in 0..n {
                self.chosen.push(matrix[row * n + self.x[row] as usize]);
            }
            let x = self.x.iter().map(|&c| Some(c as usize)).collect();
            let y = self.y.iter().map(|&r| Some(r as usize)).collect();
            LapjvSolution { cost: numpy_sum(&self.chosen), x, y }
        }
    }

    /// `lapjv_internal`: fills `self.x` (row -> column) and `self.y` (column -> row).
    /// `constant = Some((b, limit))`: every entry in a row or column `>= b` is `limit`.
    fn internal(&mut self, n: usize, cost: &[f64], constant: Option<(usize, f64)>) -> Result<(), LapjvError> {
        reset(&mut self.x, n, -1);
        reset(&mut self.y, n, 0);
        reset(&mut self.v, n, LARGE);
        reset(&mut self.free_rows, n, 0);
        reset(&mut self.unique, n, true);
        reset(&mut self.cols, n, 0);
        reset(&mut self.d, n, 0.0);
        reset(&mut self.pred, n, 0);
        if n == 0 {
            // lap's C code reads y[-1] here (undefined behaviour); its wrapper then returns
            // (0.0, [], []), which is what the caller builds from empty x and y.
            return Ok(());
        }
        let mut ret = self.ccrrt(n, cost, constant);
        let mut round = 0;
        while ret > 0 && round < 2 {
            ret = self.carr(n, cost, ret);
            round += 1;
        }
        if ret > 0 {
            self.ca(n, cost, ret)?;
        }
        // `k as u32 >= n` is `k < 0 || k >= n` (n <= i32::MAX).
        let outside = |k: &i32| *k as u32 >= n as u32;
        if self.x.iter().any(outside) || self.y.iter().any(outside) {
            // Only NaN costs can leave a row or column unassigned; lap would return garbage.
            return Err(LapjvError::NoConvergence);
        }
        Ok(())
    }

    /// `_ccrrt_dense`: column reduction and reduction transfer; returns the number of free rows.
    fn ccrrt(&mut self, n: usize, cost: &[f64], constant: Option<(usize, f64)>) -> usize {
        let (x, y, v) = (&mut self.x[..n], &mut self.y[..n], &mut self.v[..n]);
        // x, v, y already hold -1, LARGE, 0. The column minima (first row of the minimum):
        // with constant blocks, the rows from `b` on can only lower a column to `limit` at row
        // `b` (the later equal entries are not `<`), and a constant column's minimum is its
        // row 0 (`v = limit` when below LARGE, else LARGE is kept; y = 0 either way).
        let (b, limit) = constant.unwrap_or((n, LARGE));
        for (i, row) in cost[..b * n].chunks_exact(n).enumerate() {
            for ((&c, v), y) in row[..b].iter().zip(v.iter_mut()).zip(y.iter_mut()) {
                if c < *v {
                    *v = c;
                    *y = i as i32;
                }
            }
        }
        if b < n {
            for (v, y) in v[..b].iter_mut().zip(y.iter_mut()) {
                if limit < *v {
                    *v = limit;
                    *y = b as i32;
                }
            }
            if limit < LARGE {
                v[b..].fill(limit);
            }
        }
        let unique = &mut self.unique;
        let mut j = n;
        loop {
            j -= 1;
            let i = y[j] as usize;
            if x[i] < 0 {
                x[i] = j as i32;
            } else {
                unique[i] = false;
                y[j] = -1;
            }
            if j == 0 {
                break;
            }
        }
        let mut n_free_rows = 0;
        for i in 0..n {
            if x[i] < 0 {
                self.free_rows[n_free_rows] = i as i32;
                n_free_rows += 1;
            } else if unique[i] {
                let j = x[i] as usize;
                let row = &cost[i * n..(i + 1) * n];
                let mut min = LARGE;
                for (j2, (&c, &v)) in row.iter().zip(v.iter()).enumerate() {
                    if j2 == j {
                        continue;
                    }
                    let c = c - v;
                    if c < min {
                        min = c;
                    }
                }
                v[j] -= min;
            }
        }
        n_free_rows
    }

    /// `_carr_dense`: augmenting row reduction; returns the number of rows still free.
    fn carr(&mut self, n: usize, cost: &[f64], n_free_rows: usize) -> usize {
        let (x, y, v, free_rows) = (&mut self.x[..n], &mut self.y[..n], &mut self.v[..n], &mut self.free_rows[..n]);
        let mut current: usize = 0;
        let mut new_free_rows: usize = 0;
        let mut rr_cnt: u64 = 0;
        while current < n_free_rows {
            rr_cnt += 1;
            let free_i = free_rows[current] as usize;
            current += 1;
            let row = &cost[free_i * n..(free_i + 1) * n];
            let mut j1: usize = 0;
            let mut v1 = row[0] - v[0];
            let mut j2: i32 = -1;
            let mut v2 = LARGE;
            for j in 1..n {
                let c = row[j] - v[j];
                if c < v2 {
                    if c >= v1 {
                        v2 = c;
                        j2 = j as i32;
                    } else {
                        v2 = v1;
                        v1 = c;
                        j2 = j1 as i32;
                        j1 = j;
                    }
                }
            }
            let mut i0 = y[j1];
            let v1_new = v[j1] - (v2 - v1);
            let v1_lowers = v1_new < v[j1];
            if rr_cnt < current as u64 * n as u64 {
                if v1_lowers {
                    v[j1] = v1_new;
                } else if i0 >= 0 && j2 >= 0 {
                    j1 = j2 as usize;
                    i0 = y[j1];
                }
                if i0 >= 0 {
                    if v1_lowers {
                        current -= 1;
                        free_rows[current] = i0;
                    } else {
                        free_rows[new_free_rows] = i0;
                        new_free_rows += 1;
                    }
                }
            } else if i0 >= 0 {
                free_rows[new_free_rows] = i0;
                new_free_rows += 1;
            }
            x[free_i] = j1 as i32;
            y[j1] = free_i as i32;
        }
        new_free_rows
    }

    /// `_ca_dense`: augment every remaining free row along a shortest path.
    fn ca(&mut self, n: usize, cost: &[f64], n_free_rows: usize) -> Result<(), LapjvError> {
        for f in 0..n_free_rows {
            let free_i = self.free_rows[f];
            let mut j = self.find_path(n, cost, free_i as usize)? as i32;
            let mut i: i32 = -1;
            let mut k = 0;
            while i != free_i {
                if j < 0 || k > n {
                    // lap would index pred[-1] or cycle forever.
                    return Err(LapjvError::NoConvergence);
                }
                i = self.pred[j as usize];
                self.y[j as usize] = i;
                std::mem::swap(&mut j, &mut self.x[i as usize]);
                k += 1;
            }
        }
        Ok(())
    }

    /// `find_path_dense`: one modified Dijkstra search from `start_i`; updates `v` and `pred`
    /// and returns the free column reached.
    fn find_path(&mut self, n: usize, cost: &[f64], start_i: usize) -> Result<usize, LapjvError> {
        let row = &cost[start_i * n..(start_i + 1) * n];
        if let Some(j) = first_batch_free_column(row, &self.v[..n], &self.y[..n]) {
            // Found by the first `find` batch: no SCAN ran, so no `v` changes, and of `pred`
            // only `pred[j] = start_i` is read (by `ca`).
            self.pred[j] = start_i as i32;
            return Ok(j);
        }
        let mut lo: usize = 0;
        let mut hi: usize = 0;
        let mut final_j: i32 = -1;
        let mut n_ready: usize = 0;
        for (i, col) in self.cols.iter_mut().enumerate() {
            *col = i as i32;
        }
        self.pred.fill(start_i as i32);
        for ((d, &c), &v) in self.d.iter_mut().zip(row).zip(&self.v) {
            *d = c - v;
        }
        while final_j == -1 {
            if lo == hi {
                if lo >= n {
                    // lap would read cols[n] (out of bounds).
                    return Err(LapjvError::NoConvergence);
                }
                n_ready = lo;
                hi = self.find(n, lo);
                for k in lo..hi {
                    let j = self.cols[k];
                    if self.y[j as usize] < 0 {
                        final_j = j;
                    }
                }
            }
            if final_j == -1 {
                final_j = self.scan(n, cost, &mut lo, &mut hi)?;
            }
        }
        let mind = self.d[self.cols[lo] as usize];
        for k in 0..n_ready {
            let j = self.cols[k] as usize;
            self.v[j] += self.d[j] - mind;
        }
        Ok(final_j as usize)
    }

    /// `_find_dense`: moves the columns of minimum `d` from `cols[lo..]` to the front; returns
    /// the new end of the SCAN list.
    fn find(&mut self, n: usize, lo: usize) -> usize {
        let (d, cols) = (&self.d[..n], &mut self.cols[..n]);
        let mut hi = lo + 1;
        let mut mind = d[cols[lo] as usize];
        for k in lo + 1..n {
            let j = cols[k];
            if d[j as usize] <= mind {
                if d[j as usize] < mind {
                    hi = lo;
                    mind = d[j as usize];
                }
                cols[k] = cols[hi];
                cols[hi] = j;
                hi += 1;
            }
        }
        hi
    }

    /// `_scan_dense`: scans the SCAN columns `cols[lo..hi]`, lowering `d` of the TODO columns;
    /// returns a free column reached at the minimum, or -1 (then, and only then, `lo`/`hi`
    /// are written back, as lap does).
    fn scan(&mut self, n: usize, cost: &[f64], plo: &mut usize, phi: &mut usize) -> Result<i32, LapjvError> {
        let (d, cols, pred, y, v) =
            (&mut self.d[..n], &mut self.cols[..n], &mut self.pred[..n], &self.y[..n], &self.v[..n]);
        let mut lo = *plo;
        let mut hi = *phi;
        while lo != hi {
            let j = cols[lo] as usize;
            lo += 1;
            let i = y[j];
            if i < 0 {
                return Err(LapjvError::NoConvergence);
            }
            let row = &cost[i as usize * n..(i as usize + 1) * n];
            let mind = d[j];
            let h = row[j] - v[j] - mind;
            let mut k = hi;
            while k < n {
                let j = cols[k] as usize;
                let cred_ij = row[j] - v[j] - h;
                if cred_ij < d[j] {
                    d[j] = cred_ij;
                    pred[j] = i;
                    if cred_ij == mind {
                        if y[j] < 0 {
                            return Ok(j as i32);
                        }
                        cols[k] = cols[hi];
                        cols[hi] = j as i32;
                        hi += 1;
                    }
                }
                k += 1;
            }
        }
        *plo = lo;
        *phi = hi;
        Ok(-1)
    }
}

/// What `find_path_dense`'s first `_find_dense` batch decides, in one pass: the columns of
/// minimum `d = row - v` are, in `cols` order, the ones with `d == mind` in ascending order
/// (`_find_dense` on the identity `cols` only swaps visited entries), and the path ends at the
/// last free one of them. `None` when none is free (the caller then runs the full search).
fn first_batch_free_column(row: &[f64], v: &[f64], y: &[i32]) -> Option<usize> {
    let n = row.len();
    let (v, y) = (&v[..n], &y[..n]);
    let mut mind = row[0] - v[0];
    let mut last_free = if y[0] < 0 { 0 } else { usize::MAX };
    for j in 1..n {
        let d = row[j] - v[j];
        if d <= mind {
            if d < mind {
                mind = d;
                last_free = usize::MAX;
            }
            if y[j] < 0 {
                last_free = j;
            }
        }
    }
    (last_free != usize::MAX).then_some(last_free)
}

/// `ndarray.max()` of a non-empty float64 array: NaN if any entry is NaN.
fn numpy_max(values: &[f64]) -> f64 {
    let mut max = f64::NEG_INFINITY;
    for &value in values {
        if value.is_nan() {
            return f64::NAN;
        }
        if value > max {
            max = value;
        }
    }
    max
}

#[cfg(test)]
mod oracle;
#[cfg(test)]
mod tests;

//! The solver as it was before the constant blocks of the `cost_limit` extension were
//! skipped: the test oracle that the faster [`super::Lapjv`] must equal bit for bit.

use super::{LARGE, LapjvError, LapjvOptions, LapjvSolution, numpy_max};
use crate::assignment::reset;
use crate::numeric::numpy_sum;

/// Reusable buffers for [`Lapjv::solve`]: after the first calls no call allocates except
/// for the returned vectors.
#[derive(Debug, Default, Clone)]
pub(super) struct Oracle {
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

impl Oracle {
    /// A solver with empty buffers.
    pub(super) fn new() -> Self {
        Self::default()
    }

    /// `lap.lapjv(cost, extend_cost, cost_limit)` on the row-major `rows x cols` matrix `cost`
    /// (`cost.len()` must be `rows * cols`, else this is a programming error and panics).
    pub(super) fn solve(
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
        let result = self.internal(n, matrix);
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
    fn internal(&mut self, n: usize, cost: &[f64]) -> Result<(), LapjvError> {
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
        let mut ret = self.ccrrt(n, cost);
        let mut round = 0;
        while ret > 0 && round < 2 {
            ret = self.carr(n, cost, ret);
            round += 1;
        }
        if ret > 0 {
            self.ca(n, cost, ret)?;
        }
        let n_i32 = n as i32;
        if self.x.iter().chain(&self.y).any(|&k| k < 0 || k >= n_i32) {
            // Only NaN costs can leave a row or column unassigned; lap would return garbage.
            return Err(LapjvError::NoConvergence);
        }
        Ok(())
    }

    /// `_ccrrt_dense`: column reduction and reduction transfer; returns the number of free rows.
    fn ccrrt(&mut self, n: usize, cost: &[f64]) -> usize {
        let (x, y, v) = (&mut self.x[..n], &mut self.y[..n], &mut self.v[..n]);
        // x, v, y already hold -1, LARGE, 0.
        for (i, row) in cost[..n * n].chunks_exact(n).enumerate() {
            for ((&c, v), y) in row.iter().zip(v.iter_mut()).zip(y.iter_mut()) {
                if c < *v {
                    *v = c;
                    *y = i as i32;
                }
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
            for (j, (&c, &vj)) in row.iter().zip(v.iter()).enumerate().skip(1) {
                let c = c - vj;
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
        let mut lo: usize = 0;
        let mut hi: usize = 0;
        let mut final_j: i32 = -1;
        let mut n_ready: usize = 0;
        let row = &cost[start_i * n..(start_i + 1) * n];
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

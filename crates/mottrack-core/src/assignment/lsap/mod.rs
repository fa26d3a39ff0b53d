//! Minimum-cost rectangular assignment that breaks ties exactly as
//! `scipy.optimize.linear_sum_assignment` does.
//!
//! This is the shortest-augmenting-path algorithm of D. F. Crouse, "On implementing 2D
//! rectangular assignment algorithms", IEEE TAES 2016, following the structure of scipy's
//! `rectangular_lsap.cpp` (BSD-3-Clause, Copyright (c) 2001-2002 Enthought, Inc. and
//! 2003-2024 SciPy Developers). Both the tracker (every association stage) and the evaluator
//! (distractor removal, CLEAR, HOTA) use it, so a tie is broken the same way everywhere.
//!
//! The order of the iteration over free columns (`remaining`, highest column first), the
//! tie rule in favour of unassigned columns and the transposition of wide matrices are all
//! part of the result when costs tie; do not "simplify" them.

use super::reset;

/// A dense row-major cost matrix (rows x cols).
#[derive(Debug, Clone, PartialEq)]
pub struct CostMatrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl CostMatrix {
    /// A matrix filled with `value`.
    pub fn filled(rows: usize, cols: usize, value: f64) -> Self {
        Self { rows, cols, data: vec![value; rows * cols] }
    }

    /// A matrix from row-major data; `data.len()` must be `rows * cols`.
    pub fn from_row_major(rows: usize, cols: usize, data: Vec<f64>) -> Self {
        assert_eq!(data.len(), rows * cols, "cost matrix data has the wrong length");
        Self { rows, cols, data }
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    #[inline]
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.data[row * self.cols + col]
    }

    #[inline]
    pub fn set(&mut self, row: usize, col: usize, value: f64) {
        self.data[row * self.cols + col] = value;
    }

    /// One row as a slice.
    pub fn row(&self, row: usize) -> &[f64] {
        &self.data[row * self.cols..(row + 1) * self.cols]
    }

    /// The row-major data.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
}

/// Why an assignment could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssignmentError {
    /// A cost was NaN or -inf (scipy: "matrix contains invalid numeric entries").
    InvalidEntry,
    /// No complete assignment of finite cost exists (scipy: "cost matrix is infeasible").
    Infeasible,
}

impl std::fmt::Display for AssignmentError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InvalidEntry => write!(f, "cost matrix contains NaN or -inf"),
            Self::Infeasible => write!(f, "cost matrix is infeasible"),
        }
    }
}

impl std::error::Error for AssignmentError {}

/// Reusable buffers for [`Solver::solve`], so that the per-frame calls do not allocate.
#[derive(Debug, Default, Clone)]
pub struct Solver {
    transposed: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    shortest_path_costs: Vec<f64>,
    path: Vec<usize>,
    col4row: Vec<usize>,
    row4col: Vec<usize>,
    /// Rows and columns the last augmenting path search visited (each at most once).
    visited_rows: Vec<usize>,
    visited_cols: Vec<usize>,
    remaining: Vec<usize>,
    /// `nc - 1, ..., 0`, copied into `remaining` at the start of every search.
    descending: Vec<usize>,
    /// Tests: run every search through the general loop (the reference for the fast first
    /// scan).
    #[cfg(test)]
    plain: bool,
}

const UNASSIGNED: usize = usize::MAX;

impl Solver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Minimum-cost assignment of `min(rows, cols)` pairs, as `(row, col)` sorted by row.
    ///
    /// Identical to `scipy.optimize.linear_sum_assignment(cost)`, ties included.
    pub fn solve(&mut self, cost: &CostMatrix) -> Result<Vec<(usize, usize)>, AssignmentError> {
        self.solve_slice(cost.rows, cost.cols, &cost.data)
    }

    /// As [`Solver::solve`], on row-major `data` of shape rows x cols.
    pub fn solve_slice(
        &mut self,
        rows: usize,
        cols: usize,
        data: &[f64],
    ) -> Result<Vec<(usize, usize)>, AssignmentError> {
        debug_assert_eq!(data.len(), rows * cols);
        if rows == 0 || cols == 0 {
            return Ok(Vec::new());
        }
        #[cfg(test)]
        if self.plain && invalid_entry(data) {
            return Err(AssignmentError::InvalidEntry);
        }
        // NaN and -inf are looked for row by row in `first_scan`, which every row goes
        // through before any search can read it (see `invalid_entry`).
        let transpose = cols < rows;
        let mut transposed = std::mem::take(&mut self.transposed);
        let (nr, nc, matrix): (usize, usize, &[f64]) = if transpose {
            transposed.clear();
            transposed.reserve(rows * cols);
            for col in 0..cols {
                transposed.extend((0..rows).map(|row| data[row * cols + col]));
            }
            (cols, rows, &transposed)
        } else {
            (rows, cols, data)
        };
        let result = self.solve_wide(nr, nc, matrix).map_err(|e| {
            // An invalid entry is reported before infeasibility, as a scan of the whole
            // matrix first would: an infeasible search may stop before the row holding it.
            if e == AssignmentError::Infeasible && invalid_entry(matrix) { AssignmentError::InvalidEntry } else { e }
        });
        let pairs = result.map(|()| {
            if transpose {
                // col4row maps each transposed row (an original column) to an original row.
                let mut pairs: Vec<(usize, usize)> = (0..nr).map(|t| (self.col4row[t], t)).collect();
                pairs.sort_unstable_by_key(|&(row, _)| row);
                pairs
            } else {
                (0..nr).map(|row| (row, self.col4row[row])).collect()
            }
        });
        self.transposed = transposed;
        pairs
    }

    /// The core, for nr <= nc.
    fn solve_wide(&mut self, nr: usize, nc: usize, cost: &[f64]) -> Result<(), AssignmentError> {
        reset(&mut self.u, nr, 0.0);
        reset(&mut self.v, nc, 0.0);
        reset(&mut self.shortest_path_costs, nc, f64::INFINITY);
        reset(&mut self.path, nc, UNASSIGNED);
        reset(&mut self.col4row, nr, UNASSIGNED);
        reset(&mut self.row4col, nc, UNASSIGNED);
        reset(&mut self.remaining, nc, 0);
        // Every search starts from the free columns `nc - 1, ..., 0` (scipy's order).
        self.descending.clear();
        self.descending.extend((0..nc).rev());

        for current_row in 0..nr {
            let (sink, min_value) = self.augmenting_path(nc, cost, current_row)?;
            self.u[current_row] += min_value;
            // Each visited row and column once (a row is reached through its assigned
            // column, which then leaves `remaining`); every update is independent of the others.
            for &i in &self.visited_rows {
                if i != current_row {
                    self.u[i] += min_value - self.shortest_path_costs[self.col4row[i]];
                }
            }
            for &j in &self.visited_cols {
                self.v[j] -= min_value - self.shortest_path_costs[j];
            }
            let mut j = sink;
            loop {
                let i = self.path[j];
                self.row4col[j] = i;
                std::mem::swap(&mut self.col4row[i], &mut j);
                if i == current_row {
                    break;
                }
            }
        }
        Ok(())
    }

    /// Finds the shortest augmenting path from `start_row`; returns (sink column, min value).
    ///
    /// The first row of every search is scanned with [`Solver::first_scan`] (contiguous, no
    /// `remaining` permutation yet), which gives the same state as the general loop's first
    /// iteration; most searches end there (the row's best column is free).
    fn augmenting_path(&mut self, nc: usize, cost: &[f64], start_row: usize) -> Result<(usize, f64), AssignmentError> {
        self.visited_rows.clear();
        self.visited_cols.clear();
        #[cfg(test)]
        let plain = self.plain;
        #[cfg(not(test))]
        let plain = false;
        let (mut min_value, mut num_remaining, mut i);
        if plain {
            min_value = 0.0_f64;
            num_remaining = nc;
            self.remaining.copy_from_slice(&self.descending);
            self.shortest_path_costs.fill(f64::INFINITY);
            i = start_row;
        } else {
            let (j, value) = self.first_scan(nc, cost, start_row)?;
            if self.row4col[j] == UNASSIGNED {
                return Ok((j, value));
            }
            // The general loop goes on from the state the first iteration leaves:
            // `remaining` = nc-1..0 with `j` (at position nc-1-j) swap-removed.
            min_value = value;
            self.remaining.copy_from_slice(&self.descending);
            num_remaining = nc - 1;
            self.remaining[nc - 1 - j] = self.remaining[num_remaining];
            i = self.row4col[j];
        }
        loop {
            let mut index = UNASSIGNED;
            let mut lowest = f64::INFINITY;
            self.visited_rows.push(i);
            let row = &cost[i * nc..(i + 1) * nc];
            let u_i = self.u[i];
            let (v, spc_of, path, row4col) =
                (&self.v[..nc], &mut self.shortest_path_costs[..nc], &mut self.path[..nc], &self.row4col[..nc]);
            for (it, &j) in self.remaining[..num_remaining].iter().enumerate() {
                debug_assert!(j < nc);
                // SAFETY: `remaining` only ever holds column indices below `nc` (it is filled
                // with `0..nc` above and only permuted), and every slice here has length `nc`.
                unsafe {
                    let r = min_value + *row.get_unchecked(j) - u_i - *v.get_unchecked(j);
                    let spc = spc_of.get_unchecked_mut(j);
                    if r < *spc {
                        *path.get_unchecked_mut(j) = i;
                        *spc = r;
                    }
                    let spc = *spc;
                    if spc < lowest || (spc == lowest && *row4col.get_unchecked(j) == UNASSIGNED) {
                        lowest = spc;
                        index = it;
                    }
                }
            }
            min_value = lowest;
            if min_value == f64::INFINITY || index == UNASSIGNED {
                return Err(AssignmentError::Infeasible);
            }
            let j = self.remaining[index];
            self.visited_cols.push(j);
            num_remaining -= 1;
            self.remaining[index] = self.remaining[num_remaining];
            if self.row4col[j] == UNASSIGNED {
                return Ok((j, min_value));
            }
            i = self.row4col[j];
        }
    }
}

impl Solver {
    /// The general loop's first iteration for row `i` (min value 0, every shortest path
    /// cost infinite, `remaining` = `nc - 1, ..., 0`), done over contiguous columns: sets
    /// every column's shortest path cost and path, visits `i` and the chosen column, and
    /// returns (that column, its cost).
    ///
    /// The loop keeps the first strictly lowest cost in its order (nc-1 down to 0) and then
    /// any equal cost of an unassigned column: the column chosen is the lowest-numbered
    /// unassigned column of minimal cost, else the highest-numbered column of minimal cost.
    fn first_scan(&mut self, nc: usize, cost: &[f64], i: usize) -> Result<(usize, f64), AssignmentError> {
        let min_value = 0.0_f64;
        self.visited_rows.push(i);
        let row = &cost[i * nc..(i + 1) * nc];
        let u_i = self.u[i];
        let (v, spc, path) = (&self.v[..nc], &mut self.shortest_path_costs[..nc], &mut self.path[..nc]);
        // The loop sets `spc = r, path = i` where `r < inf`; elsewhere `r` is +inf (never NaN:
        // the costs are checked, the duals finite), so `spc = r` is the same value, and a
        // path entry of a column whose cost is infinite is never followed (it is set again
        // before its column can be chosen): both are written unconditionally, the costs in
        // the pass that also takes their minimum and looks for invalid entries.
        path.fill(i);
        let (lowest, invalid) = scan_row(row, v, u_i, min_value, spc);
        let spc = &*spc;
        if invalid {
            // Rows are first scanned in order, before any search reads them.
            return Err(AssignmentError::InvalidEntry);
        }
        let row4col = &self.row4col[..nc];
        // Eight columns at a time without early exit inside a block (vectorised), then the
        // column inside the first block that has one.
        let free_tie = |j: usize| spc[j] == lowest && row4col[j] == UNASSIGNED;
        let (spc_blocks, _) = spc.as_chunks::<8>();
        let (owner_blocks, _) = row4col.as_chunks::<8>();
        let block = spc_blocks
            .iter()
            .zip(owner_blocks)
            .position(|(s, o)| s.iter().zip(o).fold(false, |any, (&s, &o)| any | ((s == lowest) & (o == UNASSIGNED))));
        let first_free_tie = match block {
            Some(b) => (8 * b..8 * b + 8).find(|&j| free_tie(j)),
            None => (8 * spc_blocks.len()..nc).find(|&j| free_tie(j)),
        };
        let j = first_free_tie.or_else(|| (0..nc).rev().find(|&j| spc[j] == lowest)).unwrap_or(0);
        // The cost kept is the chosen column's own (a -0.0 and a 0.0 tie but differ).
        let value = spc[j];
        if value == f64::INFINITY {
            return Err(AssignmentError::Infeasible);
        }
        self.visited_cols.push(j);
        Ok((j, value))
    }
}

/// The first scan's one pass over a row: `spc[j] = min_value + row[j] - u_i - v[j]`, their
/// minimum (`if s < m { s } else { m }` in four lanes over blocks of four columns, the lanes
/// folded in order, then the tail) and whether any is NaN or -inf. This row's u is still 0
/// and every v finite, so a NaN cost gives a NaN and a -inf cost gives -inf, and nothing
/// else does: `s > -inf` fails exactly for those.
#[inline]
fn scan_row(row: &[f64], v: &[f64], u_i: f64, min_value: f64, spc: &mut [f64]) -> (f64, bool) {
    // Once per row: the unchecked loads below rely on it.
    assert!(row.len() == v.len() && v.len() == spc.len(), "row, duals and costs of one length");
    let blocks = row.len() / 4;
    let mut lanes = [f64::INFINITY; 4];
    #[cfg(target_arch = "x86_64")]
    let mut valid = if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX; the slices are of one length (checked above).
        unsafe { scan_blocks_avx(row, v, u_i, min_value, spc, &mut lanes) }
    } else {
        // SAFETY: SSE2 is part of x86_64; the slices are of one length (checked above).
        unsafe { scan_blocks_sse2(row, v, u_i, min_value, spc, &mut lanes) }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let mut valid = true;
    #[cfg(not(target_arch = "x86_64"))]
    for b in 0..blocks {
        for k in 0..4 {
            let j = 4 * b + k;
            let r = min_value + row[j] - u_i - v[j];
            spc[j] = r;
            lanes[k] = if r < lanes[k] { r } else { lanes[k] };
            valid &= r > f64::NEG_INFINITY;
        }
    }
    let mut lowest = lanes.iter().fold(f64::INFINITY, |m, &s| if s < m { s } else { m });
    for j in 4 * blocks..row.len() {
        let r = min_value + row[j] - u_i - v[j];
        spc[j] = r;
        lowest = if r < lowest { r } else { lowest };
        valid &= r > f64::NEG_INFINITY;
    }
    (lowest, !valid)
}

/// [`scan_row`]'s blocks of four columns with AVX: one register holds the four lanes.
/// VMINPD(a, b) is `a < b ? a : b`, the scalar select. Returns whether every value was
/// valid (`> -inf`); `lanes` receives the four lane minima.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn scan_blocks_avx(
    row: &[f64],
    v: &[f64],
    u_i: f64,
    min_value: f64,
    spc: &mut [f64],
    lanes: &mut [f64; 4],
) -> bool {
    use std::arch::x86_64::{
        _CMP_GT_OQ, _mm256_add_pd, _mm256_and_pd, _mm256_cmp_pd, _mm256_loadu_pd, _mm256_min_pd, _mm256_movemask_pd,
        _mm256_set1_pd, _mm256_storeu_pd, _mm256_sub_pd,
    };
    let blocks = row.len() / 4;
    let (base, u, neg_inf) = (_mm256_set1_pd(min_value), _mm256_set1_pd(u_i), _mm256_set1_pd(f64::NEG_INFINITY));
    let mut low = _mm256_set1_pd(f64::INFINITY);
    let mut ok = _mm256_cmp_pd::<_CMP_GT_OQ>(low, neg_inf);
    for b in 0..blocks {
        let j = 4 * b;
        // SAFETY: j + 4 <= 4 * blocks <= len of all three slices.
        unsafe {
            let r = _mm256_sub_pd(
                _mm256_sub_pd(_mm256_add_pd(base, _mm256_loadu_pd(row.as_ptr().add(j))), u),
                _mm256_loadu_pd(v.as_ptr().add(j)),
            );
            _mm256_storeu_pd(spc.as_mut_ptr().add(j), r);
            low = _mm256_min_pd(r, low);
            ok = _mm256_and_pd(ok, _mm256_cmp_pd::<_CMP_GT_OQ>(r, neg_inf));
        }
    }
    // SAFETY: `lanes` holds four f64.
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), low) };
    _mm256_movemask_pd(ok) == 0b1111
}

/// [`scan_blocks_avx`] with SSE2 (part of x86_64): two registers of two lanes.
#[cfg(target_arch = "x86_64")]
unsafe fn scan_blocks_sse2(
    row: &[f64],
    v: &[f64],
    u_i: f64,
    min_value: f64,
    spc: &mut [f64],
    lanes: &mut [f64; 4],
) -> bool {
    use std::arch::x86_64::{
        _mm_add_pd, _mm_and_pd, _mm_cmpgt_pd, _mm_loadu_pd, _mm_min_pd, _mm_movemask_pd, _mm_set1_pd, _mm_storeu_pd,
        _mm_sub_pd,
    };
    let blocks = row.len() / 4;
    // SAFETY: every access is at 4 * b + {0, 2} + 2 <= 4 * blocks <= len of all three slices.
    unsafe {
        let (base, u, neg_inf) = (_mm_set1_pd(min_value), _mm_set1_pd(u_i), _mm_set1_pd(f64::NEG_INFINITY));
        let (mut low01, mut low23) = (_mm_set1_pd(f64::INFINITY), _mm_set1_pd(f64::INFINITY));
        let mut ok = _mm_cmpgt_pd(low01, neg_inf);
        for b in 0..blocks {
            let j = 4 * b;
            let r01 = _mm_sub_pd(
                _mm_sub_pd(_mm_add_pd(base, _mm_loadu_pd(row.as_ptr().add(j))), u),
                _mm_loadu_pd(v.as_ptr().add(j)),
            );
            let r23 = _mm_sub_pd(
                _mm_sub_pd(_mm_add_pd(base, _mm_loadu_pd(row.as_ptr().add(j + 2))), u),
                _mm_loadu_pd(v.as_ptr().add(j + 2)),
            );
            _mm_storeu_pd(spc.as_mut_ptr().add(j), r01);
            _mm_storeu_pd(spc.as_mut_ptr().add(j + 2), r23);
            low01 = _mm_min_pd(r01, low01);
            low23 = _mm_min_pd(r23, low23);
            ok = _mm_and_pd(ok, _mm_and_pd(_mm_cmpgt_pd(r01, neg_inf), _mm_cmpgt_pd(r23, neg_inf)));
        }
        _mm_storeu_pd(lanes.as_mut_ptr(), low01);
        _mm_storeu_pd(lanes.as_mut_ptr().add(2), low23);
        _mm_movemask_pd(ok) == 0b11
    }
}

/// Whether a cost is NaN or -inf (scipy refuses such a matrix). A non-short-circuiting scan,
/// so that it vectorises.
fn invalid_entry(data: &[f64]) -> bool {
    data.iter().fold(false, |bad, &c| bad | c.is_nan() | (c == f64::NEG_INFINITY))
}

/// One-shot convenience wrapper around [`Solver::solve`].
pub fn linear_sum_assignment(cost: &CostMatrix) -> Result<Vec<(usize, usize)>, AssignmentError> {
    Solver::new().solve(cost)
}

#[cfg(test)]
mod tests;

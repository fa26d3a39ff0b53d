//! The per-frame maximum-score matching every TrackEval step uses (distractor removal,
//! CLEAR, HOTA): `linear_sum_assignment(-score)` with the shared scipy-exact solver, then
//! only the pairs whose score passes a floor are kept.
//!
//! The solver is only run where it can change the kept pairs. The positive scores form a
//! bipartite graph; the kept pairs are a maximum-score matching of it, and scipy's result
//! restricted to one connected component is an optimal matching of that component. So when
//! a component's optimal matching is *unique* (by a margin far above rounding error), it is
//! the component's part of scipy's answer, whatever the ties elsewhere:
//!
//! * no positive score: nothing is kept;
//! * every row and column with at most one positive score: all those pairs;
//! * a component with one edge, or one row or column whose best score beats the second by
//!   the margin: that pair;
//! * a component with few matchings: all are enumerated, the best must beat the second;
//! * a larger one: solved on its own, then certified unique by a longest-path search over
//!   the alternating paths and cycles that lead to every other matching.
//!
//! If some component cannot be proven unique, or is too large, the solver runs on the full
//! matrix, zeros included, so that ties break exactly as in scipy.
//!
//! Scores come in sparse (only the non-zero ones), so memory grows with them, not with
//! rows x cols; only the full solver needs the dense matrix. A problem larger than
//! [`MAX_FULL_CELLS`] first has components up to that size solved and certified on their
//! own, and fails with [`MatchError::TooLarge`] only if that does not settle it.

use crate::error::MatchError;
use crate::forced;
use crate::limits::MAX_FULL_CELLS;
use mottrack_core::assignment::Solver;

mod unique;

/// Relative margin by which a component's optimum must beat every other matching.
const UNIQUE_MARGIN: f64 = 1e-9;
/// Largest component (rows x cols) solved on its own.
const MAX_COMPONENT_CELLS: usize = 1 << 16;

/// One positive score: component root (filled in by the matcher), row, column, score.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Edge {
    root: u32,
    row: u32,
    col: u32,
    score: f64,
}

/// Reusable buffers for [`Matcher::matches`].
#[derive(Debug, Default)]
pub struct Matcher {
    solver: Solver,
    cost: Vec<f64>,
    dense: Vec<f64>,
    row_count: Vec<u32>,
    col_count: Vec<u32>,
    parent: Vec<u32>,
    edges: Vec<Edge>,
    component_rows: Vec<u32>,
    component_cols: Vec<u32>,
    row_local: Vec<u32>,
    col_local: Vec<u32>,
    sub: Vec<f64>,
    component_size: Vec<(usize, usize)>,
    bucket_start: Vec<usize>,
    col_mark: Vec<u64>,
    col_generation: u64,
    bucket_cursor: Vec<usize>,
    grouped: Vec<Edge>,
    adjacency: Vec<(usize, f64)>,
    adjacency_start: Vec<usize>,
    found: Vec<(u32, u32, f64)>,
    steps: Vec<(usize, f64, usize, f64)>,
    #[cfg(test)]
    sparse_input: Vec<(u32, u32, f64)>,
    tops: forced::Tops<f64>,
    /// Always run the solver on the full matrix (the reference path, for tests).
    no_shortcuts: bool,
    /// Never enumerate small components (tests the certificate path).
    no_enumeration: bool,
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let up = parent[parent[x as usize] as usize];
        parent[x as usize] = up;
        x = up;
    }
    x
}

impl Matcher {
    /// A matcher that never takes a shortcut: the solver always runs on the full matrix,
    /// exactly as TrackEval does. Slower; the shortcuts are tested against it.
    pub(crate) fn without_shortcuts() -> Self {
        Self { no_shortcuts: true, ..Self::default() }
    }

    /// The solver, for problems that are not per-frame matchings.
    pub fn solver(&mut self) -> &mut Solver {
        &mut self.solver
    }

    /// Pairs `(row, col)`, sorted by row, of scipy's `linear_sum_assignment(-score)` on the
    /// non-negative row-major `score` (rows x cols) whose score is `> floor`. `floor` must
    /// be at least 0, and every positive score must exceed it (all callers use 0 or eps with
    /// scores that are either 0 or well above it).
    #[cfg(test)]
    pub(crate) fn matches(
        &mut self,
        rows: usize,
        cols: usize,
        score: &[f64],
        floor: f64,
        out: &mut Vec<(u32, u32)>,
    ) -> Result<(), MatchError> {
        let mut edges = std::mem::take(&mut self.sparse_input);
        dense_to_edges(rows, cols, score, &mut edges);
        let result = self.matches_sparse(rows, cols, &edges, floor, out);
        self.sparse_input = edges;
        result
    }

    /// [`Matcher::matches`] on a matrix given by its non-zero scores `(row, col, score)`,
    /// in row-major order (every other score is 0). Memory grows with the scores given,
    /// not with `rows x cols`, unless the full solver must run.
    pub(crate) fn matches_sparse(
        &mut self,
        rows: usize,
        cols: usize,
        scores: &[(u32, u32, f64)],
        floor: f64,
        out: &mut Vec<(u32, u32)>,
    ) -> Result<(), MatchError> {
        // When the full problem is too large for the solver, larger components are tried on
        // their own (still exact when certified unique) before giving up.
        let component_cap =
            if rows.saturating_mul(cols) > MAX_FULL_CELLS { MAX_FULL_CELLS } else { MAX_COMPONENT_CELLS };
        if self.decomposed_capped(rows, cols, scores, None, component_cap, out)? {
            // `found` holds the pairs with their scores, sorted.
            out.clear();
            out.extend(self.found.iter().filter(|p| p.2 > floor).map(|p| (p.0, p.1)));
            return Ok(());
        }
        self.full_sparse(rows, cols, scores, out)?;
        out.retain(|&(i, j)| self.dense[i as usize * cols + j as usize] > floor);
        Ok(())
    }

    /// scipy's assignment on the full matrix; pairs with a positive score, sorted by row.
    fn full(&mut self, rows: usize, cols: usize, score: &[f64], out: &mut Vec<(u32, u32)>) -> Result<(), MatchError> {
        out.clear();
        self.cost.clear();
        self.cost.extend(score.iter().map(|&s| -s));
        let pairs = self.solver.solve_slice(rows, cols, &self.cost)?;
        out.extend(pairs.into_iter().filter(|&(i, j)| score[i * cols + j] > 0.0).map(|(i, j)| (i as u32, j as u32)));
        Ok(())
    }

    /// [`Matcher::full`] on the sparse `scores` (see [`Matcher::matches_sparse`]): fails
    /// with [`MatchError::TooLarge`] when `rows x cols` exceeds [`MAX_FULL_CELLS`]. The
    /// dense scores stay in `self.dense` until the next call.
    pub(crate) fn full_sparse(
        &mut self,
        rows: usize,
        cols: usize,
        scores: &[(u32, u32, f64)],
        out: &mut Vec<(u32, u32)>,
    ) -> Result<(), MatchError> {
        let cells = rows.checked_mul(cols).filter(|&c| c <= MAX_FULL_CELLS);
        let Some(cells) = cells else {
            return Err(MatchError::TooLarge { rows, cols, limit: MAX_FULL_CELLS });
        };
        let mut dense = std::mem::take(&mut self.dense);
        dense.clear();
        dense.resize(cells, 0.0);
        for &(i, j, s) in scores {
            dense[i as usize * cols + j as usize] = s;
        }
        let result = self.full(rows, cols, &dense, out);
        self.dense = dense;
        result
    }

    /// The positive pairs of scipy's assignment, sorted by row, found component by
    /// component (see the module documentation). Components without a row flagged in
    /// `relevant_rows` (when given) are skipped. Returns `false`, with `out` unspecified,
    /// when some component's optimum cannot be proven unique: the caller must then solve the
    /// full problem.
    #[cfg(test)]
    pub(crate) fn decomposed(
        &mut self,
        rows: usize,
        cols: usize,
        score: &[f64],
        relevant_rows: Option<&[bool]>,
        out: &mut Vec<(u32, u32)>,
    ) -> Result<bool, MatchError> {
        let mut edges = std::mem::take(&mut self.sparse_input);
        dense_to_edges(rows, cols, score, &mut edges);
        let result = self.decomposed_sparse(rows, cols, &edges, relevant_rows, out);
        self.sparse_input = edges;
        result
    }

    /// [`Matcher::decomposed`] on the non-zero `scores` in row-major order (see
    /// [`Matcher::matches_sparse`]).
    pub(crate) fn decomposed_sparse(
        &mut self,
        rows: usize,
        cols: usize,
        scores: &[(u32, u32, f64)],
        relevant_rows: Option<&[bool]>,
        out: &mut Vec<(u32, u32)>,
    ) -> Result<bool, MatchError> {
        let component_cap =
            if rows.saturating_mul(cols) > MAX_FULL_CELLS { MAX_FULL_CELLS } else { MAX_COMPONENT_CELLS };
        self.decomposed_capped(rows, cols, scores, relevant_rows, component_cap, out)
    }

    /// [`Matcher::decomposed_sparse`] solving components of up to `component_cap` cells.
    fn decomposed_capped(
        &mut self,
        rows: usize,
        cols: usize,
        scores: &[(u32, u32, f64)],
        relevant_rows: Option<&[bool]>,
        component_cap: usize,
        out: &mut Vec<(u32, u32)>,
    ) -> Result<bool, MatchError> {
        debug_assert!(scores.windows(2).all(|w| (w[0].0, w[0].1) < (w[1].0, w[1].1)));
        out.clear();
        self.found.clear();
        if self.no_shortcuts {
            return Ok(false);
        }
        if rows == 0 || cols == 0 {
            return Ok(true);
        }
        self.row_count.clear();
        self.row_count.resize(rows, 0);
        self.col_count.clear();
        self.col_count.resize(cols, 0);
        self.edges.clear();
        let mut simple = true;
        for &(i, j, score) in scores {
            if score != 0.0 {
                self.row_count[i as usize] += 1;
                self.col_count[j as usize] += 1;
                simple &= self.row_count[i as usize] == 1 && self.col_count[j as usize] == 1;
                self.edges.push(Edge { root: 0, row: i, col: j, score });
            }
        }
        if simple {
            // Every positive pair conflicts with no other: all are in every optimum.
            self.found.extend(self.edges.iter().map(|e| (e.row, e.col, e.score)));
            out.extend(self.edges.iter().map(|e| (e.row, e.col)));
            return Ok(true);
        }
        if self.take_forced_pairs(rows, cols) {
            if self.edges.is_empty() {
                // Usually in order already, which the sort finds in one pass.
                self.found.sort_unstable_by_key(|p| (p.0, p.1));
                out.extend(self.found.iter().map(|p| (p.0, p.1)));
                return Ok(true);
            }
            self.row_count.clear();
            self.row_count.resize(rows, 0);
            self.col_count.clear();
            self.col_count.resize(cols, 0);
            for e in &self.edges {
                self.row_count[e.row as usize] += 1;
                self.col_count[e.col as usize] += 1;
            }
        }
        if self.col_mark.len() < cols {
            self.col_mark.resize(cols, 0);
        }
        self.parent.clear();
        self.parent.extend(0..(rows + cols) as u32);
        for e in &self.edges {
            let a = find(&mut self.parent, e.row);
            let b = find(&mut self.parent, rows as u32 + e.col);
            if a != b {
                self.parent[a as usize] = b;
            }
        }
        for index in 0..self.edges.len() {
            let row = self.edges[index].row;
            self.edges[index].root = find(&mut self.parent, row);
        }
        // Give up early when a component is too large to be solved on its own.
        self.component_size.clear();
        self.component_size.resize(rows + cols, (0, 0));
        for i in 0..rows {
            if self.row_count[i] > 0 {
                let root = find(&mut self.parent, i as u32) as usize;
                self.component_size[root].0 += 1;
            }
        }
        for j in 0..cols {
            if self.col_count[j] > 0 {
                let root = find(&mut self.parent, (rows + j) as u32) as usize;
                self.component_size[root].1 += 1;
            }
        }
        if relevant_rows.is_none() && self.component_size.iter().any(|&(r, c)| r * c > component_cap) {
            return Ok(false);
        }
        // Group the edges by component (a stable counting sort: each group stays in
        // row-major order, so its rows come sorted).
        self.bucket_start.clear();
        self.bucket_start.resize(rows + cols + 1, 0);
        for e in &self.edges {
            self.bucket_start[e.root as usize + 1] += 1;
        }
        for k in 1..self.bucket_start.len() {
            self.bucket_start[k] += self.bucket_start[k - 1];
        }
        self.grouped.clear();
        self.grouped.resize(self.edges.len(), Edge::default());
        self.bucket_cursor.clear();
        self.bucket_cursor.extend_from_slice(&self.bucket_start);
        for &edge in &self.edges {
            let slot = &mut self.bucket_cursor[edge.root as usize];
            self.grouped[*slot] = edge;
            *slot += 1;
        }
        std::mem::swap(&mut self.edges, &mut self.grouped);
        if self.row_local.len() < rows {
            self.row_local.resize(rows, 0);
        }
        if self.col_local.len() < cols {
            self.col_local.resize(cols, 0);
        }
        for root in 0..rows + cols {
            let (start, end) = (self.bucket_start[root], self.bucket_start[root + 1]);
            if start == end {
                continue;
            }
            let relevant =
                relevant_rows.is_none_or(|flags| self.edges[start..end].iter().any(|e| flags[e.row as usize]));
            if relevant && !self.component(start..end, component_cap)? {
                return Ok(false);
            }
        }
        self.found.sort_unstable_by_key(|p| (p.0, p.1));
        out.extend(self.found.iter().map(|p| (p.0, p.1)));
        Ok(true)
    }

    /// Moves the forced pairs of `self.edges` to `self.found`, with every other edge of
    /// their rows and columns dropped, repeatedly on what is left; returns whether any was
    /// found.
    ///
    /// A pair `(i, j)` whose score beats the best other score of row `i` plus the best
    /// other score of column `j` (by the margin) is in every optimal matching: a matching
    /// without it gains by dropping the pairs of `i` and `j` for it. So the optimal
    /// matchings are the forced pairs plus the optimal matchings of the rest, and the
    /// rest's optimum is unique if and only if the whole one is. In a crowd most gt boxes
    /// have one such tracker box, which cuts the overlap graph into small pieces.
    fn take_forced_pairs(&mut self, rows: usize, cols: usize) -> bool {
        let found = &mut self.found;
        forced::take_forced_pairs(
            &mut self.tops,
            rows,
            cols,
            &mut self.edges,
            |e| (e.row, e.col, e.score),
            |w, row2, col2| w - (row2 + col2) > UNIQUE_MARGIN * (1.0 + w),
            |e| found.push((e.row, e.col, e.score)),
        )
    }

    /// Adds the unique optimal matching of the component `self.edges[range]`, with its
    /// scores, to `self.found`, or returns `false`.
    fn component(&mut self, range: std::ops::Range<usize>, component_cap: usize) -> Result<bool, MatchError> {
        let edges = &self.edges[range];
        if edges.len() == 1 {
            self.found.push((edges[0].row, edges[0].col, edges[0].score));
            return Ok(true);
        }
        let single_row = edges.iter().all(|e| e.row == edges[0].row);
        let single_col = edges.iter().all(|e| e.col == edges[0].col);
        if single_row || single_col {
            let mut best = 0;
            for (index, edge) in edges.iter().enumerate() {
                if edge.score > edges[best].score {
                    best = index;
                }
            }
            let top = edges[best].score;
            let unique =
                edges.iter().enumerate().all(|(index, e)| index == best || e.score < top - UNIQUE_MARGIN * (1.0 + top));
            if unique {
                self.found.push((edges[best].row, edges[best].col, top));
            }
            return Ok(unique);
        }
        self.component_rows.clear();
        self.component_rows.extend(edges.iter().map(|e| e.row));
        self.component_rows.dedup();
        // Any column order will do: a unique optimum does not depend on it.
        self.component_cols.clear();
        self.col_generation += 1;
        for e in edges {
            let mark = &mut self.col_mark[e.col as usize];
            if *mark != self.col_generation {
                *mark = self.col_generation;
                self.col_local[e.col as usize] = self.component_cols.len() as u32;
                self.component_cols.push(e.col);
            }
        }
        let (r, c) = (self.component_rows.len(), self.component_cols.len());
        if r * c > component_cap {
            return Ok(false);
        }
        for (a, &i) in self.component_rows.iter().enumerate() {
            self.row_local[i as usize] = a as u32;
        }
        self.sub.clear();
        self.sub.resize(r * c, 0.0);
        for e in edges {
            self.sub[self.row_local[e.row as usize] as usize * c + self.col_local[e.col as usize] as usize] = e.score;
        }
        let pairs = match if self.no_enumeration { None } else { self.enumerate_small(r, c) } {
            Some(None) => return Ok(false),
            Some(Some(pairs)) => pairs,
            None => {
                let (best, pairs) = self.solve_max(r, c)?;
                if !self.certify_unique(r, c, &pairs, UNIQUE_MARGIN * (1.0 + best)) {
                    return Ok(false);
                }
                pairs
            }
        };
        for &(a, b) in &pairs {
            let score = self.sub[a as usize * c + b as usize];
            self.found.push((self.component_rows[a as usize], self.component_cols[b as usize], score));
        }
        Ok(true)
    }
}

/// The non-zero entries of the row-major `score` (rows x cols), in row-major order.
#[cfg(test)]
fn dense_to_edges(rows: usize, cols: usize, score: &[f64], out: &mut Vec<(u32, u32, f64)>) {
    debug_assert_eq!(score.len(), rows * cols);
    out.clear();
    if cols == 0 {
        return;
    }
    for (i, row) in score.chunks_exact(cols).enumerate() {
        out.extend(row.iter().enumerate().filter(|(_, s)| **s != 0.0).map(|(j, &s)| (i as u32, j as u32, s)));
    }
}

#[cfg(test)]
mod tests;

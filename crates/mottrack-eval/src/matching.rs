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

use mottrack_core::assignment::{AssignmentError, Solver};
use crate::forced;

/// Relative margin by which a component's optimum must beat every other matching.
const UNIQUE_MARGIN: f64 = 1e-9;
/// Largest component (rows x cols) solved on its own.
const MAX_COMPONENT_CELLS: usize = 1 << 16;
/// Largest problem (rows x cols) the solver runs on as a dense matrix (about 130 MB of
/// costs); a larger one that the shortcuts cannot split fails with
/// [`MatchError::TooLarge`] instead of exhausting memory.
pub const MAX_FULL_CELLS: usize = 1 << 24;

/// Why a matching could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum MatchError {
    /// The solver failed.
    #[error(transparent)]
    Assignment(#[from] AssignmentError),
    /// The problem has to be solved densely and is larger than [`MAX_FULL_CELLS`].
    #[error(
        "a {rows} x {cols} assignment that cannot be split into independent parts is larger than the limit of {limit} cells"
    )]
    TooLarge {
        /// Rows of the problem.
        rows: usize,
        /// Columns of the problem.
        cols: usize,
        /// The limit on `rows * cols`.
        limit: usize,
    },
    /// A frame has more overlapping (gt, tracker) box pairs than
    /// [`crate::data::MAX_FRAME_PAIRS`].
    #[error("frame {frame}: more than {limit} overlapping box pairs ({gt} gt x {tracker} tracker boxes)")]
    FramePairs {
        /// The 1-based frame.
        frame: usize,
        /// Its gt boxes.
        gt: usize,
        /// Its tracker boxes.
        tracker: usize,
        /// The limit on its overlapping pairs.
        limit: usize,
    },
    /// A sequence's overlapping box pairs and distinct id pairs, over all its frames, are
    /// over the budget [`crate::data::MAX_SEQUENCE_PAIRS`].
    #[error(
        "more than {limit} units of overlapping box pairs and id pairs in the sequence (frame {frame}: {pairs} box pairs + {} x {id_pairs} id pairs)",
        crate::data::ID_PAIR_UNITS
    )]
    SequencePairs {
        /// The 1-based frame at which the budget ran out.
        frame: usize,
        /// The box pairs stored until then.
        pairs: usize,
        /// The distinct (gt id, tracker id) pairs until then.
        id_pairs: usize,
        /// The budget.
        limit: usize,
    },
    /// A connected component of Identity's co-occurring id pairs is larger than
    /// [`crate::identity::MAX_CELLS`] (its dense cost matrix would not fit).
    #[error(
        "Identity needs a {rows} x {cols} assignment of co-occurring ids that cannot be split into independent parts, more than the limit of {limit} cells ({} MiB); leave Identity out with --metrics clear,hota",
        (limit * 8) >> 20
    )]
    IdentityTooLarge {
        /// Gt ids of the component.
        rows: usize,
        /// Tracker ids of the component.
        cols: usize,
        /// The limit on `rows * cols`.
        limit: usize,
    },
}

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
    /// A matcher with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// A matcher that never takes a shortcut: the solver always runs on the full matrix,
    /// exactly as TrackEval does. Slower; the shortcuts are tested against it.
    pub fn without_shortcuts() -> Self {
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
    pub fn matches(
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
    pub fn matches_sparse(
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
    pub fn full(
        &mut self,
        rows: usize,
        cols: usize,
        score: &[f64],
        out: &mut Vec<(u32, u32)>,
    ) -> Result<(), MatchError> {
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
    pub fn full_sparse(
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
    pub fn decomposed(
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
    pub fn decomposed_sparse(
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

    /// For a component with few matchings: enumerates all of them (each node of the
    /// smaller side takes one of its edges or none) and returns `Some(Some(pairs))` when the
    /// best beats every other by the margin, `Some(None)` when it does not, and `None` when
    /// there are too many matchings to enumerate.
    fn enumerate_small(&mut self, r: usize, c: usize) -> Option<Option<Vec<(u32, u32)>>> {
        /// Most matchings enumerated (a bound on the product of (degree + 1)).
        const MAX_MATCHINGS: usize = 64;
        let transposed = c < r;
        let (outer, inner) = if transposed { (c, r) } else { (r, c) };
        let at = |sub: &[f64], a: usize, b: usize| {
            if transposed { sub[b * c + a] } else { sub[a * c + b] }
        };
        self.adjacency.clear();
        self.adjacency_start.clear();
        let mut matchings = 1usize;
        for a in 0..outer {
            self.adjacency_start.push(self.adjacency.len());
            let before = self.adjacency.len();
            for b in 0..inner {
                let w = at(&self.sub, a, b);
                if w != 0.0 {
                    self.adjacency.push((b, w));
                }
            }
            matchings = matchings.saturating_mul(self.adjacency.len() - before + 1);
        }
        self.adjacency_start.push(self.adjacency.len());
        if matchings > MAX_MATCHINGS {
            return None;
        }
        struct Search<'a> {
            adjacency: &'a [(usize, f64)],
            start: &'a [usize],
            used: Vec<bool>,
            chosen: Vec<Option<usize>>,
            best: f64,
            second: f64,
            best_choice: Vec<Option<usize>>,
        }
        fn visit(s: &mut Search<'_>, a: usize, value: f64) {
            if a + 1 == s.start.len() {
                if value > s.best {
                    s.second = s.best;
                    s.best = value;
                    s.best_choice.clone_from(&s.chosen);
                } else if value > s.second {
                    s.second = value;
                }
                return;
            }
            s.chosen[a] = None;
            visit(s, a + 1, value);
            for &(b, w) in &s.adjacency[s.start[a]..s.start[a + 1]] {
                if !s.used[b] {
                    s.used[b] = true;
                    s.chosen[a] = Some(b);
                    visit(s, a + 1, value + w);
                    s.used[b] = false;
                }
            }
            s.chosen[a] = None;
        }
        let mut search = Search {
            adjacency: &self.adjacency,
            start: &self.adjacency_start,
            used: vec![false; inner],
            chosen: vec![None; outer],
            best: f64::NEG_INFINITY,
            second: f64::NEG_INFINITY,
            best_choice: Vec::new(),
        };
        visit(&mut search, 0, 0.0);
        if search.second >= search.best - UNIQUE_MARGIN * (1.0 + search.best) {
            return Some(None);
        }
        let mut pairs: Vec<(u32, u32)> = search
            .best_choice
            .iter()
            .enumerate()
            .filter_map(|(a, b)| b.map(|b| if transposed { (b as u32, a as u32) } else { (a as u32, b as u32) }))
            .collect();
        pairs.sort_unstable();
        Some(Some(pairs))
    }

    /// Whether the optimal matching `pairs` of `self.sub` (r x c) beats every other matching
    /// by more than `margin`.
    ///
    /// Every other matching is `pairs` changed along alternating paths and cycles. Seen
    /// from the rows, such a structure starts at a free row (gain 0) or by dropping a row's
    /// pair (gain -w), and steps from row `a` over a column `b` it takes from row `a2`
    /// (gain `w(a, b) - w(a2, b)`), ending at a row or at a free column (gain `w(a, b)`).
    /// Bellman-Ford finds the best gain; every step is charged `margin` extra, so near-ties
    /// count as ties (a false alarm only costs a full solve).
    #[allow(clippy::needless_range_loop)] // rows and columns index several arrays
    fn certify_unique(&mut self, r: usize, c: usize, pairs: &[(u32, u32)], margin: f64) -> bool {
        let mut row_mate = vec![usize::MAX; r];
        let mut col_mate = vec![usize::MAX; c];
        for &(a, b) in pairs {
            let w = self.sub[a as usize * c + b as usize];
            if w <= margin {
                // Dropping this pair alone loses no more than the margin.
                return false;
            }
            row_mate[a as usize] = b as usize;
            col_mate[b as usize] = a as usize;
        }
        let mut best: Vec<f64> =
            (0..r).map(|a| if row_mate[a] == usize::MAX { 0.0 } else { -self.sub[a * c + row_mate[a]] }).collect();
        // The steps `(a, w(a, b), a2, w(a2, b))` in row-major order (a2 = usize::MAX for a
        // free column), computed once; each round relaxes them in that order.
        self.steps.clear();
        for a in 0..r {
            for b in 0..c {
                let w = self.sub[a * c + b];
                if w == 0.0 || row_mate[a] == b {
                    continue;
                }
                let a2 = col_mate[b];
                let taken = if a2 == usize::MAX { 0.0 } else { self.sub[a2 * c + b] };
                self.steps.push((a, w, a2, taken));
            }
        }
        let mut best_after_step = f64::NEG_INFINITY;
        for round in 0..=r {
            let mut changed = false;
            for &(a, w, a2, taken) in &self.steps {
                // `best[a]` does not change while row `a`'s steps run (a2 != a).
                let start = best[a];
                let gain = if a2 == usize::MAX { start + w + margin } else { start + w - taken + margin };
                best_after_step = best_after_step.max(gain);
                if a2 != usize::MAX && gain > best[a2] {
                    best[a2] = gain;
                    changed = true;
                }
            }
            if !changed {
                return best_after_step < -margin;
            }
            if round == r {
                // Still improving after r rounds: a cycle that gains.
                return false;
            }
        }
        false
    }

    /// Maximum-score matching of `self.sub` (r x c): value and positive pairs.
    fn solve_max(&mut self, r: usize, c: usize) -> Result<(f64, Vec<(u32, u32)>), AssignmentError> {
        self.cost.clear();
        self.cost.extend(self.sub.iter().map(|&s| -s));
        let pairs = self.solver.solve_slice(r, c, &self.cost)?;
        let mut total = 0.0;
        let mut positive = Vec::with_capacity(pairs.len());
        for (a, b) in pairs {
            let value = self.sub[a * c + b];
            if value > 0.0 {
                total += value;
                positive.push((a as u32, b as u32));
            }
        }
        Ok((total, positive))
    }
}

/// The non-zero entries of the row-major `score` (rows x cols), in row-major order.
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
mod tests {
    use super::*;
    use mottrack_core::assignment::CostMatrix;
    use proptest::prelude::*;

    fn reference(rows: usize, cols: usize, score: &[f64], floor: f64) -> Vec<(u32, u32)> {
        let cost = CostMatrix::from_row_major(rows, cols, score.iter().map(|s| -s).collect());
        Solver::new()
            .solve(&cost)
            .unwrap()
            .into_iter()
            .filter(|&(i, j)| score[i * cols + j] > floor)
            .map(|(i, j)| (i as u32, j as u32))
            .collect()
    }

    #[test]
    fn cardinality_probe_keeps_the_max_sum_not_the_max_count() {
        // evaluation.md §7: TrackEval takes 2 pairs (sum 1.98), not 3.
        let score = [0.99, 0.5, 0.0, 0.0, 0.99, 0.5, 0.5, 0.0, 0.0];
        let mut out = Vec::new();
        Matcher::new().matches(3, 3, &score, f64::EPSILON, &mut out).unwrap();
        assert_eq!(out, vec![(0, 0), (1, 1)]);
    }

    #[test]
    fn certificate_accepts_a_unique_optimum_and_rejects_a_tie() {
        let mut matcher = Matcher { no_enumeration: true, ..Matcher::default() };
        let mut out = Vec::new();
        // One component: the diagonal (0.9 + 0.8 + 0.7) beats everything else.
        let score = [0.9, 0.3, 0.0, 0.2, 0.8, 0.4, 0.0, 0.5, 0.7];
        assert!(matcher.decomposed(3, 3, &score, None, &mut out).unwrap());
        assert_eq!(out, vec![(0, 0), (1, 1), (2, 2)]);
        // 0.6 + 0.6 = 0.9 + 0.3: two optima, the full solver must decide.
        let score = [0.9, 0.6, 0.6, 0.3];
        assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
        // {(0, 0)} and {(0, 1), (1, 0)} both sum to 1: an alternating path of zero gain.
        let score = [1.0, 0.5, 0.5, 0.0];
        assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
    }

    #[test]
    fn forced_pairs_are_taken_and_near_ties_left_to_the_solver() {
        let mut matcher = Matcher::new();
        let mut out = Vec::new();
        // A chain 0-0, 0-1, 1-1, 1-2, 2-2: each diagonal pair beats its row's and column's
        // other best together, so all three are forced and nothing is left.
        let score = [0.9, 0.2, 0.0, 0.0, 0.8, 0.3, 0.0, 0.0, 0.7];
        matcher.edges.clear();
        dense_to_edges(3, 3, &score, &mut matcher.sparse_input);
        let edges: Vec<Edge> =
            matcher.sparse_input.iter().map(|&(row, col, score)| Edge { root: 0, row, col, score }).collect();
        matcher.edges = edges;
        matcher.found.clear();
        assert!(matcher.take_forced_pairs(3, 3));
        assert!(matcher.edges.is_empty());
        assert!(matcher.decomposed(3, 3, &score, None, &mut out).unwrap());
        assert_eq!(out, vec![(0, 0), (1, 1), (2, 2)]);
        // 0.9 is exactly 0.5 + 0.4: {(0, 0)} and {(0, 1), (1, 0)} tie, nothing is forced.
        let score = [0.9, 0.5, 0.4, 0.0];
        assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
        // Forcing (1, 1) first leaves the two equal pairs of row 0 to the full solver.
        let score = [0.3, 0.0, 0.3, 0.0, 0.9, 0.0];
        assert!(!matcher.decomposed(2, 3, &score, None, &mut out).unwrap());
        matcher.matches(2, 3, &score, 0.0, &mut out).unwrap();
        assert_eq!(out, reference(2, 3, &score, 0.0));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Crowd-like scores: strong pairs among weak overlaps, with repeated values for
        /// ties; the forced pairs must leave exactly scipy's answer.
        #[test]
        fn forced_pairs_agree_with_the_solver(
            rows in 1usize..10,
            cols in 1usize..10,
            cells in proptest::collection::vec((0u8..7, 0.0f64..1.0), 100),
        ) {
            let score: Vec<f64> = cells[..rows * cols]
                .iter()
                .map(|&(kind, v)| match kind {
                    0..=2 => 0.0,
                    3 => 0.01 + 0.2 * v,
                    4 => 0.5 + 0.5 * v,
                    5 => 0.25,
                    _ => 1000.0 + v,
                })
                .collect();
            let mut out = Vec::new();
            Matcher::new().matches(rows, cols, &score, f64::EPSILON, &mut out).unwrap();
            prop_assert_eq!(&out, &reference(rows, cols, &score, f64::EPSILON));
        }

        #[test]
        fn shortcuts_agree_with_the_solver(
            rows in 0usize..8,
            cols in 0usize..8,
            values in proptest::collection::vec(
                prop_oneof![Just(0.0), Just(0.0), Just(0.0), Just(0.0), Just(0.5), Just(0.75), 0.5f64..1.0, Just(1000.6)],
                64,
            ),
        ) {
            let score = &values[..rows * cols];
            let mut out = Vec::new();
            Matcher::new().matches(rows, cols, score, f64::EPSILON, &mut out).unwrap();
            prop_assert_eq!(&out, &reference(rows, cols, score, f64::EPSILON));
            let mut certified = Matcher { no_enumeration: true, ..Matcher::default() };
            certified.matches(rows, cols, score, f64::EPSILON, &mut out).unwrap();
            prop_assert_eq!(&out, &reference(rows, cols, score, f64::EPSILON));
        }
    }
}

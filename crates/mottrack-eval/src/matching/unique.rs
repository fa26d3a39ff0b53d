//! Proving that a component's optimal matching is unique (the [`Matcher`]'s shortcuts rest
//! on it): enumeration of a small component's matchings, or a longest-path certificate
//! over the alternating paths and cycles of a larger one after the solver has run.

use super::{Matcher, UNIQUE_MARGIN};
use mottrack_core::assignment::AssignmentError;

impl Matcher {
    /// For a component with few matchings: enumerates all of them (each node of the
    /// smaller side takes one of its edges or none) and returns `Some(Some(pairs))` when the
    /// best beats every other by the margin, `Some(None)` when it does not, and `None` when
    /// there are too many matchings to enumerate.
    pub(super) fn enumerate_small(&mut self, r: usize, c: usize) -> Option<Option<Vec<(u32, u32)>>> {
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
    pub(super) fn certify_unique(&mut self, r: usize, c: usize, pairs: &[(u32, u32)], margin: f64) -> bool {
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
    pub(super) fn solve_max(&mut self, r: usize, c: usize) -> Result<(f64, Vec<(u32, u32)>), AssignmentError> {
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

//! The per-frame maximum-score matching every TrackEval step uses (distractor removal,
//! CLEAR, HOTA): `linear_sum_assignment(-score)` with the shared scipy-exact solver, then
//! only the pairs whose score passes a floor are kept.
//!
//! Two shortcuts give the same kept pairs without running the solver:
//! * no positive score: nothing is kept whatever the assignment;
//! * every row and every column has at most one positive score: each such pair is in every
//!   optimal assignment (it conflicts with no other positive pair, and leaving it out costs
//!   its score), so exactly those pairs are kept.
//! Otherwise the solver runs on the full matrix, zeros included, so ties break as in scipy.

use crate::assignment::{AssignmentError, Solver};

/// Reusable buffers for [`Matcher::matches`].
#[derive(Debug, Default)]
pub struct Matcher {
    solver: Solver,
    cost: Vec<f64>,
    row_count: Vec<u32>,
    col_count: Vec<u32>,
}

impl Matcher {
    /// A matcher with empty buffers.
    pub fn new() -> Self {
        Self::default()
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
    ) -> Result<(), AssignmentError> {
        debug_assert_eq!(score.len(), rows * cols);
        out.clear();
        self.row_count.clear();
        self.row_count.resize(rows, 0);
        self.col_count.clear();
        self.col_count.resize(cols, 0);
        let mut simple = true;
        let mut any = false;
        for (i, row) in score.chunks_exact(cols.max(1)).take(rows).enumerate() {
            for (j, &value) in row.iter().enumerate() {
                if value != 0.0 {
                    any = true;
                    self.row_count[i] += 1;
                    self.col_count[j] += 1;
                    if self.row_count[i] > 1 || self.col_count[j] > 1 {
                        simple = false;
                    }
                }
            }
        }
        if !any {
            return Ok(());
        }
        if simple {
            for (i, row) in score.chunks_exact(cols).enumerate() {
                if let Some(j) = row.iter().position(|&v| v != 0.0)
                    && row[j] > floor
                {
                    out.push((i as u32, j as u32));
                }
            }
            return Ok(());
        }
        self.cost.clear();
        self.cost.extend(score.iter().map(|&s| -s));
        let pairs = self.solver.solve_slice(rows, cols, &self.cost)?;
        out.extend(
            pairs
                .into_iter()
                .filter(|&(i, j)| score[i * cols + j] > floor)
                .map(|(i, j)| (i as u32, j as u32)),
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assignment::CostMatrix;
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
        Matcher::new()
            .matches(3, 3, &score, f64::EPSILON, &mut out)
            .unwrap();
        assert_eq!(out, vec![(0, 0), (1, 1)]);
    }

    proptest! {
        #[test]
        fn shortcuts_agree_with_the_solver(
            rows in 0usize..6,
            cols in 0usize..6,
            values in proptest::collection::vec(prop_oneof![Just(0.0), Just(0.0), Just(0.5), Just(0.75), 0.5f64..1.0, Just(1000.6)], 36),
        ) {
            let score = &values[..rows * cols];
            let mut out = Vec::new();
            Matcher::new().matches(rows, cols, score, f64::EPSILON, &mut out).unwrap();
            prop_assert_eq!(out, reference(rows, cols, score, f64::EPSILON));
        }
    }
}

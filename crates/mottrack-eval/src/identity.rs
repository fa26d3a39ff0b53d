//! Identity metrics (TrackEval `metrics/identity.py`, evaluation.md §3): the one-to-one
//! gt-id / tracker-id assignment that maximises the number of frames in which the two
//! overlap with IoU >= 0.5 gives IDTP; IDF1, IDR, IDP follow.
//!
//! TrackEval solves a (G+T) x (G+T) problem; its optimum is the maximum-weight matching on
//! the G x T matrix of co-occurrence counts, which is what is solved here, with the shared
//! scipy-exact solver on the negated counts, one connected component of the co-occurring
//! id pairs at a time (ids in different components never compete, and all-zero rows and
//! columns cannot change the optimum). Only the optimum value is used, and it is unique,
//! so ties do not matter. Memory grows with the co-occurring pairs and the largest
//! component, not with G x T; a component larger than [`MAX_IDENTITY_CELLS`] fails the sequence
//! ([`MatchError::IdentityTooLarge`]).

use crate::error::MatchError;
use crate::forced;
use crate::limits::MAX_IDENTITY_CELLS;
use crate::sequence::Sequence;
use mottrack_core::assignment::Solver;

/// IoU threshold (TrackEval compares `>=` without eps here).
const THRESHOLD: f64 = 0.5;

/// Identity counts of one sequence or several added together.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IdentityCounts {
    /// IDTP.
    pub true_positives: u64,
    /// IDFN.
    pub false_negatives: u64,
    /// IDFP.
    pub false_positives: u64,
    /// TrackEval took its early return (no gt or no tracker boxes): the scores are int 0.
    pub early_return: bool,
}

impl std::ops::Add for IdentityCounts {
    type Output = Self;

    fn add(self, other: Self) -> Self {
        Self {
            true_positives: self.true_positives + other.true_positives,
            false_negatives: self.false_negatives + other.false_negatives,
            false_positives: self.false_positives + other.false_positives,
            early_return: false,
        }
    }
}

impl std::iter::Sum for IdentityCounts {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| a + b)
    }
}

/// Identity scores (fractions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentityScores {
    /// IDF1 = IDTP / (IDTP + IDFP/2 + IDFN/2).
    pub idf1: f64,
    /// IDR = IDTP / (IDTP + IDFN).
    pub recall: f64,
    /// IDP = IDTP / (IDTP + IDFP).
    pub precision: f64,
}

impl IdentityCounts {
    /// TrackEval's `_compute_final_fields`.
    pub fn finalize(&self) -> IdentityScores {
        let tp = self.true_positives as f64;
        let fn_ = self.false_negatives as f64;
        let fp = self.false_positives as f64;
        IdentityScores {
            idf1: tp / ((tp + 0.5 * fp) + 0.5 * fn_).max(1.0),
            recall: tp / (tp + fn_).max(1.0),
            precision: tp / (tp + fp).max(1.0),
        }
    }
}

/// Identity on one sequence.
pub fn evaluate(sequence: &Sequence, solver: &mut Solver) -> Result<IdentityCounts, MatchError> {
    evaluate_in(sequence, solver, &mut Vec::new())
}

/// [`evaluate`], counting co-occurrences in `potential` (reused between sequences).
pub(crate) fn evaluate_in(
    sequence: &Sequence,
    solver: &mut Solver,
    potential: &mut Vec<u32>,
) -> Result<IdentityCounts, MatchError> {
    let gt_dets = sequence.num_gt_dets() as u64;
    let tracker_dets = sequence.num_tracker_dets() as u64;
    if tracker_dets == 0 {
        return Ok(IdentityCounts { false_negatives: gt_dets, early_return: true, ..Default::default() });
    }
    if gt_dets == 0 {
        return Ok(IdentityCounts { false_positives: tracker_dets, early_return: true, ..Default::default() });
    }
    let (num_gt, num_tracker) = (sequence.num_gt_ids, sequence.num_tracker_ids);
    // Co-occurrence counts per id pair that occurs (`Sequence::id_pairs`), not per cell of
    // the G x T grid.
    potential.clear();
    potential.resize(sequence.id_pairs().len(), 0);
    for frame in sequence.frames() {
        for ((_, similarity), &slot) in frame.entries().zip(frame.pair_slots) {
            if similarity >= THRESHOLD {
                potential[slot as usize] += 1;
            }
        }
    }
    let edges: Vec<(u32, u32, u32)> = sequence
        .id_pairs()
        .iter()
        .zip(potential.iter())
        .filter(|(_, w)| **w > 0)
        .map(|(&(g, k), &w)| (g, k, w))
        .collect();
    let matched = max_weight_matching(num_gt, num_tracker, &edges, solver)?;
    Ok(IdentityCounts {
        true_positives: matched,
        false_negatives: gt_dets - matched,
        false_positives: tracker_dets - matched,
        early_return: false,
    })
}

/// The value of a maximum-weight matching of the `rows x cols` matrix whose positive
/// entries are `edges` `(row, col, weight)` (each cell at most once).
///
/// The value is the sum over the connected components of the positive entries, each
/// solved on its own as a dense problem (the shorter side as rows, so the solver does not
/// copy it); a component larger than [`MAX_IDENTITY_CELLS`] rows x cols fails with
/// [`MatchError::IdentityTooLarge`] before anything that size is allocated.
pub(crate) fn max_weight_matching(
    rows: usize,
    cols: usize,
    edges: &[(u32, u32, u32)],
    solver: &mut Solver,
) -> Result<u64, MatchError> {
    let mut remaining = Vec::new();
    let mut total = take_forced_pairs(rows, cols, edges, &mut remaining);
    let edges = &remaining[..];
    // Union-find over rows `0..rows` and columns `rows..rows + cols`.
    let mut parent: Vec<u32> = (0..(rows + cols) as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    }
    for &(r, c, _) in edges {
        let (a, b) = (find(&mut parent, r), find(&mut parent, rows as u32 + c));
        if a != b {
            parent[a as usize] = b;
        }
    }
    let mut by_component: Vec<(u32, u32, u32, u32)> =
        edges.iter().map(|&(r, c, w)| (find(&mut parent, r), r, c, w)).collect();
    by_component.sort_unstable();
    drop(parent);
    let mut local_row = vec![u32::MAX; rows];
    let mut local_col = vec![u32::MAX; cols];
    let (mut component_rows, mut component_cols, mut cost) = (Vec::new(), Vec::new(), Vec::new());
    for component in by_component.chunk_by(|a, b| a.0 == b.0) {
        if let [(_, _, _, w)] = component {
            total += *w as u64;
            continue;
        }
        component_rows.clear();
        component_cols.clear();
        for &(_, r, c, _) in component {
            if local_row[r as usize] == u32::MAX {
                local_row[r as usize] = component_rows.len() as u32;
                component_rows.push(r);
            }
            if local_col[c as usize] == u32::MAX {
                local_col[c as usize] = component_cols.len() as u32;
                component_cols.push(c);
            }
        }
        let (r, c) = (component_rows.len(), component_cols.len());
        if r.checked_mul(c).is_none_or(|cells| cells > MAX_IDENTITY_CELLS) {
            return Err(MatchError::IdentityTooLarge { rows: r, cols: c, limit: MAX_IDENTITY_CELLS });
        }
        // The matching's value does not depend on the orientation.
        let transpose = c < r;
        let (nr, nc) = if transpose { (c, r) } else { (r, c) };
        cost.clear();
        cost.resize(nr * nc, 0.0);
        for &(_, row, col, w) in component {
            let (a, b) = (local_row[row as usize] as usize, local_col[col as usize] as usize);
            let (a, b) = if transpose { (b, a) } else { (a, b) };
            cost[a * nc + b] = -(w as f64);
        }
        let pairs = solver.solve_slice(nr, nc, &cost)?;
        total += pairs.iter().map(|&(a, b)| (-cost[a * nc + b]) as u64).sum::<u64>();
        for &row in &component_rows {
            local_row[row as usize] = u32::MAX;
        }
        for &col in &component_cols {
            local_col[col as usize] = u32::MAX;
        }
    }
    Ok(total)
}

/// Takes forced pairs out of `edges`: returns their total weight and leaves in `remaining`
/// the edges that touch none of their rows and columns, repeatedly on what is left.
///
/// A pair whose weight is at least the best other weight of its row plus that of its
/// column is in some maximum-weight matching (a matching without it loses nothing by
/// dropping the pairs of that row and column for it), and such pairs share no row or
/// column; so the optimum is their weight plus the optimum of the rest. Only the value is
/// used, so ties do not matter. In a crowd this leaves small components to solve.
fn take_forced_pairs(rows: usize, cols: usize, edges: &[(u32, u32, u32)], remaining: &mut Vec<(u32, u32, u32)>) -> u64 {
    remaining.clear();
    remaining.extend_from_slice(edges);
    let mut total = 0u64;
    forced::take_forced_pairs(
        &mut forced::Tops::default(),
        rows,
        cols,
        remaining,
        |&e| e,
        |w, row2, col2| u64::from(w) >= u64::from(row2) + u64::from(col2),
        |&(_, _, w)| total += u64::from(w),
    );
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn tud_campus_final_fields() {
        let c = IdentityCounts { true_positives: 162, false_negatives: 197, false_positives: 60, early_return: false };
        let s = c.finalize();
        assert_eq!((s.idf1, s.recall, s.precision), (0.5576592082616179, 0.45125348189415043, 0.7297297297297297));
    }

    /// The (G+T) x (G+T) problem exactly as TrackEval builds it.
    fn trackeval_idfn(rows: usize, cols: usize, potential: &[u32], gt_count: &[f64], tracker_count: &[f64]) -> f64 {
        let n = rows + cols;
        let mut fn_mat = vec![0.0; n * n];
        let mut fp_mat = vec![0.0; n * n];
        for g in 0..rows {
            for c in cols..n {
                fn_mat[g * n + c] = 1e10;
            }
        }
        for r in rows..n {
            for t in 0..cols {
                fp_mat[r * n + t] = 1e10;
            }
        }
        for g in 0..rows {
            for t in 0..cols {
                fn_mat[g * n + t] = gt_count[g];
            }
            fn_mat[g * n + cols + g] = gt_count[g];
        }
        for t in 0..cols {
            for g in 0..rows {
                fp_mat[g * n + t] = tracker_count[t];
            }
            fp_mat[(rows + t) * n + t] = tracker_count[t];
        }
        for g in 0..rows {
            for t in 0..cols {
                fn_mat[g * n + t] -= potential[g * cols + t] as f64;
                fp_mat[g * n + t] -= potential[g * cols + t] as f64;
            }
        }
        let cost: Vec<f64> = fn_mat.iter().zip(&fp_mat).map(|(a, b)| a + b).collect();
        let pairs = Solver::new().solve_slice(n, n, &cost).unwrap();
        pairs.iter().map(|&(r, c)| fn_mat[r * n + c]).sum()
    }

    proptest! {
        /// Forced pairs and components give the value of one dense solve of the whole matrix.
        #[test]
        fn forced_pairs_keep_the_optimum(
            rows in 1usize..12,
            cols in 1usize..12,
            cells in proptest::collection::vec(prop_oneof![Just(0u32), Just(0), Just(0), 1u32..4, 20u32..40], 144),
        ) {
            let weights = &cells[..rows * cols];
            let cost: Vec<f64> = weights.iter().map(|&w| -(w as f64)).collect();
            let pairs = Solver::new().solve_slice(rows, cols, &cost).unwrap();
            let dense: u64 = pairs.iter().map(|&(r, c)| weights[r * cols + c] as u64).sum();
            let edges: Vec<(u32, u32, u32)> = (0..rows * cols)
                .filter(|&p| weights[p] > 0)
                .map(|p| ((p / cols) as u32, (p % cols) as u32, weights[p]))
                .collect();
            prop_assert_eq!(max_weight_matching(rows, cols, &edges, &mut Solver::new()).unwrap(), dense);
        }

        #[test]
        fn reduced_problem_has_trackevals_optimum(
            rows in 1usize..6,
            cols in 1usize..6,
            cells in proptest::collection::vec(0u32..6, 36),
            extra in proptest::collection::vec(0u32..4, 12),
        ) {
            let potential = &cells[..rows * cols];
            // Every id is present at least as often as it co-occurs with any other id.
            let gt_count: Vec<f64> = (0..rows)
                .map(|g| (potential[g * cols..(g + 1) * cols].iter().sum::<u32>() + extra[g]) as f64)
                .collect();
            let tracker_count: Vec<f64> = (0..cols)
                .map(|t| ((0..rows).map(|g| potential[g * cols + t]).sum::<u32>() + extra[6 + t]) as f64)
                .collect();
            let idfn = trackeval_idfn(rows, cols, potential, &gt_count, &tracker_count);
            let idtp = gt_count.iter().sum::<f64>() - idfn;
            let edges: Vec<(u32, u32, u32)> = (0..rows * cols)
                .filter(|&p| potential[p] > 0)
                .map(|p| ((p / cols) as u32, (p % cols) as u32, potential[p]))
                .collect();
            let matched = max_weight_matching(rows, cols, &edges, &mut Solver::new()).unwrap();
            prop_assert_eq!(idtp, matched as f64);
        }
    }
}

//! The assignment calls of SORT, OC-SORT and ByteTrack: `lap.lapjv(cost, extend_cost=True)`
//! and `lap.lapjv(cost, extend_cost=True, cost_limit=limit)`, as per-row / per-column
//! assignments (`None` for lap's -1).

use crate::assignment::{CostMatrix, linear_sum_assignment};
use anyhow::{Result, anyhow};

/// Row and column assignments: `x[row]` is the row's column, `y[col]` the column's row.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Assignment {
    /// Per row: its column or `None`.
    pub x: Vec<Option<usize>>,
    /// Per column: its row or `None`.
    pub y: Vec<Option<usize>>,
}

impl Assignment {
    /// `(row, col)` pairs, ascending by row.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.x.iter().enumerate().filter_map(|(row, col)| col.map(|col| (row, col)))
    }
}

/// `lapjv(cost, extend_cost=True[, cost_limit])` of a non-empty `rows x cols` matrix.
pub fn lapjv(rows: usize, cols: usize, cost: &[f64], cost_limit: Option<f64>) -> Result<Assignment> {
    if cost.iter().any(|c| c.is_nan()) {
        return Err(anyhow!("assignment: the cost matrix has NaN entries (a degenerate box?)"));
    }
    let mut x = vec![None; rows];
    let mut y = vec![None; cols];
    let pairs = match cost_limit {
        None => linear_sum_assignment(&CostMatrix::from_row_major(rows, cols, cost.to_vec())),
        Some(limit) => {
            // Leaving a row or a column unassigned costs limit / 2 each.
            let n = rows + cols;
            let mut extended = CostMatrix::filled(n, n, limit / 2.0);
            for r in 0..rows {
                for c in 0..cols {
                    extended.set(r, c, cost[r * cols + c]);
                }
                for c in cols..n {
                    extended.set(r, c, limit / 2.0);
                }
            }
            for r in rows..n {
                for c in cols..n {
                    extended.set(r, c, 0.0);
                }
            }
            linear_sum_assignment(&extended)
                .map(|pairs| pairs.into_iter().filter(|&(r, c)| r < rows && c < cols).collect())
        }
    }
    .map_err(|e| anyhow!("assignment: {e}"))?;
    for (r, c) in pairs {
        x[r] = Some(c);
        y[c] = Some(r);
    }
    Ok(Assignment { x, y })
}

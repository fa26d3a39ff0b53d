//! The assignment calls of SORT, OC-SORT and ByteTrack: `lap.lapjv(cost, extend_cost=True)`
//! and `lap.lapjv(cost, extend_cost=True, cost_limit=limit)` of lap 0.4.0
//! ([`mottrack_core::assignment::lapjv`]), whose tie-breaking decides the ids.

use mottrack_core::assignment::lapjv::{Lapjv, LapjvError, LapjvOptions, LapjvSolution};
use std::cell::RefCell;

thread_local! {
    /// One solver (its buffers) per thread: the per-frame calls do not allocate buffers.
    static SOLVER: RefCell<Lapjv> = RefCell::new(Lapjv::new());
}

/// `lapjv(cost, extend_cost=True[, cost_limit])` of a non-empty `rows x cols` matrix.
pub fn lapjv(rows: usize, cols: usize, cost: &[f64], cost_limit: Option<f64>) -> Result<LapjvSolution, LapjvError> {
    let options = match cost_limit {
        Some(limit) => LapjvOptions::limited(limit),
        None => LapjvOptions::extended(),
    };
    SOLVER.with(|solver| solver.borrow_mut().solve(rows, cols, cost, options))
}

//! Minimum-cost assignment solvers, each an exact port of the one a reference tracker calls.
//!
//! When costs tie, different solvers return different (equally optimal) assignments, and a
//! tracker's ids follow the solver's choice. So every reference gets its own solver, ported
//! operation by operation (same float64 arithmetic in the same order, same loop directions,
//! same constants), never a "better" one:
//!
//! - [`Solver`] (with [`CostMatrix`], [`linear_sum_assignment`], [`AssignmentError`]):
//!   `scipy.optimize.linear_sum_assignment` (rectangular shortest augmenting path). Deep SORT
//!   and its variants (every association stage) and the evaluator (TrackEval) use it.
//! - [`lapjv`]: `lap.lapjv` of lap 0.4.0 (Jonker-Volgenant, C++ core plus the Cython wrapper's
//!   `extend_cost` / `cost_limit` padding). SORT, OC-SORT and ByteTrack use it.
//! - [`munkres`]: `sklearn.utils.linear_assignment_.linear_assignment` of scikit-learn
//!   0.22.2.post1 (pure-Python Hungarian method). StrongSORT uses it.
//!
//! The three never panic on any input: where the reference raises, reads out of bounds or
//! never terminates (NaN, some infinite costs), they return a typed error instead.

pub mod lapjv;
mod lsap;
pub mod munkres;

pub use lsap::{AssignmentError, CostMatrix, Solver, linear_sum_assignment};

/// Empties `buffer` and fills it with `len` copies of `value`, keeping its allocation.
fn reset<T: Copy>(buffer: &mut Vec<T>, len: usize, value: T) {
    buffer.clear();
    buffer.resize(len, value);
}

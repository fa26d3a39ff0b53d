//! Exact port of scikit-learn 0.22.2.post1's `sklearn.utils.linear_assignment_.linear_assignment`
//! (BSD-3-Clause; Brian M. Clapper, Gael Varoquaux, Lars Buitinck): the Hungarian (Munkres)
//! method as the state machine `_step1`, `_step3`, `_step4`, `_step5`, `_step6` over a
//! `_HungarianState`. StrongSORT solves its association with it.
//!
//! What decides ties, kept as in the Python:
//! - a matrix with more rows than columns is transposed first (results swapped back);
//! - step 1 subtracts each row's minimum and stars zeros in row-major order (`np.where`);
//! - step 4 primes the first uncovered zero in row-major order (`np.argmax`) and looks for the
//!   first star of its row; the zero indicator is computed once per entry into step 4;
//! - step 6 adds the smallest uncovered value to the covered rows *first* and then subtracts
//!   it from the uncovered columns, so a covered-row, uncovered-column entry becomes
//!   `(c + min) - min` in float64;
//! - the result is the starred cells sorted by (row, column), i.e. by row.
//!
//! The Python loops forever when a cost is NaN or when infinities make the smallest uncovered
//! value non-finite (e.g. a row of +inf, or any -inf); [`Munkres::solve`] returns
//! [`MunkresError::NoConvergence`] there instead.

use super::reset;

/// Why [`Munkres::solve`] gave no assignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum MunkresError {
    /// The reference would not terminate (NaN or infinite costs).
    #[error("munkres: the Hungarian method does not terminate on this cost matrix (NaN or infinite costs)")]
    NoConvergence,
}

/// Marks of `_HungarianState.marked`.
const STAR: u8 = 1;
const PRIME: u8 = 2;

/// The next state of the step machine.
enum Step {
    Three,
    Four,
    Five,
    Six,
    Done,
}

/// Reusable buffers for [`Munkres::solve`].
#[derive(Debug, Default, Clone)]
pub struct Munkres {
    c: Vec<f64>,
    marked: Vec<u8>,
    zeros: Vec<u8>,
    covered: Vec<u8>,
    row_count: Vec<usize>,
    row_uncovered: Vec<bool>,
    col_uncovered: Vec<bool>,
    path: Vec<(usize, usize)>,
    z0: (usize, usize),
    n: usize,
    m: usize,
}

/// One-shot convenience wrapper around [`Munkres::solve`].
pub fn linear_assignment(rows: usize, cols: usize, cost: &[f64]) -> Result<Vec<(usize, usize)>, MunkresError> {
    Munkres::new().solve(rows, cols, cost)
}

impl Munkres {
    /// A solver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// `linear_assignment(cost)` on the row-major `rows x cols` matrix `cost` (`cost.len()`
    /// must be `rows * cols`, else this is a programming error and panics): the
    /// `min(rows, cols)` assigned `(row, col)` pairs, ascending by row.
    pub fn solve(&mut self, rows: usize, cols: usize, cost: &[f64]) -> Result<Vec<(usize, usize)>, MunkresError> {
        assert_eq!(cost.len(), rows * cols, "munkres: cost has the wrong length");
        let transposed = cols < rows;
        let (n, m) = if transposed { (cols, rows) } else { (rows, cols) };
        self.n = n;
        self.m = m;
        self.c.clear();
        if transposed {
            for col in 0..cols {
                self.c.extend((0..rows).map(|row| cost[row * cols + col]));
            }
        } else {
            self.c.extend_from_slice(cost);
        }
        reset(&mut self.row_uncovered, n, true);
        reset(&mut self.col_uncovered, m, true);
        reset(&mut self.path, n + m, (0, 0));
        reset(&mut self.marked, n * m, 0);
        self.z0 = (0, 0);
        if n > 0 && m > 0 {
            let mut step = self.step1();
            loop {
                step = match step {
                    Step::Three => self.step3(),
                    Step::Four => self.step4(),
                    Step::Five => self.step5()?,
                    Step::Six => self.step6()?,
                    Step::Done => break,
                };
            }
        }
        let mut pairs: Vec<(usize, usize)> = Vec::with_capacity(n);
        for i in 0..n {
            for j in 0..m {
                if self.marked[i * m + j] == STAR {
                    pairs.push(if transposed { (j, i) } else { (i, j) });
                }
            }
        }
        pairs.sort_unstable();
        Ok(pairs)
    }

    fn clear_covers(&mut self) {
        self.row_uncovered.fill(true);
        self.col_uncovered.fill(true);
    }

    /// Steps 1 and 2: subtract row minima, star independent zeros in row-major order.
    fn step1(&mut self) -> Step {
        let (n, m) = (self.n, self.m);
        for i in 0..n {
            let row = &mut self.c[i * m..(i + 1) * m];
            let min = nan_min(row.iter().copied());
            for value in row.iter_mut() {
                *value -= min;
            }
        }
        for i in 0..n {
            for j in 0..m {
                if self.c[i * m + j] == 0.0 && self.col_uncovered[j] && self.row_uncovered[i] {
                    self.marked[i * m + j] = STAR;
                    self.col_uncovered[j] = false;
                    self.row_uncovered[i] = false;
                }
            }
        }
        self.clear_covers();
        Step::Three
    }

    /// Step 3: cover the columns of starred zeros; done when there are n of them.
    fn step3(&mut self) -> Step {
        let (n, m) = (self.n, self.m);
        let mut stars = 0;
        for i in 0..n {
            for j in 0..m {
                if self.marked[i * m + j] == STAR {
                    self.col_uncovered[j] = false;
                    stars += 1;
                }
            }
        }
        if stars < n { Step::Four } else { Step::Done }
    }

    /// Step 4: prime uncovered zeros until one has no star in its row (step 5), or none is
    /// left (step 6).
    fn step4(&mut self) -> Step {
        let (n, m) = (self.n, self.m);
        self.zeros.clear();
        self.zeros.extend(self.c.iter().map(|&c| u8::from(c == 0.0)));
        self.covered.clear();
        self.row_count.clear();
        for i in 0..n {
            let row_factor = u8::from(self.row_uncovered[i]);
            let mut count = 0;
            for j in 0..m {
                let z = self.zeros[i * m + j] * row_factor * u8::from(self.col_uncovered[j]);
                self.covered.push(z);
                count += usize::from(z);
            }
            self.row_count.push(count);
        }
        loop {
            // np.argmax of the int matrix: the first 1 in row-major order, else (0, 0). The
            // per-row counts only find the row faster.
            let Some(row) = self.row_count.iter().position(|&count| count > 0) else {
                return Step::Six;
            };
            let col = self.covered[row * m..(row + 1) * m].iter().position(|&z| z != 0).unwrap_or(0);
            self.marked[row * m + col] = PRIME;
            let marks = &self.marked[row * m..(row + 1) * m];
            match marks.iter().position(|&mark| mark == STAR) {
                None => {
                    self.z0 = (row, col);
                    return Step::Five;
                }
                Some(star_col) => {
                    self.row_uncovered[row] = false;
                    self.col_uncovered[star_col] = true;
                    for i in 0..n {
                        let cell = &mut self.covered[i * m + star_col];
                        let z = self.zeros[i * m + star_col] * u8::from(self.row_uncovered[i]);
                        self.row_count[i] = self.row_count[i] + usize::from(z) - usize::from(*cell);
                        *cell = z;
                    }
                    self.covered[row * m..(row + 1) * m].fill(0);
                    self.row_count[row] = 0;
                }
            }
        }
    }

    /// Step 5: augment along the alternating primed/starred path from Z0, erase primes.
    fn step5(&mut self) -> Result<Step, MunkresError> {
        let (n, m) = (self.n, self.m);
        let mut count = 0;
        self.path[count] = self.z0;
        loop {
            let path_col = self.path[count].1;
            // First star in the column of the path's last cell.
            let Some(row) = (0..n).find(|&i| self.marked[i * m + path_col] == STAR) else {
                break;
            };
            if count + 2 >= self.path.len() {
                // The Python's path array would overflow (IndexError); cannot happen on finite costs.
                return Err(MunkresError::NoConvergence);
            }
            count += 1;
            self.path[count] = (row, path_col);
            // First prime in that row; the Python's fallback -1 indexes the last column.
            let col = (0..m).find(|&j| self.marked[row * m + j] == PRIME).unwrap_or(m - 1);
            count += 1;
            self.path[count] = (row, col);
        }
        for &(i, j) in &self.path[..=count] {
            let mark = &mut self.marked[i * m + j];
            *mark = if *mark == STAR { 0 } else { STAR };
        }
        self.clear_covers();
        for mark in &mut self.marked {
            if *mark == PRIME {
                *mark = 0;
            }
        }
        Ok(Step::Three)
    }

    /// Step 6: add the smallest uncovered value to covered rows, subtract it from uncovered
    /// columns.
    fn step6(&mut self) -> Result<Step, MunkresError> {
        let (n, m) = (self.n, self.m);
        if !(self.row_uncovered.iter().any(|&u| u) && self.col_uncovered.iter().any(|&u| u)) {
            // The Python returns to step 4 unchanged, forever.
            return Err(MunkresError::NoConvergence);
        }
        let mut minval = f64::INFINITY;
        let mut nan = false;
        for i in (0..n).filter(|&i| self.row_uncovered[i]) {
            for j in (0..m).filter(|&j| self.col_uncovered[j]) {
                let c = self.c[i * m + j];
                nan |= c.is_nan();
                if c < minval {
                    minval = c;
                }
            }
        }
        if nan || !minval.is_finite() {
            // inf - inf = NaN: no new zero ever appears.
            return Err(MunkresError::NoConvergence);
        }
        for i in (0..n).filter(|&i| !self.row_uncovered[i]) {
            for value in &mut self.c[i * m..(i + 1) * m] {
                *value += minval;
            }
        }
        for i in 0..n {
            for j in (0..m).filter(|&j| self.col_uncovered[j]) {
                self.c[i * m + j] -= minval;
            }
        }
        Ok(Step::Four)
    }
}

/// `np.min` of a non-empty sequence: NaN if any entry is NaN.
fn nan_min(values: impl Iterator<Item = f64>) -> f64 {
    let mut min = f64::INFINITY;
    for value in values {
        if value.is_nan() {
            return f64::NAN;
        }
        if value < min {
            min = value;
        }
    }
    min
}

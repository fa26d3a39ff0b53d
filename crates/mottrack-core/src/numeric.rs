//! Floating-point sums in the exact order numpy and Python use, so that every result is
//! bit-identical to the reference code: TrackEval's metrics (evaluation.md §4.1), Deep SORT's
//! and StrongSORT's feature norms. The one implementation of numpy's pairwise summation,
//! for float32 and float64 ([`pairwise_sum`]).
//!
//! * [`numpy_sum`]: `np.sum` / `np.mean` on contiguous float64 data: chunks of 8192 elements
//!   added one after the other to a zero start, each chunk by numpy's pairwise summation
//!   (`n < 8`: plain loop; `n <= 128`: eight interleaved accumulators; larger: split in two
//!   halves at a multiple of 8). The chunks are numpy's behaviour before 2.3 (1.26.4 runs
//!   TrackEval and made lap's oracle; `tests/data/assignment_oracle.txt` holds a case where
//!   the chunks show). numpy 2.3 reworked its buffering (numpy PR #27883): numpy 2.4.6 sums
//!   that case's array in one pairwise tree, which differs above 8192 elements.
//! * [`numpy_sum_sparse`]: the same sum for a long, mostly-zero array given only its
//!   non-zero entries. Adding 0.0 never changes a float, so skipping zeros while keeping
//!   every non-zero term at its place in the summation tree gives the same bits.
//!   [`numpy_sum_sparse_unbuffered`] is numpy >= 2.3's order for that sum: one pairwise
//!   tree over the whole array.
//! * [`python_sum`]: Python's builtin `sum`, a sequential loop from 0.

/// `np.finfo(float).eps`: the tolerance TrackEval puts on every threshold and in its IoU.
pub const EPS: f64 = f64::EPSILON;

/// numpy's reduction buffer: a long reduction is done in chunks of this many elements.
const NUMPY_BUFFER_SIZE: usize = 8192;
/// numpy's `PW_BLOCKSIZE`: longer runs are split in two.
const PAIRWISE_BLOCK: usize = 128;
/// numpy's unrolling factor (number of interleaved accumulators).
const UNROLL: usize = 8;

/// `np.sum(values)` for a contiguous float64 array.
pub fn numpy_sum(values: &[f64]) -> f64 {
    let mut total = 0.0;
    for chunk in values.chunks(NUMPY_BUFFER_SIZE) {
        total += pairwise_sum(chunk);
    }
    total
}

/// Divides a feature by its L2 norm in its own precision, as `x / np.linalg.norm(x)` does
/// for a float32 row and `x / np.linalg.norm(x, axis=1)` for a float64 one.
pub fn normalize<T: PairwiseFloat>(feature: &[T]) -> Vec<T> {
    let mut out = feature.to_vec();
    normalize_in_place(&mut out);
    out
}

/// [`normalize`] in place, without allocating.
pub fn normalize_in_place<T: PairwiseFloat>(feature: &mut [T]) {
    let norm = pairwise_sum_of_squares(feature).sqrt();
    for v in feature.iter_mut() {
        *v /= norm;
    }
}

/// `np.mean(values)`: [`numpy_sum`] divided by the length.
pub fn numpy_mean(values: &[f64]) -> f64 {
    numpy_sum(values) / values.len() as f64
}

/// A float type numpy sums pairwise (`f32`, `f64`).
pub trait PairwiseFloat:
    Copy + std::ops::Add<Output = Self> + std::ops::AddAssign + std::ops::Mul<Output = Self> + std::ops::DivAssign
{
    const ZERO: Self;

    /// The correctly rounded square root.
    fn sqrt(self) -> Self;

    /// The eight accumulators of numpy's unrolled loop over squares: lane `k` is
    /// `((0 + b0[k]^2) + b1[k]^2) + ...` over the blocks in order.
    #[inline]
    fn square_lanes(blocks: &[[Self; UNROLL]]) -> [Self; UNROLL] {
        let mut r = [Self::ZERO; UNROLL];
        for block in blocks {
            for k in 0..UNROLL {
                r[k] += block[k] * block[k];
            }
        }
        r
    }
}

impl PairwiseFloat for f32 {
    const ZERO: Self = 0.0;

    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }

    /// Two SSE registers of four lanes (SSE is part of x86_64): the same products and
    /// sums, lane for lane, without the shuffles the compiler adds to the plain loop.
    #[cfg(target_arch = "x86_64")]
    #[inline]
    fn square_lanes(blocks: &[[f32; UNROLL]]) -> [f32; UNROLL] {
        use std::arch::x86_64::{_mm_add_ps, _mm_loadu_ps, _mm_mul_ps, _mm_setzero_ps, _mm_storeu_ps};
        let mut r = [0.0_f32; UNROLL];
        // SAFETY: every block holds eight f32 (two loads of four), and so does `r`.
        unsafe {
            let (mut low, mut high) = (_mm_setzero_ps(), _mm_setzero_ps());
            for block in blocks {
                let (a, b) = (_mm_loadu_ps(block.as_ptr()), _mm_loadu_ps(block.as_ptr().add(4)));
                low = _mm_add_ps(low, _mm_mul_ps(a, a));
                high = _mm_add_ps(high, _mm_mul_ps(b, b));
            }
            _mm_storeu_ps(r.as_mut_ptr(), low);
            _mm_storeu_ps(r.as_mut_ptr().add(4), high);
        }
        r
    }
}

impl PairwiseFloat for f64 {
    const ZERO: Self = 0.0;

    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }

    /// Four SSE2 registers of two lanes (SSE2 is part of x86_64): the same products and
    /// sums, lane for lane, as the plain loop.
    #[cfg(target_arch = "x86_64")]
    #[inline]
    fn square_lanes(blocks: &[[f64; UNROLL]]) -> [f64; UNROLL] {
        use std::arch::x86_64::{_mm_add_pd, _mm_loadu_pd, _mm_mul_pd, _mm_setzero_pd, _mm_storeu_pd};
        let mut r = [0.0_f64; UNROLL];
        // SAFETY: every block holds eight f64 (four loads of two), and so does `r`.
        unsafe {
            let mut lanes = [_mm_setzero_pd(); 4];
            for block in blocks {
                for (k, lane) in lanes.iter_mut().enumerate() {
                    let a = _mm_loadu_pd(block.as_ptr().add(2 * k));
                    *lane = _mm_add_pd(*lane, _mm_mul_pd(a, a));
                }
            }
            for (k, lane) in lanes.iter().enumerate() {
                _mm_storeu_pd(r.as_mut_ptr().add(2 * k), *lane);
            }
        }
        r
    }
}

/// numpy's pairwise summation of one contiguous block (`np.add.reduce` without the 8192
/// chunking of [`numpy_sum`]): `n < 8`: a plain loop; `n <= 128`: eight interleaved
/// accumulators; larger: two halves split at a multiple of 8.
pub fn pairwise_sum<T: PairwiseFloat>(a: &[T]) -> T {
    pairwise(
        a,
        |v| v,
        |blocks| {
            let mut r = blocks[0];
            for block in &blocks[1..] {
                for (slot, &value) in r.iter_mut().zip(block) {
                    *slot += value;
                }
            }
            r
        },
    )
}

/// [`pairwise_sum`] of the squares `v * v` of `a` (each rounded to `T`, as the array of
/// squares numpy sums holds them), without materialising the squares: the same additions
/// in the same order, so the same bits. numpy starts the accumulators at the first block's
/// squares; [`PairwiseFloat::square_lanes`] starts them at zero and adds those squares,
/// which gives the same bits, since `0 + s == s` for every square (never -0.0).
#[inline]
fn pairwise_sum_of_squares<T: PairwiseFloat>(a: &[T]) -> T {
    pairwise(a, |v| v * v, T::square_lanes)
}

/// numpy's pairwise summation of `term(v)` over `a`. `lanes(blocks)` must return the eight
/// accumulators of a run of `8..=128` values (at least one whole block): lane `k` the sum of
/// `term(block[k])` over the blocks in order, so `lanes` applies `term` itself.
#[inline]
fn pairwise<T: PairwiseFloat>(
    a: &[T],
    term: impl Fn(T) -> T + Copy,
    lanes: impl Fn(&[[T; UNROLL]]) -> [T; UNROLL] + Copy,
) -> T {
    let n = a.len();
    if n < UNROLL {
        let mut result = T::ZERO;
        for &value in a {
            result += term(value);
        }
        result
    } else if n <= PAIRWISE_BLOCK {
        let (blocks, tail) = a.as_chunks::<UNROLL>();
        let r = lanes(blocks);
        let mut result = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &value in tail {
            result += term(value);
        }
        result
    } else {
        let half = n / 2;
        let split = half - half % UNROLL;
        pairwise(&a[..split], term, lanes) + pairwise(&a[split..], term, lanes)
    }
}

/// `np.sum` of a contiguous float64 array of length `len` that is zero everywhere except at
/// `entries` (`(index, value)`, indices strictly increasing and `< len`).
pub fn numpy_sum_sparse(len: usize, entries: &[(usize, f64)]) -> f64 {
    debug_assert!(entries.windows(2).all(|w| w[0].0 < w[1].0));
    debug_assert!(entries.last().is_none_or(|e| e.0 < len));
    let mut total = 0.0;
    let mut rest = entries;
    let mut start = 0;
    while start < len && !rest.is_empty() {
        let n = NUMPY_BUFFER_SIZE.min(len - start);
        let count = rest.partition_point(|e| e.0 < start + n);
        total += pairwise_sparse(start, n, &rest[..count]);
        rest = &rest[count..];
        start += n;
    }
    total
}

/// [`numpy_sum_sparse`] as numpy >= 2.3 sums a contiguous array: one pairwise tree over all
/// `len` elements, without the 8192-element chunks (equal up to 8192 elements).
pub fn numpy_sum_sparse_unbuffered(len: usize, entries: &[(usize, f64)]) -> f64 {
    debug_assert!(entries.windows(2).all(|w| w[0].0 < w[1].0));
    debug_assert!(entries.last().is_none_or(|e| e.0 < len));
    0.0 + pairwise_sparse(0, len, entries)
}

/// [`pairwise`] over the range `start..start + n`, whose non-zero entries are `entries`.
fn pairwise_sparse(start: usize, n: usize, entries: &[(usize, f64)]) -> f64 {
    // Every partial sum starts from +0.0 and the other terms are +0.0: one or two non-zero
    // terms meet in one rounding whatever the order (`0.0 +` turns a -0.0 into +0.0, as
    // the sum from zero does). Only two NaNs of different payloads could tell the orders
    // apart, and no caller sums such NaNs.
    match entries {
        [] => return 0.0,
        [(_, a)] => return 0.0 + a,
        [(_, a), (_, b)] => return (0.0 + a) + (0.0 + b),
        _ => {}
    }
    if n < UNROLL {
        let mut result = 0.0;
        for &(_, value) in entries {
            result += value;
        }
        result
    } else if n <= PAIRWISE_BLOCK {
        let whole_end = start + n - n % UNROLL;
        let mut r = [0.0; UNROLL];
        let mut tail = entries.len();
        for (position, &(index, value)) in entries.iter().enumerate() {
            if index >= whole_end {
                tail = position;
                break;
            }
            r[(index - start) % UNROLL] += value;
        }
        let mut result = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &(_, value) in &entries[tail..] {
            result += value;
        }
        result
    } else {
        let half = n / 2;
        let split = half - half % UNROLL;
        let count = entries.partition_point(|e| e.0 < start + split);
        pairwise_sparse(start, split, &entries[..count]) + pairwise_sparse(start + split, n - split, &entries[count..])
    }
}

/// Python's `sum(values)`: sequential, starting from 0.
pub fn python_sum(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut total = 0.0;
    for value in values {
        total += value;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn small_sums_are_sequential() {
        assert_eq!(numpy_sum(&[]), 0.0);
        assert_eq!(numpy_sum(&[0.1, 0.2, 0.3]), (0.1 + 0.2) + 0.3);
    }

    #[test]
    fn eight_accumulators_for_medium_lengths() {
        // n = 19, the HOTA alpha mean: r[j] = a[j] + a[8 + j], tree, then a[16..19].
        let a: Vec<f64> = (0..19).map(|i| 1.0 / (i as f64 + 3.0)).collect();
        let r: Vec<f64> = (0..8).map(|j| a[j] + a[8 + j]).collect();
        let expected = ((((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7])) + a[16]) + a[17]) + a[18];
        assert_eq!(numpy_sum(&a).to_bits(), expected.to_bits());
        assert_eq!(numpy_mean(&a).to_bits(), (expected / 19.0).to_bits());
    }

    #[test]
    fn pairwise_differs_from_sequential() {
        // The reason this module exists: the orders give different bits.
        // 1e16 + 1 rounds back to 1e16 in a sequential loop; pairwise sums the ones first.
        let a: Vec<f64> = std::iter::once(1e16).chain(std::iter::repeat_n(1.0, 999)).collect();
        let sequential = python_sum(a.iter().copied());
        assert_ne!(numpy_sum(&a).to_bits(), sequential.to_bits());
    }

    #[test]
    fn sum_of_squares_equals_the_sum_of_the_squares_array() {
        for n in 0..400 {
            let a32: Vec<f32> = (0..n).map(|i| ((i * 7919 % 113) as f32 - 56.3) * 1.37e-2).collect();
            let squares32: Vec<f32> = a32.iter().map(|v| v * v).collect();
            assert_eq!(pairwise_sum_of_squares(&a32).to_bits(), pairwise_sum(&squares32).to_bits(), "f32, n = {n}");
            let a64: Vec<f64> = a32.iter().map(|&v| f64::from(v) / 3.0).collect();
            let squares64: Vec<f64> = a64.iter().map(|v| v * v).collect();
            assert_eq!(pairwise_sum_of_squares(&a64).to_bits(), pairwise_sum(&squares64).to_bits(), "f64, n = {n}");
        }
    }

    proptest! {
        #[test]
        fn sparse_sum_equals_dense_sum(
            len in 0usize..20000,
            picks in proptest::collection::vec((0usize..20000, -1.0f64..1.0), 0..300),
        ) {
            let mut dense = vec![0.0; len];
            for &(index, value) in &picks {
                if index < len {
                    dense[index] = value;
                }
            }
            let entries: Vec<(usize, f64)> =
                dense.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, v)| (i, *v)).collect();
            prop_assert_eq!(numpy_sum_sparse(len, &entries).to_bits(), numpy_sum(&dense).to_bits());
            prop_assert_eq!(
                numpy_sum_sparse_unbuffered(len, &entries).to_bits(),
                (0.0 + pairwise_sum(&dense)).to_bits()
            );
        }
    }
}

//! The lapjv and munkres ports: documented tie cases of the references (lap's own test
//! matrices, outputs of lap 0.4.0 / sklearn 0.22.2.post1 on hand-made ties), edge cases, and
//! proptests that each returns an optimal assignment.

use mottrack_core::assignment::lapjv::{Lapjv, LapjvError, LapjvOptions, LapjvSolution, lapjv};
use mottrack_core::assignment::munkres::{Munkres, MunkresError, linear_assignment};
use proptest::prelude::*;

fn some(v: &[i64]) -> Vec<Option<usize>> {
    v.iter().map(|&k| if k < 0 { None } else { Some(k as usize) }).collect()
}

fn check(solution: &LapjvSolution, cost: f64, x: &[i64], y: &[i64]) {
    assert_eq!(solution.cost, cost, "{solution:?}");
    assert_eq!(solution.x, some(x), "{solution:?}");
    assert_eq!(solution.y, some(y), "{solution:?}");
}

fn square(n: usize, rows: &[f64]) -> LapjvSolution {
    lapjv(n, n, rows, LapjvOptions::default()).unwrap()
}

/// (n, row-major cost, opt, x, y).
type SquareCase = (usize, Vec<f64>, f64, Vec<i64>, Vec<i64>);

#[test]
fn lapjv_square_cases_from_lap_tests() {
    // lap 0.4.0 lap/tests/test_lapjv.py::test_square: (cost, opt, x, y).
    #[rustfmt::skip]
    let cases: [SquareCase; 9] = [
        (3, vec![1000., 4., 1., 1., 1000., 3., 5., 1., 1000.], 3., vec![2, 0, 1], vec![1, 2, 0]),
        (3, vec![5., 1000., 3., 1000., 2., 2., 1., 5., 1000.], 6., vec![2, 1, 0], vec![2, 1, 0]),
        (3, vec![1000., 1001., 1000., 1000., 1000., 1001., 1., 2., 3.], 2001., vec![2, 1, 0], vec![2, 1, 0]),
        // "Solution is ambiguous, [1, 0, 2] gives the same cost": the tie lap breaks.
        (3, vec![10., 10., 13., 4., 8., 8., 8., 5., 8.], 22., vec![2, 0, 1], vec![1, 2, 0]),
        (3, vec![11., 10., 6., 10., 11., 11., 11., 12., 15.], 28., vec![2, 0, 1], vec![1, 2, 0]),
        (3, vec![12., 4., 9., 16., 15., 14., 19., 13., 17.], 37., vec![1, 0, 2], vec![1, 0, 2]),
        (3, vec![2., 5., 7., 7., 10., 12., 1., 5., 9.], 18., vec![2, 1, 0], vec![2, 1, 0]),
        (4, vec![10., 6., 14., 1., 17., 18., 17., 15., 14., 17., 15., 8., 11., 13., 11., 4.],
            41., vec![1, 2, 0, 3], vec![2, 0, 1, 3]),
        (8, vec![1000., 2., 11., 10., 8., 7., 6., 5., 6., 1000., 1., 8., 8., 4., 6., 7.,
                 5., 12., 1000., 11., 8., 12., 3., 11., 11., 9., 10., 1000., 1., 9., 8., 10.,
                 11., 11., 9., 4., 1000., 2., 10., 9., 12., 8., 5., 2., 11., 1000., 11., 9.,
                 10., 11., 12., 10., 9., 12., 1000., 3., 10., 10., 10., 10., 6., 3., 1., 1000.],
            17., vec![1, 2, 0, 4, 5, 3, 7, 6], vec![2, 0, 1, 5, 3, 4, 7, 6]),
    ];
    for (n, cost, opt, x, y) in cases {
        check(&square(n, &cost), opt, &x, &y);
    }
    // test_sparse_square: infinite costs are allowed.
    let inf = f64::INFINITY;
    #[rustfmt::skip]
    let sparse = [11., 20., inf, inf, inf, 12., inf, 12., inf, inf, inf, 11., 10., 15., 9.,
                  15., inf, inf, 22., inf, 13., inf, inf, inf, 15.];
    check(&square(5, &sparse), 71., &[0, 2, 1, 3, 4], &[0, 2, 1, 3, 4]);
}

#[test]
fn lapjv_ties_as_lap_0_4_0_breaks_them() {
    // Outputs of lap 0.4.0 (unlike scipy, all-zero costs do not give the diagonal).
    check(&square(3, &[0.0; 9]), 0.0, &[2, 0, 1], &[1, 2, 0]);
    let wide = lapjv(2, 4, &[0.0; 8], LapjvOptions::extended()).unwrap();
    check(&wide, 0.0, &[3, 0], &[1, -1, -1, 0]);
    let tall = lapjv(4, 2, &[0.0; 8], LapjvOptions::extended()).unwrap();
    check(&tall, 0.0, &[-1, 0, 1, -1], &[1, 2]);
    let wide3 = lapjv(2, 3, &[0.0; 6], LapjvOptions::extended()).unwrap();
    check(&wide3, 0.0, &[2, 0], &[1, -1, 0]);
    let limited = lapjv(2, 3, &[0.0; 6], LapjvOptions::limited(0.5)).unwrap();
    check(&limited, 0.0, &[1, 0], &[1, 0, -1]);
    // A cost equal to cost_limit is a tie between matching and not matching: here lap leaves
    // row 1 (cost 0.8 == limit) unmatched.
    let at_limit = lapjv(2, 3, &[0.2, 0.8, 1.0, 0.8, 0.9, 1.0], LapjvOptions::limited(0.8)).unwrap();
    check(&at_limit, 0.2, &[0, -1], &[0, -1, -1]);
    // SORT's -IoU with zero-IoU ties.
    let sort = lapjv(2, 3, &[-0.5, 0.0, 0.0, 0.0, 0.0, -0.5], LapjvOptions::extended()).unwrap();
    check(&sort, -1.0, &[0, 2], &[0, -1, 1]);
    // lap's test_lapjv_noextension/extension semantics: extend_cost on a square matrix only
    // changes nothing but the -1 trimming, which cannot trigger.
    let same = lapjv(3, 3, &[0.0; 9], LapjvOptions::extended()).unwrap();
    check(&same, 0.0, &[2, 0, 1], &[1, 2, 0]);
}

#[test]
fn lapjv_large_constant_quirk() {
    // Costs at or above lap's LARGE = 1e6 defeat the column reduction: lap returns the
    // non-optimal [1, 0] (6e6) here, and so do we.
    check(&square(2, &[2e6, 3e6, 3e6, 2e6]), 6e6, &[1, 0], &[1, 0]);
    check(&square(2, &[2.0, 3.0, 3.0, 2.0]), 4.0, &[0, 1], &[0, 1]);
}

#[test]
fn lapjv_edge_cases() {
    // 0 x 0: lap returns (0.0, [], []).
    for options in [LapjvOptions::default(), LapjvOptions::extended(), LapjvOptions::limited(1.0)] {
        check(&lapjv(0, 0, &[], options).unwrap(), 0.0, &[], &[]);
    }
    // 1 x 1.
    check(&square(1, &[7.5]), 7.5, &[0], &[0]);
    let over = lapjv(1, 1, &[7.5], LapjvOptions::limited(2.0)).unwrap();
    check(&over, 0.0, &[-1], &[-1]);
    // Non-square without extend_cost, and empty sides with it: lap's ValueErrors.
    assert_eq!(lapjv(2, 3, &[0.0; 6], LapjvOptions::default()), Err(LapjvError::NotSquare { rows: 2, cols: 3 }));
    assert_eq!(lapjv(0, 3, &[], LapjvOptions::extended()), Err(LapjvError::EmptyExtension { rows: 0, cols: 3 }));
    assert_eq!(lapjv(3, 0, &[], LapjvOptions::limited(1.0)), Err(LapjvError::EmptyExtension { rows: 3, cols: 0 }));
    // NaN and infinities do not panic (lap returns these on them).
    let inf = f64::INFINITY;
    check(&square(2, &[f64::NAN, 1.0, 1.0, 2.0]), 2.0, &[1, 0], &[1, 0]);
    check(&square(2, &[inf, inf, inf, inf]), inf, &[1, 0], &[1, 0]);
    check(&square(2, &[-inf, 1.0, 1.0, 2.0]), -inf, &[0, 1], &[0, 1]);
    let limited = lapjv(2, 2, &[-inf, 1.0, 1.0, 2.0], LapjvOptions::limited(1.5)).unwrap();
    check(&limited, 1.0, &[1, -1], &[-1, 0]);
    // A NaN cost_limit means "no limit" (lap tests cost_limit < inf).
    let nan_limit = LapjvOptions { extend_cost: false, cost_limit: f64::NAN };
    check(&lapjv(2, 2, &[2.0, 3.0, 3.0, 2.0], nan_limit).unwrap(), 4.0, &[0, 1], &[0, 1]);
}

#[test]
fn lapjv_solver_reuse_gives_the_same_results() {
    let mut solver = Lapjv::new();
    let a = solver.solve(2, 3, &[0.0; 6], LapjvOptions::limited(0.5)).unwrap();
    let _ = solver.solve(5, 5, &[1.0; 25], LapjvOptions::default()).unwrap();
    let b = solver.solve(2, 3, &[0.0; 6], LapjvOptions::limited(0.5)).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.pairs().collect::<Vec<_>>(), vec![(0, 1), (1, 0)]);
}

#[test]
fn munkres_ties_as_sklearn_0_22_2_breaks_them() {
    // Outputs of sklearn 0.22.2.post1 linear_assignment.
    assert_eq!(linear_assignment(3, 3, &[0.0; 9]).unwrap(), vec![(0, 0), (1, 1), (2, 2)]);
    assert_eq!(linear_assignment(2, 4, &[0.0; 8]).unwrap(), vec![(0, 0), (1, 1)]);
    assert_eq!(linear_assignment(4, 2, &[0.0; 8]).unwrap(), vec![(0, 0), (1, 1)]);
    assert_eq!(linear_assignment(2, 3, &[0.70001; 6]).unwrap(), vec![(0, 0), (1, 1)]);
    assert_eq!(linear_assignment(3, 3, &[1., 1., 2., 1., 1., 2., 0., 0., 5.]).unwrap(), vec![(0, 2), (1, 1), (2, 0)]);
    // sklearn's own test_hungarian matrices (expected totals 452 and 18).
    let rect = [400., 150., 400., 1., 400., 450., 600., 2., 300., 225., 300., 3.];
    assert_eq!(linear_assignment(3, 4, &rect).unwrap(), vec![(0, 1), (1, 3), (2, 0)]);
    let sq = [10., 10., 8., 9., 8., 1., 9., 7., 4.];
    assert_eq!(linear_assignment(3, 3, &sq).unwrap(), vec![(0, 0), (1, 2), (2, 1)]);
}

#[test]
fn munkres_edge_cases() {
    assert!(linear_assignment(0, 0, &[]).unwrap().is_empty());
    assert!(linear_assignment(2, 0, &[]).unwrap().is_empty());
    assert!(linear_assignment(0, 5, &[]).unwrap().is_empty());
    assert_eq!(linear_assignment(1, 1, &[3.0]).unwrap(), vec![(0, 0)]);
    // The Python loops forever on these; we return an error.
    assert_eq!(linear_assignment(2, 2, &[f64::NAN, 1.0, 1.0, 2.0]), Err(MunkresError::NoConvergence));
    assert_eq!(linear_assignment(1, 2, &[f64::INFINITY; 2]), Err(MunkresError::NoConvergence));
    assert_eq!(linear_assignment(2, 2, &[f64::NEG_INFINITY, 1.0, 1.0, 2.0]), Err(MunkresError::NoConvergence));
    // Finite with some +inf works.
    let inf = f64::INFINITY;
    assert_eq!(linear_assignment(2, 2, &[inf, 1.0, 1.0, inf]).unwrap(), vec![(0, 1), (1, 0)]);
}

/// Minimum over assignments of min(rows, cols) pairs.
fn brute_force(rows: usize, cols: usize, cost: &[f64]) -> f64 {
    fn go(row: usize, rows: usize, cols: usize, cost: &[f64], used: &mut [bool], acc: f64, best: &mut f64) {
        if row == rows {
            *best = best.min(acc);
            return;
        }
        for col in 0..cols {
            if !used[col] {
                used[col] = true;
                go(row + 1, rows, cols, cost, used, acc + cost[row * cols + col], best);
                used[col] = false;
            }
        }
    }
    let (r, c, data) = if rows <= cols {
        (rows, cols, cost.to_vec())
    } else {
        (cols, rows, (0..cols).flat_map(|j| (0..rows).map(move |i| cost[i * cols + j])).collect())
    };
    let mut best = f64::INFINITY;
    go(0, r, c, &data, &mut vec![false; c], 0.0, &mut best);
    best
}

/// Minimum over partial matchings of Σ (c − limit), with the empty matching worth 0.
fn brute_force_limited(rows: usize, cols: usize, cost: &[f64], limit: f64) -> f64 {
    fn go(row: usize, rows: usize, cols: usize, cost: &[f64], limit: f64, used: &mut [bool], acc: f64) -> f64 {
        if row == rows {
            return acc;
        }
        let mut best = go(row + 1, rows, cols, cost, limit, used, acc);
        for col in 0..cols {
            if !used[col] {
                used[col] = true;
                best = best.min(go(row + 1, rows, cols, cost, limit, used, acc + cost[row * cols + col] - limit));
                used[col] = false;
            }
        }
        best
    }
    go(0, rows, cols, cost, limit, &mut vec![false; cols], 0.0)
}

fn matrix(max_side: usize) -> impl Strategy<Value = (usize, usize, Vec<f64>)> {
    (1..=max_side, 1..=max_side).prop_flat_map(|(rows, cols)| {
        let value = prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(0.5), (0u8..6).prop_map(f64::from), -10.0..10.0];
        proptest::collection::vec(value, rows * cols).prop_map(move |cost| (rows, cols, cost))
    })
}

fn consistent(solution: &LapjvSolution) -> bool {
    solution.x.iter().enumerate().all(|(i, c)| c.is_none_or(|c| solution.y[c] == Some(i)))
        && solution.y.iter().enumerate().all(|(j, r)| r.is_none_or(|r| solution.x[r] == Some(j)))
}

proptest! {
    #[test]
    fn lapjv_extended_is_optimal((rows, cols, cost) in matrix(5)) {
        let solution = lapjv(rows, cols, &cost, LapjvOptions::extended()).unwrap();
        prop_assert!(consistent(&solution));
        prop_assert_eq!(solution.pairs().count(), rows.min(cols));
        let total: f64 = solution.pairs().map(|(r, c)| cost[r * cols + c]).sum();
        prop_assert!((total - solution.cost).abs() < 1e-9);
        prop_assert!((total - brute_force(rows, cols, &cost)).abs() < 1e-9, "{total} {solution:?}");
    }

    #[test]
    fn lapjv_square_is_optimal((n, _, cost) in matrix(5).prop_map(|(r, _, _)| r).prop_flat_map(|n| {
        proptest::collection::vec(prop_oneof![(0u8..4).prop_map(f64::from), -5.0..5.0], n * n)
            .prop_map(move |cost| (n, n, cost))
    })) {
        let solution = lapjv(n, n, &cost, LapjvOptions::default()).unwrap();
        prop_assert!(consistent(&solution));
        prop_assert!(solution.x.iter().all(Option::is_some));
        prop_assert!((solution.cost - brute_force(n, n, &cost)).abs() < 1e-9);
    }

    #[test]
    fn lapjv_cost_limit_minimises_cost_minus_limit(
        (rows, cols, cost) in matrix(4),
        limit in prop_oneof![Just(0.5), Just(1.0), Just(2.0), 0.0..6.0],
    ) {
        let solution = lapjv(rows, cols, &cost, LapjvOptions::limited(limit)).unwrap();
        prop_assert!(consistent(&solution));
        let gain: f64 = solution.pairs().map(|(r, c)| cost[r * cols + c] - limit).sum();
        prop_assert!((gain - brute_force_limited(rows, cols, &cost, limit)).abs() < 1e-9, "{gain} {solution:?}");
    }

    #[test]
    fn munkres_is_optimal((rows, cols, cost) in matrix(5)) {
        let pairs = linear_assignment(rows, cols, &cost).unwrap();
        prop_assert_eq!(pairs.len(), rows.min(cols));
        prop_assert!(pairs.windows(2).all(|w| w[0].0 < w[1].0));
        let mut used = vec![false; cols];
        for &(_, c) in &pairs {
            prop_assert!(!used[c]);
            used[c] = true;
        }
        let total: f64 = pairs.iter().map(|&(r, c)| cost[r * cols + c]).sum();
        prop_assert!((total - brute_force(rows, cols, &cost)).abs() < 1e-9);
    }

    #[test]
    fn munkres_solver_reuse_is_stateless((rows, cols, cost) in matrix(4), (r2, c2, cost2) in matrix(4)) {
        let mut solver = Munkres::new();
        let first = solver.solve(rows, cols, &cost).unwrap();
        let _ = solver.solve(r2, c2, &cost2).unwrap();
        prop_assert_eq!(solver.solve(rows, cols, &cost).unwrap(), first);
    }
}

use super::*;
use proptest::prelude::*;

fn brute_force_min(cost: &CostMatrix) -> f64 {
    fn recurse(cost: &CostMatrix, row: usize, used: &mut Vec<bool>, acc: f64, best: &mut f64) {
        if row == cost.rows() {
            *best = best.min(acc);
            return;
        }
        for col in 0..cost.cols() {
            if !used[col] {
                used[col] = true;
                recurse(cost, row + 1, used, acc + cost.get(row, col), best);
                used[col] = false;
            }
        }
    }
    let transposed;
    let wide = if cost.rows() > cost.cols() {
        let mut data = Vec::new();
        for col in 0..cost.cols() {
            for row in 0..cost.rows() {
                data.push(cost.get(row, col));
            }
        }
        transposed = CostMatrix::from_row_major(cost.cols(), cost.rows(), data);
        &transposed
    } else {
        cost
    };
    let mut best = f64::INFINITY;
    recurse(wide, 0, &mut vec![false; wide.cols()], 0.0, &mut best);
    best
}

#[test]
fn square_example_from_scipy_docs() {
    let cost = CostMatrix::from_row_major(3, 3, vec![4., 1., 3., 2., 0., 5., 3., 2., 2.]);
    assert_eq!(linear_sum_assignment(&cost).unwrap(), vec![(0, 1), (1, 0), (2, 2)]);
}

#[test]
fn all_ties_pick_the_scipy_diagonal() {
    // scipy: linear_sum_assignment(np.zeros((3, 3))) -> rows [0 1 2], cols [0 1 2].
    let cost = CostMatrix::filled(3, 3, 0.0);
    assert_eq!(linear_sum_assignment(&cost).unwrap(), vec![(0, 0), (1, 1), (2, 2)]);
    // scipy: zeros((2, 3)) -> cols [0 1]; zeros((3, 2)) -> rows [0 1], cols [0 1].
    let wide = CostMatrix::filled(2, 3, 0.0);
    assert_eq!(linear_sum_assignment(&wide).unwrap(), vec![(0, 0), (1, 1)]);
    let tall = CostMatrix::filled(3, 2, 0.0);
    assert_eq!(linear_sum_assignment(&tall).unwrap(), vec![(0, 0), (1, 1)]);
}

#[test]
fn isolated_pair_cost_moves_clipped_assignments() {
    // A gated cost matrix as Deep SORT's cascade builds it (clipped entries at
    // 0.2 + 1e-5): the pair (2, 1) is alone in its row and column, so it is matched
    // whatever its cost up to 0.2, but its value still decides which clipped column row 0
    // gets, and with it the order of the unmatched detections (and of new track ids).
    // So a pair's exact distance is needed even when the matching of pairs below the gate
    // cannot change. scipy 1.17.1 gives these solutions.
    let s = 0.2 + 1e-5;
    let solve = |v: f64| {
        let cost = CostMatrix::from_row_major(3, 5, vec![s, s, s, 0.2, s, 0.1, s, s, 0.0788, s, s, v, s, s, s]);
        linear_sum_assignment(&cost).unwrap()
    };
    assert_eq!(solve(0.0), vec![(0, 2), (1, 3), (2, 1)]);
    assert_eq!(solve(0.19), vec![(0, 0), (1, 3), (2, 1)]);
    assert_eq!(solve(0.2), vec![(0, 0), (1, 3), (2, 1)]);
}

#[test]
fn tall_matrix_is_sorted_by_row() {
    let cost = CostMatrix::from_row_major(3, 2, vec![5., 5., 1., 9., 9., 1.]);
    assert_eq!(linear_sum_assignment(&cost).unwrap(), vec![(1, 0), (2, 1)]);
}

#[test]
fn empty_and_invalid_inputs() {
    assert!(linear_sum_assignment(&CostMatrix::filled(0, 4, 1.0)).unwrap().is_empty());
    let nan = CostMatrix::from_row_major(1, 2, vec![f64::NAN, 1.0]);
    assert_eq!(linear_sum_assignment(&nan), Err(AssignmentError::InvalidEntry));
    let inf = CostMatrix::filled(2, 2, f64::INFINITY);
    assert_eq!(linear_sum_assignment(&inf), Err(AssignmentError::Infeasible));
}

fn matrix_strategy() -> impl Strategy<Value = CostMatrix> {
    (1usize..6, 1usize..6).prop_flat_map(|(rows, cols)| {
        proptest::collection::vec(prop_oneof![Just(0.0), Just(0.5), Just(1.0), 0.0..10.0f64], rows * cols)
            .prop_map(move |data| CostMatrix::from_row_major(rows, cols, data))
    })
}

proptest! {
    #[test]
    fn optimum_equals_brute_force(cost in matrix_strategy()) {
        let pairs = linear_sum_assignment(&cost).unwrap();
        prop_assert_eq!(pairs.len(), cost.rows().min(cost.cols()));
        let total: f64 = pairs.iter().map(|&(r, c)| cost.get(r, c)).sum();
        prop_assert!((total - brute_force_min(&cost)).abs() < 1e-9);
    }

    #[test]
    fn identical_to_the_lsap_crate_on_ties(cost in matrix_strategy()) {
        // `lsap` 1.0.2 is an independent port of scipy's solver, checked against scipy on
        // 3000 tie-heavy matrices (evaluation.md section 5).
        let ours = linear_sum_assignment(&cost).unwrap();
        let (rows, cols) = lsap::solve(cost.rows(), cost.cols(), &cost.as_slice().to_vec(), false).unwrap();
        let theirs: Vec<(usize, usize)> = rows.into_iter().zip(cols).collect();
        prop_assert_eq!(ours, theirs);
    }

    #[test]
    fn the_fast_first_scan_changes_nothing(cost in gated_strategy()) {
        // Gated matrices (most entries the clipped value), signed zeros and infinities:
        // the pairs, duals and error of the general loop alone, bit for bit.
        let mut fast = Solver::new();
        let mut plain = Solver { plain: true, ..Solver::new() };
        let a = fast.solve(&cost);
        let b = plain.solve(&cost);
        prop_assert_eq!(&a, &b);
        if a.is_ok() {
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&fast.u), bits(&plain.u));
            prop_assert_eq!(bits(&fast.v), bits(&plain.v));
        }
    }
}

#[cfg(target_arch = "x86_64")]
proptest! {
    #[test]
    fn the_sse2_and_avx_scans_give_identical_bits(
        entries in proptest::collection::vec(
            prop_oneof![
                4 => -1.0..1.0f64,
                1 => Just(0.0),
                1 => Just(-0.0),
                1 => Just(f64::INFINITY),
                1 => Just(f64::NAN),
                1 => Just(f64::NEG_INFINITY),
            ],
            0..40,
        ),
        u_i in -0.5..0.5f64,
    ) {
        if !std::arch::is_x86_feature_detected!("avx") {
            return Ok(());
        }
        let n = entries.len();
        let v: Vec<f64> = (0..n).map(|j| (j as f64 * 0.37).sin() * 0.1).collect();
        let (mut spc_sse2, mut spc_avx) = (vec![0.0; n], vec![0.0; n]);
        let (mut lanes_sse2, mut lanes_avx) = ([0.0; 4], [0.0; 4]);
        // SAFETY: the CPU has AVX (checked above); all slices have length n.
        let (ok_sse2, ok_avx) = unsafe {
            (
                scan_blocks_sse2(&entries, &v, u_i, 0.0, &mut spc_sse2, &mut lanes_sse2),
                scan_blocks_avx(&entries, &v, u_i, 0.0, &mut spc_avx, &mut lanes_avx),
            )
        };
        prop_assert_eq!(ok_sse2, ok_avx);
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&lanes_sse2), bits(&lanes_avx));
        let blocks = 4 * (n / 4);
        prop_assert_eq!(bits(&spc_sse2[..blocks]), bits(&spc_avx[..blocks]));
        // And both equal the scalar definition.
        let mut lanes = [f64::INFINITY; 4];
        let mut ok = true;
        for j in 0..blocks {
            let r = 0.0 + entries[j] - u_i - v[j];
            prop_assert_eq!(r.to_bits(), spc_avx[j].to_bits());
            lanes[j % 4] = if r < lanes[j % 4] { r } else { lanes[j % 4] };
            ok &= r > f64::NEG_INFINITY;
        }
        prop_assert_eq!(bits(&lanes), bits(&lanes_avx));
        prop_assert_eq!(ok, ok_avx);
    }
}

fn gated_strategy() -> impl Strategy<Value = CostMatrix> {
    (1usize..12, 1usize..12).prop_flat_map(|(rows, cols)| {
        let entry = prop_oneof![
            120 => Just(0.20001),
            20 => Just(0.0),
            20 => Just(-0.0),
            20 => Just(0.1),
            20 => Just(f64::INFINITY),
            60 => 0.0..0.2f64,
            1 => Just(f64::NAN),
            1 => Just(f64::NEG_INFINITY),
        ];
        proptest::collection::vec(entry, rows * cols).prop_map(move |data| CostMatrix::from_row_major(rows, cols, data))
    })
}

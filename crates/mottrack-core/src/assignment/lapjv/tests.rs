use super::*;

#[test]
fn the_cost_is_numpy_s_pairwise_sum_of_the_chosen_entries() {
    // 20 x 20 with the diagonal cheapest: lap's `opt` is numpy's pairwise sum of the 20
    // chosen costs in row order, which differs from a left fold in the last bits here.
    let n = 20;
    let diagonal: Vec<f64> = (0..n).map(|i| (i * 7 % 97) as f64 / 7.0 + if i % 3 == 0 { 0.5e5 } else { 0.0 }).collect();
    let cost: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { diagonal[k / n] } else { 1e5 }).collect();
    let solution = lapjv(n, n, &cost, LapjvOptions::default()).unwrap();
    assert!(solution.pairs().eq((0..n).map(|i| (i, i))));
    assert_eq!(solution.cost.to_bits(), numpy_sum(&diagonal).to_bits());
    let fold: f64 = diagonal.iter().sum();
    assert_ne!(solution.cost.to_bits(), fold.to_bits());
}

/// xorshift64*: a fixed stream of test cases.
struct Cases(u64);

impl Cases {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: u64) -> usize {
        (self.next() % n) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Same assignment, same `None`s, same cost bits (or the same error) as the oracle.
fn agrees(
    oracle: &mut oracle::Oracle,
    solver: &mut Lapjv,
    rows: usize,
    cols: usize,
    cost: &[f64],
    options: LapjvOptions,
) {
    let expected = oracle.solve(rows, cols, cost, options);
    let got = solver.solve(rows, cols, cost, options);
    match (&expected, &got) {
        (Ok(e), Ok(g)) => {
            assert!(
                e.x == g.x && e.y == g.y && e.cost.to_bits() == g.cost.to_bits(),
                "{rows} x {cols} {options:?} {cost:?}: {e:?} != {g:?}"
            );
        }
        _ => assert_eq!(expected, got, "{rows} x {cols} {options:?} {cost:?}"),
    }
}

#[test]
fn the_solver_equals_the_oracle_on_tie_heavy_random_matrices() {
    let (mut oracle, mut solver) = (oracle::Oracle::new(), Lapjv::new());
    let mut cases = Cases(0x5eed_1a9e_2026_1224);
    for case in 0..30_000 {
        let (rows, cols) = (1 + cases.below(40), 1 + cases.below(40));
        let (rows, cols) = if case % 5 == 0 { (rows.min(8), cols.min(8)) } else { (rows, cols) };
        let limit = match cases.below(8) {
            0 | 1 => f64::INFINITY,
            2 => 0.5,
            3 => 1.0,
            4 => 0.8,
            5 => cases.unit(),
            6 => 2e6,
            _ => 0.0,
        };
        let palette = [0.0, 0.5, 1.0, limit, limit / 2.0, 0.25, 1e6, 0.8];
        let random_share = cases.below(4);
        let cost: Vec<f64> = (0..rows * cols)
            .map(|_| {
                if cases.below(4) < random_share {
                    cases.unit()
                } else {
                    let value = palette[cases.below(palette.len() as u64)];
                    if value.is_finite() { value } else { 1.0 }
                }
            })
            .collect();
        let extend_cost = rows != cols || cases.below(2) == 0;
        agrees(&mut oracle, &mut solver, rows, cols, &cost, LapjvOptions { extend_cost, cost_limit: limit });
    }
}

#[test]
fn the_solver_equals_the_oracle_on_empty_sides_and_non_finite_costs() {
    let (mut oracle, mut solver) = (oracle::Oracle::new(), Lapjv::new());
    let mut cases = Cases(0x0dd_ba11);
    let odd = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, -1.0, 0.3, 0.3];
    for case in 0..5_000 {
        let (rows, cols) = (cases.below(7), cases.below(7));
        let limit = [f64::INFINITY, f64::NAN, 0.3, -1.0, f64::NEG_INFINITY][case % 5];
        let cost: Vec<f64> = (0..rows * cols).map(|_| odd[cases.below(odd.len() as u64)]).collect();
        for extend_cost in [false, true] {
            agrees(&mut oracle, &mut solver, rows, cols, &cost, LapjvOptions { extend_cost, cost_limit: limit });
        }
    }
}

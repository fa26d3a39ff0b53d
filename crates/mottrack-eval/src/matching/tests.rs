use super::*;
use mottrack_core::assignment::CostMatrix;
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
    Matcher::default().matches(3, 3, &score, f64::EPSILON, &mut out).unwrap();
    assert_eq!(out, vec![(0, 0), (1, 1)]);
}

#[test]
fn certificate_accepts_a_unique_optimum_and_rejects_a_tie() {
    let mut matcher = Matcher { no_enumeration: true, ..Matcher::default() };
    let mut out = Vec::new();
    // One component: the diagonal (0.9 + 0.8 + 0.7) beats everything else.
    let score = [0.9, 0.3, 0.0, 0.2, 0.8, 0.4, 0.0, 0.5, 0.7];
    assert!(matcher.decomposed(3, 3, &score, None, &mut out).unwrap());
    assert_eq!(out, vec![(0, 0), (1, 1), (2, 2)]);
    // 0.6 + 0.6 = 0.9 + 0.3: two optima, the full solver must decide.
    let score = [0.9, 0.6, 0.6, 0.3];
    assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
    // {(0, 0)} and {(0, 1), (1, 0)} both sum to 1: an alternating path of zero gain.
    let score = [1.0, 0.5, 0.5, 0.0];
    assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
}

#[test]
fn forced_pairs_are_taken_and_near_ties_left_to_the_solver() {
    let mut matcher = Matcher::default();
    let mut out = Vec::new();
    // A chain 0-0, 0-1, 1-1, 1-2, 2-2: each diagonal pair beats its row's and column's
    // other best together, so all three are forced and nothing is left.
    let score = [0.9, 0.2, 0.0, 0.0, 0.8, 0.3, 0.0, 0.0, 0.7];
    matcher.edges.clear();
    dense_to_edges(3, 3, &score, &mut matcher.sparse_input);
    let edges: Vec<Edge> =
        matcher.sparse_input.iter().map(|&(row, col, score)| Edge { root: 0, row, col, score }).collect();
    matcher.edges = edges;
    matcher.found.clear();
    assert!(matcher.take_forced_pairs(3, 3));
    assert!(matcher.edges.is_empty());
    assert!(matcher.decomposed(3, 3, &score, None, &mut out).unwrap());
    assert_eq!(out, vec![(0, 0), (1, 1), (2, 2)]);
    // 0.9 is exactly 0.5 + 0.4: {(0, 0)} and {(0, 1), (1, 0)} tie, nothing is forced.
    let score = [0.9, 0.5, 0.4, 0.0];
    assert!(!matcher.decomposed(2, 2, &score, None, &mut out).unwrap());
    // Forcing (1, 1) first leaves the two equal pairs of row 0 to the full solver.
    let score = [0.3, 0.0, 0.3, 0.0, 0.9, 0.0];
    assert!(!matcher.decomposed(2, 3, &score, None, &mut out).unwrap());
    matcher.matches(2, 3, &score, 0.0, &mut out).unwrap();
    assert_eq!(out, reference(2, 3, &score, 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    /// Crowd-like scores: strong pairs among weak overlaps, with repeated values for
    /// ties; the forced pairs must leave exactly scipy's answer.
    #[test]
    fn forced_pairs_agree_with_the_solver(
        rows in 1usize..10,
        cols in 1usize..10,
        cells in proptest::collection::vec((0u8..7, 0.0f64..1.0), 100),
    ) {
        let score: Vec<f64> = cells[..rows * cols]
            .iter()
            .map(|&(kind, v)| match kind {
                0..=2 => 0.0,
                3 => 0.01 + 0.2 * v,
                4 => 0.5 + 0.5 * v,
                5 => 0.25,
                _ => 1000.0 + v,
            })
            .collect();
        let mut out = Vec::new();
        Matcher::default().matches(rows, cols, &score, f64::EPSILON, &mut out).unwrap();
        prop_assert_eq!(&out, &reference(rows, cols, &score, f64::EPSILON));
    }

    #[test]
    fn shortcuts_agree_with_the_solver(
        rows in 0usize..8,
        cols in 0usize..8,
        values in proptest::collection::vec(
            prop_oneof![Just(0.0), Just(0.0), Just(0.0), Just(0.0), Just(0.5), Just(0.75), 0.5f64..1.0, Just(1000.6)],
            64,
        ),
    ) {
        let score = &values[..rows * cols];
        let mut out = Vec::new();
        Matcher::default().matches(rows, cols, score, f64::EPSILON, &mut out).unwrap();
        prop_assert_eq!(&out, &reference(rows, cols, score, f64::EPSILON));
        let mut certified = Matcher { no_enumeration: true, ..Matcher::default() };
        certified.matches(rows, cols, score, f64::EPSILON, &mut out).unwrap();
        prop_assert_eq!(&out, &reference(rows, cols, score, f64::EPSILON));
    }
}

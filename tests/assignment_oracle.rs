//! Exact agreement of the lapjv and munkres ports with the real lap 0.4.0 and scikit-learn
//! 0.22.2.post1 on every case of `tests/data/assignment_oracle.txt` (see its header for how the
//! cases and outputs were made): same assignment, same -1s, same cost to the bit, same errors.

use mottrack_core::assignment::lapjv::{Lapjv, LapjvError, LapjvOptions};
use mottrack_core::assignment::munkres::{Munkres, MunkresError};
use mottrack_core::numeric::numpy_sum;

const DATA: &str = include_str!("data/assignment_oracle.txt");

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|t| t.parse::<f64>().unwrap_or_else(|_| panic!("bad number {t:?}"))).collect()
}

fn indices(text: &str) -> Vec<Option<usize>> {
    if text.is_empty() {
        return Vec::new();
    }
    text.split(',')
        .map(|t| {
            let k: i64 = t.parse().unwrap();
            if k < 0 { None } else { Some(k as usize) }
        })
        .collect()
}

/// Splits "HEAD : COSTS => RESULT" (COSTS may be empty).
fn split(line: &str) -> (&str, &str, &str) {
    let (case, result) = line.split_once(" => ").expect("no result");
    let (head, costs) = case.split_once(" :").expect("no costs");
    (head, costs.trim(), result)
}

fn same_f64(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn lapjv_equals_lap_0_4_0_on_every_oracle_case() {
    let mut solver = Lapjv::new();
    let (mut checked, mut padded, mut limited, mut errors) = (0, 0, 0, 0);
    for (number, line) in DATA.lines().enumerate().filter(|(_, l)| l.starts_with("L ")) {
        let (head, costs, expected) = split(line);
        let fields: Vec<&str> = head.split_whitespace().collect();
        let rows: usize = fields[1].parse().unwrap();
        let cols: usize = fields[2].parse().unwrap();
        let options = LapjvOptions { extend_cost: fields[3] == "1", cost_limit: fields[4].parse().unwrap() };
        let cost = numbers(costs);
        let got = solver.solve(rows, cols, &cost, options);
        let line_no = number + 1;
        match expected.split_once(' ').unwrap() {
            ("err", "notsquare") => {
                assert_eq!(got, Err(LapjvError::NotSquare { rows, cols }), "line {line_no}");
                errors += 1;
            }
            ("err", "empty") => {
                assert_eq!(got, Err(LapjvError::EmptyExtension { rows, cols }), "line {line_no}");
                errors += 1;
            }
            ("ok", rest) => {
                let got = got.unwrap_or_else(|e| panic!("line {line_no}: {e}"));
                let (opt, xy) = rest.split_once(' ').unwrap_or((rest, ""));
                let (x, y) = xy.split_once('/').unwrap();
                let opt: f64 = opt.parse().unwrap();
                assert!(same_f64(got.cost, opt), "line {line_no}: cost {} != {opt}", got.cost);
                assert_eq!(got.x, indices(x.trim()), "line {line_no}: x");
                assert_eq!(got.y, indices(y.trim()), "line {line_no}: y");
                padded += usize::from(rows != cols);
                limited += usize::from(options.cost_limit < f64::INFINITY);
            }
            other => panic!("line {line_no}: unknown result {other:?}"),
        }
        checked += 1;
    }
    // The data file holds 2820 lapjv cases; all must have been compared.
    assert_eq!(checked, 2820);
    assert!(padded > 800 && limited > 800 && errors > 300, "{padded} {limited} {errors}");
}

#[test]
fn munkres_equals_sklearn_0_22_2_on_every_oracle_case() {
    let mut solver = Munkres::new();
    let (mut checked, mut hangs) = (0, 0);
    for (number, line) in DATA.lines().enumerate().filter(|(_, l)| l.starts_with("M ")) {
        let (head, costs, expected) = split(line);
        let fields: Vec<&str> = head.split_whitespace().collect();
        let rows: usize = fields[1].parse().unwrap();
        let cols: usize = fields[2].parse().unwrap();
        let got = solver.solve(rows, cols, &numbers(costs));
        let line_no = number + 1;
        if expected == "err hang" {
            assert_eq!(got, Err(MunkresError::NoConvergence), "line {line_no}");
            hangs += 1;
        } else {
            let flat: Vec<usize> =
                expected.strip_prefix("ok").unwrap().split_whitespace().map(|t| t.parse().unwrap()).collect();
            let want: Vec<(usize, usize)> = flat.chunks(2).map(|p| (p[0], p[1])).collect();
            assert_eq!(got.unwrap_or_else(|e| panic!("line {line_no}: {e}")), want, "line {line_no}");
        }
        checked += 1;
    }
    assert_eq!(checked, 1020);
    assert!(hangs > 50);
}

#[test]
fn the_lapjv_cost_sum_is_numpy_pairwise_sum() {
    let mut checked = 0;
    for line in DATA.lines().filter(|l| l.starts_with("S ")) {
        let (case, want) = line.split_once(" => ").unwrap();
        let f: Vec<u64> = case.split_whitespace().skip(1).map(|t| t.parse().unwrap()).collect();
        let (n, a, b) = (f[0], f[1], f[2]);
        let xs: Vec<f64> = (0..n)
            .map(|i| {
                ((i * a) % b) as f64 / 7.0
                    * (if i % 5 == 0 { 1e16 } else { 1.0 })
                    * (if i % 3 == 0 { -1.0 } else { 1.0 })
            })
            .collect();
        let got = numpy_sum(&xs);
        let want: f64 = want.parse().unwrap();
        assert!(same_f64(got, want), "n={n} a={a}: {got} != {want}");
        checked += 1;
    }
    assert_eq!(checked, 116);
}

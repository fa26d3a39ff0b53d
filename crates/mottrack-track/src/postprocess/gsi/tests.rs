//! The GSI solver against its dense definition, bit for bit.

use super::banded::{Band, banded_with, fit, lanes_portable};
use super::*;

/// [`interpolate_into`] of a whole track.
fn interpolate(track: &[ResultRow], interval: u32) -> Vec<ResultRow> {
    let mut out = Vec::new();
    interpolate_into(track.iter(), interval, &mut out);
    out
}

/// [`fit_inputs_into`] into new buffers.
fn fit_inputs(track: &[ResultRow], tau: f64) -> (Vec<f64>, Vec<[f64; 4]>) {
    let (mut t, mut y) = (Vec::new(), Vec::new());
    fit_inputs_into(track, tau, &mut t, &mut y);
    (t, y)
}

/// [`banded`]'s means as columns (the layout of [`dense`]).
fn banded_columns(t: &[f64], y: &[[f64; 4]], band: &mut Band, portable: bool) -> Option<[Vec<u64>; 4]> {
    let means = if portable { banded_with(t, y, band, |f| fit(f, lanes_portable)) } else { banded(t, y, band) }?;
    Some(std::array::from_fn(|c| means.iter().map(|m| m[c].to_bits()).collect()))
}

fn row(frame: u32, id: u64, x: f64) -> ResultRow {
    ResultRow { frame, id, tlwh: Tlwh::new(x, 2.0 * x, 10.0, 20.0) }
}

#[test]
fn gaps_shorter_than_the_interval_are_filled_linearly() {
    let track = [row(1, 1, 0.0), row(4, 1, 3.0), row(30, 1, 9.0)];
    let filled = interpolate(&track, 20);
    let frames: Vec<u32> = filled.iter().map(|r| r.frame).collect();
    assert_eq!(frames, [1, 2, 3, 4, 30], "a gap of 26 frames is not filled");
    assert_eq!(filled[1].tlwh.x, 1.0);
    assert_eq!(filled[2].tlwh.y, 4.0);
    // f_pre + interval itself is not filled: 1 -> 21 with interval 20.
    assert_eq!(interpolate(&[row(1, 1, 0.0), row(21, 1, 1.0)], 20).len(), 2);
    assert_eq!(interpolate(&[row(1, 1, 0.0), row(20, 1, 1.0)], 20).len(), 20);
}

#[test]
fn a_straight_line_stays_straight_and_a_single_row_stays_put() {
    let track: Vec<ResultRow> = (1..=40).map(|f| row(f, 3, f64::from(f) * 2.5)).collect();
    let out = smooth(&track, Gsi { interval: 20, tau: 10.0 });
    assert_eq!(out.len(), 40);
    for (a, b) in out.iter().zip(&track) {
        assert!((a.tlwh.x - b.tlwh.x).abs() < 0.05, "{a:?} {b:?}");
    }
    let one = smooth(&[row(7, 1, 100.0)], Gsi { interval: 20, tau: 10.0 });
    assert!((one[0].tlwh.x - 100.0).abs() < 1e-6);
}

/// A random track of `n` rows: gaps of up to 30 frames, an occasional repeated frame,
/// and values that are sometimes exactly 0 or all equal.
fn random_track(random: &mut mottrack_core::random::Random, n: usize) -> Vec<ResultRow> {
    let mut frame = 1 + random.index(40) as u32;
    let constant = random.chance(0.1);
    (0..n)
        .map(|_| {
            let value = |random: &mut mottrack_core::random::Random| match random.index(8) {
                0 => 0.0,
                1 => (random.range(-5.0, 1900.0) * 100.0).round() / 100.0,
                _ => random.range(-50.0, 1900.0),
            };
            let tlwh = if constant {
                Tlwh::new(0.0, 3.5, 40.0, 80.0)
            } else {
                Tlwh::new(value(random), value(random), value(random), value(random))
            };
            let row = ResultRow { frame, id: 1, tlwh };
            frame += match random.index(12) {
                0 => 1 + random.index(30) as u32,
                1 => 0,
                _ => 1,
            };
            row
        })
        .collect()
}

/// The banded solver gives the dense solver's values bit for bit (or declines) on random
/// tracks of many lengths, with gaps, for tau 1, 5, 10 and 1000.
#[test]
fn the_banded_solver_equals_the_dense_one_bit_for_bit() {
    let mut random = mottrack_core::random::Random::new(23);
    let (mut cases, mut banded_cases) = (0, 0);
    // One scratch for every case: stale values of earlier tracks must never be read.
    let mut scratch = Scratch::default();
    for tau in [1.0, 5.0, 10.0, 1000.0] {
        for n in [1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 16, 31, 64, 97, 128, 200, 257, 381, 600] {
            for _ in 0..3 {
                let track = random_track(&mut random, n);
                let (t, y) = fit_inputs(&track, tau);
                let expected = dense(&t, &y).map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
                cases += 1;
                let portable = banded_columns(&t, &y, &mut scratch.band, true);
                let got = banded_columns(&t, &y, &mut scratch.band, false);
                if let Some(got) = &got {
                    banded_cases += 1;
                    assert_eq!(got, &expected, "tau {tau}, {n} rows");
                }
                assert_eq!(portable, got);
                let mut smoothed = vec![row(1, 9, 9.0)];
                gaussian_smooth(&track, tau, &mut scratch, |r| smoothed.push(r));
                assert_eq!(smoothed.len(), n + 1, "appended");
                for (i, r) in smoothed[1..].iter().enumerate() {
                    assert_eq!((r.frame, r.id), (track[i].frame, track[i].id));
                    let got = [r.tlwh.x, r.tlwh.y, r.tlwh.w, r.tlwh.h].map(f64::to_bits);
                    assert_eq!(got, std::array::from_fn(|k| expected[k][i]), "tau {tau}, {n} rows");
                }
            }
        }
    }
    assert!(banded_cases * 10 >= cases * 9, "the banded solver declined {} of {cases}", cases - banded_cases);
}

/// The mean gives the dense solver's bits both from the kernel's copy (a buffer with room
/// for the band twice) and from its rows made again (room for one, factored in place), on
/// dense and banded tracks.
#[test]
fn a_kept_and_a_remade_kernel_give_the_dense_values() {
    let mut random = mottrack_core::random::Random::new(71);
    let (mut cases, mut solved) = (0, 0);
    for n in [1, 2, 5, 8, 31, 64, 150, 400, 700] {
        for _ in 0..4 {
            let (t, y) = fit_inputs(&random_track(&mut random, n), 10.0);
            let expected = dense(&t, &y).map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
            let room = Band::default().room(&t);
            let remade = banded_columns(&t, &y, &mut Band::for_rows(n, room), false);
            for (room, portable) in [(room, true), (2 * room, true), (2 * room, false)] {
                let got = banded_columns(&t, &y, &mut Band::for_rows(n, room), portable);
                assert_eq!(got, remade, "{n} rows, room for {room}, portable {portable}");
            }
            cases += 1;
            if let Some(got) = remade {
                solved += 1;
                assert_eq!(got, expected, "{n} rows");
            }
        }
    }
    assert!(solved * 2 >= cases, "the banded solver declined {} of {cases}", cases - solved);
}

/// Zero means are +0 in both solvers: a track whose values are all 0 (or -0), and a long
/// track whose rows lie farther apart than the cutoff with one 0 to fit, stay on the banded
/// path (a dense solve of a long track costs its length cubed).
#[test]
fn zero_means_are_positive_zero_in_both_solvers() {
    let track: Vec<ResultRow> =
        (1..=50).map(|f| ResultRow { frame: f, id: 1, tlwh: Tlwh::new(0.0, -0.0, 1.0, 2.0) }).collect();
    let (t, y) = fit_inputs(&track, 10.0);
    let expected = dense(&t, &y).map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    assert_eq!(banded_columns(&t, &y, &mut Band::default(), false).as_ref(), Some(&expected));
    assert!(expected[0].iter().chain(&expected[1]).all(|&m| m == 0.0_f64.to_bits()), "+0 means");
    // 1000 rows: the length scale is 1 / tau, neighbours are 10 apart (100 > 90).
    let track: Vec<ResultRow> = (1..=1000)
        .map(|f| ResultRow {
            frame: f,
            id: 1,
            tlwh: Tlwh::new(if f == 500 { 0.0 } else { f64::from(f) }, -1.0, 1.0, 2.0),
        })
        .collect();
    let (t, y) = fit_inputs(&track, 10.0);
    let mut band = Band::default();
    let means = banded(&t, &y, &mut band).expect("the banded path");
    assert_eq!(means[499][0].to_bits(), 0.0_f64.to_bits());
    let mut out = Vec::new();
    gaussian_smooth(&track, 10.0, &mut Scratch::default(), |r| out.push(r));
    assert_eq!(out[499].tlwh.x.to_bits(), 0.0_f64.to_bits());
}

/// [`counting_sorted`] and [`sorted_order`] give a stable sort's order on tie-heavy keys,
/// small (counting) and spread out (`None`, then the packed keys), including 0 and
/// `u64::MAX` high keys.
#[test]
fn the_row_sorts_equal_a_stable_sort() {
    let mut random = mottrack_core::random::Random::new(64);
    let mut next = move || random.next_u64();
    let mut counted = 0;
    for case in 0..400 {
        let len = (next() % 300) as usize;
        let spread = [3, 50, 5000, u64::MAX][case % 4];
        let keys: Vec<(u64, u32)> = (0..len)
            .map(|_| {
                let high = if spread == u64::MAX && next() % 3 == 0 { u64::MAX } else { next() % spread.max(1) };
                (high, (next() % 4) as u32)
            })
            .collect();
        let mut stable: Vec<usize> = (0..len).collect();
        stable.sort_by_key(|&i| keys[i].0);
        match counting_sorted(0..len, |&i| keys[i].0) {
            Some(order) => {
                counted += 1;
                assert_eq!(order, stable, "counting sort, case {case}");
            }
            None => assert!(keys.iter().any(|k| k.0 > 4 * len as u64 + 1024), "case {case}: None for small keys"),
        }
        let mut stable2: Vec<usize> = (0..len).collect();
        stable2.sort_by_key(|&i| keys[i]);
        assert_eq!(sorted_order(len, |i| keys[i]), stable2, "packed sort, case {case}");
    }
    assert!(counted >= 200, "{counted} counting sorts checked");
}

#[test]
fn rows_placed_by_frame_equal_a_stable_frame_sort_of_smooth() {
    let mut random = mottrack_core::random::Random::new(67);
    let params = Gsi { interval: 20, tau: 10.0 };
    let key = |r: &ResultRow| (r.frame, r.id, r.tlwh.x.to_bits(), r.tlwh.y.to_bits(), r.tlwh.w.to_bits());
    let (mut placed_runs, mut fallback_runs) = (0, 0);
    for case in 0..40 {
        // Odd cases shift some tracks far out, so the frames outgrow a count per frame.
        let mut rows = Vec::new();
        for id in 1..=1 + random.index(6) as u64 {
            let shift = if case % 2 == 1 && id % 2 == 0 { 100_000 } else { random.index(50) as u32 };
            let len = 1 + random.index(60);
            for mut r in random_track(&mut random, len) {
                r.id = id;
                r.frame += shift;
                rows.push(r);
            }
        }
        let mut expected = smooth(&rows, params);
        expected.sort_by_key(|r| r.frame);
        let mut out = Vec::new();
        let placed = smooth_into(&rows, params, true, &mut out);
        if placed {
            placed_runs += 1
        } else {
            fallback_runs += 1
        }
        if !placed {
            out.sort_by_key(|r| r.frame);
        }
        assert_eq!(
            out.iter().map(key).collect::<Vec<_>>(),
            expected.iter().map(key).collect::<Vec<_>>(),
            "case {case}"
        );
    }
    assert!(placed_runs > 5 && fallback_runs > 5, "{placed_runs} {fallback_runs}");
}

/// The kernel's cutoff moves the means of long, box-like tracks (a walk with pixel noise)
/// by less than 1e-4 pixels (a tenth of the fit's rounding noise), on tracks where it cuts
/// entries the float64 kernel still holds.
#[test]
fn the_cutoff_moves_the_means_by_less_than_the_rounding_noise() {
    let mut random = mottrack_core::random::Random::new(90);
    for (n, tau) in [(300, 10.0), (400, 10.0), (600, 10.0), (60, 5.0)] {
        let (mut x, mut y) = (random.range(0.0, 1800.0), random.range(0.0, 1000.0));
        let track: Vec<ResultRow> = (1..=n)
            .map(|f| {
                (x, y) = (x + random.range(-3.0, 3.0), y + random.range(-1.0, 1.0));
                let tlwh = Tlwh::new(x, y, 40.0 + random.range(-2.0, 2.0), 100.0 + random.range(-4.0, 4.0));
                ResultRow { frame: f, id: 1, tlwh }
            })
            .collect();
        let (t, values) = fit_inputs(&track, tau);
        // The largest entry cut off (that of the nearest pair beyond the cutoff) is not 0.
        let nearest_cut =
            t.iter().flat_map(|a| t.iter().map(move |b| a - b)).filter(|d| cut_off(*d, CUTOFF_SQUARED_DISTANCE));
        let largest = nearest_cut.map(|d| (-0.5 * (d * d)).exp()).fold(0.0, f64::max);
        assert!(largest > 1e-25, "{n} rows, tau {tau}: the largest entry cut off is {largest}");
        let (with, without) = (dense(&t, &values), dense_with_cutoff(&t, &values, f64::INFINITY));
        let moved = with.iter().flatten().zip(without.iter().flatten()).map(|(a, b)| (a - b).abs());
        let most = moved.fold(0.0, f64::max);
        assert!(most < 1e-4, "{n} rows, tau {tau}: the cutoff moved a mean by {most}");
    }
}

/// Inside rayon pools of 2, 3 and 4 threads, groups of tracks are smoothed in parallel, and
/// the rows are those of one thread bit for bit, in the same order, placed by frame or not.
#[test]
fn tracks_smoothed_in_parallel_equal_one_thread() {
    let mut random = mottrack_core::random::Random::new(44);
    let params = Gsi { interval: 20, tau: 10.0 };
    let bits = |rows: &[ResultRow]| -> Vec<(u32, u64, [u64; 4])> {
        rows.iter().map(|r| (r.frame, r.id, [r.tlwh.x, r.tlwh.y, r.tlwh.w, r.tlwh.h].map(f64::to_bits))).collect()
    };
    let mut split = 0;
    for case in 0..6 {
        // Tracks of up to 400 rows, some ids interleaved, so that the work is split.
        let mut rows = Vec::new();
        for id in 1..=4 + random.index(8) as u64 {
            let len = 20 + random.index(380);
            for mut r in random_track(&mut random, len) {
                r.id = if case % 2 == 1 { id * 7 % 5 + id } else { id };
                r.frame += random.index(100) as u32;
                rows.push(r);
            }
        }
        let (mut one, mut one_placed) = (Vec::new(), Vec::new());
        let placed = smooth_into(&rows, params, true, &mut one_placed);
        smooth_into(&rows, params, false, &mut one);
        let order = track_order(&rows);
        let tracks: Vec<&[usize]> = order.chunk_by(|&a, &b| rows[a].id == rows[b].id).collect();
        let sizes = sizes(&rows, &tracks, params);
        split += usize::from(Tracks { rows: &rows, tracks: &tracks, sizes: &sizes, params }.cost() >= SPLIT_COST);
        for threads in [2, 3, 4] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let (mut many, mut many_placed) = (Vec::new(), Vec::new());
            let placed_many = pool.install(|| smooth_into(&rows, params, true, &mut many_placed));
            pool.install(|| smooth_into(&rows, params, false, &mut many));
            assert_eq!(placed_many, placed, "case {case}, {threads} threads");
            assert_eq!(bits(&many), bits(&one), "case {case}, {threads} threads");
            assert_eq!(bits(&many_placed), bits(&one_placed), "case {case}, {threads} threads, by frame");
        }
    }
    assert!(split >= 3, "only {split} cases were split");
}

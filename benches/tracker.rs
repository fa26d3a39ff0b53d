//! Criterion benchmarks of the tracker's hot kernels: the appearance distances (tracks x
//! gallery samples x detections x 128), the assignment solvers, the Kalman filter, a
//! whole sequence when the shared MOT17 detections are present, and the baseline on
//! generated crowds of 20 and 200 people (`mottrack synth --crowd`, 100 frames: the growth
//! from 20 to 200; scripts/bench_crowd.sh times whole processes).

use criterion::{Criterion, criterion_group, criterion_main};
use mottrack_core::assignment::lapjv::{Lapjv, LapjvOptions};
use mottrack_core::assignment::munkres::Munkres;
use mottrack_core::assignment::{CostMatrix, Solver};
use mottrack_core::geometry::Xyah;
use mottrack_core::numeric::normalize;
use mottrack_track::{Gallery, KalmanState};
use std::hint::black_box;

/// A deterministic pseudo-random stream (SplitMix64) in [0, 1).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn features(count: usize, seed: &mut u64) -> Vec<Vec<f32>> {
    (0..count).map(|_| normalize(&(0..128).map(|_| uniform(seed) as f32 - 0.5).collect::<Vec<_>>())).collect()
}

fn appearance(c: &mut Criterion) {
    let mut seed = 1;
    let mut gallery = Gallery::new(128);
    for f in features(100, &mut seed) {
        gallery.extend(&f, 100);
    }
    let detections = features(20, &mut seed);
    c.bench_function("gallery 100 samples x 20 detections (128-d)", |b| {
        b.iter(|| {
            let mut total = 0.0;
            for d in &detections {
                total += gallery.min_cosine_distance(black_box(d)).unwrap_or(0.0);
            }
            total
        })
    });
    // The same scan over the galleries of 1, 16 and 200 tracks (100 samples each, one
    // detection per track, as in a 200-people crowd where a track gates about one
    // detection): 50 KB and 800 KB stay in this machine's 2 MB L2, 10 MB comes from L3. The
    // time per sample is the floor of the crowd's appearance stage.
    let mut group = c.benchmark_group("gallery scan working set (100 samples per track)");
    for tracks in [1usize, 16, 200] {
        let galleries: Vec<Gallery> = (0..tracks)
            .map(|_| {
                let mut g = Gallery::new(128);
                for f in features(100, &mut seed) {
                    g.extend(&f, 100);
                }
                g
            })
            .collect();
        let probe = &detections[0];
        group.throughput(criterion::Throughput::Elements(100 * tracks as u64));
        group.bench_function(format!("{tracks} tracks ({} KB)", tracks * 100 * 128 * 4 / 1000), |b| {
            b.iter(|| galleries.iter().map(|g| g.min_cosine_distance(black_box(probe)).unwrap_or(0.0)).sum::<f64>())
        });
    }
    group.finish();
}

fn assignment(c: &mut Criterion) {
    let mut seed = 2;
    for (rows, cols) in [(10, 10), (30, 40), (100, 100)] {
        let data: Vec<f64> = (0..rows * cols).map(|_| uniform(&mut seed)).collect();
        let cost = CostMatrix::from_row_major(rows, cols, data);
        let mut solver = Solver::new();
        c.bench_function(&format!("linear sum assignment {rows}x{cols}"), |b| {
            b.iter(|| solver.solve(black_box(&cost)).map(|p| p.len()).unwrap_or(0))
        });
        let mut lap = Lapjv::new();
        c.bench_function(&format!("lapjv extend_cost cost_limit=0.8 {rows}x{cols}"), |b| {
            b.iter(|| lap.solve(rows, cols, black_box(cost.as_slice()), LapjvOptions::limited(0.8)).map(|s| s.cost))
        });
        let mut munkres = Munkres::new();
        c.bench_function(&format!("munkres {rows}x{cols}"), |b| {
            b.iter(|| munkres.solve(rows, cols, black_box(cost.as_slice())).map(|p| p.len()))
        });
    }
}

fn kalman(c: &mut Criterion) {
    let z = Xyah { cx: 300.0, cy: 200.0, a: 0.4, h: 120.0 };
    c.bench_function("kalman predict + update + gating", |b| {
        let mut state = KalmanState::initiate(&z);
        b.iter(|| {
            state.predict();
            let d = state.gating_distance(black_box(&z));
            state.update(black_box(&z));
            d
        })
    });
}

fn whole_sequence(c: &mut Criterion) {
    let shared = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data"));
    let path = shared.join("detections/MOT17_train/MOT17-05-FRCNN.npy");
    if !path.is_file() {
        eprintln!("SKIPPED whole-sequence benchmark: {} not found", path.display());
        return;
    }
    // Float64 features too, for StrongSORT (the others ignore them).
    let file =
        mottrack_data::io::detections::DetectionFile::read_with_float64(&path, 837, 128).expect("valid detections");
    for name in ["baseline", "dice", "dice-memory", "strongsort"] {
        let config = mottrack_track::config::VariantConfig::built_in(name).expect("built-in").config;
        c.bench_function(&format!("track MOT17-05-FRCNN (837 frames) {name}"), |b| {
            b.iter(|| mottrack_track::track_sequence(&file, &config, |_| {}).unwrap().rows.len())
        });
    }
}

fn crowd(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("mottrack-bench-crowd-{}", std::process::id()));
    let mut group = c.benchmark_group("crowd baseline 100 frames");
    group.sample_size(10);
    for people in [20, 200] {
        let spec = mottrack_synth::crowd::CrowdSpec { people, frames: 100, seed: people as u64 };
        let crowd = mottrack_synth::crowd::generate(spec).expect("a valid crowd");
        let (_, npy) = crowd.files.iter().find(|(path, _)| path.extension().is_some_and(|e| e == "npy")).expect("npy");
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(format!("{}.npy", spec.name()));
        std::fs::write(&path, npy).expect("write npy");
        let file =
            mottrack_data::io::detections::DetectionFile::read(&path, spec.frames, 128).expect("valid detections");
        let config = mottrack_track::config::VariantConfig::built_in("baseline").expect("built-in").config;
        group.bench_function(format!("{people} people"), |b| {
            b.iter(|| mottrack_track::track_sequence(black_box(&file), &config, |_| {}).unwrap().rows.len())
        });
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, appearance, assignment, kalman, whole_sequence, crowd);
criterion_main!(benches);

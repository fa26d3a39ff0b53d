//! Criterion benchmarks of the evaluator on `../shared` data (skipped when absent):
//! the whole evaluation of the Deep SORT fork's MOT16 train results on one thread (the
//! issue's speed target), gt parsing, preprocessing and each metric family on MOT16-04.

use criterion::{Criterion, criterion_group, criterion_main};
use mottrack_data::mot::benchmark::Benchmark;
use mottrack_data::mot::parse;
use mottrack_eval::{EvalConfig, GroundTruth, Workspace, clear, hota, identity, prepare};
use std::hint::black_box;
use std::path::PathBuf;

fn shared() -> Option<PathBuf> {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared"));
    if path.join("data/MOT16/train").is_dir() && path.join("data/tracker-results/deepsort-fork-MOT16-train").is_dir() {
        Some(path)
    } else {
        eprintln!("skipping the eval benchmarks: ../shared/data is not available");
        None
    }
}

fn benchmarks(c: &mut Criterion) {
    let Some(shared) = shared() else { return };
    let mot_dir = shared.join("data/MOT16/train");
    let results = shared.join("data/tracker-results/deepsort-fork-MOT16-train");

    let config = EvalConfig::new(&mot_dir, &results);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    c.bench_function("eval deepsort-fork MOT16 train, HOTA+CLEAR+Identity, 1 thread", |b| {
        b.iter(|| black_box(pool.install(|| mottrack_eval::evaluate(&config)).unwrap()))
    });

    let name = "MOT16-04";
    let length = mottrack_data::mot::seqinfo::SeqInfo::read(&mot_dir.join(name)).unwrap().length;
    let gt_path = mot_dir.join(name).join("gt/gt.txt");
    let tracker_path = results.join(format!("{name}.txt"));
    c.bench_function("parse + check MOT16-04 gt", |b| {
        b.iter(|| black_box(GroundTruth::read(&gt_path, name, length, Benchmark::Mot16).unwrap()))
    });
    let gt = GroundTruth::read(&gt_path, name, length, Benchmark::Mot16).unwrap();
    let table = parse::read(&tracker_path, parse::FileKind::Tracker, name, length).unwrap();
    let mut work = Workspace::new();
    c.bench_function("preprocess MOT16-04 (distractors, relabel, IoU)", |b| {
        b.iter(|| black_box(prepare(&gt, &table, &tracker_path, &mut work).unwrap()))
    });
    let sequence = prepare(&gt, &table, &tracker_path, &mut work).unwrap();
    c.bench_function("HOTA MOT16-04", |b| b.iter(|| black_box(hota::evaluate(&sequence, work.matcher()).unwrap())));
    c.bench_function("CLEAR MOT16-04", |b| b.iter(|| black_box(clear::evaluate(&sequence, work.matcher()).unwrap())));
    c.bench_function("Identity MOT16-04", |b| {
        b.iter(|| black_box(identity::evaluate(&sequence, work.matcher().solver()).unwrap()))
    });
}

criterion_group! {
    name = eval;
    config = Criterion::default().sample_size(20);
    targets = benchmarks
}
criterion_main!(eval);

#!/usr/bin/env python3
"""Timings of the Python package against the CLI (docs/python.md; run in a venv with
mottrack installed, e.g. target/py-venv/bin/python scripts/bench_python.py):

- mottrack.evaluate on the 7 MOT16 train results of deepsort-fork-MOT16-train, in process
  (median of --runs, import excluded), and `mottrack eval` on the same;
- Tracker fed MOT17-05-FRCNN frame by frame (bytetrack, baseline): total time, time per
  frame, and the same run through `mottrack run --no-eval` (whole process).
"""

import argparse
import configparser
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import mottrack

repo = Path(__file__).resolve().parents[1]
shared = (repo / ".." / "shared").resolve()
parser = argparse.ArgumentParser()
parser.add_argument("--runs", type=int, default=7)
parser.add_argument("--bin", default=os.environ.get("MOTTRACK_BIN", str(repo / "target/release/mottrack")))
args = parser.parse_args()


def median_time(f, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times), max(times)


gt = shared / "data/MOT16/train"
results = shared / "data/tracker-results/deepsort-fork-MOT16-train"
mottrack.evaluate(gt, results)  # warm the page cache
med, lo, hi = median_time(lambda: mottrack.evaluate(gt, results), args.runs)
print(f"evaluate (7 MOT16 train seqs, all cores): median {med * 1e3:.1f} ms (min {lo * 1e3:.1f}, max {hi * 1e3:.1f}, {args.runs} runs)")
med1, lo1, hi1 = median_time(lambda: mottrack.evaluate(gt, results, threads=1), args.runs)
print(f"evaluate (threads=1): median {med1 * 1e3:.1f} ms (min {lo1 * 1e3:.1f}, max {hi1 * 1e3:.1f})")
cmd = [args.bin, "eval", "--quiet", "--mot-dir", str(gt), "--results", str(results)]
med, lo, hi = median_time(lambda: subprocess.run(cmd, check=True, capture_output=True), args.runs)
print(f"mottrack eval (process): median {med * 1e3:.1f} ms (min {lo * 1e3:.1f}, max {hi * 1e3:.1f})")

seq = "MOT17-05-FRCNN"
info = configparser.ConfigParser()
info.read(shared / "data/MOT17/train" / seq / "seqinfo.ini")
length = int(info["Sequence"]["seqLength"])
dets = np.load(shared / "data/detections/MOT17_train" / f"{seq}.npy")
order = np.argsort(dets[:, 0], kind="stable")
frames = dets[order, 0].astype(int)
bounds = np.searchsorted(frames, np.arange(1, length + 2))
per_frame = [dets[order[bounds[f - 1]:bounds[f]]] for f in range(1, length + 1)]
inputs = [(r[:, 2:6].copy(), r[:, 6].copy(), r[:, 7:].copy()) for r in per_frame]

for name in ["bytetrack", "baseline"]:
    def feed():
        tracker = mottrack.Tracker(name)
        use = tracker.needs_features
        for f, (boxes, scores, feats) in enumerate(inputs, start=1):
            tracker.update(f, boxes, scores, feats if use else None)
    med, lo, hi = median_time(feed, args.runs)
    with tempfile.TemporaryDirectory() as out:
        cmd = [args.bin, "run", "--quiet", "--mot-dir", str(shared / "data/MOT17/train"),
               "--detections", str(shared / "data/detections/MOT17_train"), "--seq", seq,
               "--variant", name, "--no-eval", "--force", "--out", out, "--threads", "1"]
        cli, clo, chi = median_time(lambda: subprocess.run(cmd, check=True, capture_output=True), args.runs)
    print(f"Tracker({name!r}) {length} frames: median {med * 1e3:.1f} ms = {med / length * 1e6:.1f} us/frame "
          f"(min {lo * 1e3:.1f}); mottrack run (process): median {cli * 1e3:.1f} ms (min {clo * 1e3:.1f}); "
          f"difference {(med - cli) / length * 1e6:+.1f} us/frame")

# The fixed cost of one update() call: empty frames (argument checks, the GIL released and
# taken back, the (0, 7) array), for a tracker that reads features and one that does not.
empty_boxes, empty_scores, empty_features = np.zeros((0, 4)), np.zeros(0), np.zeros((0, 128))
for name in ["sort", "baseline"]:
    calls = 20000

    def empty():
        tracker = mottrack.Tracker(name)
        for f in range(1, calls + 1):
            tracker.update(f, empty_boxes, empty_scores, empty_features)
    med, lo, hi = median_time(empty, 3)
    print(f"update() of an empty frame ({name}): {med / calls * 1e6:.2f} us per call (min {lo / calls * 1e6:.2f})")

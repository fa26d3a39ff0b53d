#!/usr/bin/env python3
"""In-process evaluation speed on the 7 MOT16 train results (deepsort-fork-MOT16-train),
import time excluded, RUNS interleaved rounds, medians and ratios (docs/python.md):

- mottrack.evaluate (all cores);
- mottrack.compat.trackeval: Evaluator(config).evaluate, TrackEval's default outputs
  (summary and detailed files) without printing or plots;
- PyPI trackeval (1.3.0) Evaluator.evaluate with the same config (serial, its default);
- motrics 0.3: load_motchallenge_gt + load_motchallenge + preprocess_motchallenge +
  evaluate per sequence;
- the GIL: two trackers (deepsort-fork, devkit-sample) evaluated with threads=1 each, by
  one Python thread one after the other and by two Python threads at once.

Run with a Python that has mottrack, trackeval and motrics installed, e.g.
    target/py-venv/bin/pip install trackeval==1.3.0 motrics==0.3.0
    target/py-venv/bin/python scripts/bench_python_eval.py --runs 5
Missing oracles are left out of the table (named on stderr).
"""

import argparse
import contextlib
import io
import os
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

import mottrack
import mottrack.compat.trackeval as compat

repo = Path(__file__).resolve().parents[1]
shared = (repo / ".." / "shared").resolve()
parser = argparse.ArgumentParser()
parser.add_argument("--runs", type=int, default=5)
args = parser.parse_args()

gt = shared / "data/MOT16/train"
results = shared / "data/tracker-results/deepsort-fork-MOT16-train"
other = shared / "data/tracker-results/devkit-sample-MOT16-train"
sequences = sorted(p.stem for p in results.glob("*.txt"))
work = Path(tempfile.mkdtemp())
(work / "trackers").mkdir()
(work / "trackers/deepsort-fork").symlink_to(results, target_is_directory=True)


def trackeval_run(module):
    eval_config = module.Evaluator.get_default_eval_config()
    eval_config.update(PRINT_RESULTS=False, PRINT_CONFIG=False, TIME_PROGRESS=False, PLOT_CURVES=False,
                       LOG_ON_ERROR=None)
    config = module.datasets.MotChallenge2DBox.get_default_dataset_config()
    config.update(GT_FOLDER=str(gt), TRACKERS_FOLDER=str(work / "trackers"), OUTPUT_FOLDER=str(work / module.__name__),
                  SKIP_SPLIT_FOL=True, TRACKER_SUB_FOLDER="", BENCHMARK="MOT16", PRINT_CONFIG=False,
                  SEQ_INFO={s: None for s in sequences})
    with contextlib.redirect_stdout(io.StringIO()):
        metrics = [module.metrics.HOTA(), module.metrics.CLEAR({"PRINT_CONFIG": False}),
                   module.metrics.Identity({"PRINT_CONFIG": False})]
        module.Evaluator(eval_config).evaluate([module.datasets.MotChallenge2DBox(config)], metrics)


contenders = {
    "mottrack.evaluate": lambda: mottrack.evaluate(gt, results),
    "compat.trackeval": lambda: trackeval_run(compat),
}
try:
    import trackeval

    contenders["trackeval 1.3.0"] = lambda: trackeval_run(trackeval)
except ImportError as err:
    print(f"bench_python_eval: no trackeval ({err})", file=sys.stderr)
try:
    import motrics

    def motrics_run():
        for s in sequences:
            truth = motrics.load_motchallenge_gt(gt / s / "gt/gt.txt")
            pred = motrics.load_motchallenge(results / f"{s}.txt")
            gi, gb, pi, pb = motrics.preprocess_motchallenge(truth, pred, benchmark="MOT16")
            motrics.evaluate(motrics.Frames(ids=gi, boxes=gb), motrics.Frames(ids=pi, boxes=pb))

    contenders["motrics 0.3.0"] = motrics_run
except ImportError as err:
    print(f"bench_python_eval: no motrics ({err})", file=sys.stderr)


def serial():
    mottrack.evaluate(gt, results, threads=1)
    mottrack.evaluate(gt, other, threads=1)


def two_threads():
    workers = [threading.Thread(target=mottrack.evaluate, args=(gt, r), kwargs={"threads": 1}) for r in [results, other]]
    for w in workers:
        w.start()
    for w in workers:
        w.join()


contenders["GIL: 2 trackers, 1 Python thread"] = serial
contenders["GIL: 2 trackers, 2 Python threads"] = two_threads

for f in contenders.values():  # warm up (page cache, imports inside)
    f()
times = {name: [] for name in contenders}
cpu = {name: [] for name in contenders}
for _ in range(args.runs):
    for name, f in contenders.items():
        start, start_cpu = time.perf_counter(), time.process_time()
        f()
        times[name].append(time.perf_counter() - start)
        cpu[name].append((time.process_time() - start_cpu) / times[name][-1])

print(f"{os.cpu_count()} cores, {args.runs} interleaved runs, medians (min-max):")
median = {name: statistics.median(t) for name, t in times.items()}
for name, t in times.items():
    print(f"  {name:36s} {median[name] * 1e3:9.1f} ms  ({min(t) * 1e3:.1f}-{max(t) * 1e3:.1f})  "
          f"CPU/wall {statistics.median(cpu[name]):.2f}")
base = median["mottrack.evaluate"]
for name in ["trackeval 1.3.0", "motrics 0.3.0"]:
    if name in median:
        print(f"  {name} / mottrack.evaluate = {median[name] / base:.1f}x")
print(f"  compat.trackeval / mottrack.evaluate = {median['compat.trackeval'] / base:.2f}")
ratio = median["GIL: 2 trackers, 2 Python threads"] / median["GIL: 2 trackers, 1 Python thread"]
print(f"  2 Python threads / 1 Python thread = {ratio:.2f} (load average {os.getloadavg()[0]:.1f} on "
      f"{os.cpu_count()} cores: other processes take cores the second thread would use)")

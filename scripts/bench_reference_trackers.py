#!/usr/bin/env python3
"""Whole-process time of botsort, botsort-reid and deepocsort against their Python references
(scripts/reference/botsort, scripts/reference/deepocsort) on MOT17-05-FRCNN with its camera
motion, RUNS rounds interleaved (each command once per round, in turn), after one warm-up
each. Each mottrack build runs right after a run of the Python reference (so with OLD,
Python runs twice a round). Wall time is a nanosecond clock around spawn and wait, CPU time
user + sys from wait4's rusage; every command starts after a sync, so none is timed flushing
another's writes. Prints medians and ratios; with OLD, also another mottrack build's.

usage: scripts/bench_reference_trackers.py PYTHON BOT_SORT DEEP_OC_SORT [RUNS] [OLD]
(PYTHON: the venv of scripts/reference/botsort/README.md; BOT_SORT, DEEP_OC_SORT: the
checkouts of the two READMEs; the mottrack timed is this checkout's target/release build)
"""
import os, statistics, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
shared = os.path.join(root, "..", "shared", "data")
py, botsort, deepocsort = sys.argv[1:4]
runs = int(sys.argv[4]) if len(sys.argv) > 4 else 5
old = sys.argv[5] if len(sys.argv) > 5 else None
seq = "MOT17-05-FRCNN"
work = tempfile.mkdtemp()
feed = ["--npy", f"{shared}/detections/MOT17_train/{seq}.npy", "--name", seq, "--frames", "837",
        "--cmc", f"{shared}/cmc/GMC-MOT17-05.txt", "--out", f"{work}/py.txt"]
driver = {"botsort": f"{root}/scripts/reference/botsort/run_botsort.py",
          "deepocsort": f"{root}/scripts/reference/deepocsort/run_deepocsort.py"}
commands = {
    ("python", "botsort"): [py, driver["botsort"], "--repo", botsort] + feed,
    ("python", "botsort-reid"): [py, driver["botsort"], "--repo", botsort] + feed + ["--with-reid"],
    ("python", "deepocsort"): [py, driver["deepocsort"], "--repo", deepocsort] + feed,
}
builds = [("mottrack", f"{root}/target/release/mottrack")] + ([("old", old)] if old else [])
for name, binary in builds:
    for variant in ["botsort", "botsort-reid", "deepocsort"]:
        commands[(name, variant)] = [binary, "--data", shared, "run", "--seq", seq, "--variant", variant,
                                     "--out", f"{work}/{name}", "--no-eval", "--quiet", "--force", "--threads", "1"]
env = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def once(command):
    # Written data of the previous command (the Python drivers do not flush theirs) would
    # otherwise be flushed by the next mottrack's fsync and timed as its own.
    os.sync()
    devnull = os.open(os.devnull, os.O_WRONLY)
    start = time.perf_counter_ns()
    pid = os.posix_spawn(command[0], command, env, file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1)])
    _, status, usage = os.wait4(pid, 0)
    wall = (time.perf_counter_ns() - start) / 1e9
    os.close(devnull)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("FAILED: " + " ".join(command))
    return wall, usage.ru_utime + usage.ru_stime


# Each round runs, per variant, the Python reference right before each build, so that every
# build is timed in the same state: right after a large process has exited.
order = [key for variant in ["botsort", "botsort-reid", "deepocsort"] for name, _ in builds
         for key in [("python", variant), (name, variant)]]
times = {key: [] for key in commands}
for key in commands:
    once(commands[key])
for _ in range(runs):
    for key in order:
        times[key].append(once(commands[key]))
for variant in ["botsort", "botsort-reid", "deepocsort"]:
    for i, what in enumerate(["wall", "cpu"]):
        p = statistics.median(t[i] for t in times[("python", variant)])
        line = f"{variant:13} {what:4} python {p:7.3f} s"
        for name, _ in builds:
            m = statistics.median(t[i] for t in times[(name, variant)])
            line += f"  {name} {m:7.4f} s ({p / m:4.0f}x)"
        print(line)

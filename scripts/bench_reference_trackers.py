#!/usr/bin/env python3
"""Whole-process time of botsort, botsort-reid and deepocsort against their Python references
(scripts/reference/botsort, scripts/reference/deepocsort) on MOT17-05-FRCNN with its camera
motion, RUNS rounds interleaved (each command once per round, in turn), after one warm-up
each. Each mottrack build runs right after a run of the Python reference (so with OLD,
Python runs twice a round). Wall time is a nanosecond clock around spawn and wait, CPU time
user + sys from wait4's rusage; every command starts after a sync, so none is timed flushing
another's writes. Prints medians and ratios; with OLD, also another mottrack build's.
With FLOOR=1 it also times, as further builds (each after a Python run of its own):
"floor", the same mottrack run with `--set detections.score_above=2`, which starts, plans,
maps and checks the `.npy`, reads the camera motion and writes an empty result, but keeps no
detection, so tracks nothing; "floor-tmpfs", the floor writing to /dev/shm (no disk flush);
and "start", `mottrack --version`. What 100x leaves for tracking is Python / 100 minus the floor.

usage: scripts/bench_reference_trackers.py PYTHON BOT_SORT DEEP_OC_SORT [RUNS] [OLD]
(PYTHON: the venv of scripts/reference/botsort/README.md; BOT_SORT, DEEP_OC_SORT: the
checkouts of the two READMEs; the mottrack timed is this checkout's target/release build)
"""
import os, shutil, statistics, sys, tempfile, time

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
mottrack = f"{root}/target/release/mottrack"
builds = [("mottrack", mottrack)] + ([("old", old)] if old else [])
if os.environ.get("FLOOR") == "1":
    builds += [("floor", mottrack), ("start", mottrack)]
    tmpfs = tempfile.mkdtemp(dir="/dev/shm") if os.path.isdir("/dev/shm") else None
    if tmpfs:
        builds.append(("floor-tmpfs", mottrack))
for name, binary in builds:
    for variant in ["botsort", "botsort-reid", "deepocsort"]:
        out = f"{tmpfs}/{name}" if name == "floor-tmpfs" else f"{work}/{name}"
        commands[(name, variant)] = [binary, "--data", shared, "run", "--seq", seq, "--variant", variant,
                                     "--out", out, "--no-eval", "--quiet", "--force", "--threads", "1"]
        if name.startswith("floor"):
            commands[(name, variant)] += ["--set", "detections.score_above=2"]
        if name == "start":
            commands[(name, variant)] = [binary, "--version"]
env = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def once(command, quiet=False):
    # Written data of the previous command (the Python drivers do not flush theirs) would
    # otherwise be flushed by the next mottrack's fsync and timed as its own.
    os.sync()
    devnull = os.open(os.devnull, os.O_WRONLY)
    start = time.perf_counter_ns()
    # The floor warns (on standard error) that it keeps no detection.
    actions = [(os.POSIX_SPAWN_DUP2, devnull, 1)] + ([(os.POSIX_SPAWN_DUP2, devnull, 2)] if quiet else [])
    pid = os.posix_spawn(command[0], command, env, file_actions=actions)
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
    once(commands[key], key[0].startswith("floor"))
for _ in range(runs):
    for key in order:
        times[key].append(once(commands[key], key[0].startswith("floor")))
for variant in ["botsort", "botsort-reid", "deepocsort"]:
    for i, what in enumerate(["wall", "cpu"]):
        p = statistics.median(t[i] for t in times[("python", variant)])
        print(f"{variant:13} {what:4} python      {p:8.3f} s")
        for name, _ in builds:
            m = statistics.median(t[i] for t in times[(name, variant)])
            print(f"{variant:13} {what:4} {name:11} {1e3 * m:8.2f} ms ({p / m:4.0f}x)")
if any(name == "floor" for name, _ in builds):
    # Wall times: what tracking takes now (the run minus the floor) against what 100x leaves.
    for variant in ["botsort", "botsort-reid", "deepocsort"]:
        wall = {name: statistics.median(t[0] for t in times[(name, variant)]) for name in ["python", "mottrack", "floor"]}
        print(f"{variant:13} tracking {1e3 * (wall['mottrack'] - wall['floor']):5.1f} ms now, "
              f"{1e3 * (wall['python'] / 100 - wall['floor']):5.1f} ms left by 100x of Python")
if os.environ.get("FLOOR") == "1" and tmpfs:
    shutil.rmtree(tmpfs, ignore_errors=True)

#!/usr/bin/env python3
"""Whole-process time of botsort, botsort-reid and deepocsort against their Python references
(scripts/reference/botsort, scripts/reference/deepocsort) on MOT17-05-FRCNN with its camera
motion, RUNS rounds interleaved (each command once per round, in turn), after one warm-up
each. Each mottrack build runs right after a run of the Python reference (so with OLD,
Python runs twice a round). Wall time is a nanosecond clock around spawn and wait, CPU time
user + sys from wait4's rusage; every command starts after a sync, so none is timed flushing
another's writes. Prints the rounds and load, medians and ratios; with OLD, also another
mottrack build's.

With FLOOR=1 it also times, as further builds (each after a Python run of its own):
"floor", the same mottrack run with `--set detections.score_above=2`, which starts, plans,
maps and checks the `.npy`, reads the camera motion and writes an empty result, but keeps no
detection, so tracks nothing; "floor-tmpfs", the floor writing to /dev/shm (skipped where
there is none); and "start", `mottrack --version`. Then it prints, in wall time, what
tracking takes (the run minus the floor) and what 100x leaves for it (Python / 100 minus
the floor).

usage: [FLOOR=1] scripts/bench_reference_trackers.py PYTHON BOT_SORT DEEP_OC_SORT [RUNS] [OLD]
(PYTHON: the venv of scripts/reference/botsort/README.md; BOT_SORT, DEEP_OC_SORT: the
checkouts of the two READMEs; the mottrack timed is this checkout's target/release build)
"""
import atexit, os, shutil, statistics, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
shared = os.path.join(root, "..", "shared", "data")
py, botsort, deepocsort = sys.argv[1:4]
runs = int(sys.argv[4]) if len(sys.argv) > 4 else 5
old = sys.argv[5] if len(sys.argv) > 5 else None
floor = os.environ.get("FLOOR") == "1"
seq = "MOT17-05-FRCNN"
variants = ["botsort", "botsort-reid", "deepocsort"]


def temporary_folder(**where):
    folder = tempfile.mkdtemp(**where)
    atexit.register(shutil.rmtree, folder, True)
    return folder


work = temporary_folder()
tmpfs = temporary_folder(dir="/dev/shm") if floor and os.path.isdir("/dev/shm") else None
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
if floor:
    builds += [("floor", mottrack)] + ([("floor-tmpfs", mottrack)] if tmpfs else []) + [("start", mottrack)]
for name, binary in builds:
    for variant in variants:
        if name == "start":
            commands[(name, variant)] = [binary, "--version"]
            continue
        out = f"{tmpfs}/{name}" if name == "floor-tmpfs" else f"{work}/{name}"
        commands[(name, variant)] = [binary, "--data", shared, "run", "--seq", seq, "--variant", variant,
                                     "--out", out, "--no-eval", "--quiet", "--force", "--threads", "1"]
        if name.startswith("floor"):
            commands[(name, variant)] += ["--set", "detections.score_above=2"]
env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
errors = f"{work}/stderr.txt"


def once(key):
    command = commands[key]
    # Written data of the previous command (the Python drivers do not flush theirs) would
    # otherwise be flushed by the next mottrack's fsync and timed as its own.
    os.sync()
    devnull = os.open(os.devnull, os.O_WRONLY)
    actions = [(os.POSIX_SPAWN_DUP2, devnull, 1)]
    # The floor warns, on standard error, that it keeps no detection: kept aside, and shown
    # if the command fails.
    quiet = key[0].startswith("floor")
    if quiet:
        error_file = os.open(errors, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        actions.append((os.POSIX_SPAWN_DUP2, error_file, 2))
    start = time.perf_counter_ns()
    pid = os.posix_spawn(command[0], command, env, file_actions=actions)
    _, status, usage = os.wait4(pid, 0)
    wall = (time.perf_counter_ns() - start) / 1e9
    os.close(devnull)
    if quiet:
        os.close(error_file)
    if os.waitstatus_to_exitcode(status) != 0:
        if quiet:
            sys.stderr.write(open(errors).read())
        sys.exit("FAILED: " + " ".join(command))
    return wall, usage.ru_utime + usage.ru_stime


def load():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


print(f"{runs} rounds; load average at the start {load()}")
# Each round runs, per variant, the Python reference right before each build, so that every
# build is timed in the same state: right after a large process has exited.
order = [key for variant in variants for name, _ in builds for key in [("python", variant), (name, variant)]]
times = {key: [] for key in commands}
for key in commands:
    once(key)
for _ in range(runs):
    for key in order:
        times[key].append(once(key))
print(f"load average at the end {load()}")
for variant in variants:
    for i, what in enumerate(["wall", "cpu"]):
        p = statistics.median(t[i] for t in times[("python", variant)])
        print(f"{variant:13} {what:4} python      {p:8.3f} s")
        for name, _ in builds:
            m = statistics.median(t[i] for t in times[(name, variant)])
            print(f"{variant:13} {what:4} {name:11} {1e3 * m:8.2f} ms ({p / m:4.0f}x)")
if floor:
    for variant in variants:
        wall = {name: statistics.median(t[0] for t in times[(name, variant)])
                for name in ["python", "mottrack", "floor"]}
        print(f"{variant:13} wall tracking {1e3 * (wall['mottrack'] - wall['floor']):5.1f} ms now, "
              f"{1e3 * (wall['python'] / 100 - wall['floor']):5.1f} ms left by 100x of Python")

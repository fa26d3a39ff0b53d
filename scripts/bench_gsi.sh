#!/usr/bin/env bash
# Whole-process time of `mottrack postprocess` with GSI against StrongSORT's GSI.py (run_gsi.py)
# on the strongsort result file of MOT17-05-FRCNN, interleaved, ROUNDS rounds; prints the
# median wall (perf_counter_ns around posix_spawn + wait4) and CPU (user + sys of wait4's
# rusage) milliseconds of each command and each one's ratio to Python. Extra mottrack
# binaries (e.g. an older build) are timed in the same rounds, each right after a Python run.
# usage: [THREADS=N] scripts/bench_gsi.sh PYTHON STRONGSORT_CHECKOUT [ROUNDS] [OTHER_MOTTRACK...]
# (PYTHON: the venv of scripts/reference/gsi/README.md; THREADS: postprocess's --threads,
# default 1, 0 for one per core)
set -euo pipefail
py=$1; strongsort=$2; rounds=${3:-11}; shift $(($# < 3 ? $# : 3))
root=$(cd "$(dirname "$0")/.." && pwd)
shared=$root/../shared/data
bin=$root/target/release/mottrack
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seq=MOT17-05-FRCNN
"$bin" --data "$shared" run --seq $seq --variant strongsort --out "$work/ss" --no-eval --quiet --threads 1
post="--data $shared postprocess --results $work/ss/strongsort --seq $seq --variant strongsort --set postprocess.smoothing=gsi --out $work/rs --quiet --force --threads ${THREADS:-1}"
commands=("python=env OPENBLAS_NUM_THREADS=1 $py $root/scripts/reference/gsi/run_gsi.py --repo $strongsort --in $work/ss/strongsort/$seq.txt --out $work/gsi.txt"
  "mottrack=$bin $post")
python=${commands[0]}
# Every mottrack build runs right after a run of the Python reference, in the same state.
n=0
for other in "$@"; do n=$((n + 1)); commands+=("$python" "other$n-$(basename "$other")=$other $post"); done
python3 - "$rounds" "${commands[@]}" <<'PY'
import os, shutil, statistics, sys, time
rounds, commands = int(sys.argv[1]), [c.split("=", 1) for c in sys.argv[2:]]
times = {name: ([], []) for name, _ in commands}  # Python's: all its runs
null = os.open(os.devnull, os.O_WRONLY)
for round in range(rounds + 1):
    for name, command in commands:
        argv = command.split()
        argv[0] = shutil.which(argv[0]) or argv[0]
        # The previous command's unflushed output would be flushed by this one's fsync.
        os.sync()
        start = time.perf_counter_ns()
        pid = os.posix_spawn(argv[0], argv, os.environ, file_actions=[(os.POSIX_SPAWN_DUP2, null, 1)])
        _, status, usage = os.wait4(pid, 0)
        wall = (time.perf_counter_ns() - start) / 1e6
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"{name} failed: {command}")
        if round == 0:
            continue  # warm-up
        times[name][0].append(wall)
        times[name][1].append((usage.ru_utime + usage.ru_stime) * 1e3)
python_wall, python_cpu = (statistics.median(v) for v in times["python"])
for name, (wall, cpu) in times.items():
    wall, cpu = statistics.median(wall), statistics.median(cpu)
    print(f"{name:12} wall {wall:9.2f} ms ({python_wall / wall:6.1f}x)  cpu {cpu:9.2f} ms ({python_cpu / cpu:6.1f}x)")
PY

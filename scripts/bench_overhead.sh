#!/usr/bin/env bash
# The fixed cost of a whole `mottrack run` process against its tracking: `--version`, then
# `run --threads 1 --no-eval --force` of sort, botsort, botsort-reid and deepocsort on
# MOT17-05-FRCNN (its Deep SORT features and camera motion in ../shared/data), RUNS rounds
# interleaved, each binary in turn within a round. A python3 driver spawns each process and
# takes its wall time (a nanosecond clock around spawn and wait) and its CPU time (user + sys
# from wait4's rusage, microseconds). Prints per binary and command the median and the
# minimum (the figure least moved by other load) of both, and with OLD set the median of the
# per-round ratios new/old (< 1: faster now); the result files are compared byte for byte.
# INSTR=1 adds callgrind's instruction count (one run each; it does not depend on the load).
# LONG=1 adds two longer runs at --threads 2, a quarter of the rounds: sort, bytetrack and
# ocsort on every MOT16 train sequence, and every variant on the three MOT17 sequences with
# features (the fixed cost must not be bought with the cost of a long run).
# Usage: [OLD=/path/to/other/mottrack] [NEW=/path/to/mottrack] [INSTR=1] [LONG=1] scripts/bench_overhead.sh [RUNS]
# (default 31 rounds; without NEW, this checkout's release build, built first)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-31}
shared=../shared/data
[ -d "$shared" ] || { echo "needs $shared" >&2; exit 1; }
new=${NEW:-target/release/mottrack}
[ -n "${NEW:-}" ] || cargo build --release --quiet
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$runs" "$shared" "$work" "${LONG:-0}" "$new" ${OLD:+"$OLD"} <<'EOF'
import filecmp, os, statistics, sys, time
runs, shared, work, long, bins = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4] == "1", sys.argv[5:]
seq = "MOT17-05-FRCNN"
names = ["version", "sort", "botsort", "botsort-reid", "deepocsort"] + (["long-mot16", "long-mot17"] if long else [])
def command(b, name):
    if name == "version":
        return [bins[b], "--version"]
    if name == "long-mot16":
        return [bins[b], "--data", shared, "run", "--benchmark", "MOT16", "--variant", "sort,bytetrack,ocsort",
                "--out", f"{work}/long{b}", "--no-eval", "--quiet", "--force", "--threads", "2"]
    if name == "long-mot17":
        return [bins[b], "--data", shared, "run", "--seq", "MOT17-05-FRCNN,MOT17-09-FRCNN,MOT17-09-SDP",
                "--variant", "all", "--out", f"{work}/long{b}", "--no-eval", "--quiet", "--force", "--threads", "2"]
    return [bins[b], "--data", shared, "run", "--seq", seq, "--variant", name, "--out", f"{work}/out{b}",
            "--no-eval", "--quiet", "--force", "--threads", "1"]
def once(b, name):
    devnull = os.open(os.devnull, os.O_WRONLY)
    start = time.perf_counter_ns()
    pid = os.posix_spawn(command(b, name)[0], command(b, name), os.environ,
                         file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1), (os.POSIX_SPAWN_DUP2, devnull, 2)])
    _, status, usage = os.wait4(pid, 0)
    wall = (time.perf_counter_ns() - start) / 1e6
    os.close(devnull)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"FAILED: {' '.join(command(b, name))}")
    return wall, (usage.ru_utime + usage.ru_stime) * 1e3
times = {(b, n): [] for b in range(len(bins)) for n in names}
for b in range(len(bins)):
    for n in names:
        once(b, n)  # warm-up
for k in range(runs):
    for n in names:
        if n.startswith("long") and k % 4:
            continue
        for b in range(len(bins)):
            times[(b, n)].append(once(b, n))
print(f"{'command':13} {'bin':4} {'wall ms':>8} {'CPU ms':>8} {'min wall':>9} {'min CPU':>8} {'wall/old':>9} {'CPU/old':>8}")
for n in names:
    for b in range(len(bins)):
        wall = [t[0] for t in times[(b, n)]]
        cpu = [t[1] for t in times[(b, n)]]
        ratios = ["", ""]
        if b == 0 and len(bins) == 2:
            pairs = list(zip(times[(0, n)], times[(1, n)]))
            ratios = [f"{statistics.median(a[0] / o[0] for a, o in pairs):.3f}",
                      f"{statistics.median(a[1] / o[1] for a, o in pairs if o[1] > 0):.3f}"]
        print(f"{n:13} {'new' if b == 0 else 'old':4} {statistics.median(wall):8.2f} {statistics.median(cpu):8.2f} "
              f"{min(wall):9.2f} {min(cpu):8.2f} {ratios[0]:>9} {ratios[1]:>8}")
if len(bins) == 2:
    for n in names[1:5]:
        if not filecmp.cmp(f"{work}/out0/{n}/{seq}.txt", f"{work}/out1/{n}/{seq}.txt", shallow=False):
            sys.exit(f"DIFFERENT: {n}/{seq}.txt")
    if long:
        for root, _, files in os.walk(f"{work}/long0"):
            for f in files:
                mine = os.path.join(root, f)
                if not filecmp.cmp(mine, mine.replace("/long0", "/long1", 1), shallow=False):
                    sys.exit(f"DIFFERENT: {mine}")
    print("result files byte-identical between the two binaries")
EOF
if [ "${INSTR:-0}" = 1 ]; then
    for bin in "$new" ${OLD:+"$OLD"}; do
        for n in version sort botsort botsort-reid deepocsort; do
            if [ $n = version ]; then args=(--version); else
                args=(--data "$shared" run --seq MOT17-05-FRCNN --variant $n --out "$work/cg" --no-eval --quiet --force --threads 1)
            fi
            valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" "${args[@]}" >/dev/null 2>"$work/cg.log"
            printf 'instructions %-13s %-4s %8.1f M\n' "$n" "$([ "$bin" = "$new" ] && echo new || echo old)" \
                "$(awk '/Collected/ {print $4 / 1e6}' "$work/cg.log")"
        done
    done
fi

#!/usr/bin/env bash
# Crowd growth benchmark: generates CROWD-K (K people in every frame, 300 frames, seed K) with
# `mottrack synth --crowd`, then times whole `mottrack run --variant baseline --threads 1`
# processes on each: median of RUNS runs of the wall time and of the CPU time (user + sys, the
# fair figure on a loaded machine; bash's `time`, millisecond resolution), the peak RSS
# (/usr/bin/time), and the growth against the first K.
# Usage: scripts/bench_crowd.sh [RUNS] [K...]      (default 5 runs, K = 20 50 100 200)
#   BIN=/path/to/other/mottrack scripts/bench_crowd.sh   times another build (e.g. an older
#   commit's) on the same inputs; the inputs are always made by this checkout's binary.
#   FRAMES=N changes the sequence length (default 300).
#   INSTR=1 also counts the instructions of one run under valgrind's callgrind (load-independent,
#   the figure to compare on a busy machine) and their growth against the first K.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
shift || true
crowds=${*:-20 50 100 200}
frames=${FRAMES:-300}
cargo build --release --quiet
gen=target/release/mottrack
bin=${BIN:-$gen}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

echo "binary: $bin; $frames frames; median of $runs runs; one thread, whole process"
printf '%8s %10s %10s %12s %10s %10s %10s' people "wall s" "cpu s" "cpu ms/frame" "peak MB" "wall x" "cpu x"
[ -n "${INSTR:-}" ] && printf ' %12s %8s' "M instr" "instr x"
echo
first_wall="" first_cpu="" first_instr=""
for k in $crowds; do
    "$gen" synth --crowd "$k" --frames "$frames" --seed "$k" --out "$work/data" --force >/dev/null
    for _ in $(seq "$runs"); do
        TIMEFORMAT='%3R %3U %3S'
        { time /usr/bin/time -f '%M' -o "$work/rss" "$bin" run --mot-dir "$work/data/train" \
            --detections "$work/data/detections" --seq "CROWD-$k" --variant baseline --threads 1 \
            --quiet --no-eval --out "$work/out" >/dev/null 2>&1; } 2>"$work/time"
        echo "$(cat "$work/time") $(cat "$work/rss")"
    done >"$work/times"
    wall=$(awk '{print $1}' "$work/times" | median)
    cpu=$(awk '{print $2 + $3}' "$work/times" | median)
    rss=$(awk '{print $4 / 1024}' "$work/times" | median)
    first_wall=${first_wall:-$wall} first_cpu=${first_cpu:-$cpu}
    printf '%8s %10.3f %10.3f %12.3f %10.1f %10.2f %10.2f' "$k" "$wall" "$cpu" \
        "$(awk -v c="$cpu" -v f="$frames" 'BEGIN {print 1000 * c / f}')" "$rss" \
        "$(awk -v a="$wall" -v b="$first_wall" 'BEGIN {print a / b}')" \
        "$(awk -v a="$cpu" -v b="$first_cpu" 'BEGIN {print a / b}')"
    if [ -n "${INSTR:-}" ]; then
        valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" run --mot-dir "$work/data/train" \
            --detections "$work/data/detections" --seq "CROWD-$k" --variant baseline --threads 1 \
            --quiet --no-eval --out "$work/out" 2>"$work/cg" >/dev/null
        instr=$(awk '/Collected/ {print $NF / 1e6}' "$work/cg")
        first_instr=${first_instr:-$instr}
        printf ' %12.1f %8.2f' "$instr" "$(awk -v a="$instr" -v b="$first_instr" 'BEGIN {print a / b}')"
    fi
    echo
done

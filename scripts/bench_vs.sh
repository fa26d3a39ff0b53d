#!/usr/bin/env bash
# Paired, interleaved whole-process timings of this checkout's mottrack against another build
# (e.g. an older commit's) on three workloads: the bundled run (all built-in trackers), eval of
# the 7 MOT16 train results of a Deep SORT fork (../shared), and a CROWD-200 run (baseline, one
# thread; the crowd is made by this checkout's `synth --crowd`). Runs A B A B ...; prints each
# side's median wall seconds and the median of the per-pair ratios new/old (< 1: faster now).
# Usage: OLD=/path/to/old/mottrack scripts/bench_vs.sh [PAIRS]     (default 11 pairs)
set -euo pipefail
cd "$(dirname "$0")/.."
pairs=${1:-11}
old=${OLD:?set OLD to the mottrack binary of the other build}
cargo build --release --quiet
new=target/release/mottrack
shared=../shared/data
[ -d "$shared" ] || { echo "needs $shared" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$new" synth --crowd 200 --frames 300 --seed 200 --out "$work/crowd" --force >/dev/null

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
wall() { # out-dir command... ; prints wall seconds of one run
    local start end
    start=$(date +%s.%N); "$@" >/dev/null 2>&1 || { echo "FAILED: $*" >&2; exit 1; }; end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN {printf "%.4f\n", b - a}'
}
bench() { # name, then the arguments (the literal OUT is replaced by a per-binary folder)
    local name=$1; shift
    : >"$work/a"; : >"$work/b"; : >"$work/r"
    for _ in $(seq "$pairs"); do
        a=$(wall "$new" "${@//OUT/$work/out-new}")
        b=$(wall "$old" "${@//OUT/$work/out-old}")
        echo "$a" >>"$work/a"; echo "$b" >>"$work/b"
        awk -v a="$a" -v b="$b" 'BEGIN {printf "%.4f\n", a / b}' >>"$work/r"
    done
    printf '%-34s %10s %10s %12s\n' "$name" "$(median <"$work/a")" "$(median <"$work/b")" "$(median <"$work/r")"
}
printf '%-34s %10s %10s %12s\n' "workload ($pairs pairs)" "new s" "old s" "new/old"
bench "bundled run (7 trackers)" run --out OUT --quiet
bench "eval, 7 MOT16 train results" eval --mot-dir "$shared/MOT16/train" \
    --results "$shared/tracker-results/deepsort-fork-MOT16-train" --benchmark MOT16 --quiet
bench "CROWD-200 run, baseline, 1 thread" run --mot-dir "$work/crowd/train" \
    --detections "$work/crowd/detections" --seq CROWD-200 --variant baseline --threads 1 \
    --quiet --no-eval --out OUT

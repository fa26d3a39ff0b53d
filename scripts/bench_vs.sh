#!/usr/bin/env bash
# Paired, interleaved whole-process timings of this checkout's mottrack against another build
# (e.g. an older commit's) on three workloads: the bundled run (all built-in trackers), eval of
# the 7 MOT16 train results of a Deep SORT fork (../shared), and a CROWD-200 run (baseline, one
# thread; the crowd is made by this checkout's `synth --crowd`). Runs A B A B ...; prints each
# side's median wall and CPU (user + sys, /usr/bin/time) seconds and the medians of the per-pair
# ratios new/old (< 1: faster now). The bundled run runs VARIANTS (default: the seven built-ins
# of 49aac7c), so both builds do the same work.
# Usage: OLD=/path/to/old/mottrack scripts/bench_vs.sh [PAIRS]     (default 11 pairs)
set -euo pipefail
cd "$(dirname "$0")/.."
pairs=${1:-11}
old=${OLD:?set OLD to the mottrack binary of the other build}
variants=${VARIANTS:-baseline,dice,dice-memory,sort,bytetrack,ocsort,strongsort}
cargo build --release --quiet
new=target/release/mottrack
shared=../shared/data
[ -d "$shared" ] || { echo "needs $shared" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$new" synth --crowd 200 --frames 300 --seed 200 --out "$work/crowd" --force >/dev/null

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
timed() { # command... ; prints "wall cpu" seconds of one run
    /usr/bin/time -o "$work/t" -f '%e %U %S' "$@" >/dev/null 2>&1 || { echo "FAILED: $*" >&2; exit 1; }
    awk '{printf "%.4f %.4f\n", $1, $2 + $3}' "$work/t"
}
bench() { # name, then the arguments (the literal OUT is replaced by a per-binary folder)
    local name=$1; shift
    : >"$work/a"; : >"$work/b"
    for _ in $(seq "$pairs"); do
        timed "$new" "${@//OUT/$work/out-new}" >>"$work/a"
        timed "$old" "${@//OUT/$work/out-old}" >>"$work/b"
    done
    paste -d' ' "$work/a" "$work/b" >"$work/p"
    printf '%-34s %8s %8s %8s %8s %8s %8s\n' "$name" \
        "$(cut -d' ' -f1 "$work/a" | median)" "$(cut -d' ' -f1 "$work/b" | median)" \
        "$(awk '{printf "%.3f\n", $1 / $3}' "$work/p" | median)" \
        "$(cut -d' ' -f2 "$work/a" | median)" "$(cut -d' ' -f2 "$work/b" | median)" \
        "$(awk '$4 > 0 {printf "%.3f\n", $2 / $4}' "$work/p" | median)"
}
printf '%-34s %8s %8s %8s %8s %8s %8s\n' "workload ($pairs pairs)" "new wall" "old wall" "ratio" "new cpu" "old cpu" "ratio"
bench "bundled run (7 trackers)" run --variant "$variants" --out OUT --quiet
bench "eval, 7 MOT16 train results" eval --mot-dir "$shared/MOT16/train" \
    --results "$shared/tracker-results/deepsort-fork-MOT16-train" --benchmark MOT16 --quiet
bench "CROWD-200 run, baseline, 1 thread" run --mot-dir "$work/crowd/train" \
    --detections "$work/crowd/detections" --seq CROWD-200 --variant baseline --threads 1 \
    --quiet --no-eval --out OUT

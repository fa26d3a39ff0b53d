#!/usr/bin/env bash
# Both cores: every built-in tracker on (a) the bundled benchmark and (b) three crowd
# sequences (`mottrack synth --crowd K --frames 300 --seed K`, K = 50, 100, 200), whole
# `mottrack run --no-eval` processes with --threads 1 and --threads 2 in turn (A B A B ...):
# median wall time of each, the speed-up, and a byte comparison of the two result folders.
# Usage: scripts/bench_threads.sh [RUNS]     (default 7)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-7}
cargo build --release --quiet
bin=$PWD/target/release/mottrack
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/crowd/train" "$work/crowd/det"
for k in 50 100 200; do
    "$bin" synth --crowd "$k" --frames 300 --seed "$k" --out "$work/c$k" -q
    mv "$work/c$k/train/CROWD-$k" "$work/crowd/train/"
    mv "$work/c$k/detections/CROWD-$k.npy" "$work/crowd/det/"
done
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
# bench NAME ARGS...: prints the medians, the ratio and whether the outputs are identical.
bench() {
    local name=$1; shift
    : >"$work/t1"; : >"$work/t2"
    for _ in $(seq "$runs"); do
        for t in 1 2; do
            start=$(date +%s.%N)
            "$bin" run "$@" --threads "$t" --quiet --no-eval --out "$work/out$t" >/dev/null
            end=$(date +%s.%N)
            echo "$end - $start" | bc -l >>"$work/t$t"
        done
    done
    one=$(median <"$work/t1"); two=$(median <"$work/t2")
    same=$(diff -r -x .mottrack.lock "$work/out1" "$work/out2" >/dev/null && echo identical || echo DIFFERENT)
    printf '%-40s threads 1: %6.3f s  threads 2: %6.3f s  speed-up %4.2fx  files %s\n' \
        "$name" "$one" "$two" "$(echo "$one / $two" | bc -l)" "$same"
    rm -rf "$work/out1" "$work/out2"
}
echo "median of $runs runs, whole process, every built-in tracker"
bench "bundled benchmark (data/synth)"
bench "crowds of 50, 100, 200 (300 frames)" --mot-dir "$work/crowd/train" --detections "$work/crowd/det"

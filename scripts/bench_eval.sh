#!/usr/bin/env bash
# Times the whole `mottrack eval` process (release build, one thread) on the Deep SORT
# fork's MOT16 train results with HOTA + CLEAR + Identity, and compares the median with
# TrackEval's 3.4 s on one core. Usage: scripts/bench_eval.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-21}"
shared="../shared"
mot_dir="$shared/data/MOT16/train"
results="$shared/data/tracker-results/deepsort-fork-MOT16-train"
trackeval_seconds=3.4
if [[ ! -d "$mot_dir" || ! -d "$results" ]]; then
    echo "skipping: $mot_dir or $results is not available" >&2
    exit 0
fi
cargo build --release --quiet --bin mottrack
binary=target/release/mottrack
command=("$binary" eval --mot-dir "$mot_dir" --results "$results" --metrics hota,clear,identity --threads 1 --quiet)
"${command[@]}" > /dev/null  # warm the page cache
times=()
for _ in $(seq "$runs"); do
    start=$(date +%s.%N)
    "${command[@]}" > /dev/null
    end=$(date +%s.%N)
    times+=("$(echo "$end - $start" | bc -l)")
done
sorted=$(printf '%s\n' "${times[@]}" | sort -g)
median=$(echo "$sorted" | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}')
best=$(echo "$sorted" | head -n 1)
printf 'command: %s\n' "${command[*]}"
printf 'runs: %d  median: %.4f s  best: %.4f s\n' "$runs" "$median" "$best"
printf 'TrackEval: %.1f s  speed-up (median): %.1fx  (best): %.1fx\n' "$trackeval_seconds" \
    "$(echo "$trackeval_seconds / $median" | bc -l)" "$(echo "$trackeval_seconds / $best" | bc -l)"

#!/usr/bin/env bash
# Times whole `mottrack run` processes (median of N runs) on the real MOT17 sequences with
# Deep SORT features in ../shared, one variant on one thread and all variants on two.
# Usage: scripts/bench_run.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-11}
shared=../shared/data
[ -d "$shared" ] || { echo "SKIPPED: $shared not found"; exit 0; }
cargo build --release --quiet
bin=target/release/mottrack
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_runs() { # command... ; prints the median wall seconds
    for _ in $(seq "$runs"); do
        start=$(date +%s.%N); "$@" >/dev/null 2>&1; end=$(date +%s.%N)
        awk -v a="$start" -v b="$end" 'BEGIN {print b - a}'
    done | median
}

train="--mot-dir $shared/MOT17/train --detections $shared/detections/MOT17_train"
test="--mot-dir $shared/MOT17/test --detections $shared/detections/MOT17_test"
printf '%-55s %10s %10s\n' "run" "median s" "frames/s"
for seq in MOT17-05-FRCNN MOT17-09-FRCNN MOT17-09-SDP; do
    frames=$(grep -i seqLength "$shared/MOT17/train/$seq/seqinfo.ini" | cut -d= -f2 | tr -d '\r ')
    t=$(time_runs $bin run $train --seq $seq --variant baseline --threads 1 --quiet --no-eval --out "$out")
    printf '%-55s %10.4f %10.0f\n' "baseline, 1 thread, $seq" "$t" "$(awk -v t="$t" -v f="$frames" 'BEGIN {print f / t}')"
done
t=$(time_runs $bin run $test --seq MOT17-01-DPM --variant baseline --threads 1 --quiet --no-eval --out "$out")
printf '%-55s %10.4f %10.0f\n' "baseline, 1 thread, MOT17-01-DPM" "$t" "$(awk -v t="$t" 'BEGIN {print 450 / t}')"
t=$(time_runs $bin run $train --seq MOT17-05-FRCNN --seq MOT17-09-FRCNN --seq MOT17-09-SDP --threads 2 --quiet --no-eval --out "$out")
printf '%-55s %10.4f %10.0f\n' "3 variants x 3 train seqs, 2 threads" "$t" "$(awk -v t="$t" 'BEGIN {print 3 * 1887 / t}')"

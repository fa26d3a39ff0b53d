#!/usr/bin/env bash
# The evaluator at MOT20 scale: a crowd of 200 people in every frame (`mottrack synth --crowd
# 200 --seed 3000`), 3000 frames (600 000 gt boxes) and 1/10 of it (300 frames, the same first
# frames), tracked by baseline, dice and dice-memory; then the whole `mottrack eval
# --benchmark MOT20 --threads 1` process on the three trackers at both sizes: median of RUNS
# runs of wall and CPU time (user + sys, bash `time`) and peak RSS (/usr/bin/time), and the
# growth from 1/10 to full size (1.00 = linear).
# With TRACKEVAL_PYTHON=/path/to/python (a Python with the PyPI `trackeval` package, e.g. a
# venv with `pip install trackeval`), the same files are also evaluated once by TrackEval's
# MotChallenge2DBox (HOTA, CLEAR, Identity; one core) in TrackEval's folder layout, its
# pedestrian_summary.txt / pedestrian_detailed.csv are compared with `mottrack eval
# --trackeval-dir` byte for byte, and the CPU-time ratio is printed.
# Usage: scripts/bench_eval_crowd.sh [RUNS]    (default 3; KEEP=DIR keeps the data in DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
cargo build --release --quiet
bin=$PWD/target/release/mottrack
work=${KEEP:-$(mktemp -d)}
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

# measure NAME FRAMES: generate, track, and time the evaluation; prints one table row.
measure() {
    local name=$1 frames=$2 data=$work/$1
    if [ ! -f "$data/results/dice-memory/CROWD-200.txt" ]; then
        "$bin" synth --crowd 200 --frames "$frames" --seed 3000 --out "$data" >/dev/null
        "$bin" run --mot-dir "$data/train" --detections "$data/detections" --threads 1 --quiet --no-eval --variant baseline,dice,dice-memory \
            --out "$data/results" >/dev/null
    fi
    for _ in $(seq "$runs"); do
        TIMEFORMAT='%3R %3U %3S'
        { time /usr/bin/time -f '%M' -o "$work/rss" "$bin" eval --mot-dir "$data/train" --results "$data/results" \
            --benchmark MOT20 --threads 1 --quiet --trackeval-dir "$data/mottrack-te" >/dev/null 2>&1; } 2>"$work/time"
        echo "$(cat "$work/time") $(cat "$work/rss")"
    done >"$work/times-$name"
    wall=$(awk '{print $1}' "$work/times-$name" | median)
    cpu=$(awk '{print $2 + $3}' "$work/times-$name" | median)
    rss=$(awk '{print $4 / 1024}' "$work/times-$name" | median)
    boxes=$(wc -l <"$data/train/CROWD-200/gt/gt.txt")
    printf '%-6s %7s %9s %9.3f %9.3f %9.1f\n' "$name" "$frames" "$boxes" "$wall" "$cpu" "$rss"
    echo "$cpu" >"$work/cpu-$name"
}

echo "mottrack eval --benchmark MOT20 --threads 1, 3 trackers, median of $runs runs"
printf '%-6s %7s %9s %9s %9s %9s\n' size frames "gt boxes" "wall s" "cpu s" "peak MB"
measure tenth 300
measure full 3000
awk -v a="$(cat "$work/cpu-tenth")" -v b="$(cat "$work/cpu-full")" \
    'BEGIN {printf "growth 1/10 -> full: %.2f x the CPU time for 10 x the boxes (%.2f of linear)\n", b / a, b / a / 10}'

[ -n "${TRACKEVAL_PYTHON:-}" ] || exit 0
te=$work/trackeval
rm -rf "$te"
gt=$te/gt/mot_challenge
mkdir -p "$gt/seqmaps" "$gt/MOT20-train/CROWD-200/gt"
printf 'name\nCROWD-200\n' >"$gt/seqmaps/MOT20-train.txt"
ln -s "$work/full/train/CROWD-200/seqinfo.ini" "$gt/MOT20-train/CROWD-200/seqinfo.ini"
ln -s "$work/full/train/CROWD-200/gt/gt.txt" "$gt/MOT20-train/CROWD-200/gt/gt.txt"
for t in baseline dice dice-memory; do
    mkdir -p "$te/trackers/mot_challenge/MOT20-train/$t/data"
    ln -s "$work/full/results/$t/CROWD-200.txt" "$te/trackers/mot_challenge/MOT20-train/$t/data/CROWD-200.txt"
done
TIMEFORMAT='%3R %3U %3S'
{ time OPENBLAS_NUM_THREADS=1 /usr/bin/time -f '%M' -o "$work/rss" "$TRACKEVAL_PYTHON" -c '
import sys, trackeval
root = sys.argv[1]
ev = trackeval.Evaluator.get_default_eval_config()
ev.update(USE_PARALLEL=False, PRINT_CONFIG=False, PRINT_RESULTS=False, TIME_PROGRESS=False, PLOT_CURVES=False)
ds = trackeval.datasets.MotChallenge2DBox.get_default_dataset_config()
ds.update(GT_FOLDER=root + "/gt/mot_challenge", TRACKERS_FOLDER=root + "/trackers/mot_challenge",
          BENCHMARK="MOT20", SPLIT_TO_EVAL="train", PRINT_CONFIG=False)
metrics = [m({"PRINT_CONFIG": False}) for m in (trackeval.metrics.HOTA, trackeval.metrics.CLEAR, trackeval.metrics.Identity)]
trackeval.Evaluator(ev).evaluate([trackeval.datasets.MotChallenge2DBox(ds)], metrics)
' "$te" >"$work/trackeval.log" 2>&1; } 2>"$work/time"
read -r wall user sys <"$work/time"
"$TRACKEVAL_PYTHON" -c 'import numpy, trackeval.eval, importlib.metadata as m; print("TrackEval", m.version("trackeval"), "numpy", numpy.__version__)'
awk -v w="$wall" -v u="$user" -v s="$sys" -v r="$(cat "$work/rss")" -v c="$(cat "$work/cpu-full")" \
    'BEGIN {printf "TrackEval full size: wall %.1f s, cpu %.1f s, peak %.0f MB; mottrack is %.1f x faster (cpu)\n", w, u + s, r / 1024, (u + s) / c}'
for t in baseline dice dice-memory; do
    for f in pedestrian_summary.txt pedestrian_detailed.csv; do
        if cmp -s "$te/trackers/mot_challenge/MOT20-train/$t/$f" "$work/full/mottrack-te/$t/$f"; then
            echo "identical: $t/$f"
        else
            echo "DIFFERENT: $t/$f"
        fi
    done
done

#!/usr/bin/env bash
# Times `mottrack tune` against one trial done the Python way.
#
#   scripts/bench_tune.sh [SHARED_DIR] [PYTHON]
#
# 1. mottrack: a 40-trial random search of dice-memory over MOT17-05-FRCNN, MOT17-09-FRCNN and
#    MOT17-09-SDP (Deep SORT features), --threads 2, whole process, fresh journal each run;
#    prints trials/s (trials / whole-process seconds, base config and file reading included).
# 2. Python: one trial = the reference Deep SORT (SHARED_DIR/reference/deepsort-py, the
#    evaluate_motchallenge defaults) on the three sequences, one process each, then TrackEval
#    (PyPI `trackeval`, HOTA + CLEAR + Identity) on the three result files; whole-process times.
#    PYTHON needs numpy, scipy and trackeval (e.g. python3 -m venv /tmp/v && /tmp/v/bin/pip install
#    numpy scipy trackeval). Without PYTHON only part 1 runs.
set -euo pipefail
cd "$(dirname "$0")/.."
SHARED=${1:-../shared}
PY=${2:-}
SEQS=(MOT17-05-FRCNN MOT17-09-FRCNN MOT17-09-SDP)
RUNS=${RUNS:-3}
cargo build --release --quiet
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (other work on the machine slows wall times)"
BIN=target/release/mottrack
WORK=$(mktemp -d /tmp/bench-tune.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
TIMEFORMAT='%R %U %S'

seq_args=(); for s in "${SEQS[@]}"; do seq_args+=(--seq "$s"); done
echo "mottrack tune: 40-trial random search of dice-memory on ${SEQS[*]}, --threads 2 ($RUNS runs)"
for run in $(seq "$RUNS"); do
  rm -rf "$WORK/tune"
  { time "$BIN" tune --space configs/tune/dice-memory.toml --mot-dir "$SHARED/data/MOT17/train" \
    --detections "$SHARED/data/detections/MOT17_train" "${seq_args[@]}" --sampler random --trials 40 \
    --seed 0 --threads 2 --out "$WORK/tune" --quiet > /dev/null; } 2> "$WORK/time"
  read -r real user sys < "$WORK/time"
  awk -v r="$real" -v u="$user" -v s="$sys" 'BEGIN { printf "  run: %.3f s wall (%.1f trials/s, %.4f s per trial), %.3f s CPU (%.4f s per trial)\n", r, 40 / r, r / 40, u + s, (u + s) / 40 }'
done

[ -n "$PY" ] || exit 0
REF="$SHARED/reference/deepsort-py"
"$PY" "$REF/prep.py" "$SHARED/data/MOT17/train" "$SHARED/data/detections/MOT17_train" "$WORK/py" "${SEQS[@]}" > /dev/null
cat > "$WORK/trackeval_run.py" <<'PYEOF'
import sys, trackeval
gt, trackers, out = sys.argv[1:4]
seqs = sys.argv[4:]
ev = trackeval.Evaluator({"USE_PARALLEL": False, "PRINT_RESULTS": False, "PRINT_CONFIG": False,
                          "TIME_PROGRESS": False, "OUTPUT_SUMMARY": True, "OUTPUT_DETAILED": False,
                          "PLOT_CURVES": False, "DISPLAY_LESS_PROGRESS": True})
ds = trackeval.datasets.MotChallenge2DBox({"GT_FOLDER": gt, "TRACKERS_FOLDER": trackers, "OUTPUT_FOLDER": out,
                                            "BENCHMARK": "MOT17", "SPLIT_TO_EVAL": "train", "SKIP_SPLIT_FOL": True,
                                            "TRACKERS_TO_EVAL": ["py"], "SEQ_INFO": {s: None for s in seqs},
                                            "PRINT_CONFIG": False})
metrics = [trackeval.metrics.HOTA(), trackeval.metrics.CLEAR(), trackeval.metrics.Identity()]
res, _ = ev.evaluate([ds], metrics)
r = res["MotChallenge2DBox"]["py"]["COMBINED_SEQ"]["pedestrian"]
print("HOTA %.4f MOTA %.4f IDF1 %.4f" % (r["HOTA"]["HOTA"].mean(), r["CLEAR"]["MOTA"], r["Identity"]["IDF1"]))
PYEOF
echo "Python trial: reference Deep SORT on ${SEQS[*]} + TrackEval ($RUNS runs)"
for run in $(seq "$RUNS"); do
  mkdir -p "$WORK/py/res/py/data"
  { time for s in "${SEQS[@]}"; do
    (cd "$REF" && OPENBLAS_NUM_THREADS=1 "$PY" deep_sort_app.py --sequence_dir "$WORK/py/seq/$s" \
      --detection_file "$WORK/py/det/$s.npy" --output_file "$WORK/py/res/py/data/$s.txt" --min_confidence 0.3 \
      --nms_max_overlap 1.0 --min_detection_height 0 --max_cosine_distance 0.2 --nn_budget 100 --display False) > /dev/null
  done; } 2> "$WORK/time1"
  { time OPENBLAS_NUM_THREADS=1 "$PY" "$WORK/trackeval_run.py" "$SHARED/data/MOT17/train" "$WORK/py/res" "$WORK/py/te" "${SEQS[@]}" > "$WORK/score"; } 2> "$WORK/time2"
  read -r r1 u1 s1 < "$WORK/time1"; read -r r2 u2 s2 < "$WORK/time2"
  awk -v r1="$r1" -v r2="$r2" -v c="$(echo "$u1 + $s1 + $u2 + $s2" | bc)" -v s="$(tail -1 "$WORK/score")" 'BEGIN { printf "  trial: %.3f s wall (Deep SORT %.3f s + TrackEval %.3f s), %.3f s CPU; %s\n", r1 + r2, r1, r2, c, s }'
done

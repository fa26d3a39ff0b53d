#!/usr/bin/env bash
# `mottrack tune` at scale, on the bundled synthetic benchmark (3 sequences):
#
#   scripts/bench_tune_scale.sh [OTHER_BINARY]
#
# 1. peak RSS (/usr/bin/time -v) of a 1000-trial random search of dice-memory;
# 2. peak RSS of `--trials 1000000 --time-budget 10` (an OTHER_BINARY without --time-budget
#    is stopped by `timeout 90` instead, and its peak until then is shown);
# 3. time from the start to the first trial line of the journal for a 10^11-point grid
#    (three stepped int ranges of sort) with `--trials 1000000`, each of RUNS (default 3)
#    runs; an OTHER_BINARY runs once, for at most 300 s.
# OTHER_BINARY (e.g. an older build) runs each step after this tree's binary, interleaved.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
ROOT=$PWD
OTHER=${1:-}
RUNS=${RUNS:-3}
WORK=$(mktemp -d /tmp/bench-tune-scale.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (other work on the machine slows wall times)"
cat >"$WORK/grid.toml" <<'EOF'
base = "sort"
lifecycle.max_age = { int = [1, 10000], step = 1 }
lifecycle.min_hits = { int = [1, 10000], step = 1 }
postprocess.interpolate_max_gap = { int = [1, 1000], step = 1 }
EOF
binaries=("$ROOT/target/release/mottrack")
[ -n "$OTHER" ] && binaries+=("$OTHER")
supports_budget() { "$1" tune --help | grep -q -- --time-budget; }

peak() { # peak RSS in MB of "$@", and its wall time
  /usr/bin/time -v "$@" 2>&1 >/dev/null | awk -F': ' '/Maximum resident/ {rss=$2} /Elapsed/ {wall=$2} END {printf "peak RSS %.1f MB, wall %s\n", rss/1024, wall}'
}

for bin in "${binaries[@]}"; do
  rm -rf "$WORK/t1000"
  echo "$bin --trials 1000: $(peak "$bin" --data "$ROOT/data" tune --quiet --space "$ROOT/configs/tune/dice-memory.toml" --trials 1000 --out "$WORK/t1000")"
done
for bin in "${binaries[@]}"; do
  rm -rf "$WORK/tmillion"
  if supports_budget "$bin"; then
    echo "$bin --trials 1000000 --time-budget 10: $(peak "$bin" --data "$ROOT/data" tune --quiet --space "$ROOT/configs/tune/dice-memory.toml" --trials 1000000 --time-budget 10 --out "$WORK/tmillion")"
  else
    echo "$bin --trials 1000000 (no --time-budget: stopped by timeout 90): $(peak timeout 90 "$bin" --data "$ROOT/data" tune --quiet --space "$ROOT/configs/tune/dice-memory.toml" --trials 1000000 --out "$WORK/tmillion")"
  fi
done

first_trial() { # seconds from start to the journal's second line, at most $2 s
  local bin=$1 cap=$2 out="$WORK/grid"
  rm -rf "$out"
  local start end
  start=$(date +%s.%N)
  "$bin" --data "$ROOT/data" tune --quiet --space "$WORK/grid.toml" --sampler grid --trials 1000000 --out "$out" >/dev/null 2>&1 &
  local pid=$!
  while :; do
    if [ -f "$out/journal.jsonl" ] && [ "$(head -c 100000000 "$out/journal.jsonl" | wc -l)" -ge 2 ]; then
      end=$(date +%s.%N); break
    fi
    if ! kill -0 "$pid" 2>/dev/null; then end=never; break; fi
    if awk -v s="$start" -v n="$(date +%s.%N)" -v c="$cap" 'BEGIN {exit !(n - s > c)}'; then end=cap; break; fi
    sleep 0.01
  done
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  case $end in
    never) echo "exited without a trial" ;;
    cap) echo "no trial after ${cap} s" ;;
    *) awk -v s="$start" -v e="$end" 'BEGIN {printf "%.3f\n", e - s}' ;;
  esac
}

for bin in "${binaries[@]}"; do
  times=()
  cap=300; [ "$bin" = "${binaries[0]}" ] && cap=60
  for run in $(seq "$RUNS"); do
    times+=("$(first_trial "$bin" "$cap")")
    [ "$bin" != "${binaries[0]}" ] && break # the other binary once: it may take minutes
  done
  echo "$bin, 10^11-point grid, --trials 1000000: first trial after ${times[*]} s"
done

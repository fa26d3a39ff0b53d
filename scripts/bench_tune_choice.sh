#!/usr/bin/env bash
# `mottrack tune` with a large `choice`, on the bundled synthetic benchmark:
#
#   scripts/bench_tune_choice.sh [OTHER_BINARY]
#
# 1. reading a space whose choice lists 100 000 values (`--trials 1`: the base config and one
#    trial are scored too);
# 2. tpe's own cost: re-running a finished 1000-trial tpe search of a 10 000-value choice (every
#    batch is drawn again, no trial runs), beside the same for a random search (no tpe);
# 3. `--time-budget 2` on that finished tpe search with `--trials 1000000`: the whole
#    command's wall time, and the trials it added.
# Each step runs RUNS (default 3) times, this tree's binary and OTHER_BINARY interleaved.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
ROOT=$PWD
RUNS=${RUNS:-3}
WORK=$(mktemp -d /tmp/bench-tune-choice.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (other work on the machine slows wall times)"
python3 - "$WORK" <<'PY'
import sys
work = sys.argv[1]
for count, name in [(100000, "c100k"), (10000, "c10k")]:
    values = ", ".join(repr(i / count) for i in range(count))
    with open(f"{work}/{name}.toml", "w") as f:
        f.write(f'base = "sort"\nstages.sort-iou.iou_threshold = {{ choice = [{values}] }}\n')
PY
binaries=("$ROOT/target/release/mottrack")
[ -n "${1:-}" ] && binaries+=("$1")
tune() { local bin=$1; shift; "$bin" --data "$ROOT/data" tune --quiet --threads 2 "$@" >/dev/null; }
wall() { /usr/bin/time -f "%e s wall, %U s user" "$@" 2>&1 >/dev/null | tail -1; }
for sampler in tpe random; do
  tune "${binaries[0]}" --space "$WORK/c10k.toml" --sampler "$sampler" --trials 1000 --out "$WORK/$sampler"
done
for run in $(seq "$RUNS"); do
  for bin in "${binaries[@]}"; do
    rm -rf "$WORK/read"
    echo "run $run, $bin, 100 000-value choice, --trials 1: $(wall "$bin" --data "$ROOT/data" tune --quiet --space "$WORK/c100k.toml" --trials 1 --out "$WORK/read")"
    for sampler in tpe random; do
      echo "run $run, $bin, finished 1000-trial $sampler search again: $(wall "$bin" --data "$ROOT/data" tune --quiet --threads 2 --space "$WORK/c10k.toml" --sampler "$sampler" --trials 1000 --out "$WORK/$sampler")"
    done
    rm -rf "$WORK/budget" && cp -r "$WORK/tpe" "$WORK/budget"
    took=$(wall "$bin" --data "$ROOT/data" tune --quiet --threads 2 --space "$WORK/c10k.toml" --sampler tpe --trials 1000000 --time-budget 2 --out "$WORK/budget")
    echo "run $run, $bin, --time-budget 2 after 1000 tpe trials: $took, $(($(wc -l <"$WORK/budget/journal.jsonl") - 1001)) trials added"
  done
done

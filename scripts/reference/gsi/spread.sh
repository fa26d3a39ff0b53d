#!/usr/bin/env bash
# How well the reference GSI agrees with itself: runs run_gsi.py on the strongsort result of
# each sequence with OpenBLAS's default kernels and with OPENBLAS_CORETYPE=Sandybridge,
# Nehalem and Prescott, then prints, for each pair among those runs, the committed golden and
# mottrack's own GSI, how many rows print the same x, y, w and h (two decimals).
# usage: scripts/reference/gsi/spread.sh PYTHON STRONGSORT_CHECKOUT SEQ... (MOT17 names need
# the shared data; SYNTH-0N are the bundled sequences)
set -euo pipefail
py=$1; repo=$2; shift 2
root=$(cd "$(dirname "$0")/../../.." && pwd)
bin=$root/target/release/mottrack
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for seq in "$@"; do
  data=(); [[ $seq == SYNTH-* ]] || data=(--data "$root/../shared/data")
  (cd "$root" && "$bin" "${data[@]}" run --seq "$seq" --variant strongsort --out "$work/in" --no-eval --quiet --force)
  (cd "$root" && "$bin" "${data[@]}" run --seq "$seq" --variant strongsort --set postprocess.smoothing=gsi --out "$work/mottrack" --no-eval --quiet --force)
  cp "$work"/mottrack/strongsort*/"$seq.txt" "$work/$seq-mottrack.txt"
  gzip -dc "$root/tests/golden/gsi/$seq.txt.gz" >"$work/$seq-golden.txt"
  for core in default Sandybridge Nehalem Prescott; do
    if [[ $core == default ]]; then envs=(); else envs=(OPENBLAS_CORETYPE=$core); fi
    env "${envs[@]}" OPENBLAS_NUM_THREADS=1 "$py" "$root/scripts/reference/gsi/run_gsi.py" --repo "$repo" \
      --in "$work/in/strongsort/$seq.txt" --out "$work/$seq-$core.txt" >/dev/null
  done
done
"$py" - "$work" "$@" <<'PY'
import itertools, sys
work, seqs = sys.argv[1], sys.argv[2:]
def load(path):
    rows = {}
    for line in open(path):
        v = line.strip().split(",")
        rows[(int(float(v[0])), int(float(v[1])))] = tuple(f"{float(x):.2f}" for x in v[2:6])
    return rows
runs = ["golden", "default", "Sandybridge", "Nehalem", "Prescott", "mottrack"]
for seq in seqs:
    got = {r: load(f"{work}/{seq}-{r}.txt") for r in runs}
    for a, b in itertools.combinations(runs, 2):
        same = sum(got[b].get(k) == v for k, v in got[a].items())
        print(f"{seq}  {a:>11} vs {b:<11} {same:5d} / {len(got[a])} rows print the same ({100 * same / len(got[a]):.1f} %)")
PY

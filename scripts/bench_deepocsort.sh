#!/usr/bin/env bash
# Whole-process time of deepocsort against the original Deep OC-SORT (its driver,
# scripts/reference/deepocsort/) on MOT17-05-FRCNN with its camera motion, interleaved, RUNS
# times each; prints the median wall (nanosecond clock) and CPU (user + sys, /usr/bin/time,
# which resolves 0.01 s) seconds and the ratios.
# usage: scripts/bench_deepocsort.sh PYTHON DEEP_OC_SORT_CHECKOUT [RUNS]
# (PYTHON: the venv of scripts/reference/deepocsort/README.md)
set -euo pipefail
py=$1; repo=$2; runs=${3:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
shared=$root/../shared/data
bin=$root/target/release/mottrack
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seq=MOT17-05-FRCNN
declare -A cmd
cmd[python]="env OPENBLAS_NUM_THREADS=1 $py $root/scripts/reference/deepocsort/run_deepocsort.py --repo $repo --npy $shared/detections/MOT17_train/$seq.npy --name $seq --frames 837 --cmc $shared/cmc/GMC-MOT17-05.txt --out $work/py.txt"
cmd[mottrack]="$bin --data $shared run --seq $seq --variant deepocsort --out $work/rs --no-eval --quiet --force --threads 1"
for ((r = 0; r < runs; r++)); do
  for n in python mottrack; do
    start=$(date +%s%N)
    /usr/bin/time -f "%U %S" -o "$work/cpu" ${cmd[$n]} >/dev/null
    end=$(date +%s%N)
    echo "$n $(( (end - start) / 1000 )) $(awk '{print $1 + $2}' "$work/cpu")" >>"$work/times"
  done
done
median() { grep "^$1 " "$work/times" | awk -v c="$2" '{print (c == "cpu") ? $3 : $2 / 1e6}' | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for c in wall cpu; do
  p=$(median python $c); m=$(median mottrack $c)
  printf 'deepocsort %-4s python %8.3f s  mottrack %7.3f s  ratio %6.0fx\n' "$c" "$p" "$m" "$(echo "$p / $m" | bc -l)"
done
echo "runs: $(cat "$work/times" | tr '\n' ';')"

#!/usr/bin/env bash
# Whole-process time of botsort, botsort-reid and GSI against their Python references on
# MOT17-05-FRCNN, interleaved, RUNS times each; prints the median wall (nanosecond clock) and
# CPU (user + sys, /usr/bin/time, which resolves 0.01 s) seconds and the ratios. GSI is
# `mottrack postprocess` against GSI.py (run_gsi.py), both on the same `strongsort` result file.
# usage: scripts/bench_reference_python.sh PYTHON BOTSORT_CHECKOUT STRONGSORT_CHECKOUT [RUNS]
# (PYTHON: the venv of scripts/reference/botsort/README.md, with scikit-learn 1.3.2 added)
set -euo pipefail
py=$1; botsort=$2; strongsort=$3; runs=${4:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
shared=$root/../shared/data
bin=$root/target/release/mottrack
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seq=MOT17-05-FRCNN
npy=$shared/detections/MOT17_train/$seq.npy
cmc=$shared/cmc/GMC-MOT17-05.txt
"$bin" --data "$shared" run --seq $seq --variant strongsort --out "$work/ss" --no-eval --quiet
declare -A cmd
cmd[py_botsort]="env OPENBLAS_NUM_THREADS=1 $py $root/scripts/reference/botsort/run_botsort.py --repo $botsort --npy $npy --name $seq --frames 837 --cmc $cmc --out $work/py.txt"
cmd[py_botsort_reid]="${cmd[py_botsort]} --with-reid"
cmd[py_gsi]="env OPENBLAS_NUM_THREADS=1 $py $root/scripts/reference/gsi/run_gsi.py --repo $strongsort --in $work/ss/strongsort/$seq.txt --out $work/gsi.txt"
cmd[rs_botsort]="$bin --data $shared run --seq $seq --variant botsort --out $work/rs --no-eval --quiet --force --threads 1"
cmd[rs_botsort_reid]="$bin --data $shared run --seq $seq --variant botsort-reid --out $work/rs --no-eval --quiet --force --threads 1"
cmd[rs_gsi]="$bin --data $shared postprocess --results $work/ss/strongsort --seq $seq --variant strongsort --set postprocess.smoothing=gsi --out $work/rs --quiet --force --threads 1"
names=(py_botsort rs_botsort py_botsort_reid rs_botsort_reid py_gsi rs_gsi)
for ((r = 0; r < runs; r++)); do
  for n in "${names[@]}"; do
    # wall and CPU (user + sys) seconds of the whole process
    start=$(date +%s%N)
    /usr/bin/time -f "%U %S" -o "$work/cpu" ${cmd[$n]} >/dev/null
    end=$(date +%s%N)
    echo "$n $(echo "($end - $start) / 1000000000" | bc -l) $(cat "$work/cpu")" >>"$work/times"
  done
done
median() { grep "^$1 " "$work/times" | awk -v c="$2" '{print (c == "cpu") ? $3 + $4 : $2}' | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for t in botsort botsort_reid gsi; do
  for c in wall cpu; do
    p=$(median py_$t $c); m=$(median rs_$t $c)
    printf '%-13s %-4s python %8.3f s  mottrack %7.3f s  ratio %6.0fx\n' "$t" "$c" "$p" "$m" "$(echo "$p / $m" | bc -l)"
  done
done

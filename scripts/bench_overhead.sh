#!/usr/bin/env bash
# The fixed cost of a whole `mottrack run` process against its tracking: `--version`, then
# `run --threads 1 --no-eval` of sort, botsort, botsort-reid and deepocsort on MOT17-05-FRCNN
# (its Deep SORT features and camera motion in ../shared/data), RUNS rounds interleaved, each
# binary in turn within a round. Prints per binary and command the median wall time
# and CPU time of the process (`perf stat`'s elapsed time and task-clock; without perf, a
# nanosecond clock and user + sys of /usr/bin/time, which resolves 0.01 s), and with OLD set, the median of the per-round
# ratios new/old (< 1: faster now). INSTR=1 adds callgrind's instruction count (one run
# each; it does not depend on the load). Results are compared byte for byte between binaries.
# Usage: [OLD=/path/to/other/mottrack] [INSTR=1] scripts/bench_overhead.sh [RUNS]  (default 31)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-31}
shared=../shared/data
[ -d "$shared" ] || { echo "needs $shared" >&2; exit 1; }
new=${NEW:-target/release/mottrack}
[ -n "${NEW:-}" ] || cargo build --release --quiet
bins=("$new")
[ -n "${OLD:-}" ] && bins+=("$OLD")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seq=MOT17-05-FRCNN
names=(version sort botsort botsort-reid deepocsort)
perf=0
perf stat -x, -e task-clock -o "$work/probe" true 2>/dev/null && perf=1
command_of() { # binary, name, output folder
    if [ "$2" = version ]; then echo "$1 --version"; return; fi
    echo "$1 --data $shared run --seq $seq --variant $2 --out $3 --no-eval --quiet --force --threads 1"
}
once() { # binary index, name; appends "wall cpu" milliseconds to $work/<index>-<name>
    local b=$1 n=$2 cmd start end
    cmd=$(command_of "${bins[$b]}" "$n" "$work/out$b")
    if [ $perf = 1 ]; then
        # perf's own elapsed time: the child's, without perf's start-up
        perf stat -e task-clock -o "$work/cpu" $cmd >/dev/null
        awk '/msec task-clock/ {c = $1} /seconds time elapsed/ {w = $1 * 1000} END {print w, c}' "$work/cpu" \
            >>"$work/$b-$n"
    else
        start=$(date +%s%N)
        /usr/bin/time -f "%U %S" -o "$work/cpu" $cmd >/dev/null
        end=$(date +%s%N)
        echo "$(((end - start) / 1000)) $(awk '{print 1000 * ($1 + $2)}' "$work/cpu")" | awk '{print $1 / 1000, $2}' \
            >>"$work/$b-$n"
    fi
}
for b in "${!bins[@]}"; do for n in "${names[@]}"; do once "$b" "$n"; : >"$work/$b-$n"; done; done
for ((r = 0; r < runs; r++)); do
    for n in "${names[@]}"; do for b in "${!bins[@]}"; do once "$b" "$n"; done; done
done
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
printf '%-13s %-5s %10s %10s %8s %8s\n' command bin "wall ms" "CPU ms" "wall/old" "CPU/old"
for n in "${names[@]}"; do
    for b in "${!bins[@]}"; do
        wall=$(awk '{print $1}' "$work/$b-$n" | median)
        cpu=$(awk '{print $2}' "$work/$b-$n" | median)
        ratios=("" "")
        if [ "$b" = 0 ] && [ ${#bins[@]} = 2 ]; then
            paste -d' ' "$work/0-$n" "$work/1-$n" >"$work/pair"
            ratios=("$(awk '{printf "%.3f\n", $1 / $3}' "$work/pair" | median)"
                "$(awk '$4 > 0 {printf "%.3f\n", $2 / $4}' "$work/pair" | median)")
        fi
        printf '%-13s %-5s %10.2f %10.2f %8s %8s\n' "$n" "$([ "$b" = 0 ] && echo new || echo old)" "$wall" "$cpu" \
            "${ratios[0]}" "${ratios[1]}"
    done
done
if [ ${#bins[@]} = 2 ]; then
    for n in sort botsort botsort-reid deepocsort; do
        cmp -s "$work/out0/$n/$seq.txt" "$work/out1/$n/$seq.txt" || { echo "DIFFERENT: $n/$seq.txt" >&2; exit 1; }
    done
    echo "result files byte-identical between the two binaries"
fi
if [ "${INSTR:-0}" = 1 ]; then
    for b in "${!bins[@]}"; do
        for n in "${names[@]}"; do
            valgrind --tool=callgrind --callgrind-out-file="$work/cg" $(command_of "${bins[$b]}" "$n" "$work/cg$b") \
                >/dev/null 2>"$work/cg.log"
            printf 'instructions %-13s %-4s %8.1f M\n' "$n" "$([ "$b" = 0 ] && echo new || echo old)" \
                "$(awk '/Collected/ {print $4 / 1e6}' "$work/cg.log")"
        done
    done
fi

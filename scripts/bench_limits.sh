#!/usr/bin/env bash
# Time and peak memory of the largest-frame cases, whole process:
#   eval: one frame of 30 000 gt and 30 000 tracker boxes (a grid; every tracker box
#         overlaps its own gt box, every 7th also its right neighbour's);
#   eval: 3 frames of 1400 gt and 1400 tracker boxes piled on one another (every pair
#         overlaps: 1.96 M pairs a frame, under the limit of 2^21; long IoU rows, a dense
#         matching);
#   run:  one sequence of 2 frames with 40 000 detections each (plus a 3-frame sequence),
#         every built-in tracker, --threads 2: each tracker's big job fails alone with the
#         cost matrix's size and the limit, the small sequence is written;
#   run:  a .npy whose header announces 16 MiB of unbalanced brackets (refused before it is
#         read), and five malformed headers under the limit (each refused in linear time);
#   eval: a 4 MiB gt.txt of NUL bytes (refused at its first chunk);
#   run:  the bundled benchmark, baseline, one thread, with lifecycle.max_age and
#         stages.0.cascade_depth at 10 000 against the defaults (30): fastest of 7
#         interleaved runs each, and their ratio (it should stay near 1).
# These are the times the tests (tests/run_scale.rs, tests/eval_scale.rs,
# tests/hardening_readers.rs) do not assert: wall clocks vary with the machine's load.
# Prints wall seconds, peak RSS (MB, /usr/bin/time) and the exit status of each.
# Usage: scripts/bench_limits.sh        (needs python3 for writing the inputs; no numpy)
#   BIN=/path/to/other/mottrack scripts/bench_limits.sh   times another build on the same inputs.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -n ${BIN:-} ]] || cargo build --release --quiet
bin=${BIN:-${CARGO_TARGET_DIR:-$PWD/target}/release/mottrack}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" <<'PY'
import os, struct, sys
root = sys.argv[1]
def seqinfo(path, name, length):
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "seqinfo.ini"), "w") as f:
        f.write(f"[Sequence]\nname={name}\nimDir=img1\nframeRate=30\nseqLength={length}\nimWidth=1920\nimHeight=1080\nimExt=.jpg\n")
# eval: MOT17-style names so that the MOT17 rules apply; one frame.
seq = os.path.join(root, "eval/train/ONE-01")
seqinfo(seq, "ONE-01", 1)
os.makedirs(os.path.join(seq, "gt"))
os.makedirs(os.path.join(root, "eval/results/grid"))
with open(os.path.join(seq, "gt/gt.txt"), "w") as gt, open(os.path.join(root, "eval/results/grid/ONE-01.txt"), "w") as tr:
    for r in range(150):
        for c in range(200):
            k = r * 200 + c
            x, y = 30 * c, 30 * r
            gt.write(f"1,{k + 1},{x},{y},20,20,1,1,1\n")
            w = 31 if k % 7 == 0 and c + 1 < 200 else 20
            tr.write(f"1,{k + 1},{x + 1},{y + 1},{w},20,1,-1,-1,-1\n")
# eval: boxes piled within 5 px of each other, 3 frames (tracker ids against gt order).
seq = os.path.join(root, "piled/train/PILE-01")
seqinfo(seq, "PILE-01", 3)
os.makedirs(os.path.join(seq, "gt"))
os.makedirs(os.path.join(root, "piled/results/pile"))
with open(os.path.join(seq, "gt/gt.txt"), "w") as gt, open(os.path.join(root, "piled/results/pile/PILE-01.txt"), "w") as tr:
    n = 1400
    for f in (1, 2, 3):
        for i in range(n):
            x, y = 100 + (i * 37 % 500) / 100, 100 + (i * 53 % 500) / 100
            gt.write(f"{f},{i + 1},{x:.2f},{y:.2f},50,120,1,1,1\n")
            tr.write(f"{f},{n - i},{x + 1:.2f},{y:.2f},50,120,1,-1,-1,-1\n")
# run: Deep SORT .npy layout (10 columns + a 4-d feature), float64.
def npy(path, rows):
    cols = len(rows[0])
    header = "{'descr': '<f8', 'fortran_order': False, 'shape': (%d, %d), }" % (len(rows), cols)
    header += " " * (63 - (len(header) + 10) % 64) + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode())
        for row in rows:
            f.write(struct.pack("<%dd" % cols, *row))
def row(frame, x, y):
    return [frame, -1, x, y, 20, 40, 0.9, -1, -1, -1, 1, 0.5, 0.25, 0.125]
os.makedirs(os.path.join(root, "run/dets"))
seqinfo(os.path.join(root, "run/train/BIG-01"), "BIG-01", 2)
npy(os.path.join(root, "run/dets/BIG-01.npy"),
    [row(f, (i % 200) * 25, (i // 200) * 45) for f in (1, 2) for i in range(40000)])
seqinfo(os.path.join(root, "run/train/SMALL-01"), "SMALL-01", 3)
npy(os.path.join(root, "run/dets/SMALL-01.npy"), [row(f, 10 + f, 10) for f in (1, 2, 3)])
# run: .npy version-2 headers, one detections folder each, for a 10-frame SEQ-01.
seqinfo(os.path.join(root, "header/train/SEQ-01"), "SEQ-01", 10)
def raw_npy(folder, header):
    os.makedirs(os.path.join(root, "header", folder))
    with open(os.path.join(root, "header", folder, "SEQ-01.npy"), "wb") as f:
        f.write(b"\x93NUMPY\x02\x00" + struct.pack("<I", len(header)) + header)
shape = b"{'descr': '<f8', 'fortran_order': False, 'shape': "
raw_npy("big", shape + b"(" * ((16 << 20) - len(shape)))
for k, header in enumerate([shape + b"(" * 9900, b"{'descr': [" + b"[" * 9900, b"{'descr': '" + b"x" * 9900,
                            shape + b"(3, 14), 'extra': 1}", b"{'descr': '<f8', 'fortran_order': False}"]):
    raw_npy(f"malformed{k + 1}", header)
# eval: a gt.txt of 4 MiB of NUL bytes.
seq = os.path.join(root, "zeros/train/ZERO-01")
seqinfo(seq, "ZERO-01", 10)
os.makedirs(os.path.join(seq, "gt"))
with open(os.path.join(seq, "gt/gt.txt"), "wb") as f:
    f.write(bytes(4 << 20))
os.makedirs(os.path.join(root, "zeros/results/t"))
with open(os.path.join(root, "zeros/results/t/ZERO-01.txt"), "w") as f:
    f.write("1,1,10,10,20,40,1,-1,-1,-1\n")
PY
measure() {
    local label=$1; shift
    local status=0
    /usr/bin/time -f '%e %M' -o "$work/time" "$@" >"$work/stdout" 2>"$work/stderr" || status=$?
    read -r wall rss < <(tail -n 1 "$work/time")
    printf '%-58s %8.2f s %8.0f MB  exit %d\n' "$label" "$wall" "$((rss / 1024))" "$status"
}
measure "eval: 1 frame, 30 000 gt x 30 000 tracker boxes" \
    "$bin" eval --mot-dir "$work/eval/train" --results "$work/eval/results" --benchmark MOT17 --threads 1 --quiet
grep -E '^COMBINED' "$work/stdout" || true
measure "eval: 3 frames of 1400 x 1400 piled boxes (all overlap)" \
    "$bin" eval --mot-dir "$work/piled/train" --results "$work/piled/results" --benchmark MOT17 --threads 1 --quiet
grep -E '^COMBINED' "$work/stdout" || true
measure "run: 40 000 detections in a frame, 7 trackers, --threads 2" \
    "$bin" run --mot-dir "$work/run/train" --detections "$work/run/dets" --seq BIG-01,SMALL-01 --feature-dim 4 \
    --threads 2 --quiet --no-eval --out "$work/run/out"
grep -m1 'baseline / BIG-01' "$work/stderr" || true
echo "small sequence written by $(ls "$work"/run/out/*/SMALL-01.txt | wc -l) of 7 trackers"
# baseline on the 10-frame SEQ-01 with the .npy of header/FOLDER (the last argument)
header_run=("$bin" run --mot-dir "$work/header/train" --seq SEQ-01 --variant baseline --feature-dim 4 --quiet --no-eval
    --out "$work/header/out" --detections)
measure "run: a .npy header of 16 MiB (refused before it is read)" "${header_run[@]}" "$work/header/big"
grep -m1 'error:' "$work/stderr" | cut -c1-150 || true
for k in 1 2 3 4 5; do
    measure "run: malformed .npy header $k of 5 (under the limit)" "${header_run[@]}" "$work/header/malformed$k"
done
measure "eval: a 4 MiB gt.txt of NUL bytes" \
    "$bin" eval --mot-dir "$work/zeros/train" --results "$work/zeros/results" --benchmark MOT17 --threads 1 --quiet
grep -m1 'error:' "$work/stderr" | cut -c1-150 || true
# cascade: fastest of 7 interleaved runs of each (the other work on the machine slows some).
cascade_run() { # OUT [ARGS...]: baseline on the bundled benchmark, one thread
    local out=$1; shift
    "$bin" run --variant baseline --threads 1 --quiet --no-eval --force --out "$out" "$@" >/dev/null 2>&1
}
best_default=999 best_deep=999
for _ in 1 2 3 4 5 6 7; do
    for kind in default deep; do
        start=$(date +%s.%N)
        if [[ $kind == default ]]; then
            cascade_run "$work/cascade-default"
        else
            cascade_run "$work/cascade-deep" --set lifecycle.max_age=10000 --set stages.0.cascade_depth=10000
        fi
        end=$(date +%s.%N)
        t=$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')
        if [[ $kind == default ]]; then
            best_default=$(awk -v a="$best_default" -v b="$t" 'BEGIN {print (b < a) ? b : a}')
        else
            best_deep=$(awk -v a="$best_deep" -v b="$t" 'BEGIN {print (b < a) ? b : a}')
        fi
    done
done
printf '%-58s %8.3f s\n' "run: bundled, baseline, 1 thread, defaults (best of 7)" "$best_default"
printf '%-58s %8.3f s  x%.2f\n' "run: bundled, max_age = cascade_depth = 10 000 (best of 7)" "$best_deep" \
    "$(awk -v a="$best_deep" -v b="$best_default" 'BEGIN {print a / b}')"

#!/usr/bin/env bash
# Checks that the current tree's mottrack gives byte-identical output to an earlier commit's:
# builds REV (default 49aac7c) in a temporary git worktree and the current tree (uncommitted
# changes included), then runs both binaries on the same inputs, each into its own folders, at
# --threads 1 and --threads 2:
#   a. the bundled benchmark: `mottrack run` from the repository root (data/synth), with the
#      comparison printed as JSON (`--format json`);
#   b. the three MOT17 train sequences with Deep SORT features in ../shared (MOT17-05-FRCNN,
#      MOT17-09-FRCNN, MOT17-09-SDP), likewise;
# both with REV's built-in variants (VARIANTS, default the seven of 49aac7c), and after each
# run `mottrack eval --format json` on the results folder it wrote.
# Compared: every result file (<variant>/<SEQ>.txt) byte for byte, and the exit statuses;
# each variant's config.toml, and run's and eval's JSON on stdout, as "REV's document is
# contained in the current one": every value REV has is there, of the same type and equal, at
# the same place; keys and fields added since (e.g. motion.cmc, eval's coverage) are not
# compared, nor are comments or key order (the result files show what the configs do).
# Prints one line per comparison, `same` or `DIFFERENT` (and `FAILED` for a command that
# exits non-zero), and exits 1 when anything differs or fails.
#
# Usage: scripts/check_same_as.sh [REV]
#   CHECK_SAME_AS_TARGET_DIR=DIR   build REV with DIR as its CARGO_TARGET_DIR (kept, so a
#                                  second check rebuilds only what changed); default: a
#                                  folder inside the temporary folder, removed at the end.
#   CARGO_TARGET_DIR               as for cargo: where the current tree is built (default
#                                  target/).
#   KEEP=1                         keep the temporary folder (outputs, for a look at a diff).
#   VARIANTS=a,b,...               the variants to run (default: 49aac7c's seven built-ins).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
rev=${1:-49aac7c}
variants=${VARIANTS:-baseline,dice,dice-memory,sort,bytetrack,ocsort,strongsort}
commit=$(git rev-parse --verify "$rev^{commit}")
shared=../shared/data
[[ -d $shared/MOT17/train && -d $shared/detections/MOT17_train ]] || {
    echo "error: $shared/MOT17/train or $shared/detections/MOT17_train not found (needed for b.)" >&2
    exit 2
}
work=$(mktemp -d)
cleanup() {
    git -C "$root" worktree remove --force "$work/rev" 2>/dev/null || true
    if [[ -n ${KEEP:-} ]]; then echo "kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
started=$(date +%s)

echo "building $rev ($commit) in $work/rev" >&2
git worktree add --quiet --detach "$work/rev" "$commit"
rev_target=${CHECK_SAME_AS_TARGET_DIR:-$work/rev-target}
(cd "$work/rev" && CARGO_TARGET_DIR=$rev_target cargo build --release --quiet)
cp "$rev_target/release/mottrack" "$work/mottrack-rev"
echo "building the current tree" >&2
cargo build --release --quiet
cp "${CARGO_TARGET_DIR:-$root/target}/release/mottrack" "$work/mottrack-now"

mot17=(--mot-dir "$shared/MOT17/train" --seq MOT17-05-FRCNN --seq MOT17-09-FRCNN --seq MOT17-09-SDP)
# run_case BUILD CASE THREADS: the run and its eval, into $work/out-BUILD/CASE-tTHREADS*
run_case() {
    local build=$1 case=$2 threads=$3
    local bin=$work/mottrack-$build out=$work/out-$build/$case-t$threads
    local run_args=() eval_args=()
    if [[ $case == mot17 ]]; then
        run_args=("${mot17[@]}" --detections "$shared/detections/MOT17_train")
        eval_args=("${mot17[@]}")
    fi
    mkdir -p "$work/out-$build"
    local status=0
    "$bin" run --quiet --threads "$threads" --format json --out "$out" --variant "$variants" "${run_args[@]}" \
        >"$out.run.json" 2>"$out.run.stderr" || status=$?
    echo "$status" >"$out.run.status"
    status=0
    "$bin" eval --quiet --threads "$threads" --format json --results "$out" "${eval_args[@]}" \
        >"$out.eval.json" 2>"$out.eval.stderr" || status=$?
    echo "$status" >"$out.eval.status"
}

differences=0 comparisons=0
# report SAME? LABEL: one line; SAME? is 0 when the two builds agree.
report() {
    comparisons=$((comparisons + 1))
    if [[ $1 == 0 ]]; then
        printf 'same       %s\n' "$2"
    else
        printf 'DIFFERENT  %s\n' "$2"
        differences=$((differences + 1))
    fi
}
# contained OLD NEW FORMAT: every value of OLD is in NEW at the same place (objects may have
# gained keys; arrays, strings and numbers must be equal; for toml, NEW's added tables/keys
# are ignored the same way). Numbers compare as printed text, so 0.1 and 0.10 differ.
contained() {
    python3 - "$1" "$2" "$3" <<'PY'
import json, sys
old_path, new_path, kind = sys.argv[1:]
if kind == "toml":
    import tomllib
    load = lambda p: tomllib.load(open(p, "rb"), parse_float=lambda t: ("float", t))
else:
    load = lambda p: json.load(open(p), parse_float=lambda t: ("float", t), parse_int=lambda t: ("int", t))
def inside(old, new, path):
    if isinstance(old, dict):
        if not isinstance(new, dict):
            return f"{path}: an object in one, not the other"
        for k, v in old.items():
            if k not in new:
                return f"{path}.{k}: missing"
            bad = inside(v, new[k], f"{path}.{k}")
            if bad:
                return bad
        return None
    if isinstance(old, list):
        if not isinstance(new, list) or len(old) != len(new):
            return f"{path}: lists differ in length"
        for i, (x, y) in enumerate(zip(old, new)):
            bad = inside(x, y, f"{path}[{i}]")
            if bad:
                return bad
        return None
    # type() too: in Python True == 1 and 1 == 1.0.
    return None if type(old) is type(new) and old == new else f"{path}: {old!r} != {new!r}"
bad = inside(load(old_path), load(new_path), "")
if bad:
    print(f"{new_path}: {bad}", file=sys.stderr)
    sys.exit(1)
PY
}
failures=0
# check_status FILE: a command that failed is reported (the same failure in both builds
# compares equal, but then little was compared).
check_status() {
    if [[ $(cat "$1.status") != 0 ]]; then
        printf 'FAILED     %s exited %s: %s\n' "${1#"$work"/}" "$(cat "$1.status")" "$(head -n 1 "$1.stderr")"
        failures=$((failures + 1))
    fi
}
for case in bundled mot17; do
    for threads in 1 2; do
        run_case rev "$case" "$threads"
        run_case now "$case" "$threads"
        a=$work/out-rev/$case-t$threads b=$work/out-now/$case-t$threads
        label="$case --threads $threads:"
        for f in "$a.run" "$a.eval" "$b.run" "$b.eval"; do check_status "$f"; done
        same=0
        cmp -s "$a.run.status" "$b.run.status" && cmp -s "$a.eval.status" "$b.eval.status" || same=1
        report "$same" "$label exit statuses (run $(cat "$a.run.status") / $(cat "$b.run.status"), eval $(cat "$a.eval.status") / $(cat "$b.eval.status"))"
        same=0
        (cd "$a" && find . -name '*.txt' | sort) >"$a.files"
        (cd "$b" && find . -name '*.txt' | sort) >"$b.files"
        cmp -s "$a.files" "$b.files" || same=1
        while read -r f; do cmp -s "$a/$f" "$b/$f" || { same=1; echo "differs: $f" >>"$b.diff"; }; done <"$a.files"
        report "$same" "$label result files ($(wc -l <"$b.files") files)"
        same=0
        for c in "$a"/*/config.toml; do
            v=${c#"$a"/}
            contained "$c" "$b/$v" toml || { same=1; echo "differs: $v" >>"$b.diff"; }
        done
        report "$same" "$label config.toml of each variant ($(ls "$a"/*/config.toml | wc -l) files, keys added since dropped)"
        same=0
        contained "$a.run.json" "$b.run.json" json || same=1
        report "$same" "$label run --format json ($(wc -c <"$a.run.json") bytes of $rev's, contained)"
        same=0
        contained "$a.eval.json" "$b.eval.json" json || same=1
        report "$same" "$label eval --format json ($(wc -c <"$a.eval.json") bytes of $rev's, contained)"
    done
done
echo "$rev against the current tree: $differences of $comparisons comparisons differ, $failures commands failed ($(($(date +%s) - started)) s)"
[[ $differences == 0 && $failures == 0 ]]

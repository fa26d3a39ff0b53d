#!/usr/bin/env bash
# Runs the same tune searches on the bundled data with two mottrack binaries (e.g. the main
# branch's and this tree's) at --threads 1 and checks that their outputs (trials.csv,
# best.toml or front/, leaderboard) are byte-identical; prints each journal's size.
# Usage: scripts/check_tune_outputs.sh OLD_BINARY NEW_BINARY [WORK_DIR]
set -euo pipefail
old=${1:?old binary}
new=${2:?new binary}
work=${3:-$(mktemp -d)}
cd "$(dirname "$0")/.."
mkdir -p "$work"
grid="$work/grid.toml"
printf 'base = "sort"\nlifecycle.max_age = { int = [1, 30], step = 10 }\nlifecycle.min_hits = { int = [1, 5], step = 2 }\n' >"$grid"
status=0
run() { # NAME ARGS...: the search with both binaries
    local name=$1
    shift
    for which in old new; do
        local binary=$old
        [ "$which" = new ] && binary=$new
        rm -rf "$work/$which-$name"
        "$binary" tune "$@" --threads 1 --quiet --out "$work/$which-$name" >"$work/$which-$name.board"
    done
    compare "$name"
}
compare() { # NAME: outputs equal, journal sizes
    local name=$1 same=yes
    cmp -s "$work/old-$name.board" "$work/new-$name.board" || same=no
    for file in trials.csv best.toml; do
        if [ -e "$work/old-$name/$file" ] || [ -e "$work/new-$name/$file" ]; then
            cmp -s "$work/old-$name/$file" "$work/new-$name/$file" || same=no
        fi
    done
    if [ -d "$work/old-$name/front" ]; then diff -r "$work/old-$name/front" "$work/new-$name/front" >/dev/null || same=no; fi
    local sizes=""
    for which in old new; do
        local journal=$work/$which-$name/journal.jsonl
        [ -e "$journal" ] && sizes="$sizes $which journal $(wc -c <"$journal") B,"
    done
    echo "$name: outputs identical: $same;$sizes"
    [ "$same" = yes ] || status=1
}
run grid --space "$grid" --sampler grid
run random --space configs/tune/baseline.toml --trials 12
run tpe --space configs/tune/sort.toml --sampler tpe --trials 24
run front --space configs/tune/sort.toml --trials 10 --objective HOTA,-IDSW
# Shards 0..2 of 3 and their merge (journals in the work folder).
for which in old new; do
    binary=$old
    [ "$which" = new ] && binary=$new
    journals=()
    for shard in 0 1 2; do
        rm -rf "$work/$which-shard$shard"
        "$binary" tune --space configs/tune/baseline.toml --trials 8 --shard "$shard/3" --threads 1 --quiet \
            --out "$work/$which-shard$shard" >"$work/$which-shard$shard.board"
        journals+=("$work/$which-shard$shard/journal.jsonl")
    done
    rm -rf "$work/$which-merged"
    "$binary" tune merge "${journals[@]}" --out "$work/$which-merged" >"$work/$which-merged.board" 2>/dev/null
done
for shard in 0 1 2; do compare "shard$shard"; done
compare merged
exit $status

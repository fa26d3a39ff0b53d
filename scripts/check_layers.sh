#!/usr/bin/env bash
# Checks the workspace's layering: no library crate depends on clap, anyhow or indicatif
# (not even as an optional feature), no import cycle between the modules of one crate,
# no source file over 600 lines (tests aside) and no dead code. Runs every check; exits 1 if any
# fails. tests/layers.rs runs the same cycle, dependency and size checks under `cargo test`.
# Usage: scripts/check_layers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
status=0

echo "== crate graph (direct normal dependencies of each workspace crate, default features)"
for manifest in Cargo.toml crates/*/Cargo.toml; do
    crate=$(sed -n 's/^name = "\(.*\)"/\1/p' "$manifest" | head -1)
    deps=$(cargo tree -p "$crate" --depth 1 -e normal --prefix none --format '{p}' 2>/dev/null \
        | tail -n +2 | awk '{print $1}' | sort -u | tr '\n' ' ')
    echo "$crate -> $deps"
done
for manifest in crates/*/Cargo.toml; do
    crate=$(basename "$(dirname "$manifest")")
    tree=$(cargo tree -p "$crate" -e normal --all-features --prefix none --format '{p}')
    bad=$(grep -E '^(clap|anyhow|indicatif) ' <<<"$tree" || true)
    if [ -n "$bad" ]; then echo "FAIL: $crate depends on: $bad"; status=1; fi
done

echo "== import cycles inside each crate (scripts/layers/cycles.py)"
python3 scripts/layers/cycles.py . || status=1

echo "== files over 600 lines (src/, crates/*/src/; unit-test files named tests.rs aside)"
over=$(find src crates/*/src -name '*.rs' ! -name tests.rs -exec wc -l {} + | grep -v ' total$' \
    | awk '$1 > 600' | sort -rn)
if [ -n "$over" ]; then echo "$over" | sed 's/^ */FAIL: /'; status=1; fi

echo "== dead code (cargo check --workspace)"
dead=$(cargo check --workspace --message-format short 2>&1 | grep -cE 'never (used|read|constructed)|is never' || true)
echo "$dead dead-code warnings"
[ "$dead" -eq 0 ] || status=1

[ $status -eq 0 ] && echo "all layer checks pass"
exit $status

#!/usr/bin/env bash
# Checks the workspace's layering: no library crate depends on clap, anyhow or indicatif
# (outside its optional `clap` feature), no import cycle between the modules of one crate,
# and no source file over 600 lines (tests aside). Exits 1 on the first kind of failure found.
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
    bad=$(cargo tree -p "$crate" -e normal --no-default-features --prefix none --format '{p}' 2>/dev/null \
        | grep -E '^(clap|anyhow|indicatif) ' || true)
    if [ -n "$bad" ]; then echo "FAIL: $crate depends on: $bad"; status=1; fi
done

echo "== import cycles inside each crate (use crate:: / super:: edges between files)"
python3 - <<'PY' || status=1
import pathlib, re, sys
failed = False
for src in sorted(pathlib.Path('crates').glob('*/src')) + [pathlib.Path('src')]:
    files = sorted(src.rglob('*.rs'))
    def module_of(path):
        parts = list(path.relative_to(src).with_suffix('').parts)
        if parts[-1] in ('mod', 'lib', 'main'):
            parts = parts[:-1]
        return tuple(parts)
    mods = {module_of(f): f for f in files}
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        text = f.read_text()
        text = re.sub(r'#\[cfg\(test\)\]\s*mod tests\s*\{.*', '', text, flags=re.S)
        for path in re.findall(r'\bcrate((?:::[a-z_][a-z0-9_]*)+)', text):
            target = tuple(path.strip(':').split('::'))
            while target and target not in mods:
                target = target[:-1]
            if target and target != m and not (m[:len(target)] == target):
                edges[m].add(target)
        for path in re.findall(r'\bsuper((?:::[a-z_][a-z0-9_]*)+)', text):
            target = m[:-1] + tuple(path.strip(':').split('::'))
            while target and target not in mods:
                target = target[:-1]
            if target and target != m and not (m[:len(target)] == target):
                edges[m].add(target)
    # Tarjan's strongly connected components.
    index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)
    def visit(v):
        index[v] = low[v] = counter[0]; counter[0] += 1; stack.append(v); on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w); low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop(); on.discard(w); comp.append(w)
                if w == v: break
            if len(comp) > 1: sccs.append(comp)
    for v in mods:
        if v not in index: visit(v)
    for comp in sccs:
        failed = True
        print(f"FAIL: cycle in {src}: " + ', '.join('::'.join(c) or '(root)' for c in sorted(comp)))
sys.exit(1 if failed else 0)
PY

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

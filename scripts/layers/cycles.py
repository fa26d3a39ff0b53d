"""Import cycles between the modules (files) of each crate of the workspace.

An edge a -> b is a path in a's code that names an item of b: `use crate::...`,
`use super::...`/`self::...` (use trees with groups expanded), or such a path inline.
A path through a `pub use` re-export counts as an edge to the module that defines the item.
Unit-test code (`#[cfg(test)] mod tests { ... }` and `tests.rs` files) is left out: tests
may use anything. Prints one line per cycle; exit status 1 if there is one.
Usage: python3 scripts/layers/cycles.py [ROOT]   (ROOT: the workspace; default: cwd)
"""
import pathlib
import re
import sys

IDENT = r'[A-Za-z_][A-Za-z0-9_]*'


def module_of(src, path):
    parts = list(path.relative_to(src).with_suffix('').parts)
    if parts[-1] in ('mod', 'lib', 'main'):
        parts = parts[:-1]
    return tuple(parts)


def strip_comments_and_tests(text):
    text = re.sub(r'//[^\n]*', '', text)
    out, i = [], 0
    for match in re.finditer(r'#\[cfg\(test\)\]\s*(pub(\(crate\))?\s+)?mod\s+' + IDENT + r'\s*\{', text):
        if match.start() < i:
            continue
        out.append(text[i:match.start()])
        depth, j = 1, match.end()
        while j < len(text) and depth:
            depth += {'{': 1, '}': -1}.get(text[j], 0)
            j += 1
        i = j
    out.append(text[i:])
    return ''.join(out)


def expand(prefix, tree):
    """`a::{b, c::{d, e}}` -> [[a, b], [a, c, d], [a, c, e]]."""
    tree = tree.strip()
    match = re.match(r'^((?:' + IDENT + r'::)*)\{(.*)\}$', tree, re.S)
    if match:
        head = [p for p in match.group(1).split('::') if p]
        depth, current, items = 0, '', []
        for ch in match.group(2):
            depth += {'{': 1, '}': -1}.get(ch, 0)
            if ch == ',' and depth == 0:
                items.append(current)
                current = ''
            else:
                current += ch
        items.append(current)
        return [p for item in items if item.strip() for p in expand(prefix + head, item)]
    path = re.split(r'\s+as\s+', tree)[0].strip()
    return [prefix + [p for p in path.split('::') if p]]


def cycles(src):
    files = [f for f in sorted(src.rglob('*.rs')) if f.name != 'tests.rs']
    mods = {module_of(src, f): f for f in files}
    texts = {m: strip_comments_and_tests(f.read_text()) for m, f in mods.items()}

    def absolute(m, path):
        if path[0] == 'crate':
            return tuple(path[1:])
        if path[0] == 'self':
            return m + tuple(path[1:])
        if path[0] == 'super':
            base, rest = m, list(path)
            while rest and rest[0] == 'super':
                base, rest = base[:-1], rest[1:]
            return base + tuple(rest)
        return m + tuple(path)  # a path relative to m (inside a `pub use` of m)

    reexports = {}
    for m, text in texts.items():
        for tree in re.findall(r'\bpub(?:\([a-z]+\))?\s+use\s+([^;]+);', text):
            for path in expand([], tree):
                path = [p for p in path if p != 'self']
                if path:
                    full = absolute(m, path)
                    reexports[m + (full[-1],)] = full[:-1]

    def resolve(m, path):
        full = absolute(m, path)
        for _ in range(8):
            if full[:-1] + (full[-1],) in reexports and full not in mods:
                full = reexports[full] + (full[-1],)
            else:
                break
        while full and full not in mods:
            full = full[:-1]
        return full

    edges = {m: set() for m in mods}
    for m, text in texts.items():
        paths = [p for tree in re.findall(r'\buse\s+((?:crate|super|self)\b[^;]+);', text) for p in expand([], tree)]
        paths += [p.split('::') for p in re.findall(r'\b((?:crate|super|self)(?:::' + IDENT + r')+)', text)]
        for path in paths:
            target = resolve(m, path)
            if target != m:
                edges[m].add(target)

    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in mods:
        if v not in index:
            visit(v)
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.')
    failed = False
    for src in sorted(root.glob('crates/*/src')) + [root / 'src']:
        for component in cycles(src):
            failed = True
            print(f"FAIL: cycle in {src.relative_to(root)}: " + ', '.join('::'.join(c) or '(root)' for c in component))
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main()

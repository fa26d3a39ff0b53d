#!/usr/bin/env bash
# Makes target/trackeval-venv with PyPI trackeval 1.3.0 and numpy: the oracle that
# tests/eval_layouts.rs runs (scripts/trackeval_layout.py). Prints the venv's python.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${CARGO_TARGET_DIR:-target}/trackeval-venv
if ! "$venv/bin/python" -c 'import trackeval, numpy, scipy' 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check trackeval==1.3.0 "numpy>=2.3,<3" "scipy>=1.11,<2"
fi
echo "$venv/bin/python"

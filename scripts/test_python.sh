#!/usr/bin/env bash
# Builds and tests the Python package (crates/mottrack-py) from a fresh clone:
#   1. a venv under target/py-venv (python3 -m venv; $PYTHON picks the interpreter);
#   2. pip installs pytest, numpy, maturin (the build backend, from PyPI) and then
#      ./crates/mottrack-py, built by that maturin (no build isolation: no index lookups
#      after the first run) with CARGO_TARGET_DIR=target/py, so that it never waits for or
#      fights the outer cargo's build directory lock;
#   3. builds the release CLI (target/release/mottrack) unless $MOTTRACK_BIN names one:
#      the tests compare the package against `mottrack run`;
#   4. runs pytest on crates/mottrack-py/tests with MOTTRACK_REPO set to the repo root.
# Exit status: pytest's; "no tests collected" (5) counts as a failure. Extra arguments go
# to pytest. MOTTRACK_REQUIRE_SHARED=1 makes the tests that need ../shared fail, not skip,
# without it. tests/python.rs runs this script under `cargo test`.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
python="${PYTHON:-python3}"
venv="$repo/target/py-venv"
mkdir -p "$repo/target"

if [ ! -x "$venv/bin/python" ]; then
    echo "test_python.sh: creating $venv" >&2
    "$python" -m venv "$venv"
fi
# The venv first on PATH: maturin's build hook runs the `maturin` executable.
export PATH="$venv/bin:$PATH"
pip=("$venv/bin/python" -m pip --disable-pip-version-check --quiet)
"${pip[@]}" install pytest numpy "maturin>=1.9,<2.0"
# The package itself; pip builds it in place (the workspace around the crate is needed).
echo "test_python.sh: pip install ./crates/mottrack-py" >&2
CARGO_TARGET_DIR="$repo/target/py" "${pip[@]}" install --no-build-isolation --force-reinstall --no-deps \
    ./crates/mottrack-py

if [ -z "${MOTTRACK_BIN:-}" ]; then
    echo "test_python.sh: cargo build --release --bin mottrack" >&2
    cargo build --release --quiet --bin mottrack
    # CARGO_TARGET_DIR, when set, moves the binary.
    MOTTRACK_BIN="${CARGO_TARGET_DIR:-$repo/target}/release/mottrack"
fi
export MOTTRACK_BIN MOTTRACK_REPO="$repo"

status=0
"$venv/bin/python" -m pytest -q -p no:cacheprovider "$repo/crates/mottrack-py/tests" "$@" || status=$?
if [ "$status" -eq 5 ]; then
    echo "test_python.sh: pytest collected no tests" >&2
    exit 1
fi
exit "$status"

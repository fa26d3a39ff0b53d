#!/usr/bin/env bash
# Builds and tests the Python package (crates/mottrack-py) from a fresh clone:
#   1. builds the release CLI (target/release/mottrack) unless $MOTTRACK_BIN names one:
#      the tests compare the package against `mottrack run`;
#   2. for numpy 2.x and numpy 1.26, a venv (target/py-venv, target/py-venv-np1; python3 -m
#      venv, $PYTHON picks the interpreter) where pip installs pytest, numpy, pandas, the
#      oracle trackeval 1.3.0, maturin (the build backend, from PyPI) and then
#      ./crates/mottrack-py, built by that maturin (no build isolation) with
#      CARGO_TARGET_DIR=target/py, so that it never waits for or fights the outer cargo's
#      build directory lock (the second install reuses the first's build);
#   3. runs pytest on crates/mottrack-py/tests in each, with MOTTRACK_REPO set to the repo root.
# Exit status: pytest's (the last failing run's); "no tests collected" (5) counts as a failure. Extra arguments go
# to pytest. MOTTRACK_REQUIRE_SHARED=1 makes the tests that need ../shared fail, not skip,
# without it. tests/python.rs runs this script under `cargo test`.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
python="${PYTHON:-python3}"
mkdir -p "$repo/target"

if [ -z "${MOTTRACK_BIN:-}" ]; then
    echo "test_python.sh: cargo build --release --bin mottrack" >&2
    cargo build --release --quiet --bin mottrack
    # CARGO_TARGET_DIR, when set, moves the binary.
    MOTTRACK_BIN="${CARGO_TARGET_DIR:-$repo/target}/release/mottrack"
fi
export MOTTRACK_BIN MOTTRACK_REPO="$repo"

# setup VENV NUMPY_SPEC: the venv with pytest, pandas, numpy, maturin, the oracle (PyPI
# trackeval 1.3.0) and the package. trackeval 1.3.0 declares numpy >= 2.3 on Python >= 3.11
# but runs on 1.26: beside numpy 1.x it is installed without its dependencies (its
# MOTChallenge code needs numpy and scipy only).
setup() {
    local venv=$1 numpy_spec=$2
    if [ ! -x "$venv/bin/python" ]; then
        echo "test_python.sh: creating $venv" >&2
        "$python" -m venv "$venv"
    fi
    local pip=("$venv/bin/python" -m pip --disable-pip-version-check --quiet)
    case "$numpy_spec" in
        numpy\<2*)
            "${pip[@]}" install pytest "$numpy_spec" "scipy>=1.11,<1.14" "pandas<2.3" "maturin>=1.9,<2.0" "optuna>=4,<5"
            "${pip[@]}" install --no-deps trackeval==1.3.0 ;;
        *)
            "${pip[@]}" install pytest "$numpy_spec" scipy pandas "maturin>=1.9,<2.0" "optuna>=4,<5" trackeval==1.3.0 ;;
    esac
    # The package itself; pip builds it in place (the workspace around the crate is needed).
    # The venv first on PATH: maturin's build hook runs the `maturin` executable.
    echo "test_python.sh: pip install ./crates/mottrack-py into $venv" >&2
    PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$repo/target/py" "${pip[@]}" install --no-build-isolation \
        --force-reinstall --no-deps ./crates/mottrack-py
}

# The numpy matrix: numpy 2.x (target/py-venv) and numpy 1.26 (target/py-venv-np1);
# MOTTRACK_NUMPY=2 or MOTTRACK_NUMPY=1 runs one.
status=0
for numpy in ${MOTTRACK_NUMPY:-2 1}; do
    case "$numpy" in
        2) venv="$repo/target/py-venv" spec="numpy>=2.3,<3" ;;
        1) venv="$repo/target/py-venv-np1" spec="numpy<2,>=1.26" ;;
        *) echo "test_python.sh: MOTTRACK_NUMPY must be 1 or 2, found $numpy" >&2; exit 2 ;;
    esac
    setup "$venv" "$spec"
    echo "test_python.sh: pytest with $("$venv/bin/python" -c 'import numpy; print("numpy", numpy.__version__)')" >&2
    result=0
    # The Slurm test runs once, beside numpy 2 (it exercises the CLI, not numpy).
    once=()
    [ "$numpy" = 1 ] && once=(--deselect "$repo/crates/mottrack-py/tests/test_slurm.py::test_tune_array_under_real_slurm")
    "$venv/bin/python" -m pytest -q -p no:cacheprovider "$repo/crates/mottrack-py/tests" "${once[@]}" "$@" || result=$?
    if [ "$result" -eq 5 ]; then
        echo "test_python.sh: pytest collected no tests" >&2
        result=1
    fi
    [ "$result" -eq 0 ] || status=$result
done
exit "$status"

"""Shared fixtures of the mottrack Python tests.

MOTTRACK_REPO names the repository root (scripts/test_python.sh sets it; default: two
folders up); the benchmark data is ../shared beside it. MOTTRACK_BIN names the release CLI
the Tracker tests compare against (default: target/release/mottrack). Without ../shared the
tests that need it skip, unless MOTTRACK_REQUIRE_SHARED=1, which makes them fail.
"""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(os.environ.get("MOTTRACK_REPO", Path(__file__).resolve().parents[3]))
SHARED = (REPO / ".." / "shared").resolve()


def require(path: Path) -> Path:
    """`path` under ../shared, or skip (fail under MOTTRACK_REQUIRE_SHARED=1) without it."""
    if path.exists():
        return path
    message = f"{path} not found: this test needs the shared benchmark data (../shared beside the repo)"
    if os.environ.get("MOTTRACK_REQUIRE_SHARED") == "1":
        pytest.fail(message + ", and MOTTRACK_REQUIRE_SHARED=1 requires it")
    pytest.skip(message)


def require_module(name: str):
    """The module `name` (e.g. the oracle trackeval), or skip (fail under
    MOTTRACK_REQUIRE_SHARED=1) without it; scripts/test_python.sh installs the oracles."""
    try:
        return __import__(name)
    except ImportError as err:
        message = f"{name} is not installed ({err}); scripts/test_python.sh installs it"
        if os.environ.get("MOTTRACK_REQUIRE_SHARED") == "1":
            pytest.fail(message)
        pytest.skip(message)


@pytest.fixture(scope="session")
def shared() -> Path:
    require(SHARED / "data")
    require(SHARED / "reference")
    return SHARED


@pytest.fixture(scope="session")
def mottrack_bin() -> Path:
    path = Path(os.environ.get("MOTTRACK_BIN", REPO / "target" / "release" / "mottrack"))
    if not path.is_file():
        pytest.fail(f"the mottrack CLI {path} is not built (scripts/test_python.sh builds it; or set MOTTRACK_BIN)")
    return path


def run_cli(mottrack_bin: Path, *args: str) -> None:
    done = subprocess.run([str(mottrack_bin), *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError(f"mottrack {' '.join(args)} failed ({done.returncode}):\n{done.stderr}")

"""scripts/slurm/tune-array.sh under a real single-node Slurm (slurmctld + slurmd on
localhost, started by scripts/slurm/test-local.sh): the array's merged best equals the
unsharded run's. scripts/test_python.sh runs it once, in its numpy 2 venv (deselected beside numpy 1.26)."""

import os
import shutil
import subprocess

import pytest

from conftest import REPO


def test_tune_array_under_real_slurm(shared, mottrack_bin):
    can_install = os.geteuid() == 0 and shutil.which("apt-get")
    if not shutil.which("slurmctld") and not can_install:
        message = "Slurm (slurm-wlm, munge) is not installed and cannot be installed here (needs root and apt-get)"
        if os.environ.get("MOTTRACK_REQUIRE_SHARED") == "1":
            pytest.fail(message)
        pytest.skip(message)
    env = dict(os.environ, MOTTRACK=str(mottrack_bin), SHARED=str(shared))
    done = subprocess.run(["bash", str(REPO / "scripts/slurm/test-local.sh")], env=env, capture_output=True,
                          text=True, timeout=900)
    assert done.returncode == 0, f"stdout:\n{done.stdout}\nstderr:\n{done.stderr}"
    assert "OK: the merged best.toml and trials.csv" in done.stderr

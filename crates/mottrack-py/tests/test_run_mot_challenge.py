"""TrackEval's run_mot_challenge.py flow (tests/scripts/run_mot_challenge_flow.py), with its
own argument names, on PyPI's trackeval and on mottrack.compat.trackeval: the same printed
output (but for the timing lines) and the same files."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import require, require_module

FLOW = Path(__file__).parent / "scripts" / "run_mot_challenge_flow.py"


def flow(module, *args):
    env = dict(os.environ, FLOW_MODULE=module)
    return subprocess.run([sys.executable, str(FLOW), *args], env=env, capture_output=True, text=True)


def comparable(stdout, out):
    """The printed lines, without what differs by design: the timing lines, the default
    error-log path, the run's own output folder and trackeval's import notes."""
    keep = []
    for line in stdout.replace(str(out), "OUT").splitlines():
        if line.startswith(("LOG_ON_ERROR", "Error importing BURST")) or " sec" in line or "finished in" in line:
            continue
        if line.strip() == "Timing analysis:":
            continue
        keep.append(line)
    return keep


def test_run_mot_challenge_flow(shared, tmp_path):
    require_module("trackeval")
    small = require(shared / "reference/trackeval/mot_small")
    runs = {}
    for module in ["trackeval", "mottrack"]:
        # The results are written beside the tracker files (OUTPUT_FOLDER None: on the
        # command line it would become a list), so into a copy of them.
        trackers = tmp_path / module / "MOT17-train"
        shutil.copytree(small / "trackers/mot_challenge/MOT17-train/mmtest/data", trackers / "mmtest/data")
        done = flow(module, "--GT_FOLDER", str(small / "gt/mot_challenge"), "--TRACKERS_FOLDER", str(tmp_path / module),
                    "--BENCHMARK", "MOT17", "--SPLIT_TO_EVAL", "train", "--TRACKERS_TO_EVAL", "mmtest",
                    "--METRICS", "HOTA", "CLEAR", "Identity", "--USE_PARALLEL", "False", "--PLOT_CURVES", "False")
        assert done.returncode == 0, done.stderr
        runs[module] = comparable(done.stdout, tmp_path / module)
    assert runs["mottrack"] == runs["trackeval"]
    assert "HOTA: mmtest-pedestrian" + " " * 12 + "HOTA" in "\n".join(runs["mottrack"])
    for file in ["pedestrian_summary.txt", "pedestrian_detailed.csv"]:
        ours = (tmp_path / "mottrack/MOT17-train/mmtest" / file).read_bytes()
        assert ours == (tmp_path / "trackeval/MOT17-train/mmtest" / file).read_bytes(), file


def test_flow_with_an_unsupported_metric_names_it(shared, tmp_path):
    small = require(shared / "reference/trackeval/mot_small")
    done = flow("mottrack", "--GT_FOLDER", str(small / "gt/mot_challenge"), "--TRACKERS_FOLDER",
                str(small / "trackers/mot_challenge"), "--METRICS", "HOTA", "VACE", "--PRINT_CONFIG", "False")
    assert done.returncode != 0
    assert "NotImplementedError" in done.stderr and "VACE" in done.stderr

"""mottrack.Tracker fed MOT17-05-FRCNN frame by frame gives, for every built-in tracker,
the result file `mottrack run` writes, byte for byte."""

import configparser

import numpy as np
import pytest

import mottrack
from conftest import require, run_cli

SEQ = "MOT17-05-FRCNN"
TRACKERS = mottrack.built_in_trackers()
# A config with post-processing: ByteTrack with dti-style interpolation.
INTERPOLATED = {"postprocess.interpolate_max_gap": 20, "postprocess.interpolate_min_track_len": 5}


def mot_rows(rows):
    """Rows `[frame, id, x, y, w, h, ...]` as `mottrack run` writes them (`%.2f` boxes)."""
    return "".join(
        f"{int(r[0])},{int(r[1])},{r[2]:.2f},{r[3]:.2f},{r[4]:.2f},{r[5]:.2f},1,-1,-1,-1\n" for r in rows
    )


@pytest.fixture(scope="session")
def sequence(shared):
    """(length, detections matrix, rows of each frame)."""
    info = configparser.ConfigParser()
    info.read(require(shared / "data/MOT17/train" / SEQ / "seqinfo.ini"))
    length = int(info["Sequence"]["seqLength"])
    detections = np.load(require(shared / "data/detections/MOT17_train" / f"{SEQ}.npy"))
    assert detections.shape[1] == 135
    frames = detections[:, 0].astype(int)
    per_frame = {f: np.flatnonzero(frames == f) for f in range(1, length + 1)}
    return length, detections, per_frame


@pytest.fixture(scope="session")
def cli_results(shared, mottrack_bin, tmp_path_factory):
    """The results folder of one `mottrack run` of every built-in tracker on SEQ, and of
    the interpolating ByteTrack."""
    out = tmp_path_factory.mktemp("run")
    common = [
        "run", "--mot-dir", str(shared / "data/MOT17/train"),
        "--detections", str(shared / "data/detections/MOT17_train"),
        "--seq", SEQ, "--no-eval", "--out", str(out),
    ]
    run_cli(mottrack_bin, *common, "--variant", ",".join(TRACKERS))
    sets = [a for key, value in INTERPOLATED.items() for a in ("--set", f"{key}={value}")]
    run_cli(mottrack_bin, *common, "--variant", "bytetrack", *sets)
    return out


def track(tracker, sequence, features_dtype=None):
    """Feeds every frame; returns the concatenated update() rows."""
    length, detections, per_frame = sequence
    out = []
    for frame in range(1, length + 1):
        rows = detections[per_frame[frame]]
        features = None
        if tracker.needs_features:
            features = rows[:, 7:] if features_dtype is None else rows[:, 7:].astype(features_dtype)
        got = tracker.update(frame, rows[:, 2:6], rows[:, 6], features)
        assert got.dtype == np.float64 and got.ndim == 2 and got.shape[1] == 7
        assert (got[:, 0] == frame).all()
        index = got[:, 6]
        assert ((index == -1) | ((index >= 0) & (index < len(rows)))).all()
        assert (index == np.round(index)).all()
        out.append(got)
    return np.concatenate(out)


@pytest.mark.parametrize("name", TRACKERS)
def test_frame_by_frame_equals_mottrack_run(name, sequence, cli_results, shared):
    expected = (cli_results / name / f"{SEQ}.txt").read_text()
    tracker = mottrack.Tracker(name)
    if tracker.needs_camera:
        # The camera-motion file `run` reads for the sequence.
        tracker = mottrack.Tracker(name, camera=require(shared / "data/cmc" / mottrack.camera_file_name(SEQ)))
    assert tracker.name == name
    rows = track(tracker, sequence)
    assert mot_rows(rows) == expected
    # No built-in config post-processes, so finish() is the same text.
    assert tracker.finish() == expected
    assert len(rows) > 1000


def test_finish_applies_the_postprocessing(sequence, cli_results):
    tracker = mottrack.Tracker("bytetrack", set=INTERPOLATED)
    name = "bytetrack+interpolate_max_gap=20+interpolate_min_track_len=5"
    assert tracker.name == name
    rows = track(tracker, sequence)
    expected = (cli_results / name / f"{SEQ}.txt").read_text()
    plain = (cli_results / "bytetrack" / f"{SEQ}.txt").read_text()
    # update() returns the rows before interpolation (the plain ByteTrack's); finish()
    # the interpolated file.
    assert mot_rows(rows) == plain
    text = tracker.finish()
    assert text == expected and len(text.splitlines()) > len(plain.splitlines())
    with pytest.raises(mottrack.ArgumentError, match="finished"):
        tracker.update(10**6, np.zeros((0, 4)), np.zeros(0))


def test_float32_features_are_read_as_the_npy_reader_reads_them(sequence, cli_results):
    # The .npy reader casts features to float32 before normalising: float32 input is the same.
    tracker = mottrack.Tracker("baseline")
    rows = track(tracker, sequence, features_dtype=np.float32)
    assert mot_rows(rows) == (cli_results / "baseline" / f"{SEQ}.txt").read_text()


def test_det_index_names_the_matched_input_row(sequence):
    length, detections, per_frame = sequence
    tracker = mottrack.Tracker("ocsort")
    matched = 0
    for frame in range(1, length + 1):
        rows = detections[per_frame[frame]]
        # Reverse the file order: det_index is a position in the rows given.
        rows = rows[::-1]
        got = tracker.update(frame, rows[:, 2:6], rows[:, 6])
        for row in got:
            if row[6] >= 0:
                # OC-SORT writes a matched track's last observation: that detection's box.
                assert np.allclose(row[2:6], rows[int(row[6]), 2:6], atol=1e-6)
                matched += 1
    assert matched > 1000


def test_empty_frames_and_list_inputs():
    tracker = mottrack.Tracker("sort")
    assert tracker.update(1, np.zeros((0, 4)), np.zeros(0)).shape == (0, 7)
    got = tracker.update(2, [[10, 20, 30, 60]], [0.9])
    assert got.shape == (1, 7) and got[0, 1] == 1 and got[0, 6] == 0
    assert tracker.update(3, np.empty((0, 4), dtype=np.float32), []).shape == (0, 7)
    assert tracker.update(4, [], []).shape == (0, 7)
    assert tracker.update(5, np.empty(0), np.empty(0), np.empty((0, 128))).shape == (0, 7)

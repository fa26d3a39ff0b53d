"""Every built-in tracker, fed frame by frame (Tracker.update, rows formatted as `mottrack
run` formats them) and run by mottrack.track, gives `mottrack run`'s result file byte for
byte: on the three MOT17 train sequences with appearance features and on the bundled
benchmark."""

import configparser
import os
from pathlib import Path

import numpy as np
import pytest

import mottrack
from conftest import REPO, require, run_cli
from test_tracker import TRACKERS, mot_rows

MOT17 = ["MOT17-05-FRCNN", "MOT17-09-FRCNN", "MOT17-09-SDP"]
BUNDLED = REPO / "data/synth"


def dataset_folders(which, shared):
    if which == "MOT17":
        return require(shared / "data/MOT17/train"), require(shared / "data/detections/MOT17_train"), MOT17
    names = sorted(p.stem for p in (BUNDLED / "detections").glob("*.npy"))
    return BUNDLED / "train", BUNDLED / "detections", names


@pytest.fixture(scope="session", params=["MOT17", "bundled"])
def dataset(request, shared, mottrack_bin, tmp_path_factory):
    """(split folder, detections folder, sequences, `mottrack run` results folder)."""
    split, detections, names = dataset_folders(request.param, shared)
    out = tmp_path_factory.mktemp(f"run-{request.param}")
    run_cli(mottrack_bin, "run", "--mot-dir", str(split), "--detections", str(detections), "--seq", ",".join(names),
            "--variant", ",".join(TRACKERS), "--no-eval", "--out", str(out))
    return split, detections, names, out


def length_of(split, name):
    info = configparser.ConfigParser()
    info.read(split / name / "seqinfo.ini")
    return int(info["Sequence"]["seqLength"])


@pytest.mark.parametrize("name", TRACKERS)
def test_every_tracker_frame_by_frame_and_track_equal_run(name, dataset):
    split, detections, names, out = dataset
    texts = mottrack.track(split, name, detections=detections, names=names)
    assert sorted(texts) == sorted(names)
    for seq in names:
        expected = (out / name / f"{seq}.txt").read_text()
        assert texts[seq] == expected, f"track {name} {seq}"
        rows = np.load(detections / f"{seq}.npy")
        lead = 7 if rows.shape[1] == 7 + 128 else 10
        tracker = mottrack.Tracker(name)
        if tracker.needs_camera:
            # The camera-motion file `run` reads (per-frame warps: test_errors.py).
            gmc = split.parent.parent / "cmc" / mottrack.camera_file_name(seq)
            tracker = mottrack.Tracker(name, camera=gmc)
        frames = rows[:, 0].astype(int)
        got = []
        for frame in range(1, length_of(split, seq) + 1):
            picked = rows[frames == frame]
            features = picked[:, lead:] if tracker.needs_features else None
            got.append(tracker.update(frame, picked[:, 2:6], picked[:, 6], features))
        assert mot_rows(np.concatenate(got)) == expected, f"frame by frame {name} {seq}"
        assert expected.count("\n") > 100


def test_track_arrays_interpolation_and_out(shared, tmp_path, mottrack_bin):
    split, detections, names = dataset_folders("MOT17", shared)
    seq = names[0]
    arrays = {seq: np.load(detections / f"{seq}.npy")}
    sets = {"postprocess.interpolate_max_gap": 20, "postprocess.interpolate_min_track_len": 5}
    texts = mottrack.track(arrays, "bytetrack", lengths={seq: length_of(split, seq)}, set=sets, out=tmp_path / "py")
    args = [a for key, value in sets.items() for a in ("--set", f"{key}={value}")]
    run_cli(mottrack_bin, "run", "--mot-dir", str(split), "--detections", str(detections), "--seq", seq,
            "--variant", "bytetrack", *args, "--no-eval", "--out", str(tmp_path / "cli"))
    variant = "bytetrack+interpolate_max_gap=20+interpolate_min_track_len=5"
    expected = (tmp_path / "cli" / variant / f"{seq}.txt").read_text()
    assert texts[seq] == expected
    assert (tmp_path / "py" / variant / f"{seq}.txt").read_text() == expected
    with pytest.raises(mottrack.InputError, match="lengths"):
        mottrack.track(arrays, "sort")
    bad = {seq: arrays[seq].copy()}
    bad[seq][5, 0] = 10**6
    with pytest.raises(mottrack.InputError, match=r"row 5: frame 1e\+06 is outside"):
        mottrack.track(bad, "sort", lengths={seq: length_of(split, seq)})
    # sort reads det/det.txt where there is no .npy; an appearance tracker cannot.
    with pytest.raises(mottrack.InputError, match="no such detection file"):
        mottrack.track(split, "baseline", detections=tmp_path, names=[seq])


def test_track_without_feature_files_reads_det_txt_as_run_does(shared, tmp_path, mottrack_bin):
    split, _, names = dataset_folders("MOT17", shared)
    empty = tmp_path / "no-npy"
    empty.mkdir()
    trackers = [t for t in mottrack.built_in_trackers() if not mottrack.Tracker(t).needs_features]
    assert {"sort", "bytetrack", "ocsort", "botsort"} <= set(trackers)
    run_cli(mottrack_bin, "run", "--mot-dir", str(split), "--detections", str(empty), "--seq", ",".join(names),
            "--variant", ",".join(trackers), "--no-eval", "--out", str(tmp_path / "cli"))
    for name in trackers:
        texts = mottrack.track(split, name, names=names)
        for seq in names:
            expected = (tmp_path / "cli" / name / f"{seq}.txt").read_text()
            assert expected.count("\n") > 100 and texts[seq] == expected, f"{name} {seq}"
    rows = mottrack.read_det_txt(split / names[0] / "det" / "det.txt", length_of(split, names[0]))
    assert rows.shape[1] == 7 and (np.diff(rows[:, 0]) >= 0).all()
    with pytest.raises(mottrack.InputError, match="compares appearance"):
        mottrack.track(split, "baseline", names=names)

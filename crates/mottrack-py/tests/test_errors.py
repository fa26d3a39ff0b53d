"""Errors raise mottrack.MottrackError (a subclass per kind) with the Rust message, which
names the file and line."""

import shutil

import numpy as np
import pytest

import mottrack


def test_exception_classes():
    for cls in [mottrack.InputError, mottrack.ConfigError, mottrack.ArgumentError, mottrack.TrackingError]:
        assert issubclass(cls, mottrack.MottrackError)
    assert issubclass(mottrack.MottrackError, Exception)
    assert mottrack.MottrackError.__module__ == "mottrack"


@pytest.fixture
def small_copy(shared, tmp_path):
    """A writable copy of mot_small's MOT17-train gt and tracker."""
    base = shared / "reference/trackeval/mot_small"
    gt = tmp_path / "gt"
    shutil.copytree(base / "gt/mot_challenge/MOT17-train", gt)
    results = tmp_path / "results"
    shutil.copytree(base / "trackers/mot_challenge/MOT17-train/mmtest/data", results)
    return gt, results


def corrupt_line(path, number, text):
    lines = path.read_text().splitlines(keepends=True)
    lines[number - 1] = text + "\n"
    path.write_text("".join(lines))


def test_a_bad_gt_line_names_the_file_and_line(small_copy):
    gt, results = small_copy
    sequence = sorted(p.name for p in gt.iterdir() if p.is_dir())[0]
    path = gt / sequence / "gt/gt.txt"
    corrupt_line(path, 3, "1,2,oops,4,5,6,1,1,1")
    with pytest.raises(mottrack.InputError) as error:
        mottrack.evaluate(gt, results)
    assert f"{path}:3:" in str(error.value)


def test_a_bad_result_line_names_the_file_and_line(small_copy):
    gt, results = small_copy
    path = sorted(results.glob("*.txt"))[0]
    corrupt_line(path, 2, "1,1,10,20")
    with pytest.raises(mottrack.InputError) as error:
        mottrack.evaluate(gt, results)
    assert f"{path}:2:" in str(error.value)


def test_a_missing_result_file_is_named(small_copy):
    gt, results = small_copy
    path = sorted(results.glob("*.txt"))[0]
    path.unlink()
    with pytest.raises(mottrack.InputError, match=path.stem):
        mottrack.evaluate(gt, results)


def test_missing_folders(tmp_path):
    with pytest.raises(mottrack.InputError, match="does not exist"):
        mottrack.evaluate(tmp_path / "nope", tmp_path)


def test_config_errors(tmp_path):
    with pytest.raises(mottrack.ConfigError, match="did you mean baseline"):
        mottrack.Tracker("basline")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n[detections\nmin_confidence = 0.3\n')
    with pytest.raises(mottrack.ConfigError) as error:
        mottrack.Tracker(bad)
    assert f"{bad}:2:" in str(error.value)
    with pytest.raises(mottrack.ConfigError, match="no such key"):
        mottrack.Tracker("dice-memory", set={"stages.memory.max_agee": 90})
    with pytest.raises(mottrack.ConfigError, match="holds an integer, not a string"):
        mottrack.Tracker("dice-memory", set={"stages.memory.max_age": "soon"})
    with pytest.raises(mottrack.ArgumentError, match="frame_rate"):
        mottrack.Tracker("sort", frame_rate=0)


def test_set_and_config_files(tmp_path):
    changed = mottrack.Tracker("dice-memory", set={"stages.memory.max_age": 90, "stages.memory.max_cosine_distance": None})
    assert changed.name == "dice-memory+max_age=90+max_cosine_distance=off"
    assert "max_age = 90" in changed.config_text
    path = tmp_path / "mine.toml"
    path.write_text(changed.config_text)
    assert mottrack.Tracker(str(path)).name == changed.name
    assert mottrack.Tracker(path, frame_rate=25).frame_rate == 25


def test_update_errors():
    tracker = mottrack.Tracker("baseline")
    boxes, scores = np.array([[1.0, 2.0, 30.0, 60.0]]), np.array([0.9])
    with pytest.raises(mottrack.InputError, match="features .N, D. are required"):
        tracker.update(1, boxes, scores)
    with pytest.raises(mottrack.InputError, match="all zeros"):
        tracker.update(1, boxes, scores, np.zeros((1, 8)))
    with pytest.raises(mottrack.InputError, match="expected 1 rows"):
        tracker.update(1, boxes, scores, np.ones((2, 8)))
    with pytest.raises(mottrack.InputError, match=r"frame 1: row 0: box width and height must be positive"):
        tracker.update(1, np.array([[1.0, 2.0, 0.0, 60.0]]), scores, np.ones((1, 8)))
    with pytest.raises(mottrack.InputError, match="non-finite"):
        tracker.update(1, np.array([[np.nan, 2.0, 3.0, 60.0]]), scores, np.ones((1, 8)))
    with pytest.raises(mottrack.InputError, match=r"shape \(N, 4\)"):
        tracker.update(1, np.ones((1, 5)), scores, np.ones((1, 8)))
    with pytest.raises(mottrack.InputError, match="expected 1 values"):
        tracker.update(1, boxes, np.ones(3), np.ones((1, 8)))
    assert tracker.update(1, boxes, scores, np.ones((1, 8))).shape == (0, 7)
    with pytest.raises(mottrack.InputError, match="earlier frames had 8"):
        tracker.update(2, boxes, scores, np.ones((1, 4)))
    with pytest.raises(mottrack.ArgumentError, match="frames must increase"):
        tracker.update(1, boxes, scores, np.ones((1, 8)))
    with pytest.raises(mottrack.ArgumentError, match="1-based"):
        mottrack.Tracker("sort").update(0, boxes, scores)


def test_camera_motion_errors(tmp_path):
    boxes, scores = np.array([[1.0, 2.0, 30.0, 60.0]]), np.array([0.9])
    tracker = mottrack.Tracker("botsort")
    assert tracker.needs_camera and not mottrack.Tracker("sort").needs_camera
    with pytest.raises(mottrack.InputError, match=r"camera: expected a 2x3 warp"):
        tracker.update(1, boxes, scores, camera=np.eye(3))
    with pytest.raises(mottrack.InputError, match=r"camera: non-finite value"):
        tracker.update(1, boxes, scores, camera=[[1, 0, np.inf], [0, 1, 0]])
    with pytest.raises(mottrack.ArgumentError, match=r"botsort compensates camera motion: pass .*camera=\[\[a, b, tx\]"):
        tracker.update(1, boxes, scores)
    # Refused before tracking: the tracker goes on.
    assert tracker.update(1, boxes, scores, camera=[1, 0, 0, 0, 1, 0]).shape[1] == 7
    short = tmp_path / "GMC-X.txt"
    short.write_text("0\t1\t0\t0\t0\t1\t0\t\n")
    tracker = mottrack.Tracker("botsort", camera=short)
    tracker.update(1, boxes, scores)
    with pytest.raises(mottrack.TrackingError, match="has 1 lines and has none for tracker step 2"):
        tracker.update(2, boxes, scores)
    with pytest.raises(mottrack.InputError, match="no-such.txt"):
        mottrack.Tracker("botsort", camera=tmp_path / "no-such.txt")
    assert mottrack.camera_file_name("MOT17-05-FRCNN") == "GMC-MOT17-05.txt"
    arrays = {"MOT17-05-FRCNN": np.array([[1, -1, 1, 2, 30, 60, 0.9, -1, -1, -1]], dtype=np.float64)}
    with pytest.raises(mottrack.InputError, match=r"pass cmc=<folder of GMC-<VIDEO>.txt>.*GMC-MOT17-05.txt"):
        mottrack.track(arrays, "botsort", lengths={"MOT17-05-FRCNN": 3})
    with pytest.raises(mottrack.InputError, match=r"GMC-MOT17-05.txt: no camera-motion file"):
        mottrack.track(arrays, "botsort", lengths={"MOT17-05-FRCNN": 3}, cmc=tmp_path)


def test_per_step_warps_equal_the_camera_file_across_an_empty_frame(tmp_path):
    lines = [f"{k}\t1.0\t0.0\t{2.0 * k}\t0.0\t1.0\t1.0\t" for k in range(12)]
    gmc = tmp_path / "GMC-X.txt"
    gmc.write_text("\n".join(lines) + "\n")
    by_file, by_warp = mottrack.Tracker("botsort", camera=gmc), mottrack.Tracker("botsort")
    step, rows = 0, 0
    for frame in range(1, 11):
        boxes = np.empty((0, 4)) if frame == 4 else np.array(
            [[100.0 + 3 * frame, 50.0, 30.0, 60.0], [300.0 - 2 * frame, 80.0, 40.0, 80.0]])
        scores = np.full(len(boxes), 0.9)
        warp = np.array(lines[step].split("\t")[1:7], dtype=np.float64).reshape(2, 3)
        a = by_file.update(frame, boxes, scores)
        b = by_warp.update(frame, boxes, scores, camera=warp)
        assert np.array_equal(a, b), frame
        rows += len(a)
        step += 1 if len(boxes) else 0   # botsort skips empty frames: no step, no line
    assert rows > 5 and by_file.finish() == by_warp.finish()

"""mottrack.Objective and mottrack.optuna.suggest: a trial's value is that of `mottrack run
--config` + evaluate, every configs/tune space maps onto Optuna's suggest calls, and
examples/optuna_journal.py with 2 workers on one JournalStorage file runs every trial once
and its best parameters reproduce through `mottrack run --config`."""

import subprocess
import sys

import pytest

import mottrack
import mottrack.optuna
from conftest import REPO, require, require_module, run_cli

SEQUENCES = ["MOT17-05-FRCNN", "MOT17-09-FRCNN"]
SPACES = sorted((REPO / "configs/tune").glob("*.toml"))


@pytest.fixture(scope="session")
def data(shared):
    return require(shared / "data/MOT17/train"), require(shared / "data/detections/MOT17_train")


def run_and_evaluate(mottrack_bin, config_text, mot_dir, detections, out, sequences=SEQUENCES):
    config = out / "config.toml"
    out.mkdir(parents=True, exist_ok=True)
    config.write_text(config_text)
    run_cli(mottrack_bin, "run", "--config", str(config), "--mot-dir", str(mot_dir), "--detections", str(detections),
            "--seq", ",".join(sequences), "--no-eval", "--out", str(out / "results"), "--quiet")
    (tracker,) = [p for p in (out / "results").iterdir() if p.is_dir()]
    return mottrack.evaluate(mot_dir, tracker, sequences=sequences).to_dict()[tracker.name]


def test_objective_equals_run_and_evaluate(data, mottrack_bin, tmp_path):
    mot_dir, detections = data
    space = REPO / "configs/tune/sort.toml"
    objective = mottrack.Objective(space, mot_dir, detections, sequences=SEQUENCES, val_sequences="MOT17-09-SDP")
    assert objective.sequences == SEQUENCES and objective.val_sequences == ["MOT17-09-SDP"]
    assert objective.direction == "maximize"
    params = {"stages.sort-iou.iou_threshold": 0.25, "lifecycle.max_age": 12, "lifecycle.min_hits": 2}
    value = objective(params)
    expected = run_and_evaluate(mottrack_bin, objective.config_text(params), mot_dir, detections, tmp_path / "a")
    assert value == expected["COMBINED"]["HOTA"]
    report = objective.report(params)
    assert sorted(report) == sorted(SEQUENCES + ["COMBINED"])
    assert report == {name: expected[name] for name in report}
    val = objective.report(params, split="val")
    assert sorted(val) == ["COMBINED", "MOT17-09-SDP"]
    other = dict(params, **{"lifecycle.max_age": 1})
    assert objective(other) != value
    with pytest.raises(mottrack.ConfigError, match="not a parameter"):
        objective(dict(params, **{"lifecycle.n_init": 3}))
    with pytest.raises(mottrack.ConfigError, match="no value for"):
        objective({"lifecycle.max_age": 12})
    # A built-in tracker as the base: any dotted key, as Tracker(set=...).
    plain = mottrack.Objective("sort", mot_dir, detections, sequences=SEQUENCES, objective="-IDSW")
    assert plain.direction == "minimize"
    assert plain(params) == expected["COMBINED"]["IDSW"]
    with pytest.raises(mottrack.MottrackError, match="HOTTA"):
        mottrack.Objective("sort", mot_dir, detections, sequences=SEQUENCES, objective="HOTTA")


class RecordingTrial:
    """Optuna's suggest API, answering the lowest value."""

    def __init__(self):
        self.calls = []

    def suggest_int(self, name, low, high, step=1, log=False):
        self.calls.append(("int", name, low, high, step, log))
        return low

    def suggest_float(self, name, low, high, log=False):
        self.calls.append(("float", name, low, high, log))
        return low

    def suggest_categorical(self, name, choices):
        self.calls.append(("categorical", name, tuple(choices)))
        return choices[0]


@pytest.mark.parametrize("space", SPACES, ids=[p.stem for p in SPACES])
def test_suggest_maps_every_space(space, data):
    trial = RecordingTrial()
    params = mottrack.optuna.suggest(trial, space)
    keys = [call[1] for call in trial.calls]
    assert list(params) == keys and len(keys) >= 3
    text = space.read_text()
    for key in keys:
        assert f"{key} = " in text
    # The suggested values make a valid config of the space.
    mot_dir, detections = data
    objective = mottrack.Objective(space, mot_dir, detections, sequences="MOT17-05-FRCNN")
    assert "[lifecycle]" in objective.config_text(params)


def test_optuna_journal_example_with_two_workers(data, mottrack_bin, tmp_path):
    optuna = require_module("optuna")
    mot_dir, detections = data
    trials, storage = 10, tmp_path / "study.log"
    done = subprocess.run(
        [sys.executable, str(REPO / "examples/optuna_journal.py"), "--space", str(REPO / "configs/tune/sort.toml"),
         "--mot-dir", str(mot_dir), "--detections", str(detections), "--sequences", *SEQUENCES,
         "--trials", str(trials), "--workers", "2", "--startup", "3", "--storage", str(storage),
         "--out", str(tmp_path / "best.toml")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert f"{trials} trials complete ({trials} in the study) by 2 workers" in done.stdout
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    study = optuna.load_study(study_name="mottrack", storage=JournalStorage(JournalFileBackend(str(storage))))
    numbers = sorted(t.number for t in study.trials)
    assert numbers == list(range(trials)), "every trial once"
    assert all(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)
    best = run_and_evaluate(mottrack_bin, (tmp_path / "best.toml").read_text(), mot_dir, detections, tmp_path / "run")
    assert best["COMBINED"]["HOTA"] == study.best_value


def test_objective_of_a_camera_motion_tracker_equals_run(shared, tmp_path, mottrack_bin):
    split = require(shared / "data/MOT17/train")
    detections = require(shared / "data/detections/MOT17_train")
    seq = "MOT17-05-FRCNN"
    objective = mottrack.Objective("botsort", split, detections, sequences=[seq])
    value = objective({"stages.0.match_thresh": 0.8})
    out = tmp_path / "res"
    run_cli(mottrack_bin, "run", "--mot-dir", str(split), "--detections", str(detections), "--seq", seq,
            "--variant", "botsort", "--set", "stages.0.match_thresh=0.8", "--no-eval", "--out", str(out))
    report = mottrack.evaluate(split, out / "botsort+match_thresh=0.8", sequences=[seq])
    assert value == report.to_dict()[report.trackers[0]]["COMBINED"]["HOTA"]
    with pytest.raises(mottrack.InputError, match="GMC-MOT17-05.txt"):
        mottrack.Objective("botsort", split, detections, sequences=[seq], cmc=tmp_path)

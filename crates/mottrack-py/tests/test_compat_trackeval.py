"""mottrack.compat.trackeval and mottrack.evaluate against PyPI's trackeval (1.3.0) on the
numpy installed beside it, and against TrackEval's reference files: results (every field,
every alpha, key order, int/float/array kinds), printed tables and written files, on
mot_small (MOT15 and MOT17 rules), the MOT17 train tracker, the two MOT16 train trackers
and a crowd of 100. TrackEval runs once per case (session fixture)."""

import contextlib
import gzip
import io
import os

import numpy as np
import pytest

import mottrack
import mottrack.compat.trackeval as compat
from mottrack.compat.trackeval.eval import numpy_sums
from conftest import require, require_module, run_cli

CASES = ["mot_small-MOT15", "mot_small-MOT17", "mot17-train-tracker", "MOT16-trackers", "crowd-100"]


def link(target, path):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.symlink_to(target, target_is_directory=True)


def seq_info(gt_folder, names=None):
    names = names or [p.name for p in gt_folder.iterdir() if (p / "gt" / "gt.txt").is_file()]
    return {name: None for name in sorted(names)}


def case_config(name, shared, mottrack_bin, work):
    """TrackEval's dataset config of a case (results always written under `work`)."""
    small = shared / "reference/trackeval/mot_small"
    if name.startswith("mot_small"):
        benchmark = name.split("-")[1]
        return dict(GT_FOLDER=str(small / "gt/mot_challenge"), TRACKERS_FOLDER=str(small / "trackers/mot_challenge"),
                    BENCHMARK=benchmark, SPLIT_TO_EVAL="train")
    if name == "mot17-train-tracker":
        gt = require(shared / "data/MOT17/train")
        link(require(shared / "reference/trackeval/mot17-train-tracker"), work / "trackers/mot17-train-tracker")
        return dict(GT_FOLDER=str(gt), TRACKERS_FOLDER=str(work / "trackers"), SKIP_SPLIT_FOL=True,
                    SEQ_INFO=seq_info(gt), BENCHMARK="MOT17")
    if name == "MOT16-trackers":
        gt = require(shared / "data/MOT16/train")
        for tracker in ["deepsort-fork", "devkit-sample"]:
            link(require(shared / f"data/tracker-results/{tracker}-MOT16-train"), work / "trackers" / tracker)
        return dict(GT_FOLDER=str(gt), TRACKERS_FOLDER=str(work / "trackers"), SKIP_SPLIT_FOL=True,
                    TRACKER_SUB_FOLDER="", TRACKERS_TO_EVAL=["deepsort-fork", "devkit-sample"],
                    SEQ_INFO=seq_info(gt), BENCHMARK="MOT16")
    assert name == "crowd-100"
    run_cli(mottrack_bin, "synth", "--crowd", "100", "--frames", "300", "--seed", "100", "--out", str(work / "data"))
    tracker = work / "trackers/deepsort"
    tracker.mkdir(parents=True)
    golden = os.environ["MOTTRACK_REPO"] + "/tests/golden/crowd/CROWD-100.txt.gz"
    (tracker / "CROWD-100.txt").write_bytes(gzip.decompress(open(golden, "rb").read()))
    return dict(GT_FOLDER=str(work / "data/train"), TRACKERS_FOLDER=str(work / "trackers"), SKIP_SPLIT_FOL=True,
                TRACKER_SUB_FOLDER="", SEQ_INFO={"CROWD-100": None}, BENCHMARK="MOT17")


def run(module, dataset_config, output, parallel=False):
    """(output_res, output_msg, stdout) of `module`'s Evaluator on the three metrics."""
    eval_config = module.Evaluator.get_default_eval_config()
    eval_config.update(PLOT_CURVES=False, TIME_PROGRESS=False, LOG_ON_ERROR=None, USE_PARALLEL=parallel,
                       NUM_PARALLEL_CORES=2)
    config = module.datasets.MotChallenge2DBox.get_default_dataset_config()
    config.update(dataset_config, OUTPUT_FOLDER=str(output))
    # SEQ_INFO is filled in place.
    config["SEQ_INFO"] = dict(config["SEQ_INFO"]) if config["SEQ_INFO"] else None
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        metrics = [module.metrics.HOTA(), module.metrics.CLEAR(), module.metrics.Identity()]
        res, msg = module.Evaluator(eval_config).evaluate([module.datasets.MotChallenge2DBox(config)], metrics)
    return res, msg, out.getvalue()


@pytest.fixture(scope="session", params=CASES)
def case(request, shared, mottrack_bin, tmp_path_factory):
    trackeval = require_module("trackeval")
    work = tmp_path_factory.mktemp(request.param)
    config = case_config(request.param, shared, mottrack_bin, work)
    theirs = run(trackeval, config, work / "trackeval", parallel=True)
    return request.param, config, work, theirs


def kind(value):
    if isinstance(value, np.ndarray):
        return "array"
    if isinstance(value, (int, np.integer)):
        return "int"
    assert isinstance(value, (float, np.floating)), type(value)
    return "float"


def same_bits(ours, theirs):
    return np.array_equal(np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float), equal_nan=True)


def compare(ours, theirs, counts, path=""):
    if isinstance(theirs, dict):
        assert list(ours) == list(theirs), f"{path}: keys {list(ours)} != {list(theirs)}"
        for key in theirs:
            compare(ours[key], theirs[key], counts, f"{path}/{key}")
        return
    assert kind(ours) == kind(theirs), f"{path}: {kind(ours)} != {kind(theirs)}"
    assert same_bits(ours, theirs), f"{path}: ours {ours!r}, TrackEval {theirs!r}"
    counts["fields"] += 1
    counts["alphas"] += theirs.size if isinstance(theirs, np.ndarray) else 0


def test_compat_equals_trackeval(case):
    name, config, work, (their_res, their_msg, their_out) = case
    our_res, our_msg, our_out = run(compat, config, work / "mottrack", parallel=True)
    assert our_msg == their_msg
    # The printed configs name each run's own OUTPUT_FOLDER.
    assert our_out == their_out.replace(str(work / "trackeval"), str(work / "mottrack")), "the printed output"
    counts = {"sequences": 0, "fields": 0, "alphas": 0}
    compare(our_res, their_res, counts)
    for tracker, res in their_res["MotChallenge2DBox"].items():
        counts["sequences"] += len(res) - 1
        for file in ["pedestrian_summary.txt", "pedestrian_detailed.csv"]:
            ours = (work / "mottrack" / tracker / file).read_bytes()
            assert ours == (work / "trackeval" / tracker / file).read_bytes(), f"{tracker}/{file}"
    # This case compared something: sequences, fields and the 19 alphas of the HOTA arrays.
    print(f"\ncompat.trackeval vs TrackEval, {name}: {counts}")
    assert counts["sequences"] > 0 and counts["alphas"] > 0 and counts["fields"] > counts["alphas"] / 19, counts


REFERENCES = {
    "mot_small-MOT15": ("mmtest", "mot_small/trackers/mot_challenge/MOT15-train/mmtest"),
    "mot_small-MOT17": ("mmtest", "mot_small/trackers/mot_challenge/MOT17-train/mmtest"),
    "mot17-train-tracker": ("mot17-train-tracker", "mot17-train-tracker"),
}


@pytest.mark.parametrize("name", sorted(REFERENCES))
def test_compat_files_equal_the_reference_on_numpy_1(name, shared, mottrack_bin, tmp_path):
    """TrackEval's reference files were made on numpy 1.x: the summary is the same on any
    numpy, the detailed file byte for byte on numpy < 2.3 (on 2.3 and later some last
    bits differ, as TrackEval's own do: the comparison with PyPI trackeval covers it)."""
    tracker, folder = REFERENCES[name]
    reference = require(shared / "reference/trackeval" / folder)
    run(compat, case_config(name, shared, mottrack_bin, tmp_path), tmp_path / "mottrack")
    ours = tmp_path / "mottrack" / tracker
    assert (ours / "pedestrian_summary.txt").read_bytes() == (reference / "pedestrian_summary.txt").read_bytes()
    same = (ours / "pedestrian_detailed.csv").read_bytes() == (reference / "pedestrian_detailed.csv").read_bytes()
    # mot_small's sums are all shorter than numpy 1.x's 8192-element chunks.
    expected = numpy_sums() == "1" or name.startswith("mot_small")
    assert same == expected, "the numpy version decides"


def test_evaluate_dict_equals_trackeval(case):
    """mottrack.evaluate's to_dict (numpy_sums of the installed numpy) against TrackEval's
    res: every scalar field, the per-alpha ones as TrackEval's `___AUC` means."""
    name, config, work, (their_res, _, _) = case
    gt = config["GT_FOLDER"] if config.get("SKIP_SPLIT_FOL") else os.path.join(
        config["GT_FOLDER"], f"{config['BENCHMARK']}-train")
    trackers = their_res["MotChallenge2DBox"]
    for tracker, res in trackers.items():
        sub = config.get("TRACKER_SUB_FOLDER", "data")
        folder = os.path.join(config["TRACKERS_FOLDER"], *([] if config.get("SKIP_SPLIT_FOL") else
                                                          [f"{config['BENCHMARK']}-train"]), tracker, sub)
        report = mottrack.evaluate(gt, folder, benchmark=config["BENCHMARK"], sequences=sorted(k for k in res
                                   if k != "COMBINED_SEQ"), numpy_sums=numpy_sums())
        (ours,) = report.to_dict().values()
        for seq, per_class in res.items():
            theirs = {}
            for metric, values in per_class["pedestrian"].items():
                for field, value in values.items():
                    theirs[field] = np.mean(value) if isinstance(value, np.ndarray) else value
            mine = ours["COMBINED" if seq == "COMBINED_SEQ" else seq]
            for field, value in mine.items():
                assert same_bits(value, theirs[field]), f"{tracker} {seq} {field}: {value!r} != {theirs[field]!r}"
                assert kind(value) == kind(theirs[field]) or field == "Frag"


def test_evaluate_arrays_equal_folders(shared):
    """gt and results as arrays give what the files give."""
    gt = require(shared / "data/MOT16/train")
    results = require(shared / "data/tracker-results/deepsort-fork-MOT16-train")
    folder = mottrack.evaluate(gt, results).to_dict()["deepsort-fork-MOT16-train"]
    sequences = sorted(p.stem for p in results.glob("*.txt"))
    gt_arrays = {s: np.loadtxt(gt / s / "gt/gt.txt", delimiter=",") for s in sequences}
    lengths = {}
    for s in sequences:
        (line,) = [x for x in (gt / s / "seqinfo.ini").read_text().splitlines() if x.startswith("seqLength")]
        lengths[s] = int(line.split("=")[1])
    arrays = {s: np.loadtxt(results / f"{s}.txt", delimiter=",") for s in sequences}
    report = mottrack.evaluate(gt_arrays, {"a": arrays, "b": {s: a[:, :6] for s, a in arrays.items()}}, lengths=lengths)
    assert report.trackers == ["a", "b"]
    assert report.to_dict()["a"] == folder and report.to_dict()["b"] == folder
    assert mottrack.evaluate(gt, {"a": arrays}).to_dict()["a"] == folder
    with pytest.raises(mottrack.ArgumentError, match="lengths"):
        mottrack.evaluate(gt_arrays, {"a": arrays})
    with pytest.raises(mottrack.InputError, match="has no rows for sequence"):
        mottrack.evaluate(gt, {"a": {sequences[0]: arrays[sequences[0]]}})
    bad = dict(arrays)
    bad[sequences[1]] = bad[sequences[1]].copy()
    bad[sequences[1]][2, 0] = np.nan
    with pytest.raises(mottrack.InputError, match=r'results\["a"\]\["MOT16-04"\]:3: .*NaN'):
        mottrack.evaluate(gt, {"a": bad})


def test_numpy_sums_decide_last_bits(shared):
    """The summation order matters on real data (so the comparisons above can fail)."""
    gt = require(shared / "data/MOT17/train")
    results = require(shared / "reference/trackeval/mot17-train-tracker/data")
    one = mottrack.evaluate(gt, results, numpy_sums="1").trackeval_results()["data"]["COMBINED_SEQ"]["HOTA"]
    two = mottrack.evaluate(gt, results, numpy_sums="2").trackeval_results()["data"]["COMBINED_SEQ"]["HOTA"]
    assert not np.array_equal(one["AssA"], two["AssA"])
    np.testing.assert_allclose(one["AssA"], two["AssA"], rtol=1e-14)


def test_report_pandas_and_trackeval_files(shared, tmp_path):
    gt = require(shared / "data/MOT16/train")
    results = require(shared / "data/tracker-results/deepsort-fork-MOT16-train")
    report = mottrack.evaluate(gt, results)
    report.write_trackeval(tmp_path)
    expected = tmp_path / "cli"
    run_cli(require_bin(), "eval", "--mot-dir", str(gt), "--results", str(results), "--quiet",
            "--trackeval-dir", str(expected))
    for file in ["pedestrian_summary.txt", "pedestrian_detailed.csv"]:
        name = "deepsort-fork-MOT16-train"
        assert (tmp_path / name / file).read_bytes() == (expected / name / file).read_bytes()
    pandas = pytest.importorskip("pandas")
    frame = report.to_pandas()
    assert isinstance(frame, pandas.DataFrame) and len(frame) == 8
    assert frame.loc[("deepsort-fork-MOT16-train", "COMBINED"), "IDSW"] == report.to_dict()[
        "deepsort-fork-MOT16-train"]["COMBINED"]["IDSW"]


def require_bin():
    return os.environ.get("MOTTRACK_BIN", os.path.join(os.environ["MOTTRACK_REPO"], "target/release/mottrack"))


def test_unsupported_options_raise_naming_them(shared):
    small = require(shared / "reference/trackeval/mot_small")
    base = dict(GT_FOLDER=str(small / "gt/mot_challenge"), TRACKERS_FOLDER=str(small / "trackers/mot_challenge"),
                PRINT_CONFIG=False)
    for key, value in [("INPUT_AS_ZIP", True), ("DO_PREPROC", False), ("GT_LOC_FORMAT", "{gt_folder}/{seq}.txt")]:
        with pytest.raises(NotImplementedError, match=key):
            compat.datasets.MotChallenge2DBox({**base, key: value})
    with pytest.raises(NotImplementedError, match="THRESHOLD"):
        compat.metrics.CLEAR({"THRESHOLD": 0.6, "PRINT_CONFIG": False})
    with pytest.raises(NotImplementedError, match="VACE"):
        compat.metrics.VACE()
    assert compat.metrics.VACE.get_name() == "VACE"
    with pytest.raises(NotImplementedError, match="Kitti2DBox"):
        compat.datasets.Kitti2DBox({})
    with pytest.raises(compat.utils.TrackEvalException, match="Tracker file not found"):
        compat.datasets.MotChallenge2DBox({**base, "TRACKER_SUB_FOLDER": "nothing"})


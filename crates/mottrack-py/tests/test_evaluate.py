"""mottrack.evaluate against TrackEval's own output files in ../shared/reference/trackeval,
field by field (the layout and rules of tests/eval_trackeval_reference.rs)."""

import math
import threading
import time

import pytest

import mottrack

# Fields that are means over the alphas: TrackEval's detailed CSV calls them NAME___AUC.
AUC_FIELDS = {"HOTA", "DetA", "AssA", "DetRe", "DetPr", "AssRe", "AssPr", "LocA", "OWTA"}


def references(shared):
    """(gt split folder, results folder, tracker name, folder of TrackEval's files)."""
    small = shared / "reference/trackeval/mot_small"
    out = []
    for split in ["MOT15-train", "MOT17-train"]:
        results = small / "trackers/mot_challenge" / split
        out.append((small / "gt/mot_challenge" / split, results, "mmtest", results / "mmtest"))
    real = shared / "reference/trackeval/mot17-train-tracker"
    out.append((shared / "data/MOT17/train", real, "mot17-train-tracker", real))
    return out


def python_value(text):
    """A detailed-CSV cell as TrackEval's `str()` wrote it: int or float."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_detailed(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = {}
    for line in lines[1:]:
        cells = line.split(",")
        rows[cells[0]] = dict(zip(header[1:], (python_value(c) for c in cells[1:])))
    return header[1:], rows


def same(ours, theirs):
    if isinstance(theirs, float) and math.isnan(theirs):
        return isinstance(ours, float) and math.isnan(ours)
    return ours == theirs


def summary_text(value):
    """A COMBINED value as TrackEval's summary prints it."""
    if isinstance(value, int):
        return f"{value:d}"
    return f"{100 * value:1.5g}"


@pytest.mark.parametrize("which", [0, 1, 2], ids=["mot_small-MOT15", "mot_small-MOT17", "mot17-train-tracker"])
def test_evaluate_equals_trackeval_files(shared, which):
    gt, results, tracker, expected = references(shared)[which]
    report = mottrack.evaluate(gt, results)
    assert report.trackers == [tracker]
    ours = report.to_dict()[tracker]
    header, theirs = read_detailed(expected / "pedestrian_detailed.csv")
    assert sorted(ours) == sorted(theirs), "the same sequences and COMBINED"
    assert report.sequences == sorted(k for k in theirs if k != "COMBINED")
    compared = 0
    for sequence, fields in ours.items():
        assert len(fields) == 44
        for field, value in fields.items():
            column = field + "___AUC" if field in AUC_FIELDS else field
            assert column in theirs[sequence], f"{column} is not a TrackEval column"
            expected_value = theirs[sequence][column]
            assert same(value, expected_value), f"{tracker} {sequence} {field}: ours {value!r}, TrackEval {expected_value!r}"
            if isinstance(value, int):
                # Counts are ints in both (a float in TrackEval is a ratio, or Frag's 7.0).
                assert isinstance(expected_value, int) or field == "Frag", field
            compared += 1
    assert compared >= 44 * 2
    # Every TrackEval column is one of ours or a per-alpha array value.
    ours_columns = {f + "___AUC" if f in AUC_FIELDS else f for f in ours["COMBINED"]}
    for column in header:
        assert column in ours_columns or "___" in column, column
    # The summary file: TrackEval's console format of the COMBINED values.
    names, values = (expected / "pedestrian_summary.txt").read_text().splitlines()[:2]
    for name, text in zip(names.split(" "), values.split(" ")):
        assert summary_text(ours["COMBINED"][name]) == text, name


def test_counts_are_ints_and_fractions_floats(shared):
    gt, results, tracker, _ = references(shared)[1]
    combined = mottrack.evaluate(gt, results).to_dict()[tracker]["COMBINED"]
    for name in ["CLR_TP", "CLR_FN", "CLR_FP", "IDSW", "MT", "PT", "ML", "Frag", "IDTP", "Dets", "GT_IDs"]:
        assert type(combined[name]) is int, name
    for name in ["HOTA", "MOTA", "IDF1", "MOTP_sum"]:
        assert type(combined[name]) is float, name


def test_options_select_and_agree(shared):
    gt, results, tracker, _ = references(shared)[2]
    everything = mottrack.evaluate(gt, results, threads=1).to_dict()[tracker]
    two = ["MOT17-05-FRCNN", "MOT17-09-DPM"]
    report = mottrack.evaluate(gt, results, sequences=two, benchmark="MOT17", threads=2)
    assert report.sequences == two and report.benchmark == "MOT17"
    part = report.to_dict()[tracker]
    for name in two:
        assert part[name] == everything[name]
    assert mottrack.evaluate(gt, results, sequences="MOT17-05-FRCNN").sequences == ["MOT17-05-FRCNN"]
    with pytest.raises(mottrack.ArgumentError, match="unknown benchmark"):
        mottrack.evaluate(gt, results, benchmark="MOT99")


def test_a_folder_of_tracker_folders(shared):
    results = shared / "reference/trackeval/mot_small/trackers/mot_challenge/MOT17-train"
    gt = shared / "reference/trackeval/mot_small/gt/mot_challenge/MOT17-train"
    report = mottrack.evaluate(gt, results)
    assert report.trackers == ["mmtest"] and report.benchmark == "MOT17"


def test_evaluate_releases_the_gil(shared):
    gt = shared / "data/MOT16/train"
    results = shared / "data/tracker-results/deepsort-fork-MOT16-train"
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    report = None
    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.01)
        start = time.perf_counter()
        report = mottrack.evaluate(gt, results, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    during = [t for t in ticks if start < t < end]
    # Holding the GIL the whole call would leave the other thread no tick in it.
    assert end - start > 0.05 and len(during) >= 10, (end - start, len(during))
    assert len(report.sequences) == 7

#!/usr/bin/env python3
"""Runs the original BoT-SORT tracker (NirAharon/BoT-SORT @ 2519854) on precomputed
detections and a camera-motion file, driven as tools/track.py's image_track drives it.

Only what needs images, a network or a GPU is replaced (see README.md): cv2 and
matplotlib.pyplot (imported, never called in file mode), and fast_reid's
FastReIDInterface, whose `inference` returns the row-aligned Deep SORT features of the
boxes it is given (checked against the boxes the driver expects).

usage: run_botsort.py --repo BOT_SORT_CHECKOUT --npy SEQ.npy --name SEQ --frames N
                      --cmc GMC-VIDEO.txt --out OUT.txt [--with-reid]
"""
import argparse
import ast
import os
import shutil
import sys
import tempfile
import types

import numpy as np


def stub_modules():
    """cv2, matplotlib.pyplot and fast_reid.fast_reid_interfece stand-ins."""
    cv2 = types.ModuleType("cv2")
    sys.modules["cv2"] = cv2
    matplotlib = types.ModuleType("matplotlib")
    pyplot = types.ModuleType("matplotlib.pyplot")
    matplotlib.pyplot = pyplot
    sys.modules["matplotlib"] = matplotlib
    sys.modules["matplotlib.pyplot"] = pyplot
    fast_reid = types.ModuleType("fast_reid")
    interface = types.ModuleType("fast_reid.fast_reid_interfece")

    class FastReIDInterface:
        """Serves the features the driver queued for the boxes of this frame."""

        queued = None  # (boxes, features) of the next call

        def __init__(self, config_file, weights_path, device, batch_size=8):
            pass

        def inference(self, image, detections):
            boxes, features = FastReIDInterface.queued
            FastReIDInterface.queued = None
            if detections is None or np.size(detections) == 0:
                assert len(boxes) == 0
                return []
            assert np.array_equal(np.asarray(detections)[:, :4], boxes[:, :4]), "encoder boxes differ"
            return features.copy()

    interface.FastReIDInterface = FastReIDInterface
    fast_reid.fast_reid_interfece = interface
    sys.modules["fast_reid"] = fast_reid
    sys.modules["fast_reid.fast_reid_interfece"] = interface
    return FastReIDInterface


def track_args(repo, name, with_reid):
    """tools/track.py's make_parser() (exec'd from its source) with its defaults, and the
    attributes its __main__ sets per sequence (ablation False, mot20 False, fps 30)."""
    source = open(os.path.join(repo, "tools", "track.py")).read()
    tree = ast.parse(source)
    function = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "make_parser")
    namespace = {"argparse": argparse}
    exec(compile(ast.Module(body=[function], type_ignores=[]), "track.py", "exec"), namespace)
    argv = ["unused-path"] + (["--with-reid"] if with_reid else [])
    args = namespace["make_parser"]().parse_args(argv)
    args.name = name
    args.ablation = False
    args.mot20 = False
    args.fps = 30
    return args


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--npy", required=True)
    parser.add_argument("--name", required=True)
    parser.add_argument("--frames", type=int, required=True, help="seqLength")
    parser.add_argument("--cmc", required=True, help="the sequence's GMC-<VIDEO>.txt")
    parser.add_argument("--out", required=True)
    parser.add_argument("--with-reid", action="store_true")
    opts = parser.parse_args()
    repo = os.path.abspath(opts.repo)
    encoder = stub_modules()
    sys.path.insert(0, repo)
    args = track_args(repo, opts.name, opts.with_reid)

    data = np.load(opts.npy).astype(np.float64)
    feature_start = 10 if data.shape[1] == 138 else 7
    # GMC opens tracker/GMC_files/MOTChallenge/GMC-<VIDEO>.txt relative to the working
    # folder: a temporary one holding the given file under that name.
    work = tempfile.mkdtemp()
    video = opts.name
    for suffix in ("-FRCNN", "-DPM", "-SDP"):
        if suffix in video:
            video = video[: -len(suffix)]
    gmc_dir = os.path.join(work, "tracker", "GMC_files", "MOTChallenge")
    os.makedirs(gmc_dir)
    shutil.copyfile(opts.cmc, os.path.join(gmc_dir, "GMC-" + video + ".txt"))
    cwd = os.getcwd()
    os.chdir(work)
    from tracker.bot_sort import BoTSORT

    tracker = BoTSORT(args, frame_rate=args.fps)
    results = []
    frames = data[:, 0].astype(int)
    for frame_id in range(1, opts.frames + 1):
        rows = data[frames == frame_id]
        if len(rows) == 0:
            continue  # image_track: the detector found nothing, update is not called
        x, y, w, h, score = rows[:, 2], rows[:, 3], rows[:, 4], rows[:, 5], rows[:, 6]
        detections = np.stack([x, y, x + w, y + h, score], axis=1)
        if args.with_reid:
            keep = score > args.track_low_thresh
            high = score[keep] > args.track_high_thresh
            boxes = detections[keep][high]
            encoder.queued = (boxes, rows[keep][high][:, feature_start:].astype(np.float64))
        online_targets = tracker.update(detections, None)
        for t in online_targets:
            tlwh = t.tlwh
            tid = t.track_id
            vertical = tlwh[2] / tlwh[3] > args.aspect_ratio_thresh
            if tlwh[2] * tlwh[3] > args.min_box_area and not vertical:
                results.append(
                    f"{frame_id},{tid},{tlwh[0]:.2f},{tlwh[1]:.2f},{tlwh[2]:.2f},{tlwh[3]:.2f},{t.score:.2f},-1,-1,-1\n"
                )
    os.chdir(cwd)
    shutil.rmtree(work)
    with open(opts.out, "w") as f:
        f.writelines(results)


if __name__ == "__main__":
    main()

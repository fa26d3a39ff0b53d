#!/usr/bin/env python3
"""Runs the original Deep OC-SORT tracker (GerardMaggiolino/Deep-OC-SORT @ 6bb51d0) on
precomputed detections, their row-aligned appearance features and a camera-motion file,
driven as main.py drives it (one sequence, --grid_off, the MOT17 defaults).

Only what needs images, a network or a GPU is replaced (see README.md): torch,
torchvision and cv2 (imported at the top; cv2.cvtColor is called on the image by the
camera-motion code, whose "file" method never reads it), and the module
trackers/integrated_ocsort_embedding/embedding.py, whose EmbeddingComputer is replaced by
one that serves its cache: the features of the rows update() embeds (score > det_thresh,
in row order), checked against the boxes it is given.

usage: run_deepocsort.py --repo DEEP_OC_SORT_CHECKOUT --npy SEQ.npy --name SEQ --frames N
                         --cmc GMC-VIDEO.txt --out OUT.txt
"""
import argparse
import ast
import os
import shutil
import sys
import tempfile
import types

import numpy as np


class Shape:
    """The image tensor stand-in: update() reads only its shape (the rescale is 1)."""

    def __init__(self, *shape):
        self.shape = shape


def stub_modules():
    """torch, torchvision, cv2 and the embedding module."""
    for name in ("torch", "torchvision"):
        sys.modules[name] = types.ModuleType(name)
    cv2 = types.ModuleType("cv2")
    cv2.COLOR_BGR2GRAY = 6
    cv2.cvtColor = lambda image, code: image[..., 0]
    sys.modules["cv2"] = cv2
    embedding = types.ModuleType("trackers.integrated_ocsort_embedding.embedding")

    class EmbeddingComputer:
        """Serves the features queued for the boxes of this frame (the original's cache path)."""

        queued = None  # (tag, boxes, features) of the next call

        def __init__(self, dataset, test_dataset, grid_off, max_batch=1024):
            assert grid_off, "grid embeddings need image crops"
            self.cache = {}

        def compute_embedding(self, img, bbox, tag):
            queued_tag, boxes, features = EmbeddingComputer.queued
            EmbeddingComputer.queued = None
            assert queued_tag == tag and np.array_equal(bbox, boxes), "embedded boxes differ"
            self.cache[tag] = features
            return self.cache[tag]

        def dump_cache(self):
            pass

    embedding.EmbeddingComputer = EmbeddingComputer
    sys.modules["trackers.integrated_ocsort_embedding.embedding"] = embedding
    return EmbeddingComputer


def main_args(repo, tracker_module):
    """main.py's get_main_args() (exec'd from its source) with its defaults and --grid_off."""
    source = open(os.path.join(repo, "main.py")).read()
    tree = ast.parse(source)
    function = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "get_main_args")
    namespace = {"os": os, "tracker_module": tracker_module}
    exec(compile(ast.Module(body=[function], type_ignores=[]), "main.py", "exec"), namespace)
    argv, sys.argv = sys.argv, ["main.py", "--grid_off"]
    try:
        return namespace["get_main_args"]()
    finally:
        sys.argv = argv


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--npy", required=True)
    parser.add_argument("--name", required=True)
    parser.add_argument("--frames", type=int, required=True, help="seqLength")
    parser.add_argument("--cmc", required=True, help="the sequence's GMC-<VIDEO>.txt")
    parser.add_argument("--out", required=True)
    opts = parser.parse_args()
    repo = os.path.abspath(opts.repo)
    cmc = os.path.abspath(opts.cmc)
    out = os.path.abspath(opts.out)
    embedder = stub_modules()
    sys.path.insert(0, repo)
    from trackers import integrated_ocsort_embedding as tracker_module
    import utils

    args = main_args(repo, tracker_module)
    data = np.load(opts.npy).astype(np.float64)
    feature_start = 10 if data.shape[1] == 138 else 7
    # CMCComputer lists ./cache/cmc_files/{DanceTrack,MOT17_ablation,MOT20_ablation,MOTChallenge}
    # relative to the working folder: a temporary one holding the given file.
    work = tempfile.mkdtemp()
    for folder in ("DanceTrack", "MOT17_ablation", "MOT20_ablation", "MOTChallenge"):
        os.makedirs(os.path.join(work, "cache", "cmc_files", folder))
    cwd = os.getcwd()
    os.chdir(work)
    # main.py's oc_sort_args.
    oc_sort_args = dict(
        args=args,
        det_thresh=args.track_thresh,
        iou_threshold=args.iou_thresh,
        asso_func=args.asso,
        delta_t=args.deltat,
        inertia=args.inertia,
        w_association_emb=args.w_assoc_emb,
        alpha_fixed_emb=args.alpha_fixed_emb,
        embedding_off=args.emb_off,
        cmc_off=args.cmc_off,
        aw_off=args.aw_off,
        aw_param=args.aw_param,
        new_kf_off=args.new_kf_off,
        grid_off=args.grid_off,
    )
    tracker = tracker_module.ocsort.OCSort(**oc_sort_args)
    # The full-sequence file for this sequence's tag (upstream's map would prefer the
    # second-half MOT17_ablation file, and has no DPM/SDP or synthetic names).
    tracker.cmc.file_names[opts.name] = cmc
    # A 1x1 image: the rescale min(1 / 1, 1 / 1) is 1, and the camera-motion mask it is
    # given is never read by the "file" method.
    img_tensor, img_numpy = Shape(1, 3, 1, 1), np.zeros((1, 1, 3), dtype=np.uint8)
    results = []
    frames = data[:, 0].astype(int)
    for frame_id in range(1, opts.frames + 1):
        rows = data[frames == frame_id]
        if len(rows) == 0:
            continue  # main.py: the detector found nothing, update is not called
        tag = f"{opts.name}:{frame_id}"
        x, y, w, h, score = rows[:, 2], rows[:, 3], rows[:, 4], rows[:, 5], rows[:, 6]
        pred = np.stack([x, y, x + w, y + h, score], axis=1)
        keep = score > args.track_thresh
        embedder.queued = (tag, pred[keep][:, :4], rows[keep][:, feature_start:].astype(np.float64))
        targets = tracker.update(pred, img_tensor, img_numpy, tag)
        if not keep.any():
            embedder.queued = None  # update() embeds nothing when no row passes
        tlwhs, ids = utils.filter_targets(targets, args.aspect_ratio_thresh, args.min_box_area)
        results.append((frame_id, tlwhs, ids))
    os.chdir(cwd)
    shutil.rmtree(work)
    utils.write_results_no_score(out, results)


if __name__ == "__main__":
    main()

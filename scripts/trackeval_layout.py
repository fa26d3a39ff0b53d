#!/usr/bin/env python3
"""Runs PyPI trackeval's MotChallenge2DBox with a given dataset config and writes every
sequence's scalar fields (HOTA family as means over the alphas, CLEAR, Identity, Count) as
JSON: {"tracker": {"sequence": {"field": value}}}, COMBINED as "COMBINED_SEQ".

Usage: trackeval_layout.py CONFIG.json OUT.json   (CONFIG: MotChallenge2DBox's keys)
A test oracle for tests/eval_layouts.rs; make its venv with scripts/trackeval_venv.sh.
"""
import json
import sys

import numpy as np
import trackeval


def scalar(value):
    if isinstance(value, np.ndarray):
        return float(np.mean(value))
    if isinstance(value, (np.integer, int)):
        return int(value)
    return float(value)


def main():
    with open(sys.argv[1]) as f:
        dataset_config = json.load(f)
    dataset_config.update({"PRINT_CONFIG": False})
    eval_config = {
        "USE_PARALLEL": False,
        "PRINT_RESULTS": False,
        "PRINT_ONLY_COMBINED": False,
        "PRINT_CONFIG": False,
        "TIME_PROGRESS": False,
        "DISPLAY_LESS_PROGRESS": True,
        "OUTPUT_SUMMARY": False,
        "OUTPUT_EMPTY_CLASSES": False,
        "OUTPUT_DETAILED": False,
        "PLOT_CURVES": False,
        "BREAK_ON_ERROR": True,
        "RETURN_ON_ERROR": False,
        "LOG_ON_ERROR": None,
    }
    evaluator = trackeval.Evaluator(eval_config)
    datasets = [trackeval.datasets.MotChallenge2DBox(dataset_config)]
    metrics = [trackeval.metrics.HOTA(), trackeval.metrics.CLEAR(), trackeval.metrics.Identity()]
    results, _ = evaluator.evaluate(datasets, metrics)
    out = {}
    for tracker, sequences in results["MotChallenge2DBox"].items():
        out[tracker] = {}
        for sequence, classes in sequences.items():
            fields = {}
            for family in classes["pedestrian"].values():
                for name, value in family.items():
                    if name in ("HOTA_TP", "HOTA_FN", "HOTA_FP"):
                        fields[name] = [int(x) for x in value]
                    else:
                        fields[name] = scalar(value)
            out[tracker][sequence] = fields
    with open(sys.argv[2], "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()

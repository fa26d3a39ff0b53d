"""TrackEval's ``Evaluator``: the same config, prints, files and return values, with every
(tracker, sequence) evaluated by mottrack (in parallel, the GIL released)."""

import csv
import os
import time
import traceback

import numpy as np

from ... import _native
from .metrics import Count, _Metric
from .datasets import MotChallenge2DBox
from .utils import TrackEvalException, get_code_path, init_config, validate_metrics_list

# Summary columns that come first, in this order (TrackEval's `default_order`).
_SUMMARY_ORDER = ["HOTA", "DetA", "AssA", "DetRe", "DetPr", "AssRe", "AssPr", "LocA", "OWTA", "HOTA(0)", "LocA(0)",
                  "HOTALocA(0)", "MOTA", "MOTP", "MODA", "CLR_Re", "CLR_Pr", "MTR", "PTR", "MLR", "CLR_TP", "CLR_FN",
                  "CLR_FP", "IDSW", "MT", "PT", "ML", "Frag", "sMOTA", "IDF1", "IDR", "IDP", "IDTP", "IDFN", "IDFP",
                  "Dets", "GT_Dets", "IDs", "GT_IDs"]


def numpy_sums():
    """The summation order of the installed numpy ("2" from 2.3 on, else "1"): TrackEval's
    last bits follow it."""
    major, minor = (int(part) for part in np.__version__.split(".")[:2])
    return "2" if (major, minor) >= (2, 3) else "1"


def write_summary_results(summaries, cls, output_folder):
    """``cls_summary.txt``: the summary fields (default order first), then their values."""
    merged = {}
    for summary in summaries:
        merged.update(summary)
    ordered = {field: merged[field] for field in _SUMMARY_ORDER if field in merged}
    ordered.update({field: value for field, value in merged.items() if field not in ordered})
    out_file = os.path.join(output_folder, cls + "_summary.txt")
    os.makedirs(os.path.dirname(out_file), exist_ok=True)
    with open(out_file, "w", newline="") as f:
        writer = csv.writer(f, delimiter=" ")
        writer.writerow(list(ordered))
        writer.writerow(list(ordered.values()))


def write_detailed_results(details, cls, output_folder):
    """``cls_detailed.csv``: one row per sequence (sorted), then COMBINED."""
    out_file = os.path.join(output_folder, cls + "_detailed.csv")
    os.makedirs(os.path.dirname(out_file), exist_ok=True)
    with open(out_file, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["seq"] + [column for d in details for column in d["COMBINED_SEQ"]])
        for seq in sorted(details[0]):
            if seq != "COMBINED_SEQ":
                writer.writerow([seq] + [value for d in details for value in d[seq].values()])
        writer.writerow(["COMBINED"] + [value for d in details for value in d["COMBINED_SEQ"].values()])


class Evaluator:
    """Evaluates metrics on datasets: ``Evaluator(config).evaluate(datasets, metrics)``."""

    @staticmethod
    def get_default_eval_config():
        return {
            "USE_PARALLEL": False,
            "NUM_PARALLEL_CORES": 8,
            "BREAK_ON_ERROR": True,
            "RETURN_ON_ERROR": False,
            "LOG_ON_ERROR": os.path.join(get_code_path(), "error_log.txt"),
            "PRINT_RESULTS": True,
            "PRINT_ONLY_COMBINED": False,
            "PRINT_CONFIG": True,
            "TIME_PROGRESS": True,
            "DISPLAY_LESS_PROGRESS": True,
            "OUTPUT_SUMMARY": True,
            "OUTPUT_EMPTY_CLASSES": True,
            "OUTPUT_DETAILED": True,
            "PLOT_CURVES": True,
        }

    def __init__(self, config=None):
        self.config = init_config(config, self.get_default_eval_config(), "Eval")

    def _evaluate_tracker(self, dataset, tracker, metrics_list, metric_names):
        """``res[seq or "COMBINED_SEQ"]["pedestrian"][metric][field]`` of one tracker."""
        computed = [name for name in metric_names if name != "Count"]
        report = _native.evaluate(
            dataset.gt_fol,
            dataset.tracker_files_folder(tracker),
            benchmark=dataset.rules,
            sequences=list(dataset.seq_list),
            metrics=computed,
            numpy_sums=numpy_sums(),
        )
        (values,) = report.trackeval_results().values()
        res = {}
        for seq in sorted(dataset.seq_list):
            per_metric = {}
            for metric, name in zip(metrics_list, metric_names):
                result = values[seq][name]
                if name == "Count":
                    result["Frames"] = dataset.seq_lengths[seq]
                per_metric[name] = metric._ordered(result, combined=False)
            res[seq] = {cls: per_metric for cls in dataset.class_list}
        combined = {name: metric._ordered(values["COMBINED_SEQ"][name], combined=True)
                    for metric, name in zip(metrics_list, metric_names)}
        res["COMBINED_SEQ"] = {cls: combined for cls in dataset.class_list}
        return res

    def _output(self, dataset, tracker, res, metrics_list, metric_names):
        config = self.config
        output_fol = dataset.get_output_fol(tracker)
        display_name = dataset.get_display_name(tracker)
        for cls in res["COMBINED_SEQ"]:
            summaries, details = [], []
            if not (config["OUTPUT_EMPTY_CLASSES"] or res["COMBINED_SEQ"][cls]["Count"]["Dets"] > 0):
                continue
            for metric, name in zip(metrics_list, metric_names):
                table_res = {seq: value[cls][name] for seq, value in res.items()}
                if config["PRINT_RESULTS"] and config["PRINT_ONLY_COMBINED"]:
                    metric.print_table({"COMBINED_SEQ": table_res["COMBINED_SEQ"]}, display_name, cls)
                elif config["PRINT_RESULTS"]:
                    metric.print_table(table_res, display_name, cls)
                if config["OUTPUT_SUMMARY"]:
                    summaries.append(metric.summary_results(table_res))
                if config["OUTPUT_DETAILED"]:
                    details.append(metric.detailed_results(table_res))
                if config["PLOT_CURVES"]:
                    metric.plot_single_tracker_results(table_res, display_name, cls, output_fol)
            if config["OUTPUT_SUMMARY"]:
                write_summary_results(summaries, cls, output_fol)
            if config["OUTPUT_DETAILED"]:
                write_detailed_results(details, cls, output_fol)

    def evaluate(self, dataset_list, metrics_list, show_progressbar=False):
        """Evaluates every tracker of every dataset (see ``_evaluate``); with TIME_PROGRESS
        (serial, DISPLAY_LESS_PROGRESS false) it ends with TrackEval's timing analysis,
        which here has the one line of ``Evaluator.evaluate``."""
        start = time.perf_counter()
        result = self._evaluate(dataset_list, metrics_list)
        config = self.config
        if config["TIME_PROGRESS"] and not config["USE_PARALLEL"] and not config["DISPLAY_LESS_PROGRESS"]:
            print("")
            print("Timing analysis:")
            print("%-70s %2.4f sec" % ("Evaluator.evaluate", time.perf_counter() - start))
        return result

    def _evaluate(self, dataset_list, metrics_list):
        """Evaluates every tracker of every dataset; returns ``(output_res, output_msg)``:
        ``output_res[dataset][tracker][seq or "COMBINED_SEQ"]["pedestrian"][metric][field]``
        (HOTA's per-alpha fields as numpy arrays over the 19 alphas) and
        ``output_msg[dataset][tracker]`` ("Success" or the error)."""
        config = self.config
        for metric in metrics_list:
            if not isinstance(metric, _Metric):
                raise NotImplementedError(
                    f"mottrack.compat.trackeval: metric {type(metric).__name__} is not supported "
                    "(use mottrack.compat.trackeval.metrics)")
        metrics_list = metrics_list + [Count()]
        metric_names = validate_metrics_list(metrics_list)
        output_res, output_msg = {}, {}
        for dataset in dataset_list:
            if not isinstance(dataset, MotChallenge2DBox):
                raise NotImplementedError(
                    f"mottrack.compat.trackeval: dataset {type(dataset).__name__} is not supported (MotChallenge2DBox is)")
            name = dataset.get_name()
            output_res[name], output_msg[name] = {}, {}
            tracker_list, seq_list, class_list = dataset.get_eval_info()
            print("\nEvaluating %i tracker(s) on %i sequence(s) for %i class(es) on %s dataset using the following "
                  "metrics: %s\n" % (len(tracker_list), len(seq_list), len(class_list), name, ", ".join(metric_names)))
            for tracker in tracker_list:
                try:
                    print("\nEvaluating %s\n" % tracker)
                    start = time.time()
                    try:
                        res = self._evaluate_tracker(dataset, tracker, metrics_list, metric_names)
                    except _native.MottrackError as err:
                        raise TrackEvalException(str(err)) from err
                    if config["TIME_PROGRESS"]:
                        print("\nAll sequences for %s finished in %.2f seconds" % (tracker, time.time() - start))
                    self._output(dataset, tracker, res, metrics_list, metric_names)
                    output_res[name][tracker] = res
                    output_msg[name][tracker] = "Success"
                except Exception as err:
                    output_res[name][tracker] = None
                    output_msg[name][tracker] = str(err) if type(err) is TrackEvalException else "Unknown error occurred."
                    print("Tracker %s was unable to be evaluated." % tracker)
                    print(err)
                    traceback.print_exc()
                    if config["LOG_ON_ERROR"] is not None:
                        with open(config["LOG_ON_ERROR"], "a") as f:
                            print(name, file=f)
                            print(tracker, file=f)
                            print(traceback.format_exc(), file=f)
                            print("\n\n\n", file=f)
                    if config["BREAK_ON_ERROR"]:
                        raise err
                    if config["RETURN_ON_ERROR"]:
                        return output_res, output_msg
        return output_res, output_msg

"""TrackEval's metric classes: the fields, tables and result rows of HOTA, CLEAR, Identity
and Count. mottrack computes the values (``Evaluator.evaluate``); these classes select the
metrics and format their results as TrackEval does."""

import os

import numpy as np

from .utils import TrackEvalException, init_config

# The keys of TrackEval's per-sequence and combined result dicts, in its order.
_SEQUENCE_KEYS = {
    "HOTA": ["HOTA", "DetA", "AssA", "DetRe", "DetPr", "AssRe", "AssPr", "LocA", "OWTA", "HOTA_TP", "HOTA_FN",
             "HOTA_FP", "HOTA(0)", "LocA(0)", "HOTALocA(0)"],
    "CLEAR": ["MOTA", "MOTP", "MODA", "CLR_Re", "CLR_Pr", "MTR", "PTR", "MLR", "sMOTA", "CLR_F1", "FP_per_frame",
              "MOTAL", "MOTP_sum", "CLR_TP", "CLR_FN", "CLR_FP", "IDSW", "MT", "PT", "ML", "Frag", "CLR_Frames"],
    "Identity": ["IDF1", "IDR", "IDP", "IDTP", "IDFN", "IDFP"],
    "Count": ["Dets", "GT_Dets", "IDs", "GT_IDs", "Frames"],
}
_COMBINED_KEYS = {
    "HOTA": ["HOTA_TP", "HOTA_FN", "HOTA_FP", "AssRe", "AssPr", "AssA", "LocA", "DetRe", "DetPr", "DetA", "HOTA",
             "OWTA", "HOTA(0)", "LocA(0)", "HOTALocA(0)"],
    "CLEAR": ["CLR_TP", "CLR_FN", "CLR_FP", "IDSW", "MT", "PT", "ML", "Frag", "CLR_Frames", "MOTP_sum", "MTR", "MLR",
              "PTR", "CLR_Re", "CLR_Pr", "MODA", "MOTA", "MOTP", "sMOTA", "CLR_F1", "FP_per_frame", "MOTAL"],
    "Identity": ["IDTP", "IDFN", "IDFP", "IDR", "IDP", "IDF1"],
    "Count": ["Dets", "GT_Dets", "IDs", "GT_IDs"],
}


def _unsupported(what):
    return NotImplementedError(f"mottrack.compat.trackeval: {what} is not supported (HOTA, CLEAR, Identity and Count are)")


class _Metric:
    """What every metric has: its name, field lists, and TrackEval's tables and rows."""

    plottable = False
    integer_fields = []
    float_fields = []
    array_labels = []
    integer_array_fields = []
    float_array_fields = []
    summary_fields = []

    def __init__(self, config=None):
        self.fields = self.float_array_fields + self.integer_array_fields + self.float_fields + self.integer_fields
        self.registered = False

    @classmethod
    def get_name(cls):
        return cls.__name__

    def _ordered(self, values, combined):
        keys = (_COMBINED_KEYS if combined else _SEQUENCE_KEYS)[self.get_name()]
        return {key: values[key] for key in keys if key in values}

    def eval_sequence(self, data):
        raise _unsupported(f"{self.get_name()}.eval_sequence (Evaluator.evaluate computes every sequence)")

    def combine_sequences(self, all_res):
        raise _unsupported(f"{self.get_name()}.combine_sequences (Evaluator.evaluate combines the sequences)")

    def combine_classes_class_averaged(self, all_res, ignore_empty_classes=False):
        raise _unsupported(f"{self.get_name()}.combine_classes_class_averaged (one class: pedestrian)")

    def combine_classes_det_averaged(self, all_res):
        raise _unsupported(f"{self.get_name()}.combine_classes_det_averaged (one class: pedestrian)")

    def plot_single_tracker_results(self, all_res, tracker, cls, output_folder):
        pass

    def _summary_row(self, results):
        row = []
        for field in self.summary_fields:
            if field in self.float_array_fields:
                row.append("{0:1.5g}".format(100 * np.mean(results[field])))
            elif field in self.float_fields:
                row.append("{0:1.5g}".format(100 * float(results[field])))
            else:
                row.append("{0:d}".format(int(results[field])))
        return row

    @staticmethod
    def _row_print(*cells):
        if len(cells) == 1:
            cells = cells[0]
        print("%-35s" % cells[0] + "".join("%-10s" % str(cell) for cell in cells[1:]))

    def print_table(self, table_res, tracker, cls):
        """Prints the summary fields of every sequence (sorted) and COMBINED."""
        print("")
        self._row_print([self.get_name() + ": " + tracker + "-" + cls] + self.summary_fields)
        for seq, results in sorted(table_res.items()):
            if seq != "COMBINED_SEQ":
                self._row_print([seq] + self._summary_row(results))
        self._row_print(["COMBINED"] + self._summary_row(table_res["COMBINED_SEQ"]))

    def summary_results(self, table_res):
        """``{field: text}`` of COMBINED, as the summary file holds it."""
        return dict(zip(self.summary_fields, self._summary_row(table_res["COMBINED_SEQ"])))

    def detailed_results(self, table_res):
        """``{seq: {column: value}}``: the detailed file's columns (per-alpha ones and their mean ``___AUC``)."""
        columns = self.float_fields + self.integer_fields
        for field in self.float_array_fields + self.integer_array_fields:
            columns += [f"{field}___{int(100 * alpha)}" for alpha in self.array_labels] + [field + "___AUC"]
        out = {}
        for seq, res in table_res.items():
            row = [res[field] for field in self.float_fields + self.integer_fields]
            for field in self.float_array_fields + self.integer_array_fields:
                row += [res[field][i] for i in range(len(self.array_labels))] + [np.mean(res[field])]
            if len(row) != len(columns):
                raise TrackEvalException(
                    "Field names and data have different sizes (%i and %i)" % (len(row), len(columns)))
            out[seq] = dict(zip(columns, row))
        return out


class HOTA(_Metric):
    """HOTA over the 19 alphas 0.05, ..., 0.95 (arrays), and HOTA(0), LocA(0), HOTALocA(0)."""

    plottable = True
    array_labels = np.arange(0.05, 0.99, 0.05)
    integer_array_fields = ["HOTA_TP", "HOTA_FN", "HOTA_FP"]
    float_array_fields = ["HOTA", "DetA", "AssA", "DetRe", "DetPr", "AssRe", "AssPr", "LocA", "OWTA"]
    float_fields = ["HOTA(0)", "LocA(0)", "HOTALocA(0)"]
    summary_fields = float_array_fields + float_fields

    def plot_single_tracker_results(self, table_res, tracker, cls, output_folder):
        """TrackEval's alpha curves of COMBINED: ``cls_plot.pdf`` and ``.png`` (needs matplotlib)."""
        from matplotlib import pyplot as plt

        res = table_res["COMBINED_SEQ"]
        styles = ["r", "b", "g", "b--", "b:", "g--", "g:", "m"]
        for name, style in zip(self.float_array_fields, styles):
            plt.plot(self.array_labels, res[name], style)
        plt.xlabel("alpha")
        plt.ylabel("score")
        plt.title(tracker + " - " + cls)
        plt.axis([0, 1, 0, 1])
        plt.legend([f"{name} ({np.round(np.mean(res[name]), 2)})" for name in self.float_array_fields],
                   loc="lower left")
        out_file = os.path.join(output_folder, cls + "_plot.pdf")
        os.makedirs(os.path.dirname(out_file), exist_ok=True)
        plt.savefig(out_file)
        plt.savefig(out_file.replace(".pdf", ".png"))
        plt.clf()


class _Thresholded(_Metric):
    """A metric with TrackEval's THRESHOLD option; mottrack computes it at 0.5 only."""

    def __init__(self, config=None):
        super().__init__(config)
        self.config = init_config(config, {"THRESHOLD": 0.5, "PRINT_CONFIG": True}, self.get_name())
        self.threshold = float(self.config["THRESHOLD"])
        if self.threshold != 0.5:
            raise _unsupported(f"{self.get_name()} THRESHOLD={self.config['THRESHOLD']!r} (only 0.5)")


class CLEAR(_Thresholded):
    """CLEAR MOT: MOTA, MOTP, IDSW, MT/PT/ML, Frag, ..."""

    integer_fields = ["CLR_TP", "CLR_FN", "CLR_FP", "IDSW", "MT", "PT", "ML", "Frag", "CLR_Frames"]
    float_fields = ["MOTA", "MOTP", "MODA", "CLR_Re", "CLR_Pr", "MTR", "PTR", "MLR", "sMOTA", "CLR_F1",
                    "FP_per_frame", "MOTAL", "MOTP_sum"]
    summary_fields = float_fields[:9] + integer_fields[:8]

    @staticmethod
    def get_default_config():
        return {"THRESHOLD": 0.5, "PRINT_CONFIG": True}


class Identity(_Thresholded):
    """IDF1, IDR, IDP and the identity counts."""

    integer_fields = ["IDTP", "IDFN", "IDFP"]
    float_fields = ["IDF1", "IDR", "IDP"]
    summary_fields = float_fields + integer_fields

    @staticmethod
    def get_default_config():
        return {"THRESHOLD": 0.5, "PRINT_CONFIG": True}


class Count(_Metric):
    """Box and id counts (always computed)."""

    integer_fields = ["Dets", "GT_Dets", "IDs", "GT_IDs"]
    summary_fields = integer_fields


def _unsupported_metric(name):
    def __init__(self, config=None):
        raise _unsupported(f"metric {name}")

    return type(name, (_Metric,), {"__init__": __init__, "__doc__": f"TrackEval's {name}: not supported."})


VACE = _unsupported_metric("VACE")
IDEucl = _unsupported_metric("IDEucl")
TrackMAP = _unsupported_metric("TrackMAP")
JAndF = _unsupported_metric("JAndF")

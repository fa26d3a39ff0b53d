"""TrackEval's ``MotChallenge2DBox`` dataset: its config, folders, sequence list and file
checks, with TrackEval's messages. The evaluation itself is mottrack's."""

import configparser
import csv
import os

from .utils import TrackEvalException, get_code_path, init_config

# Options whose non-default values mottrack does not support.
_UNSUPPORTED = {"INPUT_AS_ZIP": False, "GT_LOC_FORMAT": "{gt_folder}/{seq}/gt/gt.txt"}


def _seq_length(gt_fol, seq):
    ini_file = os.path.join(gt_fol, seq, "seqinfo.ini")
    if not os.path.isfile(ini_file):
        raise TrackEvalException("ini file does not exist: " + seq + "/" + os.path.basename(ini_file))
    ini = configparser.ConfigParser()
    ini.read(ini_file)
    return int(ini["Sequence"]["seqLength"])


class MotChallenge2DBox:
    """MOTChallenge 2D boxes (MOT15, MOT16, MOT17, MOT20 rules), class pedestrian."""

    @staticmethod
    def get_default_dataset_config():
        code_path = get_code_path()
        return {
            "GT_FOLDER": os.path.join(code_path, "data/gt/mot_challenge/"),
            "TRACKERS_FOLDER": os.path.join(code_path, "data/trackers/mot_challenge/"),
            "OUTPUT_FOLDER": None,
            "TRACKERS_TO_EVAL": None,
            "CLASSES_TO_EVAL": ["pedestrian"],
            "BENCHMARK": "MOT17",
            "SPLIT_TO_EVAL": "train",
            "INPUT_AS_ZIP": False,
            "PRINT_CONFIG": True,
            "DO_PREPROC": True,
            "TRACKER_SUB_FOLDER": "data",
            "OUTPUT_SUB_FOLDER": "",
            "TRACKER_DISPLAY_NAMES": None,
            "SEQMAP_FOLDER": None,
            "SEQMAP_FILE": None,
            "SEQ_INFO": None,
            "GT_LOC_FORMAT": "{gt_folder}/{seq}/gt/gt.txt",
            "SKIP_SPLIT_FOL": False,
        }

    @classmethod
    def get_class_name(cls):
        return cls.__name__

    def get_name(self):
        return self.get_class_name()

    def __init__(self, config=None):
        self.config = init_config(config, self.get_default_dataset_config(), self.get_name())
        for key, default in _UNSUPPORTED.items():
            if self.config[key] != default:
                raise NotImplementedError(
                    f"mottrack.compat.trackeval: MotChallenge2DBox {key}={self.config[key]!r} is not supported")
        self.benchmark = self.config["BENCHMARK"]
        self.gt_set = self.benchmark + "-" + self.config["SPLIT_TO_EVAL"]
        split_fol = "" if self.config["SKIP_SPLIT_FOL"] else self.gt_set
        self.gt_fol = os.path.join(self.config["GT_FOLDER"], split_fol)
        self.tracker_fol = os.path.join(self.config["TRACKERS_FOLDER"], split_fol)
        self.should_classes_combine = False
        self.use_super_categories = False
        self.data_is_zipped = False
        self.do_preproc = self.config["DO_PREPROC"]
        # TrackEval's rules: MOT15 never preprocesses, MOT20 has one more distractor class,
        # any other benchmark name follows MOT17.
        self.rules = self.benchmark if self.benchmark in ("MOT15", "MOT16", "MOT20") else "MOT17"
        if not self.do_preproc and self.rules != "MOT15":
            raise NotImplementedError(
                "mottrack.compat.trackeval: MotChallenge2DBox DO_PREPROC=False is not supported "
                "(mottrack always removes distractors, except under MOT15 rules)")
        self.output_fol = self.config["OUTPUT_FOLDER"]
        if self.output_fol is None:
            self.output_fol = self.tracker_fol
        self.tracker_sub_fol = self.config["TRACKER_SUB_FOLDER"]
        self.output_sub_fol = self.config["OUTPUT_SUB_FOLDER"]

        self.valid_classes = ["pedestrian"]
        self.class_list = [c.lower() if c.lower() in self.valid_classes else None for c in self.config["CLASSES_TO_EVAL"]]
        if not all(self.class_list):
            raise TrackEvalException("Attempted to evaluate an invalid class. Only pedestrian class is valid.")

        self.seq_list, self.seq_lengths = self._get_seq_info()
        if len(self.seq_list) < 1:
            raise TrackEvalException("No sequences are selected to be evaluated.")
        for seq in self.seq_list:
            gt_file = self.config["GT_LOC_FORMAT"].format(gt_folder=self.gt_fol, seq=seq)
            if not os.path.isfile(gt_file):
                print("GT file not found " + gt_file)
                raise TrackEvalException("GT file not found for sequence: " + seq)

        if self.config["TRACKERS_TO_EVAL"] is None:
            self.tracker_list = os.listdir(self.tracker_fol)
        else:
            self.tracker_list = self.config["TRACKERS_TO_EVAL"]
        names = self.config["TRACKER_DISPLAY_NAMES"]
        if names is None:
            self.tracker_to_disp = dict(zip(self.tracker_list, self.tracker_list))
        elif self.config["TRACKERS_TO_EVAL"] is not None and len(names) == len(self.tracker_list):
            self.tracker_to_disp = dict(zip(self.tracker_list, names))
        else:
            raise TrackEvalException("List of tracker files and tracker display names do not match.")
        for tracker in self.tracker_list:
            for seq in self.seq_list:
                tracker_file = os.path.join(self.tracker_fol, tracker, self.tracker_sub_fol, seq + ".txt")
                if not os.path.isfile(tracker_file):
                    print("Tracker file not found: " + tracker_file)
                    raise TrackEvalException(
                        "Tracker file not found: " + tracker + "/" + self.tracker_sub_fol + "/"
                        + os.path.basename(tracker_file))

    def _get_seq_info(self):
        if self.config["SEQ_INFO"]:
            lengths = self.config["SEQ_INFO"]
            for seq, length in lengths.items():
                if length is None:
                    lengths[seq] = _seq_length(self.gt_fol, seq)
                elif length != _seq_length(self.gt_fol, seq):
                    raise NotImplementedError(
                        f"mottrack.compat.trackeval: SEQ_INFO length {length} of {seq} differs from its seqinfo.ini")
            return list(lengths), lengths
        if self.config["SEQMAP_FILE"]:
            seqmap_file = self.config["SEQMAP_FILE"]
        elif self.config["SEQMAP_FOLDER"] is None:
            seqmap_file = os.path.join(self.config["GT_FOLDER"], "seqmaps", self.gt_set + ".txt")
        else:
            seqmap_file = os.path.join(self.config["SEQMAP_FOLDER"], self.gt_set + ".txt")
        if not os.path.isfile(seqmap_file):
            print("no seqmap found: " + seqmap_file)
            raise TrackEvalException("no seqmap found: " + os.path.basename(seqmap_file))
        seq_list, lengths = [], {}
        with open(seqmap_file) as f:
            for i, row in enumerate(csv.reader(f)):
                if i == 0 or not row or row[0] == "":
                    continue
                seq_list.append(row[0])
                lengths[row[0]] = _seq_length(self.gt_fol, row[0])
        return seq_list, lengths

    def get_eval_info(self):
        return self.tracker_list, self.seq_list, self.class_list

    def get_output_fol(self, tracker):
        return str(os.path.join(self.output_fol, tracker, self.output_sub_fol))

    def get_display_name(self, tracker):
        return self.tracker_to_disp[tracker]

    def tracker_files_folder(self, tracker):
        """The folder of ``tracker``'s ``<SEQ>.txt`` files."""
        return os.path.join(self.tracker_fol, tracker, self.tracker_sub_fol)


def _unsupported_dataset(name):
    def __init__(self, config=None):
        raise NotImplementedError(f"mottrack.compat.trackeval: dataset {name} is not supported (MotChallenge2DBox is)")

    return type(name, (), {"__init__": __init__, "__doc__": f"TrackEval's {name}: not supported."})


Kitti2DBox = _unsupported_dataset("Kitti2DBox")
KittiMOTS = _unsupported_dataset("KittiMOTS")
MOTSChallenge = _unsupported_dataset("MOTSChallenge")
BDD100K = _unsupported_dataset("BDD100K")
DAVIS = _unsupported_dataset("DAVIS")
TAO = _unsupported_dataset("TAO")
TAO_OW = _unsupported_dataset("TAO_OW")
YouTubeVIS = _unsupported_dataset("YouTubeVIS")
HeadTrackingChallenge = _unsupported_dataset("HeadTrackingChallenge")
PersonPath22 = _unsupported_dataset("PersonPath22")
RobMOTS = _unsupported_dataset("RobMOTS")

"""mottrack from Python: TrackEval-exact MOTChallenge evaluation (:func:`evaluate`, and the
TrackEval drop-in :mod:`mottrack.compat.trackeval`) and the mottrack trackers, frame by
frame (:class:`Tracker`) or over whole sequences (:func:`track`). See docs/python.md.
"""

from ._native import (
    ArgumentError,
    ConfigError,
    InputError,
    MottrackError,
    Objective,
    Report,
    Tracker,
    TrackingError,
    __version__,
    built_in_trackers,
    camera_file_name,
    evaluate,
    read_det_txt,
)
from ._track import track

__all__ = [
    "ArgumentError",
    "ConfigError",
    "InputError",
    "MottrackError",
    "Objective",
    "Report",
    "Tracker",
    "TrackingError",
    "__version__",
    "built_in_trackers",
    "camera_file_name",
    "evaluate",
    "read_det_txt",
    "track",
]

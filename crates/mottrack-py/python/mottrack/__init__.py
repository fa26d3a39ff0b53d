"""mottrack from Python: TrackEval-exact MOTChallenge evaluation (:func:`evaluate`) and the
mottrack trackers fed frame by frame (:class:`Tracker`). See docs/python.md.
"""

from ._native import (
    ArgumentError,
    ConfigError,
    InputError,
    MottrackError,
    Report,
    Tracker,
    TrackingError,
    __version__,
    built_in_trackers,
    evaluate,
)

__all__ = [
    "ArgumentError",
    "ConfigError",
    "InputError",
    "MottrackError",
    "Report",
    "Tracker",
    "TrackingError",
    "__version__",
    "built_in_trackers",
    "evaluate",
]

"""A drop-in for TrackEval's MOTChallenge evaluation API (``import
mottrack.compat.trackeval as trackeval``): ``Evaluator``, ``datasets.MotChallenge2DBox``,
``metrics.HOTA/CLEAR/Identity/Count`` and ``utils``, with TrackEval's configs, prints,
files and results (numpy arrays over the 19 alphas), computed by mottrack. The values are
TrackEval's on the installed numpy (whose version decides the last bit of some sums).
Options and classes mottrack does not support raise NotImplementedError naming them.
"""

from . import datasets, metrics, utils
from .eval import Evaluator

__version__ = "1.3.0"

__all__ = ["Evaluator", "datasets", "metrics", "utils"]

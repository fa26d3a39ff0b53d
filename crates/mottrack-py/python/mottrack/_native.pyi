"""Type stubs of the native module (crates/mottrack-py/src)."""

import os
from typing import Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class MottrackError(Exception): ...
class InputError(MottrackError): ...
class ConfigError(MottrackError): ...
class ArgumentError(MottrackError): ...
class TrackingError(MottrackError): ...

Path = Union[str, "os.PathLike[str]"]
Value = Union[int, float]

class Report:
    @property
    def trackers(self) -> List[str]: ...
    @property
    def sequences(self) -> List[str]: ...
    @property
    def benchmark(self) -> str: ...
    def to_dict(self) -> Dict[str, Dict[str, Dict[str, Value]]]: ...

def evaluate(
    gt: Path,
    results: Path,
    *,
    benchmark: Optional[str] = None,
    sequences: Union[str, Sequence[str], None] = None,
    threads: Optional[int] = None,
) -> Report: ...
def built_in_trackers() -> List[str]: ...

class Tracker:
    def __init__(
        self,
        name_or_config_path: Path,
        set: Optional[Mapping[str, Union[bool, int, float, str, None]]] = None,
        frame_rate: Optional[float] = None,
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def config_text(self) -> str: ...
    @property
    def needs_features(self) -> bool: ...
    @property
    def frame_rate(self) -> Optional[float]: ...
    def update(
        self,
        frame: int,
        boxes: npt.ArrayLike,
        scores: npt.ArrayLike,
        features: Optional[npt.ArrayLike] = None,
    ) -> npt.NDArray[np.float64]: ...
    def finish(self) -> str: ...

"""Type stubs of the compiled module mocaplabel._core (kept by hand, one section per area)."""

from typing import Callable, Optional

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[int, int], Optional[bool]]]

# --- errors -----------------------------------------------------------------
class MocapError(RuntimeError): ...
class FileFormatError(MocapError): ...
class Cancelled(MocapError): ...

# --- skeleton ---------------------------------------------------------------
class MarkerSet:
    def __init__(self, name: str, segment_names: list[str], segment_parents: list[int],
                 marker_names: list[str], marker_segments: list[int]) -> None: ...
    name: str
    segment_names: list[str]
    segment_parents: list[int]
    marker_names: list[str]
    marker_segments: list[int]
    marker_count: int
    def marker_index(self, marker: str) -> int: ...

class SkeletonModel:
    def __init__(self, marker_set: MarkerSet, rest: npt.ArrayLike) -> None: ...
    marker_set: MarkerSet
    rest: np.ndarray  # (markers, 3) float64, metres
    marker_parents: list[int]
    rest_lengths: list[float]

# --- labeling ---------------------------------------------------------------
class Labeling:
    frames: int
    points: int
    markers: int
    labels: np.ndarray       # (frames, points) int32, -1 = unlabeled
    confidence: np.ndarray   # (frames, points) float32 in [0, 1]
    positions: np.ndarray    # (frames, markers, 3) float32, or (0, markers, 3)
    iterations: np.ndarray   # (frames,) int32

# --- som --------------------------------------------------------------------

# --- io ---------------------------------------------------------------------
# Readers return {"points": (F, C, 3) float32 metres NaN=missing, "residuals": (F, C) float32
# (negative = missing) or None, "labels": list[str], "descriptions": list[str], "rate": float,
# "first_frame": int, "up_axis": "Y" | "Z", "units": str}; mocaplabel.io wraps it in a Capture.
CaptureFields = dict
def read_c3d(path: str) -> CaptureFields: ...
def read_c3d_bytes(data: bytes, name: str = "<bytes>") -> CaptureFields: ...
def read_trc(path: str) -> CaptureFields: ...
def read_trc_bytes(data: bytes, name: str = "<bytes>") -> CaptureFields: ...
def read_pc2(path: str, rate: float) -> CaptureFields: ...
def read_exr(path: str, default_rate: float) -> CaptureFields: ...
def write_c3d(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ...) -> None: ...
def write_trc(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ...) -> None: ...
def write_pc2(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ...) -> None: ...
def write_exr(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ...) -> None: ...

# --- robust -----------------------------------------------------------------

"""Type stubs of the compiled module mocaplabel._core (kept by hand, one section per area)."""

from typing import Callable, Optional, Sequence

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
    stage_names: list[str]   # robust with trace_stages: the stages that ran, else []
    changed_by: np.ndarray   # (frames, points) int8 index into stage_names, -1 = none; or (0, points)

# --- som --------------------------------------------------------------------
class SomParams:
    """Parameters of the SOM labeler (SomParams.table() describes each one)."""
    def __init__(self, *, epsilon: float = 0.049, sigma: float = 0.03, lpm: float = 0.4, max_iterations: int = 50,
                 tolerance: float = 0.0001, symmetric_lengths: bool = False) -> None: ...
    # <params SomParams>: checked against SomParams.table() by tests/python/test_params.py
    epsilon: float  # default 0.049
    sigma: float  # default 0.03
    lpm: float  # default 0.4
    max_iterations: int  # default 50
    tolerance: float  # default 0.0001
    symmetric_lengths: bool  # default False
    # </params>
    @staticmethod
    def table() -> list[dict]: ...
    def validate(self) -> None: ...

def som_label(model: SkeletonModel, points: npt.ArrayLike, params: SomParams = ...,
              seed: int = 0, progress: Progress = None,
              corrections: Optional[Sequence[tuple[int, int, Optional[int]]]] = None) -> Labeling: ...
def som_initialise(model: SkeletonModel, cloud: npt.ArrayLike) -> np.ndarray: ...  # (markers, 3) float64
def som_error(labeling: Labeling, points: npt.ArrayLike,
              max_iterations: int = 50) -> tuple[np.ndarray, float]: ...  # per frame (F,) float64, mean
def som_grid_search(model: SkeletonModel, points: npt.ArrayLike, epsilons: list[float], sigmas: list[float],
                    lpms: list[float], max_iterations: int = 50, tolerance: float = 1e-4,
                    symmetric_lengths: bool = False, seed: int = 0,
                    progress: Progress = None) -> tuple[np.ndarray, tuple[float, float, float]]: ...

# --- io ---------------------------------------------------------------------
# Readers return {"points": (F, C, 3) float32 metres NaN=missing, "residuals": (F, C) float32
# metres (negative = missing) or None, "confidence": (F, C) float32 or None, "labels": list[str],
# "descriptions": list[str], "rate": float, "first_frame": int, "up_axis": "Y" | "Z",
# "screen": (x_screen, y_screen), "units": str, "c3d_parameters": list[tuple]}; mocaplabel.io
# wraps it in a Capture.
CaptureFields = dict
def read_c3d(path: str) -> CaptureFields: ...
def read_c3d_bytes(data: bytes, name: str = "<bytes>") -> CaptureFields: ...
def read_trc(path: str) -> CaptureFields: ...
def read_trc_bytes(data: bytes, name: str = "<bytes>") -> CaptureFields: ...
def read_pc2(path: str, rate: float) -> CaptureFields: ...
def read_exr(path: str, default_rate: float) -> CaptureFields: ...
def write_c3d(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ..., confidence: Optional[npt.ArrayLike] = None,
              screen: tuple[str, str] = ("", ""), c3d_parameters: list[tuple] = ..., name: str = "") -> None: ...
def write_trc(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ..., confidence: Optional[npt.ArrayLike] = None,
              screen: tuple[str, str] = ("", ""), c3d_parameters: list[tuple] = ..., name: str = "") -> None: ...
def write_pc2(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ..., confidence: Optional[npt.ArrayLike] = None,
              screen: tuple[str, str] = ("", ""), c3d_parameters: list[tuple] = ..., name: str = "") -> None: ...
def write_exr(path: str, points: npt.ArrayLike, labels: list[str], rate: float, first_frame: int = 1,
              residuals: Optional[npt.ArrayLike] = None, up_axis: str = "Z", units: str = "mm",
              descriptions: list[str] = ..., confidence: Optional[npt.ArrayLike] = None,
              screen: tuple[str, str] = ("", ""), c3d_parameters: list[tuple] = ..., name: str = "") -> None: ...

# --- robust -----------------------------------------------------------------
class RobustParams:
    """Tunables of the robust labeler; distances are fractions of the template's height
    (RobustParams.table() describes each one)."""
    def __init__(self, **params: bool | int | float) -> None: ...
    # <params RobustParams>: checked against RobustParams.table() by tests/python/test_params.py
    keep_positions: bool  # default False
    track_gate: float  # default 0.06
    fill_gate: float  # default 0.05
    length_tolerance: float  # default 0.012
    length_slack: float  # default 0.08
    confirm_frames: int  # default 10
    init_candidates: int  # default 24
    judged_starts: int  # default 3
    reinit_share: float  # default 0.5
    backward_pass: bool  # default True
    refine_geometry: bool  # default True
    rigid_fragments: bool  # default True
    mirror_check: bool  # default True
    chain_check: bool  # default True
    pair_check: bool  # default True
    witness_check: bool  # default True
    shift_check: bool  # default True
    shape_merge: bool  # default True
    fragment_vote: bool  # default True
    cut_swaps: bool  # default True
    min_confidence: float  # default 0.0
    trace_stages: bool  # default False
    # </params>
    @staticmethod
    def table() -> list[dict]: ...

def robust_label(model: SkeletonModel, points: npt.ArrayLike, fragments: Optional[npt.ArrayLike],
                 params: RobustParams, up_axis: int = 2, progress: Progress = None,
                 corrections: Optional[Sequence[tuple[int, int, Optional[int]]]] = None) -> Labeling:
    """points (frames, points, 3) float32 metres NaN-padded; fragments (frames, points) int32 or None;
    up_axis 0/1/2; corrections (frame, slot, marker index or None) hard constraints.
    Releases the GIL; raises ValueError on bad input, Cancelled when progress says stop."""
    ...

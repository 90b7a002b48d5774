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
class SomParams:
    """epsilon (winner's learning rate), sigma (neighbourhood, metres; also the
    confidence scale), lpm (others' rate / epsilon), max_iterations per frame,
    tolerance (metres of the largest neuron move that counts as converged)."""
    def __init__(self, epsilon: float = 0.049, sigma: float = 0.03, lpm: float = 0.4,
                 max_iterations: int = 50, tolerance: float = 1e-4, symmetric_lengths: bool = False) -> None: ...
    epsilon: float
    sigma: float
    lpm: float
    max_iterations: int
    tolerance: float
    symmetric_lengths: bool  # not in the paper: the length step moves parent and child half way each
    def validate(self) -> None: ...

def som_label(model: SkeletonModel, points: npt.ArrayLike, params: SomParams = ...,
              seed: int = 0, progress: Progress = None) -> Labeling: ...
def som_initialise(model: SkeletonModel, cloud: npt.ArrayLike) -> np.ndarray: ...  # (markers, 3) float64
def som_error(labeling: Labeling, points: npt.ArrayLike,
              max_iterations: int = 50) -> tuple[np.ndarray, float]: ...  # per frame (F,) float64, mean
def som_grid_search(model: SkeletonModel, points: npt.ArrayLike, epsilons: list[float], sigmas: list[float],
                    lpms: list[float], max_iterations: int = 50, tolerance: float = 1e-4,
                    symmetric_lengths: bool = False, seed: int = 0, progress: Progress = None) -> tuple[np.ndarray, tuple[float, float, float]]: ...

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
class RobustParams:
    """Tunables of the robust labeler; distances are fractions of the template's height."""
    def __init__(self) -> None: ...
    keep_positions: bool     # keep (frames, markers, 3) positions (default False)
    track_gate: float        # bound of the per-track gate around the prediction (0.06)
    fill_gate: float         # upper bound of the gate around a rigid-fit prediction; init residual scale (0.05)
    length_tolerance: float  # tolerance on marker-to-marker distances (0.012) ...
    length_slack: float      # ... plus this share of the distance, x3 across a joint (0.08)
    confirm_frames: int      # frames a structure-only find must last (10)
    init_candidates: int     # start frames tried (6)
    reinit_share: float      # re-initialise below this share of markers labeled (0.5)
    backward_pass: bool      # second sweep the other way, merged (True)
    refine_geometry: bool    # measure the subject's geometry between sweeps (True)
    rigid_fragments: bool    # unlabeled markers take the free fragment that keeps their distances (True)
    mirror_check: bool       # undo exchanges that mirror a segment, by the template's signs (True)
    chain_check: bool        # undo stretches of one-marker segments (elbow, wrist) exchanged (True)
    pair_check: bool         # the same for two (or three rotated) markers of one segment (True)
    witness_check: bool      # undo a pair's exchange an adjacent segment's marker shows (True)
    shift_check: bool        # undo labels shifted along a segment onto a free point (True)
    shape_merge: bool        # where the sweeps differ on a segment, the one fitting its shape far better (True)
    fragment_vote: bool      # drop coexisting claims, then one label per fragment unless it swapped (True)
    cut_swaps: bool          # cut fragments where their points show a swap (True)
    min_confidence: float    # drop labels below this confidence (0.0)

def robust_label(model: SkeletonModel, points: npt.ArrayLike, fragments: Optional[npt.ArrayLike],
                 params: RobustParams, up_axis: int = 2, progress: Progress = None) -> Labeling:
    """points (frames, points, 3) float32 metres NaN-padded; fragments (frames, points) int32 or None;
    up_axis 0/1/2. Releases the GIL; raises ValueError on bad input, Cancelled when progress says stop."""
    ...

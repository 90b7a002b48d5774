"""Reading and writing F-curve keys in bulk (foreach_get/foreach_set on float32
buffers): per-key Python calls are what makes a long take take minutes."""

from __future__ import annotations

import numpy as np

# Keys closer than this (in frames) are the same sample time. Capture rates map
# onto scene frames as multiples of 1/rate*fps, far coarser than this.
TIME_TOLERANCE = 1e-3

INTERPOLATION = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}


def read_keys(fcurve) -> tuple[np.ndarray, np.ndarray]:
    """(times, values) float64 arrays of an F-curve's keys, in key order."""
    n = len(fcurve.keyframe_points)
    buf = np.empty(2 * n, dtype=np.float32)
    if n:
        fcurve.keyframe_points.foreach_get("co", buf)
    co = buf.reshape(n, 2).astype(np.float64)
    return co[:, 0], co[:, 1]


def write_keys(fcurve, times: np.ndarray, values: np.ndarray, interpolation: str = "LINEAR") -> None:
    """Replaces nothing: appends len(times) keys to an empty F-curve in one go.

    times must be sorted ascending (then `update()` has nothing to reorder and
    only recomputes handles).
    """
    n = len(times)
    if n == 0:
        return
    co = np.empty((n, 2), dtype=np.float32)
    co[:, 0] = times
    co[:, 1] = values
    points = fcurve.keyframe_points
    points.add(n)
    flat = co.ravel()
    points.foreach_set("co", flat)
    # update() recomputes the (auto) handles, so they are not set here
    points.foreach_set("interpolation", np.full(n, INTERPOLATION[interpolation], dtype=np.int32))
    fcurve.update()


def merge_times(time_arrays: list[np.ndarray]) -> np.ndarray:
    """Sorted distinct sample times of several key sets (float64 frames).

    Times within TIME_TOLERANCE of each other count as one; the first of such
    a run stands for it.
    """
    arrays = [np.asarray(t, dtype=np.float64) for t in time_arrays if len(t)]
    if not arrays:
        return np.zeros(0, dtype=np.float64)
    all_times = np.sort(np.concatenate(arrays))
    keep = np.concatenate([[True], np.diff(all_times) > TIME_TOLERANCE])
    return all_times[keep]


def time_rows(times: np.ndarray, key_times: np.ndarray) -> np.ndarray:
    """Row in `times` of each key time (int64); every key time must be in `times`."""
    rows = np.searchsorted(times, key_times - TIME_TOLERANCE)
    rows = np.clip(rows, 0, len(times) - 1)
    bad = np.abs(times[rows] - key_times) > TIME_TOLERANCE
    if bad.any():
        raise ValueError(f"key time {key_times[bad][0]:.4f} is not one of the sample times")
    return rows

"""Between a file's axes and Blender's (Z up), without bpy.

A Y-up file (TRC from OpenSim, many C3D files) maps to Blender as importers
do it: Blender (x, y, z) = file (x, -z, y), a rotation (no mirror), so marker
sets keep their handedness.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .mocaplabel import Capture


def points_to_z_up(points: np.ndarray, up_axis: str) -> np.ndarray:
    """(..., 3) points of a file with that up axis, in Blender's axes (float32)."""
    points = np.asarray(points, dtype=np.float32)
    if up_axis == "Z":
        return points.copy()
    if up_axis == "Y":
        return np.stack([points[..., 0], -points[..., 2], points[..., 1]], axis=-1)
    raise ValueError(f"unknown up axis '{up_axis}'")


def points_from_z_up(points: np.ndarray, up_axis: str) -> np.ndarray:
    """The inverse of points_to_z_up."""
    points = np.asarray(points, dtype=np.float32)
    if up_axis == "Z":
        return points.copy()
    if up_axis == "Y":
        return np.stack([points[..., 0], points[..., 2], -points[..., 1]], axis=-1)
    raise ValueError(f"unknown up axis '{up_axis}'")


def capture_to_z_up(capture: Capture) -> Capture:
    """The capture in Blender's axes; meta['file_up_axis'] remembers the file's."""
    meta = dict(capture.meta, file_up_axis=capture.meta.get("file_up_axis", capture.up_axis))
    return dataclasses.replace(capture, points=points_to_z_up(capture.points, capture.up_axis),
                               up_axis="Z", meta=meta)


def capture_to_file_axes(capture: Capture, up_axis: str) -> Capture:
    """A Z-up capture back in a file's axes (for export)."""
    if capture.up_axis == up_axis:
        return capture
    return dataclasses.replace(capture, points=points_from_z_up(capture.points, up_axis), up_axis=up_axis)

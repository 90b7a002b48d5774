"""Between a file's axes and Blender's (Z up), without bpy.

Reading turns a Y-up file into Blender's axes with ``mocaplabel.io.to_z_up``
(file (x, y, z) -> Blender (x, -z, y), a rotation, so marker sets keep their
handedness); export turns labeled markers back into the axes of the file
the take came from, remembered as ``meta["file_up_axis"]``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .mocaplabel import Capture


def capture_to_z_up(capture: Capture) -> Capture:
    """The capture in Blender's axes; meta['file_up_axis'] remembers the file's."""
    from .mocaplabel import io

    file_up_axis = capture.meta.get("file_up_axis", capture.up_axis)
    turned = io.to_z_up(capture)
    return dataclasses.replace(turned, meta=dict(turned.meta, file_up_axis=file_up_axis))


def points_from_z_up(points: np.ndarray, up_axis: str) -> np.ndarray:
    """Blender-axes points in a file's axes: the inverse of io.to_z_up."""
    points = np.asarray(points, dtype=np.float32)
    if up_axis == "Z":
        return points.copy()
    if up_axis == "Y":
        return np.stack([points[..., 0], points[..., 2], -points[..., 1]], axis=-1)
    raise ValueError(f"unknown up axis '{up_axis}'")


def capture_to_file_axes(capture: Capture, up_axis: str) -> Capture:
    """A Z-up capture back in a file's axes (for export)."""
    if capture.up_axis == up_axis:
        return capture
    return dataclasses.replace(capture, points=points_from_z_up(capture.points, up_axis), up_axis=up_axis)

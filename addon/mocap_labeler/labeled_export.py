"""The labeled markers of a scene collection as a Capture at the take's own
rate, frame numbers and sample count, in the file's axes, ready for the
native C3D/TRC writers."""

from __future__ import annotations

import dataclasses

import numpy as np

from . import axes, pipeline
from .mocaplabel import Capture


def resample_to_take(capture: Capture, times, collection) -> Capture:
    """Puts the samples read back from the scene on the take's own sample grid,
    using the timing the Label run stored on the collection; a collection
    without it (made by hand) is exported as read."""
    if pipeline.PROP_RATE not in collection:
        return capture
    frames = int(collection[pipeline.PROP_FRAMES])
    t0 = float(collection[pipeline.PROP_TIME0])
    step = float(collection[pipeline.PROP_TIME_STEP]) or 1.0
    index = np.rint((np.asarray(times, dtype=np.float64) - t0) / step).astype(np.int64)
    keep = (index >= 0) & (index < frames) & (np.abs(index * step + t0 - np.asarray(times)) < 0.25 * abs(step))
    points = np.full((frames, capture.columns, 3), np.nan, dtype=np.float32)
    points[index[keep]] = capture.points[keep]
    residuals = None
    if capture.residuals is not None:
        residuals = np.full((frames, capture.columns), -1.0, dtype=np.float32)
        residuals[index[keep]] = capture.residuals[keep]
    return dataclasses.replace(capture, points=points, residuals=residuals,
                               rate=float(collection[pipeline.PROP_RATE]),
                               first_frame=int(collection[pipeline.PROP_FIRST_FRAME]))


def capture_for_export(scene, collection) -> Capture:
    """The collection's labeled markers, in the axes of the file they came from."""
    from . import scene_sources

    capture, info = scene_sources.capture_from_source(collection, scene)
    capture = resample_to_take(capture, info.times, collection)
    up_axis = str(collection.get(pipeline.PROP_UP_AXIS, "Z"))
    return axes.capture_to_file_axes(capture, up_axis)


def write_labeled(path: str, capture: Capture) -> None:
    """Writes through the native writers; the extension picks the format."""
    from .mocaplabel import io

    io.write_capture(path, capture)

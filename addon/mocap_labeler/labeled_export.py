"""The labeled markers of a scene collection as a Capture at the take's own
rate, frame numbers and sample count, in the file's axes, ready for the
native C3D/TRC writers."""

from __future__ import annotations

import dataclasses
import json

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
    def on_grid(values, empty):
        if values is None:
            return None
        out = np.full((frames, capture.columns), empty, dtype=np.float32)
        out[index[keep]] = values[keep]
        return out

    return dataclasses.replace(capture, points=points, residuals=on_grid(capture.residuals, -1.0),
                               confidence=on_grid(capture.confidence, 0.0),
                               rate=float(collection[pipeline.PROP_RATE]),
                               first_frame=int(collection[pipeline.PROP_FIRST_FRAME]))


def with_fit_residuals(capture: Capture, collection) -> Capture:
    """The residuals a C3D reader filters by: each sample's fit error to the subject the Label run
    measured (kept on the collection), so edits made in the scene are judged too; a collection
    without it (made by hand) keeps the capture's."""
    from .mocaplabel import subject

    if pipeline.PROP_SUBJECT not in collection:
        return capture
    measure = subject.SubjectMeasure.from_dict(json.loads(collection[pipeline.PROP_SUBJECT]))
    errors = subject.fit_residuals(capture.labels, capture.points, measure)
    residuals = np.where(capture.present(), errors, -1.0).astype(np.float32)
    return dataclasses.replace(capture, residuals=residuals)


def capture_for_export(scene, collection) -> Capture:
    """The collection's labeled markers, in the axes of the file they came from."""
    from . import scene_sources

    capture, info = scene_sources.capture_from_source(collection, scene)
    capture = with_fit_residuals(resample_to_take(capture, info.times, collection), collection)
    up_axis = str(collection.get(pipeline.PROP_UP_AXIS, "Z"))
    return axes.capture_to_file_axes(capture, up_axis)


def write_labeled(path: str, capture: Capture) -> None:
    """Writes through the native writers; the extension picks the format."""
    from .mocaplabel import io

    io.write_capture(path, capture)

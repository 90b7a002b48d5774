"""Reference skeleton models from a labeled static capture or a marker-set file."""

from __future__ import annotations

import numpy as np

from ._core import MarkerSet, SkeletonModel
from .capture import Capture
from .markerset import markerset_from_dict, read_markerset_json


def model_from_capture(markers: MarkerSet, capture: Capture) -> SkeletonModel:
    """Rest positions from a labeled (static) capture.

    Uses the frames where every marker of the set is seen (the first such
    stretch's median is robust to a stray sample); falls back to each marker's
    own median over the frames it is seen. ValueError names markers the
    capture lacks or never sees.
    """
    try:
        columns = capture.columns_of(markers.marker_names)
    except ValueError as e:
        raise ValueError(f"the template: {e}") from None
    pts = capture.points[:, columns, :].astype(np.float64)
    seen = np.isfinite(pts).all(axis=2)
    never = [markers.marker_names[i] for i in np.flatnonzero(~seen.any(axis=0))]
    if never:
        raise ValueError(f"the template capture never sees: {', '.join(never)}")
    complete = seen.all(axis=1)
    if complete.any():
        rest = np.median(pts[complete], axis=0)
    else:
        rest = np.nanmedian(pts, axis=0)
    return SkeletonModel(markers, rest)


def model_from_markerset_file(path: str) -> SkeletonModel:
    """A marker-set JSON file with ``rest_positions`` (metres) as a skeleton model."""
    data = read_markerset_json(path)
    markers = markerset_from_dict(data, source=path)
    rest = data.get("rest_positions")
    if not isinstance(rest, dict):
        raise ValueError(f"{path}: no 'rest_positions' object, so it cannot serve as a template")
    missing = [m for m in markers.marker_names if m not in rest]
    if missing:
        raise ValueError(f"{path}: 'rest_positions' lacks {', '.join(missing)}")
    try:
        positions = np.array([rest[m] for m in markers.marker_names], dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{path}: every rest position must be three numbers") from None
    if positions.shape != (markers.marker_count, 3):
        raise ValueError(f"{path}: every rest position must be three numbers")
    try:
        return SkeletonModel(markers, positions)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None

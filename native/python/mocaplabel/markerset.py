"""Marker-set JSON files.

Form (insertion order is the marker order)::

    {"name": "...",
     "segments": {"pelvis": null, "femur_r": "pelvis", ...},
     "markers": {"R.ASIS": "pelvis", ...},
     "rest_positions": {"R.ASIS": [x, y, z], ...}}   # optional, metres

``rest_positions``, when present, makes the file a complete skeleton model
(see ``template.model_from_markerset_file``).
"""

from __future__ import annotations

import json
import os

from ._core import MarkerSet


def markerset_from_dict(data: dict, source: str = "marker set") -> MarkerSet:
    """Builds a MarkerSet from the parsed JSON form; ValueError names what is wrong."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: expected a JSON object")
    segments = data.get("segments")
    markers = data.get("markers")
    if not isinstance(segments, dict) or not segments:
        raise ValueError(f"{source}: 'segments' must be a non-empty object of segment -> parent")
    if not isinstance(markers, dict) or not markers:
        raise ValueError(f"{source}: 'markers' must be a non-empty object of marker -> segment")
    segment_names = list(segments)
    index = {name: i for i, name in enumerate(segment_names)}
    parents = []
    for name, parent in segments.items():
        if parent is None:
            parents.append(-1)
        elif parent in index:
            parents.append(index[parent])
        else:
            raise ValueError(f"{source}: segment '{name}' has unknown parent '{parent}'")
    marker_segments = []
    for marker, segment in markers.items():
        if segment not in index:
            raise ValueError(f"{source}: marker '{marker}' is on unknown segment '{segment}'")
        marker_segments.append(index[segment])
    name = data.get("name") or os.path.splitext(os.path.basename(source))[0]
    try:
        return MarkerSet(str(name), segment_names, parents, list(markers), marker_segments)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def read_markerset_json(path: str) -> dict:
    """Parses a marker-set file; ValueError names the file when it is not JSON."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON ({e})") from None


def load_markerset(path: str) -> MarkerSet:
    """Reads a marker-set JSON file."""
    return markerset_from_dict(read_markerset_json(path), source=path)

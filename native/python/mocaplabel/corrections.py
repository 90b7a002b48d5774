"""A user's corrections of a labeling: "this point at this frame is that marker"
(or no marker), which the labelers hold as hard constraints from that frame on
along the point's trajectory and carry into the rest of the take.

In Python a correction is ``(frame, column, label)``: frame a row of the input
(0-based), column an input column's index, label a marker name or None. On
disk (``label --corrections FIX.json``) it is a JSON list of
``{"frame": 120, "column": "C_07", "label": "LWRA"}`` objects, the column by
its name in the input file and ``"label": null`` for "no marker".
"""

from __future__ import annotations

import json
import os
from typing import Iterable, Optional, Sequence, Tuple

Correction = Tuple[int, int, Optional[str]]


def resolve(corrections: Iterable[Sequence], marker_names: Sequence[str]) -> list[tuple[int, int, int | None]]:
    """(frame, column, label) items as the native labelers take them: the
    label a marker index or None. ValueError names an unknown marker."""
    index = {name: i for i, name in enumerate(marker_names)}
    out = []
    for i, item in enumerate(corrections):
        if len(item) != 3:
            raise ValueError(f"correction {i}: expected (frame, column, label), got {item!r}")
        frame, column, label = item
        if label is not None and not isinstance(label, str):
            raise ValueError(f"correction {i}: the label must be a marker name or None, not {label!r}")
        if label is not None and label not in index:
            raise ValueError(f"correction {i} (frame {frame}): '{label}' is not a marker of the template")
        out.append((int(frame), int(column), None if label is None else index[label]))
    return out


def from_json(data, column_names: Sequence[str], source: str = "corrections") -> list[Correction]:
    """The parsed JSON form as (frame, column index, label); ValueError names
    the entry that is wrong."""
    if not isinstance(data, list):
        raise ValueError(f"{source}: expected a JSON list of {{frame, column, label}} objects")
    columns = {name: i for i, name in enumerate(column_names)}
    out = []
    for i, entry in enumerate(data):
        where = f"{source}: entry {i}"
        if not isinstance(entry, dict) or set(entry) != {"frame", "column", "label"}:
            raise ValueError(f"{where}: expected an object with exactly frame, column and label")
        frame, column, label = entry["frame"], entry["column"], entry["label"]
        if not isinstance(frame, int) or isinstance(frame, bool) or frame < 0:
            raise ValueError(f"{where}: frame must be a row number of the input (0 or more), not {frame!r}")
        if column not in columns:
            raise ValueError(f"{where}: the input has no column {column!r}")
        if label is not None and not isinstance(label, str):
            raise ValueError(f"{where}: label must be a marker name or null, not {label!r}")
        out.append((frame, columns[column], label))
    return out


def to_json(corrections: Iterable[Correction], column_names: Sequence[str]) -> list[dict]:
    """The JSON form of (frame, column index, label) items."""
    return [{"frame": int(f), "column": column_names[c], "label": label} for f, c, label in corrections]


def load(path: str, column_names: Sequence[str]) -> list[Correction]:
    """Reads a corrections file; ValueError (or OSError) names the file."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path} is not JSON: {e}") from None
    return from_json(data, column_names, source=os.fspath(path))

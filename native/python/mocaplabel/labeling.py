"""One entry point for every labeling method, so callers (the CLI, the add-on,
the benchmarks) pick a method by name and pass parameters as plain keys."""

from __future__ import annotations

from typing import Callable, Iterable, Optional, Sequence

import numpy as np

from . import _core
from .corrections import resolve as resolve_corrections

METHODS = ("robust", "som")
DEFAULT_METHOD = "robust"
UP_AXES = {"X": 0, "Y": 1, "Z": 2}

ProgressCallback = Callable[[int, int], Optional[bool]]


def make_params(method: str, overrides: dict | None = None):
    """The native parameter struct of a method with overrides applied.

    Values given as strings (from ``--param k=v``) are converted to the type
    of the default. Unknown keys raise ValueError listing the known ones.
    """
    if method == "som":
        params = _core.SomParams()
    elif method == "robust":
        params = _core.RobustParams()
    else:
        raise ValueError(f"unknown method '{method}' (choose from {', '.join(METHODS)})")
    known = [row["name"] for row in type(params).table()]
    for key, value in (overrides or {}).items():
        if key not in known:
            raise ValueError(f"unknown parameter '{key}' for method {method} (known: {', '.join(known)})")
        default = getattr(params, key)
        if isinstance(value, str):
            try:
                value = _parse_like(default, value)
            except ValueError:
                raise ValueError(f"parameter '{key}' needs a {type(default).__name__}, not '{value}'") from None
        setattr(params, key, value)
    return params


# The robust method's bool parameters that change what is reported, not the labels.
_REPORTING_SWITCHES = ("keep_positions", "trace_stages")


def stage_switches() -> list[str]:
    """The robust method's parameters that switch a stage of its pipeline off (docs/labeling.md),
    in the native table's order: its bool parameters but the reporting ones."""
    return [row["name"] for row in _core.RobustParams.table()
            if row["type"] == "bool" and row["name"] not in _REPORTING_SWITCHES]


def params_markdown(method: str) -> str:
    """The method's parameters as a markdown table, from the native table (the
    docs carry exactly this; tests/python/test_params.py checks they do)."""
    rows = ["| parameter | type | default | range | what it does |", "|---|---|---|---|---|"]
    for row in type(make_params(method)).table():
        rows.append(f"| `{row['name']}` | {row['type']} | {row['default']!r} | {row['range']} | {row['help']} |")
    return "\n".join(rows) + "\n"


def _parse_like(default, text: str):
    if isinstance(default, bool):
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ValueError(text)
    return type(default)(text)


def label_points(
    model: _core.SkeletonModel,
    points: np.ndarray,
    method: str = DEFAULT_METHOD,
    params: dict | None = None,
    fragments: np.ndarray | None = None,
    up_axis: str = "Z",
    seed: int = 0,
    progress: ProgressCallback | None = None,
    corrections: Iterable[Sequence] | None = None,
) -> _core.Labeling:
    """Labels a take.

    points: (frames, slots, 3) float32 metres, NaN for empty slots (a float32
        C-contiguous array is used without copying).
    fragments: optional (frames, slots) int32 trajectory id of each point
        (-1 for none); a raw capture's column index is the natural id. The
        robust method uses it to keep one label along a fragment.
    up_axis: the take's vertical axis, "X", "Y" or "Z".
    progress: called as progress(done_frames, total_frames) about a hundred
        times from the native loop; return False to cancel (raises Cancelled).
    corrections: (frame, column, marker name or None) items (mocaplabel.corrections),
        held from their frame on along the column's fragment and carried on.
    """
    native_params = make_params(method, params)
    if up_axis not in UP_AXES:
        raise ValueError(f"up_axis must be one of {', '.join(UP_AXES)}")
    fixes = resolve_corrections(corrections or [], model.marker_set.marker_names)
    if method == "som":
        return _core.som_label(model, points, native_params, seed=seed, progress=progress, corrections=fixes)
    if fragments is None:
        fragments = np.full(np.shape(points)[:2], -1, dtype=np.int32)
    return _core.robust_label(
        model, points, fragments, native_params, up_axis=UP_AXES[up_axis], progress=progress, corrections=fixes
    )

"""Reading and writing captures in every supported format (C3D, TRC, PC2, EXR).

The native readers do the work; this module picks one by the file's extension,
wraps the result in a :class:`Capture`, and writes atomically (to a temporary
file in the same folder, renamed into place), so a failed run never leaves a
half-written file behind.
"""

from __future__ import annotations

import json
import os
import tempfile

import numpy as np

from . import _core
from .capture import Capture

FORMATS = (".c3d", ".trc", ".pc2", ".exr")
# PC2 stores no rate in Hz; Blender plays one sample per scene frame and its
# default scene rate is 24 fps.
DEFAULT_CACHE_RATE = 24.0


def format_of(path: str) -> str:
    """The format of a path by its extension ('.c3d', ...); ValueError for others."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext not in FORMATS:
        raise ValueError(f"{path}: unknown capture format '{ext or '(none)'}' (expected {', '.join(FORMATS)})")
    return ext


def read_capture(path: str, z_up: bool = False, rate: float | None = None) -> Capture:
    """Reads a capture; units become metres.

    z_up: turn a Y-up capture into Blender's Z-up frame (see :func:`to_z_up`).
    rate: samples per second for formats that do not store it (PC2, EXR
        without mocaplabel attributes); ignored otherwise.
    Raises FileFormatError naming the file when it is missing or corrupt,
    ValueError for an unknown extension.
    """
    path = os.fspath(path)
    ext = format_of(path)
    fallback = float(rate) if rate else DEFAULT_CACHE_RATE
    if ext == ".c3d":
        fields = _core.read_c3d(path)
    elif ext == ".trc":
        fields = _core.read_trc(path)
    elif ext == ".pc2":
        fields = _core.read_pc2(path, fallback)
    else:
        fields = _core.read_exr(path, fallback)
    capture = capture_from_fields(fields, source=path, fmt=ext[1:])
    return to_z_up(capture) if z_up else capture


def capture_from_fields(fields: dict, source: str = "", fmt: str = "") -> Capture:
    """A Capture from the dict a native reader returns (arrays are not copied)."""
    meta = {"format": fmt, "source": source, "units": fields["units"]}
    if fields["descriptions"]:
        meta["descriptions"] = list(fields["descriptions"])
    if any(fields["screen"]):
        meta["screen"] = tuple(fields["screen"])
    if fields["c3d_parameters"]:
        meta["c3d_parameters"] = list(fields["c3d_parameters"])
    return Capture(
        points=fields["points"],
        labels=list(fields["labels"]),
        rate=float(fields["rate"]),
        first_frame=int(fields["first_frame"]),
        residuals=fields["residuals"],
        up_axis=fields["up_axis"],
        meta=meta,
        confidence=fields["confidence"],
    )


def to_z_up(capture: Capture) -> Capture:
    """The capture in a Z-up frame: a Y-up capture is turned +90 degrees about X,
    (x, y, z) -> (x, -z, y), so its up (+Y) becomes +Z and its forward stays
    right-handed; this matches how Blender's C3D importer shows a Y-up file.
    A Z-up capture is returned unchanged."""
    if capture.up_axis == "Z":
        return capture
    p = capture.points
    turned = np.stack([p[..., 0], -p[..., 2], p[..., 1]], axis=-1)
    meta = {**capture.meta, "converted_from": "Y-up"}
    if "screen" in meta:
        meta["screen"] = tuple(_TURNED_TO_Z_UP.get(axis, "") for axis in meta["screen"])
    return Capture(
        points=turned,
        labels=list(capture.labels),
        rate=capture.rate,
        first_frame=capture.first_frame,
        residuals=capture.residuals,
        up_axis="Z",
        meta=meta,
        confidence=capture.confidence,
    )


# Where each screen axis of a Y-up file points after to_z_up's turn (x, y, z) -> (x, -z, y).
_TURNED_TO_Z_UP = {"+X": "+X", "-X": "-X", "+Y": "+Z", "-Y": "-Z", "+Z": "-Y", "-Z": "+Y"}


def write_capture(path: str, capture: Capture, units: str | None = None) -> None:
    """Writes a capture in the format its extension names, atomically.

    units: "mm" or "m" for C3D and TRC; default: the capture's source unit
    when that is "m", else "mm". PC2 and EXR are always metres.
    A C3D keeps the source's screen axes and the parameters it carried
    (meta "screen", "c3d_parameters"), and stores the confidence.
    """
    path = os.fspath(path)
    ext = format_of(path)
    units = units or ("m" if capture.meta.get("units") == "m" else "mm")
    if units not in ("mm", "m"):
        raise ValueError(f"units must be 'mm' or 'm', not '{units}'")
    writer = {".c3d": _core.write_c3d, ".trc": _core.write_trc, ".pc2": _core.write_pc2, ".exr": _core.write_exr}[ext]
    descriptions = capture.meta.get("descriptions") or []
    if len(descriptions) != capture.columns:
        descriptions = []
    screen = tuple(capture.meta.get("screen") or ("", ""))
    write_atomically(path, lambda temporary: writer(
        temporary,
        capture.points,
        list(capture.labels),
        float(capture.rate),
        first_frame=int(capture.first_frame),
        residuals=capture.residuals,
        up_axis=capture.up_axis,
        units=units,
        descriptions=list(descriptions),
        confidence=capture.confidence,
        screen=screen,
        c3d_parameters=list(capture.meta.get("c3d_parameters") or []),
        name=os.path.basename(path),
    ))


def write_atomically(path: str, write) -> None:
    """Calls write(temporary) on a temporary file beside `path`, then renames it over `path`:
    readers see the old file or the whole new one, and a failed write leaves nothing behind."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".part")
    os.close(fd)
    try:
        write(temporary)
        _keep_umask_permissions(temporary)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


def write_json(path: str, data) -> None:
    """Writes `data` as indented JSON, atomically."""

    def write(temporary):
        with open(temporary, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=1)
            f.write("\n")

    write_atomically(os.fspath(path), write)


def _keep_umask_permissions(path: str) -> None:
    # mkstemp makes the file private (0600); give it the mode a plain open() would.
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, 0o666 & ~mask)


def describe(capture: Capture) -> str:
    """A few lines about a capture: rate, frames, points, missing share, labels."""
    present = capture.present()
    seen = present.any(axis=0) if capture.frames else np.zeros(capture.columns, bool)
    lines = [
        f"rate:    {capture.rate:g} Hz",
        f"frames:  {capture.frames} (first {capture.first_frame}, {capture.frames / capture.rate:.2f} s)",
        f"points:  {capture.columns} ({int(seen.sum())} ever seen)",
        f"missing: {100.0 * capture.missing_share():.1f} % of samples",
        f"up axis: {capture.up_axis}; source units: {capture.meta.get('units', 'm')}",
        "labels:  " + (", ".join(capture.labels) if capture.labels else "(none)"),
    ]
    return "\n".join(lines)

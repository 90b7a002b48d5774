"""Which takes a batch labels, where each one's output goes, and which are done already."""

from __future__ import annotations

import dataclasses
import fnmatch
import glob
import os

from ..io import FORMATS

DEFAULT_PATTERNS = ("*.c3d", "*.trc")
# A take's corrections, found beside it: take.c3d -> take.corrections.json (docs/corrections.md).
CORRECTIONS_SUFFIX = ".corrections.json"


@dataclasses.dataclass(frozen=True)
class TakeSpec:
    """One take: its file, its path relative to the input it was found under (the output's
    relative path), the output file, and its corrections file beside it (or None)."""

    path: str
    relative: str
    output: str
    corrections: str | None = None


def _matches(name: str, patterns) -> bool:
    return any(fnmatch.fnmatch(name.lower(), p.lower()) for p in patterns)


def find_takes(inputs, outdir: str, patterns=DEFAULT_PATTERNS, out_format: str | None = None) -> list[TakeSpec]:
    """Every take under the inputs (folders searched recursively, files, globs), in a stable
    order, each with its output path under `outdir` (same relative path, the input's format or
    `out_format`). ValueError names an input that does not exist, and two inputs that would write
    the same output."""
    found: dict[str, TakeSpec] = {}
    outdir = os.path.abspath(outdir)
    for item in inputs:
        matches = sorted(glob.glob(item)) if glob.has_magic(item) else [item]
        if not matches:
            raise ValueError(f"no file matches {item}")
        for match in matches:
            if os.path.isdir(match):
                root = os.path.abspath(match)
                for folder, dirs, files in os.walk(root):
                    dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != outdir)
                    for name in sorted(files):
                        if _matches(name, patterns):
                            path = os.path.join(folder, name)
                            _add(found, path, os.path.relpath(path, root), outdir, out_format)
            elif os.path.isfile(match):
                _add(found, os.path.abspath(match), os.path.basename(match), outdir, out_format)
            else:
                raise ValueError(f"no such file or folder: {match}")
    return sorted(found.values(), key=lambda t: t.relative)


def _add(found, path, relative, outdir, out_format) -> None:
    stem, ext = os.path.splitext(relative)
    fmt = (out_format or ext.lstrip(".")).lower()
    if f".{fmt}" not in FORMATS:
        raise ValueError(f"{path}: cannot write a .{fmt} output (formats: {', '.join(FORMATS)})")
    output = os.path.join(outdir, f"{stem}.{fmt}")
    previous = next((t for t in found.values() if t.output == output), None)
    if previous is not None and previous.path != path:
        raise ValueError(f"{previous.path} and {path} would both be written to {output}")
    beside = os.path.splitext(path)[0] + CORRECTIONS_SUFFIX
    found[path] = TakeSpec(path, relative, output, beside if os.path.isfile(beside) else None)


def is_done(take: TakeSpec, previous_rows: dict) -> bool:
    """Whether a take was labeled by an earlier run: its output is newer than its input (and its
    corrections) and its summary row says ok."""
    row = previous_rows.get(take.relative)
    if row is None or row.get("status") != "ok" or not os.path.isfile(take.output):
        return False
    newest_input = max(os.path.getmtime(p) for p in (take.path, take.corrections) if p)
    return os.path.getmtime(take.output) > newest_input

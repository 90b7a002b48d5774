"""Every difference between the Blender versions the add-on supports (3.4 to 5.x)
lives here, so the rest of the add-on never tests versions.

Prefer feature tests (hasattr) over version numbers: they keep working on
versions nobody has tried yet.
"""

from __future__ import annotations

import contextlib

import bpy


def temp_override(context, **overrides):
    """A context manager overriding context members.

    4.0 removed dict overrides passed to operators; ``temp_override`` exists
    from 3.2, so 3.4 has both and this only falls back for older builds.
    """
    if hasattr(context, "temp_override"):
        return context.temp_override(**overrides)
    return _dict_override(context, overrides)


@contextlib.contextmanager
def _dict_override(context, overrides):
    # Pre-3.2 style: the caller passes the dict as the first operator argument.
    merged = context.copy()
    merged.update(overrides)
    yield merged


def status_text_set(context, text: str | None) -> None:
    """The status-bar text while a long job runs (None clears it)."""
    workspace = getattr(context, "workspace", None)
    if workspace is not None and hasattr(workspace, "status_text_set"):
        workspace.status_text_set(text)


def addons_preferences(context):
    """The enabled add-ons as Blender keeps them (same collection in 3.x-5.x)."""
    return context.preferences.addons


def is_extension_package(package: str) -> bool:
    """True when Blender loaded the add-on as a 4.2+ extension (bl_ext.<repo>.<id>)."""
    return package.startswith("bl_ext.")

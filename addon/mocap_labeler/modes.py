"""Operators read and write objects in Object Mode and put the user back in
the mode they were in, whatever happens."""

from __future__ import annotations

import contextlib

import bpy


@contextlib.contextmanager
def object_mode(context):
    """Object Mode for the duration (edit-mode data is only synced on leaving it)."""
    view_layer = getattr(context, "view_layer", None)
    active = view_layer.objects.active if view_layer is not None else None
    previous = active.mode if active is not None else "OBJECT"
    if previous != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    try:
        yield
    finally:
        if previous != "OBJECT" and active is not None and active.name in bpy.data.objects:
            try:
                view_layer.objects.active = active
                bpy.ops.object.mode_set(mode=previous)
            except (RuntimeError, TypeError):
                pass  # the object can no longer enter that mode; Object Mode is a safe end

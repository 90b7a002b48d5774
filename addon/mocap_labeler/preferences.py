"""The add-on's entry in Preferences: where its documentation is (bundled with it: README and
docs/) and a problem report to paste into a message (versions, build, platform, the last error)."""

from __future__ import annotations

import json
import os
import platform

import bpy

from .errors import LAST_MESSAGE

HERE = os.path.dirname(__file__)
DOCS = os.path.join(HERE, "docs")  # build_addon.py copies README.md and docs/*.md here


def problem_report() -> str:
    """What a developer needs to know about this installation, as plain text."""
    try:
        with open(os.path.join(HERE, "build_info.json"), encoding="utf-8") as f:
            build = json.load(f)
    except (OSError, ValueError):
        build = {"version": "unknown (not built by build_addon.py)"}
    lines = [
        f"Mocap Labeler {build.get('version')} ({build.get('platform', '?')}, Python {build.get('python', '?')})",
        f"Blender {bpy.app.version_string}, Python {platform.python_version()}, {platform.platform()}",
    ]
    if LAST_MESSAGE["text"]:
        lines.append(f"last error: {LAST_MESSAGE['text']}")
    return "\n".join(lines)


class MOCAPLABEL_OT_copy_problem_report(bpy.types.Operator):
    """Copy this installation's versions, build and last error to the clipboard, to paste into a problem report"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.copy_problem_report"
    bl_label = "Copy Problem Report"

    def execute(self, context):
        context.window_manager.clipboard = problem_report()
        self.report({"INFO"}, "Problem report copied to the clipboard")
        return {"FINISHED"}


def preferences_class(package: str):
    """The preferences entry (bl_idname must be the add-on's package)."""

    def draw(self, _context):
        layout = self.layout
        row = layout.row()
        docs = row.operator("wm.path_open", text="Documentation", icon="HELP")
        docs.filepath = DOCS if os.path.isdir(DOCS) else HERE
        row.operator(MOCAPLABEL_OT_copy_problem_report.bl_idname, icon="COPYDOWN")
        layout.label(text=f"Documentation: {os.path.join(DOCS, 'README.md')}")

    return type("MOCAPLABEL_AP_preferences", (bpy.types.AddonPreferences,), {"bl_idname": package, "draw": draw})

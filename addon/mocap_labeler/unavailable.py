"""What the add-on registers when this build cannot run in this Blender: a
panel and a preferences note with the reason, instead of a traceback."""

from __future__ import annotations

import bpy

PROBLEM = ""


class MOCAPLABEL_PT_unavailable(bpy.types.Panel):
    """Why Mocap Labeler cannot run here"""

    bl_label = "Mocap Labeler"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Mocap"

    def draw(self, _context):
        draw_problem(self.layout)


def draw_problem(layout):
    col = layout.column()
    col.label(text="Mocap Labeler cannot run in this Blender:", icon="ERROR")
    # Labels do not wrap: one line per few words keeps the sentence readable.
    words, line = PROBLEM.split(), ""
    for word in words:
        if len(line) + len(word) > 48:
            col.label(text=line)
            line = ""
        line = f"{line} {word}".strip()
    if line:
        col.label(text=line)


def preferences_class(package: str):
    """Add-on preferences showing the problem (bl_idname must be the package)."""
    return type("MOCAPLABEL_AP_unavailable", (bpy.types.AddonPreferences,),
                {"bl_idname": package, "draw": lambda self, _context: draw_problem(self.layout)})


_registered = []


def register(package: str, problem: str):
    global PROBLEM
    PROBLEM = problem
    print(f"Mocap Labeler: {problem}")
    for cls in (MOCAPLABEL_PT_unavailable, preferences_class(package)):
        bpy.utils.register_class(cls)
        _registered.append(cls)


def unregister():
    while _registered:
        bpy.utils.unregister_class(_registered.pop())

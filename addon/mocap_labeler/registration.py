"""Registers the add-on's classes in order (property groups before the
operators and panels that use them) and unregisters them in reverse."""

from __future__ import annotations

import bpy
from bpy.props import PointerProperty

from . import ops_correct, ops_io, ops_label, ops_template, panels, preferences, properties

classes = (
    *properties.classes,
    *ops_label.classes,
    *ops_template.classes,
    *ops_correct.classes,
    *ops_io.classes,
    *panels.classes,
    preferences.MOCAPLABEL_OT_copy_problem_report,
)
# Registered beside them: its bl_idname is the package, known only here.
_preferences = preferences.preferences_class(__package__)


def register():
    for cls in (*classes, _preferences):
        bpy.utils.register_class(cls)
    bpy.types.Scene.mocaplabel = PointerProperty(type=properties.MOCAPLABEL_PG_settings)
    ops_io.register_menus()


def unregister():
    ops_io.unregister_menus()
    del bpy.types.Scene.mocaplabel
    for cls in reversed((*classes, _preferences)):
        bpy.utils.unregister_class(cls)

"""Operators that make a labeling template from labeled markers: marker empties
parented to the bones of an existing rig, or a new rig built from the markers."""

from __future__ import annotations

import bpy

from .errors import USER_ERRORS, user_message
from .mocaplabel import load_markerset
from .modes import object_mode


class MOCAPLABEL_OT_create_marker_template(bpy.types.Operator):
    """Parent each labeled marker of the source (at the current frame) to the nearest bone of the template rig, making the rig a labeling template; edit the result freely"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.create_marker_template"
    bl_label = "Create Marker Template"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        return (settings is not None and settings.source() is not None
                and settings.rig is not None and settings.rig.type == "ARMATURE")

    def execute(self, context):
        from . import rig_template

        settings = context.scene.mocaplabel
        try:
            with object_mode(context):
                empties = rig_template.create_marker_template(context.scene, settings.source(), settings.rig,
                                                              context.scene.frame_current)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        settings.template_kind = "RIG"
        self.report({"INFO"}, f"{len(empties)} marker empties parented to the bones of '{settings.rig.name}'")
        return {"FINISHED"}


class MOCAPLABEL_OT_create_rig_from_markers(bpy.types.Operator):
    """Build a new armature from the labeled markers of the source at the current frame: one bone per segment of the marker set, joints between the marker clusters"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.create_rig_from_markers"
    bl_label = "Create Rig from Markers"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        return settings is not None and settings.source() is not None and bool(settings.markerset_path)

    def execute(self, context):
        from . import rig_template

        settings = context.scene.mocaplabel
        scene = context.scene
        try:
            markerset = load_markerset(bpy.path.abspath(settings.markerset_path))
            with object_mode(context):
                rig = rig_template.create_rig_from_markers(scene, settings.source(), markerset,
                                                           scene.frame_current)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        settings.rig = rig
        settings.template_kind = "RIG"
        self.report({"INFO"}, f"Created rig '{rig.name}' with {len(rig.data.bones)} bones")
        return {"FINISHED"}


classes = (MOCAPLABEL_OT_create_marker_template, MOCAPLABEL_OT_create_rig_from_markers)

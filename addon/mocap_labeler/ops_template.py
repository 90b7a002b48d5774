"""Operators that make a labeling template from labeled markers: marker empties
parented to the bones of an existing rig, or a new rig built from the markers."""

from __future__ import annotations

import bpy

from .errors import USER_ERRORS, user_message
from .mocaplabel import load_markerset
from .modes import object_mode


def poll_message(cls, text: str) -> bool:
    """Says why an operator is greyed out (poll_message_set exists from Blender 3.0); False."""
    if hasattr(cls, "poll_message_set"):
        cls.poll_message_set(text)
    return False


class MOCAPLABEL_OT_create_marker_template(bpy.types.Operator):
    """Parent each labeled marker of the source that the marker set names (at the current frame) to its segment's bone of the template rig (else the nearest bone), making the rig a labeling template; edit the result freely"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.create_marker_template"
    bl_label = "Create Marker Template"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        if settings is None:
            return False
        if settings.source() is None:
            return poll_message(cls, "Choose the labeled markers (a static trial) as the Source first")
        if settings.rig is None or settings.rig.type != "ARMATURE":
            return poll_message(cls, "Choose the rig to put the markers on (Rig), e.g. one made by Create "
                                     "Rig from Markers")
        return True

    def execute(self, context):
        from . import rig_template

        settings = context.scene.mocaplabel
        try:
            markerset = load_markerset(bpy.path.abspath(settings.markerset_path)) if settings.markerset_path else None
            with object_mode(context):
                empties, left_out = rig_template.create_marker_template(
                    context.scene, settings.source(), settings.rig, context.scene.frame_current, markerset=markerset)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        settings.template_kind = "RIG"
        message = f"{len(empties)} marker empties parented to the bones of '{settings.rig.name}'"
        if left_out:
            self.report({"WARNING"}, f"{message}; left out, not in the marker set: {', '.join(left_out)}")
        elif markerset is None:
            self.report({"WARNING"}, f"{message}: every labeled marker of the source (no Marker set chosen, "
                                     "so none was left out)")
        else:
            self.report({"INFO"}, message)
        return {"FINISHED"}


class MOCAPLABEL_OT_create_rig_from_markers(bpy.types.Operator):
    """Build a new armature from the labeled markers of the source at the current frame: one bone per segment of the marker set, joints between the marker clusters"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.create_rig_from_markers"
    bl_label = "Create Rig from Markers"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        if settings is None:
            return False
        if settings.source() is None:
            return poll_message(cls, "Choose the labeled markers (a static trial) as the Source first")
        if not settings.markerset_path:
            return poll_message(cls, "Choose the Marker set: it says which bones to make")
        return True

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

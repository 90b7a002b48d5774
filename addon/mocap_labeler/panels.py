"""The sidebar panel (3D View > Sidebar > Mocap): source, template, method and
its parameters, the Label button, and the last run's per-marker results."""

from __future__ import annotations

import json

import bpy

from .ops_label import MOCAPLABEL_OT_label
from .ops_template import MOCAPLABEL_OT_create_marker_template, MOCAPLABEL_OT_create_rig_from_markers


class MOCAPLABEL_UL_marker_results(bpy.types.UIList):
    """One row per marker: share of frames labeled and mean confidence."""

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_propname, _index):
        row = layout.row(align=True)
        weak = item.labeled_share < 90.0 or item.mean_confidence < 0.5
        row.label(text=item.name, icon="ERROR" if weak else "CHECKMARK")
        row.label(text=f"{item.labeled_share:.1f} %")
        row.label(text=f"{item.mean_confidence:.2f}")


class _MocapPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Mocap"


class MOCAPLABEL_PT_main(_MocapPanel, bpy.types.Panel):
    """Label unlabeled optical markers and fit a skeleton to them"""

    bl_label = "Mocap Labeler"

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False

        col = layout.column()
        col.prop(settings, "source_kind", expand=True)
        col.prop(settings, "source_collection" if settings.source_kind == "COLLECTION" else "source_object")

        col = layout.column()
        col.prop(settings, "template_kind", expand=True)
        if settings.template_kind == "RIG":
            col.prop(settings, "rig")
        else:
            col.prop(settings, "template_path")
        col.prop(settings, "markerset_path")

        col = layout.column()
        col.prop(settings, "method")
        col.prop(settings, "make_armature")
        layout.operator(MOCAPLABEL_OT_label.bl_idname, icon="PLAY")


class MOCAPLABEL_PT_parameters(_MocapPanel, bpy.types.Panel):
    """The chosen method's parameters"""

    bl_label = "Parameters"
    bl_parent_id = "MOCAPLABEL_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        group = getattr(settings, settings.method)
        if not type(group).available:
            layout.label(text="This build has no such method", icon="ERROR")
            return
        for name in type(group).fields:
            layout.prop(group, name)
        layout.prop(settings, "seed")


class MOCAPLABEL_PT_template_tools(_MocapPanel, bpy.types.Panel):
    """Make a template from labeled markers"""

    bl_label = "Template Tools"
    bl_parent_id = "MOCAPLABEL_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, _context):
        col = self.layout.column(align=True)
        col.operator(MOCAPLABEL_OT_create_marker_template.bl_idname, icon="BONE_DATA")
        col.operator(MOCAPLABEL_OT_create_rig_from_markers.bl_idname, icon="ARMATURE_DATA")


class MOCAPLABEL_PT_results(_MocapPanel, bpy.types.Panel):
    """The last run, per marker"""

    bl_label = "Results"
    bl_parent_id = "MOCAPLABEL_PT_main"

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        return settings is not None and bool(settings.result_summary)

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        layout.label(text=settings.result_summary)
        if settings.result_subject:
            draw_subject(layout, settings)
        if settings.result_collection is not None:
            layout.label(text=f"Markers: {settings.result_collection.name}", icon="OUTLINER_COLLECTION")
        if settings.result_armature is not None:
            layout.label(text=f"Armature: {settings.result_armature.name}", icon="ARMATURE_DATA")
        header = layout.row()
        for text in ("Marker", "Labeled", "Confidence"):
            header.label(text=text)
        layout.template_list("MOCAPLABEL_UL_marker_results", "", settings, "results", settings, "results_index",
                             rows=6)


def draw_subject(layout, settings):
    """The subject's measured size, and on demand each segment's (over the template's)."""
    box = layout.box()
    row = box.row()
    row.prop(settings, "show_segment_scales", text="", emboss=False,
             icon="TRIA_DOWN" if settings.show_segment_scales else "TRIA_RIGHT")
    row.label(text=settings.result_subject.partition(";")[0].capitalize(), icon="ARMATURE_DATA")
    if not settings.show_segment_scales:
        return
    try:
        scales = json.loads(settings.result_segment_scales or "{}")
    except ValueError:
        scales = {}
    for name, scale in scales.items():
        line = box.row()
        line.label(text=name)
        line.label(text=f"{scale:.3f} x")


classes = (
    MOCAPLABEL_UL_marker_results,
    MOCAPLABEL_PT_main,
    MOCAPLABEL_PT_parameters,
    MOCAPLABEL_PT_template_tools,
    MOCAPLABEL_PT_results,
)

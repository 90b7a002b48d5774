"""The sidebar panels (3D View > Sidebar > Mocap): source, template, method and its grouped
parameters, the Label button, the last run's results with a warning when it is poor, and the
corrections; and the full results (every marker's numbers, its doubtful stretches to jump to) in
Properties > Scene, where there is room for them."""

from __future__ import annotations

import json

import bpy

from .mocaplabel.labeling import stage_switches
from .ops_correct import (
    MOCAPLABEL_OT_assign_label,
    MOCAPLABEL_OT_jump_to_stretch,
    MOCAPLABEL_OT_remove_correction,
    MOCAPLABEL_OT_swap_labels,
    MOCAPLABEL_OT_unlabel,
    MOCAPLABEL_OT_use_active_source,
)
from .ops_label import MOCAPLABEL_OT_label, active_source
from .ops_template import MOCAPLABEL_OT_create_marker_template, MOCAPLABEL_OT_create_rig_from_markers

# Below these a marker's row is marked (mocaplabel.review has the run's thresholds).
WEAK_SHARE = 90.0
WEAK_CONFIDENCE = 0.5
REPORTING = ("keep_positions", "trace_stages")


def is_weak(item) -> bool:
    return item.labeled_share < WEAK_SHARE or item.mean_confidence < WEAK_CONFIDENCE or item.doubtful > 0


class MOCAPLABEL_UL_marker_results(bpy.types.UIList):
    """One row per marker: share of frames labeled, mean confidence, fit error and doubtful stretches."""

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_propname, _index):
        row = layout.row(align=True)
        row.label(text=item.name, icon="ERROR" if is_weak(item) else "CHECKMARK")
        row.label(text=f"{item.labeled_share:.1f} %")
        row.label(text=f"{item.mean_confidence:.3f}")
        row.label(text="-" if item.fit_error < 0 else f"{item.fit_error:.1f} mm")
        row.label(text=str(item.doubtful) if item.doubtful else "")


class _MocapPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Mocap"


def corrections_here(settings, context) -> int:
    """Corrections the next run of the chosen source holds."""
    source = settings.source() or active_source(context)
    return len(settings.corrections) if source is not None and source.name == settings.corrections_source else 0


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
        if settings.source() is None:
            active = active_source(context)
            if active is not None:
                col.label(text=f"Label uses the active '{active.name}'", icon="INFO")
                col.operator(MOCAPLABEL_OT_use_active_source.bl_idname, icon="EYEDROPPER")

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
        held = corrections_here(settings, context)
        text = f"Relabel with Corrections ({held})" if held else "Label Markers"
        layout.operator(MOCAPLABEL_OT_label.bl_idname, text=text, icon="PLAY")


class MOCAPLABEL_PT_parameters(_MocapPanel, bpy.types.Panel):
    """The chosen method's parameters, grouped"""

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
        fields = list(type(group).fields)
        stages = [f for f in stage_switches() if f in fields] if settings.method == "robust" else []
        reporting = [f for f in REPORTING if f in fields]
        tuning = [f for f in fields if f not in stages and f not in reporting]
        for title, names in (("Tuning", tuning), ("Stages", stages), ("Reporting", reporting)):
            if not names:
                continue
            box = layout.box()
            box.label(text=title)
            for name in names:
                box.prop(group, name)
        layout.prop(settings, "seed")


class MOCAPLABEL_PT_template_tools(_MocapPanel, bpy.types.Panel):
    """Make a template from labeled markers"""

    bl_label = "Template Tools"
    bl_parent_id = "MOCAPLABEL_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.label(text="From the labeled markers of the Source, at this frame:")
        layout.prop(settings, "markerset_path")
        col = layout.column(align=True)
        col.operator(MOCAPLABEL_OT_create_rig_from_markers.bl_idname, icon="ARMATURE_DATA")
        col.operator(MOCAPLABEL_OT_create_marker_template.bl_idname, icon="BONE_DATA")


def draw_warnings(layout, settings) -> None:
    """The run's warnings as a marked box (nothing when the run is not poor)."""
    if not settings.result_warnings:
        return
    box = layout.box()
    box.alert = True
    box.label(text="Poor result", icon="ERROR")
    for line in settings.result_warnings.split("\n"):
        for part in wrap(line, 60):
            box.label(text=part)


def wrap(text: str, width: int) -> list[str]:
    """Lines of at most about `width` characters, broken between words (labels do not wrap)."""
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return lines + ([line] if line else [])


class _AfterRun:
    """A panel shown once a run left results."""

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        return settings is not None and bool(settings.result_summary)


class MOCAPLABEL_PT_results(_AfterRun, _MocapPanel, bpy.types.Panel):
    """The last run"""

    bl_label = "Results"
    bl_parent_id = "MOCAPLABEL_PT_main"

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        draw_warnings(layout, settings)
        for part in wrap(settings.result_summary, 40):
            layout.label(text=part)
        if settings.result_subject:
            draw_subject(layout, settings)
        if settings.result_collection is not None:
            layout.label(text=f"Markers: {settings.result_collection.name}", icon="OUTLINER_COLLECTION")
        if settings.result_armature is not None:
            layout.label(text=f"Armature: {settings.result_armature.name}", icon="ARMATURE_DATA")
        weak = [item.name for item in settings.results if is_weak(item)]
        layout.label(text=f"{len(weak)} of {len(settings.results)} markers to check" if weak
                     else "Every marker labeled well", icon="ERROR" if weak else "CHECKMARK")
        layout.label(text="Every marker, its stretches: Properties > Scene", icon="PROPERTIES")


class MOCAPLABEL_PT_corrections(_MocapPanel, bpy.types.Panel):
    """Corrections the next run holds"""

    bl_label = "Corrections"
    bl_parent_id = "MOCAPLABEL_PT_main"

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        return settings is not None and (bool(settings.result_summary) or len(settings.corrections) > 0)

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        col = layout.column(align=True)
        col.operator(MOCAPLABEL_OT_assign_label.bl_idname, icon="SORTALPHA")
        col.operator(MOCAPLABEL_OT_swap_labels.bl_idname, icon="ARROW_LEFTRIGHT")
        col.operator(MOCAPLABEL_OT_unlabel.bl_idname, icon="X")
        if not settings.corrections:
            layout.label(text="No corrections yet")
            return
        layout.label(text=f"Of '{settings.corrections_source}':")
        for i, c in enumerate(settings.corrections):
            row = layout.row(align=True)
            row.label(text=f"{c.frame:g}: {c.column} is {c.label or 'no marker'}")
            row.operator(MOCAPLABEL_OT_remove_correction.bl_idname, text="", icon="X").index = i
        held = corrections_here(settings, context)
        layout.operator(MOCAPLABEL_OT_label.bl_idname, text=f"Relabel with Corrections ({held})", icon="FILE_REFRESH")


class MOCAPLABEL_PT_results_properties(_AfterRun, bpy.types.Panel):
    """Every marker of the last run and its doubtful stretches (Properties > Scene)"""

    bl_label = "Mocap Labeler Results"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "scene"

    def draw(self, context):
        settings = context.scene.mocaplabel
        layout = self.layout
        draw_warnings(layout, settings)
        layout.label(text=settings.result_summary)
        header = layout.row(align=True)
        for text in ("Marker", "Labeled", "Confidence", "Fit error", "Doubtful"):
            header.label(text=text)
        layout.template_list("MOCAPLABEL_UL_marker_results", "", settings, "results", settings, "results_index",
                             rows=10)
        if not 0 <= settings.results_index < len(settings.results):
            return
        name = settings.results[settings.results_index].name
        box = layout.box()
        stretches = [(i, s) for i, s in enumerate(settings.stretches) if s.marker == name]
        box.label(text=f"{name}: {len(stretches)} doubtful stretch{'es' * (len(stretches) != 1)}")
        for i, s in stretches:
            row = box.row(align=True)
            others = s.markers.partition(",")[2].strip()
            row.label(text=f"{s.frame_start}-{s.frame_end}: {s.reasons}" + (f" (with {others})" if others else ""))
            row.operator(MOCAPLABEL_OT_jump_to_stretch.bl_idname, text="", icon="TIME").index = i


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
    MOCAPLABEL_PT_corrections,
    MOCAPLABEL_PT_results_properties,
)

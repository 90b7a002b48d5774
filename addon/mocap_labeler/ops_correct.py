"""Review and corrections of the last labeling run: jump to a doubtful stretch, and with a marker
selected at a frame Assign Label, Swap Labels from Here, Unlabel from Here; the corrections are
stored in the scene beside the result (each removable) and the next Label run of that source holds
them (mocaplabel.corrections). Every operator is one undo step."""

from __future__ import annotations

import bpy
import numpy as np
from bpy.props import EnumProperty, IntProperty

from . import pipeline
from .errors import USER_ERRORS, user_message
from .ops_template import poll_message
from .scene_sources import capture_from_source, marker_label

# A labeled empty sits exactly on its source point (its keys are copies): anything farther is
# another point.
SAME_POINT = 1e-4  # metres


def _result_ready(cls, context) -> bool:
    settings = getattr(context.scene, "mocaplabel", None)
    if settings is None or settings.result_collection is None or settings.source() is None:
        return poll_message(cls, "Label a take first: corrections are made on its result")
    if not context.selected_objects:
        return poll_message(cls, "Select a labeled marker (or a point of the source) at the frame to correct")
    return True


def _nearest_row(times: np.ndarray, frame: float) -> int:
    return int(np.argmin(np.abs(np.asarray(times) - frame)))


class PointFinder:
    """Finds, at the current frame, the source point a selected object stands for: a labeled empty
    of the result (the point it sits on) or a point of the source itself."""

    def __init__(self, context):
        scene = context.scene
        self.settings = scene.mocaplabel
        self.frame = scene.frame_current + scene.frame_subframe
        self.take = pipeline.take_from_source(scene, self.settings.source())
        self.row = _nearest_row(self.take.times, self.frame)
        self.labeled, info = capture_from_source(self.settings.result_collection, scene)
        self.labeled_row = _nearest_row(info.times, self.frame)
        self.result_objects = set(self.settings.result_collection.all_objects)

    def point_of(self, ob) -> tuple[str, str | None]:
        """(the source column, the marker the result labels it) of a selected object here."""
        points = self.take.capture.points[self.row]
        name = marker_label(ob)
        if ob in self.result_objects:
            if name not in self.labeled.labels:
                raise ValueError(f"'{ob.name}' is not a marker of the result")
            at = self.labeled.points[self.labeled_row, self.labeled.labels.index(name)]
            if not np.isfinite(at).all():
                raise ValueError(f"{name} is not labeled at frame {self.frame:g}: select the point itself "
                                 "(in the source) to give it a label")
            distance = np.linalg.norm(points - at, axis=1)
            column = int(np.nanargmin(np.where(np.isfinite(distance), distance, np.inf)))
            if not distance[column] <= SAME_POINT:
                raise ValueError(f"no source point lies under {name} at frame {self.frame:g}")
            return self.take.capture.labels[column], name
        if name in self.take.capture.labels:
            column = self.take.capture.labels.index(name)
            if not np.isfinite(points[column]).all():
                raise ValueError(f"the point '{name}' is not seen at frame {self.frame:g}")
            return name, None
        raise ValueError(f"'{ob.name}' is neither a labeled marker of the result nor a point of the source")

    def add(self, column: str, label: str | None) -> None:
        """Stores a correction from the current row on (those of another source are dropped)."""
        settings = self.settings
        if settings.corrections_source != self.take.name:
            settings.corrections.clear()
            settings.corrections_source = self.take.name
        item = settings.corrections.add()
        item.row = self.row
        item.frame = float(self.take.times[self.row])
        item.column = column
        item.label = label or ""
        settings.corrections_index = len(settings.corrections) - 1


# Blender keeps only pointers to the strings a dynamic enum's callback returns: they must outlive it.
_MARKER_ITEMS: list = []


def _marker_items(_self, context):
    settings = getattr(context.scene, "mocaplabel", None) if context else None
    names = [item.name for item in settings.results] if settings is not None else []
    _MARKER_ITEMS[:] = [(name, name, f"Label the point {name}") for name in names] or [("", "(no result)", "")]
    return _MARKER_ITEMS


class _Correction:
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _result_ready(cls, context)

    def execute(self, context):
        try:
            finder = PointFinder(context)
            message = self.correct(finder, context.selected_objects, context.active_object)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{message}; Relabel with Corrections carries it through the take")
        return {"FINISHED"}


class MOCAPLABEL_OT_assign_label(_Correction, bpy.types.Operator):
    """From the current frame on, the selected marker's point (or the selected source point) is the chosen marker"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.assign_label"
    bl_label = "Assign Label"
    bl_property = "label"

    label: EnumProperty(name="Label", items=_marker_items, description="The marker the point is")

    def invoke(self, context, _event):
        context.window_manager.invoke_search_popup(self)
        return {"RUNNING_MODAL"}

    def correct(self, finder, selected, active):
        ob = active if active in selected else selected[0]
        column, had = finder.point_of(ob)
        finder.add(column, self.label)
        return f"{column} is {self.label} from frame {finder.frame:g}" + (f" (was {had})" if had else "")


class MOCAPLABEL_OT_swap_labels(_Correction, bpy.types.Operator):
    """From the current frame on, the two selected markers exchange their points"""

    bl_idname = "mocaplabel.swap_labels"
    bl_label = "Swap Labels from Here"

    @classmethod
    def poll(cls, context):
        if not _result_ready(cls, context):
            return False
        if len(context.selected_objects) != 2:
            return poll_message(cls, "Select exactly two labeled markers to swap")
        return True

    def correct(self, finder, selected, _active):
        (col_a, a), (col_b, b) = (finder.point_of(ob) for ob in selected)
        if a is None or b is None:
            raise ValueError("select two labeled markers of the result to swap (a source point has no label)")
        finder.add(col_a, b)
        finder.add(col_b, a)
        return f"{a} and {b} swapped from frame {finder.frame:g}"


class MOCAPLABEL_OT_unlabel(_Correction, bpy.types.Operator):
    """From the current frame on, the selected marker's point (or the selected source point) is no marker (a ghost)"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.unlabel"
    bl_label = "Unlabel from Here"

    def correct(self, finder, selected, _active):
        names = []
        for ob in selected:
            column, had = finder.point_of(ob)
            finder.add(column, None)
            names.append(had or column)
        return f"{', '.join(names)} unlabeled from frame {finder.frame:g}"


class MOCAPLABEL_OT_remove_correction(bpy.types.Operator):
    """Remove this correction: the next run of the source no longer holds it"""

    bl_idname = "mocaplabel.remove_correction"
    bl_label = "Remove Correction"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}

    index: IntProperty(default=-1)

    def execute(self, context):
        corrections = context.scene.mocaplabel.corrections
        if not 0 <= self.index < len(corrections):
            self.report({"ERROR"}, "no such correction")
            return {"CANCELLED"}
        corrections.remove(self.index)
        return {"FINISHED"}


class MOCAPLABEL_OT_jump_to_stretch(bpy.types.Operator):
    """Go to the first frame of this doubtful stretch and select the markers involved"""

    bl_idname = "mocaplabel.jump_to_stretch"
    bl_label = "Jump to Stretch"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}

    index: IntProperty(default=-1)

    def execute(self, context):
        settings = context.scene.mocaplabel
        if not 0 <= self.index < len(settings.stretches) or settings.result_collection is None:
            self.report({"ERROR"}, "no such stretch (label the take again)")
            return {"CANCELLED"}
        stretch = settings.stretches[self.index]
        context.scene.frame_set(stretch.frame_start)
        wanted = {name.strip() for name in stretch.markers.split(",")}
        if context.mode != "OBJECT" and context.active_object is not None:
            bpy.ops.object.mode_set(mode="OBJECT")
        for ob in context.view_layer.objects:
            ob.select_set(False)
        picked = [ob for ob in settings.result_collection.all_objects if marker_label(ob) in wanted]
        for ob in picked:
            if ob.name in context.view_layer.objects:
                ob.select_set(True)
        if picked and picked[0].name in context.view_layer.objects:
            context.view_layer.objects.active = picked[0]
        self.report({"INFO"}, f"{stretch.marker}: frames {stretch.frame_start}-{stretch.frame_end} ({stretch.reasons})")
        return {"FINISHED"}


class MOCAPLABEL_OT_use_active_source(bpy.types.Operator):
    """Use the active object (e.g. the armature io_anim_c3d imported) as the Source"""

    bl_idname = "mocaplabel.use_active_source"
    bl_label = "Use Active Object"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        from .scene_sources import looks_like_source

        if not looks_like_source(getattr(context, "active_object", None)):
            return poll_message(cls, "The active object holds no unlabeled markers (an animated empty, an "
                                     "imported C3D armature or a point-cache mesh)")
        return True

    def execute(self, context):
        settings = context.scene.mocaplabel
        settings.source_kind = "OBJECT"
        settings.source_object = context.active_object
        return {"FINISHED"}


classes = (
    MOCAPLABEL_OT_assign_label,
    MOCAPLABEL_OT_swap_labels,
    MOCAPLABEL_OT_unlabel,
    MOCAPLABEL_OT_remove_correction,
    MOCAPLABEL_OT_jump_to_stretch,
    MOCAPLABEL_OT_use_active_source,
)

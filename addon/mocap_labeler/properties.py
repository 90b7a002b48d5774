"""The add-on's settings, stored on the scene (one PointerProperty) so they are
saved with the file and survive redraws, including the last run's results."""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)
from bpy.types import PropertyGroup

from .mocaplabel import _core
from .mocaplabel.labeling import DEFAULT_METHOD

METHOD_ITEMS = (
    ("robust", "Robust", "Tracks fragments and the skeleton frame to frame; copes with gaps and "
     "ghost markers (the default)"),
    ("som", "Self-organizing map", "The paper's method: a SOM of the marker tree adapted to every frame "
     "(Weber, Ben Amor, Alexander 2008)"),
)
NATIVE_PARAMS = {"som": "SomParams", "robust": "RobustParams"}


def native_defaults(method: str):
    """The native parameter struct of a method with its defaults, or None when
    this build of the module lacks the method."""
    cls = getattr(_core, NATIVE_PARAMS[method], None)
    return cls() if cls is not None else None


def native_table(params) -> list[dict]:
    """The native parameter table of a struct (name, type, default, range, help
    per parameter, in the struct's order), [] without one."""
    return list(type(params).table()) if params is not None else []


def native_fields(params) -> list[str]:
    """The names of a native parameter struct's fields, in the struct's order."""
    return [row["name"] for row in native_table(params)]


def _bounds(row) -> dict:
    """min/max for a Blender number property: the closed bounds of the native range."""
    bounds = {}
    if row["min"] is not None and not row["min_open"]:
        bounds["min"] = row["min"]
    if row["max"] is not None and not row["max_open"] and row["max"] != float("inf"):
        bounds["max"] = row["max"]
    if row["type"] == "int":
        bounds = {k: int(v) for k, v in bounds.items()}
    return bounds


def params_group(method: str) -> type:
    """A PropertyGroup mirroring the method's native parameter table.

    Built from the compiled module at registration, so the panel always offers
    exactly the parameters (names, types, defaults, ranges, help) the native
    code takes, and the values go to ``labeling.make_params`` under the same names.
    """
    params = native_defaults(method)
    annotations = {}
    for row in native_table(params):
        name, default = row["name"], row["default"]
        label = name.replace("_", " ").capitalize()
        doc = f"{row['help'][:1].upper()}{row['help'][1:].rstrip('.')}. Range {row['range']}"
        if row["type"] == "bool":
            annotations[name] = BoolProperty(name=label, description=doc, default=default)
        elif row["type"] == "int":
            annotations[name] = IntProperty(name=label, description=doc, default=default, **_bounds(row))
        else:
            annotations[name] = FloatProperty(name=label, description=doc, default=default, precision=4,
                                              **_bounds(row))
    return type(
        f"MOCAPLABEL_PG_{method}_params",
        (PropertyGroup,),
        {"__annotations__": annotations, "fields": tuple(annotations), "available": params is not None},
    )


MOCAPLABEL_PG_som_params = params_group("som")
MOCAPLABEL_PG_robust_params = params_group("robust")


class MOCAPLABEL_PG_marker_result(PropertyGroup):
    """How one marker fared in the last run."""

    # `name` (inherited) is the marker label.
    labeled_share: FloatProperty(name="Labeled", description="Share of frames in which the marker was "
                                 "identified", subtype="PERCENTAGE", min=0.0, max=100.0)
    mean_confidence: FloatProperty(name="Confidence", description="Mean confidence of the marker's labels "
                                   "over the frames it was identified", min=0.0, max=1.0)
    fit_error: FloatProperty(name="Fit error", description="Median over its labeled frames of how far the "
                             "marker is from where the subject's segments put it (mm); a right label is "
                             "off by noise and skin slide, an exchanged one by its segment's size",
                             min=-1.0)  # -1: never labeled
    doubtful: IntProperty(name="Doubtful", description="Stretches of frames where the marker's labels are "
                          "doubtful (a label change, a poor fit, a low confidence)", min=0)


class MOCAPLABEL_PG_stretch(PropertyGroup):
    """Frames of the last run where one marker's labels are doubtful."""

    marker: StringProperty(name="Marker")
    frame_start: IntProperty(name="From", description="First scene frame of the stretch")
    frame_end: IntProperty(name="To", description="Last scene frame of the stretch")
    reasons: StringProperty(name="Why", description="What makes the stretch doubtful")
    markers: StringProperty(name="Markers", description="The markers involved, comma-separated")


class MOCAPLABEL_PG_correction(PropertyGroup):
    """A correction the next run holds: from `row` on, the point `column` is `label`."""

    row: IntProperty(name="Sample", description="Row of the source take (0-based) from which it holds", min=0)
    frame: FloatProperty(name="Frame", description="The scene frame of that row")
    column: StringProperty(name="Point", description="The source point (trajectory) corrected")
    label: StringProperty(name="Label", description="The marker it is; empty: no marker (a ghost)")


def _is_armature(_self, obj):
    return obj.type == "ARMATURE"


def _can_be_source(_self, obj):
    """Objects that can hold unlabeled markers: empties, imported point armatures, point-cache meshes."""
    return obj.type in {"EMPTY", "ARMATURE", "MESH"}


class MOCAPLABEL_PG_settings(PropertyGroup):
    """Everything the Mocap panel shows, per scene."""

    source_kind: EnumProperty(
        name="Source kind",
        items=(("COLLECTION", "Collection", "A collection of empties, one per trajectory"),
               ("OBJECT", "Object", "An empty in a collection, an imported C3D armature, or a mesh "
                "with a point cache")),
        default="COLLECTION",
    )
    source_collection: PointerProperty(name="Source", type=bpy.types.Collection,
                                       description="The unlabeled markers: a collection of empties")
    source_object: PointerProperty(name="Source", type=bpy.types.Object, poll=_can_be_source,
                                   description="The unlabeled markers: an empty, a C3D armature (as "
                                   "io_anim_c3d imports it) or a point-cache mesh")
    template_kind: EnumProperty(
        name="Template",
        items=(("RIG", "Rig", "An armature in rest pose with marker empties parented to its bones"),
               ("FILE", "File", "A static capture (C3D/TRC) with a marker-set file, or a marker-set "
                "file with rest positions")),
        default="RIG",
    )
    rig: PointerProperty(name="Rig", type=bpy.types.Object, poll=_is_armature,
                         description="Template armature: marker empties parented to its bones give "
                         "the marker set and rest positions. It is never changed")
    template_path: StringProperty(name="Static", subtype="FILE_PATH",
                                  description="A labeled static capture (C3D or TRC), or a marker-set "
                                  "JSON file with rest_positions")
    markerset_path: StringProperty(name="Marker set", subtype="FILE_PATH",
                                   description="Marker-set JSON: segments, their parents and the "
                                   "segment of each marker")
    method: EnumProperty(name="Method", items=METHOD_ITEMS, default=DEFAULT_METHOD)
    som: PointerProperty(type=MOCAPLABEL_PG_som_params)
    robust: PointerProperty(type=MOCAPLABEL_PG_robust_params)
    seed: IntProperty(name="Seed", min=0, default=0, description="Seed of the method's random choices, "
                      "so a run can be repeated exactly")
    make_armature: BoolProperty(name="Animate armature", default=True,
                                description="Also write a new armature that follows the labeled markers")
    show_parameters: BoolProperty(name="Parameters", default=False)

    # The last run, kept so the panel can show it after redraws and reloads.
    results: CollectionProperty(type=MOCAPLABEL_PG_marker_result)
    results_index: IntProperty(name="Marker", description="The marker whose doubtful stretches are listed")
    stretches: CollectionProperty(type=MOCAPLABEL_PG_stretch)
    # Newline-separated reasons the last run is poor (mocaplabel.review.run_warnings); empty when it is not.
    result_warnings: StringProperty(name="Warnings")
    # Corrections of the source `corrections_source`, held by the next run of that source.
    corrections: CollectionProperty(type=MOCAPLABEL_PG_correction)
    corrections_index: IntProperty()
    corrections_source: StringProperty(name="Corrected source")
    result_summary: StringProperty(name="Summary")
    result_subject: StringProperty(name="Subject", description="The subject's size as the labeled take measures "
                                   "it, relative to the template's")
    # {segment: size over the template's} as JSON (mocaplabel.subject.SubjectMeasure.segment_scales)
    result_segment_scales: StringProperty(name="Segment sizes")
    show_segment_scales: BoolProperty(name="Segment sizes", default=False)
    result_collection: PointerProperty(name="Labeled markers", type=bpy.types.Collection)
    result_armature: PointerProperty(name="Animated armature", type=bpy.types.Object)

    def source(self):
        """The chosen source datablock, or None."""
        return self.source_collection if self.source_kind == "COLLECTION" else self.source_object

    def held_corrections(self, source_name: str) -> list[tuple]:
        """The corrections for a source as LabelJob takes them (none for another source)."""
        if source_name != self.corrections_source:
            return []
        return [(c.row, c.column, c.label or None) for c in self.corrections]

    def method_params(self) -> dict:
        """The chosen method's parameters by native name (for labeling.make_params)."""
        group = getattr(self, self.method)
        return {name: getattr(group, name) for name in type(group).fields}


classes = (
    MOCAPLABEL_PG_som_params,
    MOCAPLABEL_PG_robust_params,
    MOCAPLABEL_PG_marker_result,
    MOCAPLABEL_PG_stretch,
    MOCAPLABEL_PG_correction,
    MOCAPLABEL_PG_settings,
)


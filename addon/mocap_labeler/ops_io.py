"""File > Import of unlabeled C3D/TRC captures as empties (for users without
another importer) and File > Export of labeled markers to C3D/TRC."""

from __future__ import annotations

import os

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import labeled_export, pipeline
from .errors import USER_ERRORS, user_message
from .modes import object_mode


def import_capture(scene, path: str, fit_scene: bool = True):
    """Creates one empty per trajectory of the file, keyed where it is seen;
    returns the new collection. The scene rate follows the file's when asked."""
    from . import scene_write

    take = pipeline.take_from_file(scene, path, fit_scene=fit_scene)
    capture = take.capture
    seen = capture.present().astype(np.float32)
    collection = scene_write.write_labeled_empties(scene, capture, seen, take.times, take.name)
    pipeline.remember_timing(collection, take)
    return collection


def point_cache_path(path: str) -> str:
    """Where the point cache of an imported file goes: beside it, named after it."""
    return os.path.splitext(path)[0] + ".mocaplabel.pc2"


def import_point_cache(scene, path: str, fit_scene: bool = True):
    """Creates a mesh with one vertex per trajectory, moved by a Mesh Cache
    modifier reading a PC2 file written beside the capture (NaN where a
    trajectory is not seen). Lighter than empties for long, fragmented takes.
    Returns the new object."""
    from .mocaplabel import io

    take = pipeline.take_from_file(scene, path, fit_scene=fit_scene)
    capture = take.capture
    cache = point_cache_path(path)
    io.write_capture(cache, capture)
    mesh = bpy.data.meshes.new(take.name)
    mesh.vertices.add(capture.columns)
    ob = bpy.data.objects.new(take.name, mesh)
    scene.collection.objects.link(ob)
    mod = ob.modifiers.new("Point Cache", "MESH_CACHE")
    mod.cache_format = "PC2"
    mod.filepath = cache
    # Sample i sits at scene frame times[i]: index = frame_scale * frame - frame_start.
    scale = capture.rate / pipeline.scene_fps(scene)
    mod.frame_scale = scale
    mod.frame_start = scale * float(take.times[0])
    pipeline.remember_timing(ob, take)
    return ob


class MOCAPLABEL_OT_import_capture(bpy.types.Operator, ImportHelper):
    """Import an unlabeled C3D or TRC capture as one keyed empty per trajectory, ready to label"""

    bl_idname = "mocaplabel.import_capture"
    bl_label = "Import Unlabeled Markers"
    bl_options = {"REGISTER", "UNDO"}

    filter_glob: StringProperty(default="*.c3d;*.trc", options={"HIDDEN"})
    fit_scene: BoolProperty(name="Match Scene Rate", default=True,
                            description="Set the scene's frame rate to the capture's (when it is a whole "
                            "number) and its frame range to the take")
    import_as: EnumProperty(
        name="Import As",
        items=(("EMPTIES", "Empties", "One keyed empty per trajectory, in a new collection"),
               ("POINT_CACHE", "Point Cache Mesh", "One mesh vertex per trajectory, moved by a Mesh Cache "
                "modifier reading a .mocaplabel.pc2 file written beside the capture")),
        default="EMPTIES",
    )

    def execute(self, context):
        settings = context.scene.mocaplabel
        try:
            with object_mode(context):
                if self.import_as == "POINT_CACHE":
                    ob = import_point_cache(context.scene, self.filepath, fit_scene=self.fit_scene)
                else:
                    collection = import_capture(context.scene, self.filepath, fit_scene=self.fit_scene)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        if self.import_as == "POINT_CACHE":
            settings.source_kind = "OBJECT"
            settings.source_object = ob
            self.report({"INFO"}, f"Imported {len(ob.data.vertices)} trajectories as the point cache "
                        f"'{ob.name}' ({ob.modifiers[0].filepath})")
        else:
            settings.source_kind = "COLLECTION"
            settings.source_collection = collection
            self.report({"INFO"}, f"Imported {len(collection.objects)} trajectories into '{collection.name}'")
        return {"FINISHED"}


def _export_collection(context, name: str):
    if name:
        return bpy.data.collections.get(name)
    settings = getattr(context.scene, "mocaplabel", None)
    return settings.result_collection if settings is not None else None


class MOCAPLABEL_OT_export_labeled(bpy.types.Operator, ExportHelper):
    """Export labeled markers to C3D or TRC at the capture's own rate and sample count"""

    bl_idname = "mocaplabel.export_labeled"
    bl_label = "Export Labeled Markers"

    filename_ext = ".c3d"
    filter_glob: StringProperty(default="*.c3d;*.trc", options={"HIDDEN"})
    file_format: EnumProperty(name="Format", items=(("C3D", "C3D", "Binary C3D (floating point)"),
                                                    ("TRC", "TRC", "Tab-separated text (OpenSim)")))
    collection: StringProperty(name="Collection", description="Collection of labeled empties to "
                               "export; empty = the last labeling result")

    @classmethod
    def poll(cls, context):
        # Scripts may name any collection, so only an empty file has nothing to offer.
        return len(bpy.data.collections) > 0

    def check(self, _context):
        # Keep the file name's extension in step with the chosen format.
        ext = "." + self.file_format.lower()
        stem, old = os.path.splitext(self.filepath)
        if old.lower() == ext:
            return False
        self.filepath = (stem if old.lower() in (".c3d", ".trc") else self.filepath) + ext
        return True

    def execute(self, context):
        collection = _export_collection(context, self.collection)
        if collection is None:
            self.report({"ERROR"}, f"No collection of labeled markers named '{self.collection}'"
                        if self.collection else "Label a take first: there is nothing to export")
            return {"CANCELLED"}
        path = self.filepath
        if os.path.splitext(path)[1].lower() not in (".c3d", ".trc"):
            path += "." + self.file_format.lower()
        try:
            with object_mode(context):
                capture = labeled_export.capture_for_export(context.scene, collection)
            labeled_export.write_labeled(path, capture)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Wrote {capture.columns} markers x {capture.frames} frames to {path}")
        return {"FINISHED"}


def io_anim_c3d_enabled() -> bool:
    """Whether io_anim_c3d's importer is registered (its File > Import > C3D entry is there)."""
    return hasattr(bpy.types, "IMPORT_ANIM_OT_c3d")  # its operator is import_anim.c3d


def menu_import(self, _context):
    # One C3D entry in File > Import: with io_anim_c3d's there, ours offers TRC only (its armature
    # is a source as it is: the panel picks it up as the active object).
    if io_anim_c3d_enabled():
        op = self.layout.operator(MOCAPLABEL_OT_import_capture.bl_idname, text="Unlabeled Mocap (.trc)")
        op.filter_glob = "*.trc"
    else:
        self.layout.operator(MOCAPLABEL_OT_import_capture.bl_idname, text="Unlabeled Mocap (.c3d/.trc)")


def menu_export(self, _context):
    self.layout.operator(MOCAPLABEL_OT_export_labeled.bl_idname, text="Labeled Mocap (.c3d/.trc)")


classes = (MOCAPLABEL_OT_import_capture, MOCAPLABEL_OT_export_labeled)


def register_menus():
    bpy.types.TOPBAR_MT_file_import.append(menu_import)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister_menus():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)

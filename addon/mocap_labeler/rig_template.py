"""Skeleton templates from rigs, and rigs from markers.

- model_from_rig: an armature with marker empties parented to its bones (Bone
  parenting) is a complete reference skeleton: bones = segments, the bone
  hierarchy = the segment hierarchy, the empties' rest-pose positions = the
  markers' rest positions (world metres).
- create_marker_template: parents each labeled marker to the nearest bone of
  a rig posed to match them, so the rig becomes such a template.
- create_rig_from_markers: one bone per segment of a marker set, laid out
  from the marker clusters (mocaplabel.bone_layout), for users without a rig.
"""

from __future__ import annotations

import bpy
import numpy as np
from mathutils import Matrix

from . import compat
from .mocaplabel import Capture, MarkerSet, SkeletonModel
from .mocaplabel.bone_layout import bone_layout
from .scene_sources import PROP_LABEL, capture_from_source, marker_label



def _bone_tail_frame(rig, bone, pose: bool) -> Matrix:
    """World matrix a Bone-parented child hangs from (the bone's tail)."""
    base = rig.pose.bones[bone.name].matrix if pose else bone.matrix_local
    return rig.matrix_world @ base @ Matrix.Translation((0.0, bone.length, 0.0))


def marker_empties(rig) -> list:
    """The empties parented to the rig's bones, in bone order then by label."""
    bones = rig.data.bones
    order = {b.name: i for i, b in enumerate(bones)}
    found = [ob for ob in rig.children
             if ob.type == "EMPTY" and ob.parent_type == "BONE" and ob.parent_bone in order]
    return sorted(found, key=lambda ob: (order[ob.parent_bone], marker_label(ob)))


def model_from_rig(rig) -> SkeletonModel:
    """The rig as a reference skeleton (see the module docstring).

    Rest positions come from the bones' rest matrices, whatever the current
    pose. ValueError when the object is no armature, has no marker empties
    on its bones, or two markers share a label.
    """
    if rig is None or rig.type != "ARMATURE":
        raise ValueError("the template rig must be an armature")
    bpy.context.view_layer.update()  # the rig's world matrix, if it was just moved
    empties = marker_empties(rig)
    if not empties:
        raise ValueError("the rig has no marker empties parented to bones")
    labels = [marker_label(ob) for ob in empties]
    dupes = sorted({name for name in labels if labels.count(name) > 1})
    if dupes:
        raise ValueError(f"the rig has more than one marker called {', '.join(dupes)}")
    bones = list(rig.data.bones)
    index = {b.name: i for i, b in enumerate(bones)}
    parents = [index[b.parent.name] if b.parent else -1 for b in bones]
    rest = np.empty((len(empties), 3), dtype=np.float64)
    for i, ob in enumerate(empties):
        bone = rig.data.bones[ob.parent_bone]
        world = _bone_tail_frame(rig, bone, pose=False) @ ob.matrix_parent_inverse @ ob.matrix_basis
        rest[i] = world.translation
    markers = MarkerSet(rig.name, [b.name for b in bones], parents, labels, [index[ob.parent_bone] for ob in empties])
    return SkeletonModel(markers, rest)


def _sample(source, scene, frame):
    """(positions (C,3) at the chosen sample, labels). A Capture is indexed by
    row; a scene source by scene frame (its nearest sample). A column not seen
    there takes its nearest seen sample; never-seen columns are NaN."""
    if isinstance(source, Capture):
        cap, row = source, int(frame)
        if not 0 <= row < cap.frames:
            raise ValueError(f"frame {row} is outside the capture (0..{cap.frames - 1})")
    else:
        cap, info = capture_from_source(source, scene)
        row = int(np.argmin(np.abs(info.times - float(frame))))
    seen = cap.present()
    out = np.full((cap.columns, 3), np.nan, dtype=np.float64)
    for c in range(cap.columns):
        rows = np.flatnonzero(seen[:, c])
        if len(rows):
            out[c] = cap.points[rows[np.argmin(np.abs(rows - row))], c]
    return out, list(cap.labels)


def _point_segment_distance(p, a, b) -> float:
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def fullest_row(capture: Capture, markerset: MarkerSet) -> int:
    """The row of a labeled capture that sees the most of the set's markers (the first such)."""
    columns = [c for c, label in enumerate(capture.labels) if label in set(markerset.marker_names)]
    if not columns:
        raise ValueError(f"the capture has none of the markers of {markerset.name}")
    return int(np.argmax(capture.present()[:, columns].sum(axis=1)))


def create_marker_template(scene, source, rig, frame, markerset: MarkerSet | None = None):
    """Parents each labeled marker of `source` (a Capture, or a scene source
    read with capture_from_source) to the nearest bone of `rig` as posed now,
    as new empties named by label in a new collection "<rig> Markers".

    frame: the Capture row, or the scene frame for a scene source; markers not
    seen there use their nearest seen sample; never-seen ones are skipped.
    markerset: when given, only its markers are made (a static trial often
    carries more: calibration markers, a medial knee), and a marker of the set
    goes to its own segment's bone when the rig has one.
    Returns (the new empties, the labels left out as not in the set). The rig
    itself is not changed.
    """
    if rig is None or rig.type != "ARMATURE" or len(rig.data.bones) == 0:
        raise ValueError("the template rig must be an armature with bones")
    positions, labels = _sample(source, scene, frame)
    left_out = []
    segment_of = {}
    if markerset is not None:
        wanted = set(markerset.marker_names)
        left_out = [label for label in labels if label not in wanted]
        segment_of = {m: markerset.segment_names[s] for m, s in zip(markerset.marker_names, markerset.marker_segments)}
        missing = [m for m in markerset.marker_names if m not in labels]
        if missing:
            raise ValueError(f"the labeled markers lack {', '.join(missing)} of the marker set "
                             f"{markerset.name}")
    bpy.context.view_layer.update()  # the pose as it is now
    bones = list(rig.data.bones)
    mw = rig.matrix_world
    segments = [(np.array(mw @ rig.pose.bones[b.name].head), np.array(mw @ rig.pose.bones[b.name].tail))
                for b in bones]
    collection = bpy.data.collections.new(f"{rig.name} Markers")
    scene.collection.children.link(collection)
    created = []
    names = [b.name for b in bones]
    for label, p in zip(labels, positions):
        if not np.isfinite(p).all() or label in left_out:
            continue
        if segment_of.get(label) in names:
            bone = bones[names.index(segment_of[label])]
        else:
            bone = bones[min(range(len(bones)), key=lambda i: _point_segment_distance(p, *segments[i]))]
        ob = bpy.data.objects.new(label, None)
        ob.empty_display_size = 0.015
        ob[PROP_LABEL] = label
        collection.objects.link(ob)
        ob.parent = rig
        ob.parent_type = "BONE"
        ob.parent_bone = bone.name
        ob.matrix_parent_inverse = Matrix.Identity(4)
        ob.matrix_basis = _bone_tail_frame(rig, bone, pose=True).inverted() @ Matrix.Translation(p.tolist())
        created.append(ob)
    if not created:
        bpy.data.collections.remove(collection)
        raise ValueError("no labeled marker is seen, so there is nothing to attach to the rig")
    return created, left_out


def create_rig_from_markers(scene, source, markerset: MarkerSet, frame, name: str | None = None):
    """A new armature with one bone per segment of `markerset`, built from the
    labeled markers of `source` (Capture row or scene frame as in
    create_marker_template). ValueError names markers the source lacks."""
    positions, labels = _sample(source, scene, frame)
    index = {label: i for i, label in enumerate(labels)}
    absent = [m for m in markerset.marker_names if m not in index or not np.isfinite(positions[index[m]]).all()]
    if absent:
        raise ValueError(f"the labeled markers lack (or never see): {', '.join(absent)}")
    rest = np.array([positions[index[m]] for m in markerset.marker_names])
    return rig_from_rest(scene, markerset, rest, name or f"{markerset.name} rig")


def rig_from_rest(scene, markerset: MarkerSet, rest: np.ndarray, name: str):
    """A new armature object (identity transform) laid out by bone_layout,
    bones named by segment, parented as the segments, not connected (so a
    fitted pose may move each joint)."""
    layout = bone_layout(markerset, np.asarray(rest, dtype=np.float64))
    arm = bpy.data.armatures.new(name)
    ob = bpy.data.objects.new(name, arm)
    # Bones need edit mode, and every operator call re-evaluates the context's
    # view layer: in a scene holding a long take that costs seconds per call,
    # so the bones are made in a temporary scene holding only the new rig.
    workshop = bpy.data.scenes.new(f"{name} (building)")
    try:
        workshop.collection.objects.link(ob)
        view_layer = workshop.view_layers[0]
        view_layer.objects.active = ob
        with compat.context_override(scene=workshop, view_layer=view_layer, active_object=ob, object=ob,
                                     selected_objects=[ob]):
            bpy.ops.object.mode_set(mode="EDIT")
            try:
                edit = arm.edit_bones
                for seg, (head, tail) in zip(markerset.segment_names, layout):
                    eb = edit.new(seg)
                    eb.head, eb.tail = head.tolist(), tail.tolist()
                for seg, parent in zip(markerset.segment_names, markerset.segment_parents):
                    if parent >= 0:
                        edit[seg].parent = edit[markerset.segment_names[parent]]
                        edit[seg].use_connect = False
            finally:
                bpy.ops.object.mode_set(mode="OBJECT")
        scene.collection.objects.link(ob)
    finally:
        bpy.data.scenes.remove(workshop)
    return ob

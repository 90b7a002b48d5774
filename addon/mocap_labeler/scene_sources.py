"""Reading the mocap already in a scene into a `Capture` (world metres, Z up).

Sources, as mocap reaches Blender today:
- EMPTIES: a collection (or a list) of animated empties, one per trajectory
  (pyC3D-style importers, scripts). A missing sample is a time without a key.
- C3D_ARMATURE: the io_anim_c3d armature, one unparented bone per trajectory
  keyed through `pose.bones["label"].location`, keys only where seen.
- MESH_CACHE: a mesh whose vertices are the points, driven by a Mesh Cache
  modifier (PC2 or MDD); a NaN vertex is absent at that sample.
- POINT_CACHE_FILE: a mesh (or empty) whose custom property
  `mocaplabel_point_cache` names a point-cache file mocaplabel.io reads (the
  project's EXR caches, also PC2/TRC/C3D), sample 0 at the scene frame in
  `mocaplabel_point_cache_start` (default: the scene's start frame).

Keys are read in bulk; the scene is evaluated (one frame_set per sample time,
one batched read per time) only where keys alone cannot give positions:
moving parents, constraints, drivers, NLA, F-curve modifiers, non-default
Mesh Cache settings. A static parent (an importer's axis-conversion root) is
applied as a fixed matrix, and such a container is not itself a trajectory. Rows are the capture's own sample
times (SourceInfo.times), never
resampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import compat
from .fcurve_keys import TIME_TOLERANCE, merge_times, read_keys, time_rows
from .mocaplabel import Capture
from .point_cache import read_mdd, read_pc2

EMPTIES = "EMPTIES"
C3D_ARMATURE = "C3D_ARMATURE"
MESH_CACHE = "MESH_CACHE"
POINT_CACHE_FILE = "POINT_CACHE_FILE"

PROP_POINT_CACHE = "mocaplabel_point_cache"
PROP_POINT_CACHE_START = "mocaplabel_point_cache_start"
# Written on labeled empties: the exact label (the object name may carry a
# .001 Blender added), and the labeling confidence animated beside location.
PROP_LABEL = "mocap_label"
PROP_CONFIDENCE = "confidence"


def marker_label(ob) -> str:
    """The marker label of an object: its `mocap_label` property, else its name."""
    return str(ob.get(PROP_LABEL, ob.name))


@dataclass
class SourceInfo:
    """What a capture was read from, so results can be written back beside it.

    kind: EMPTIES, C3D_ARMATURE, MESH_CACHE or POINT_CACHE_FILE.
    name: the object or collection name the user chose.
    columns: per capture column, the name of what it came from (object, bone,
        or "point_<i>" for a vertex).
    objects: per column, the bpy object it came from (for an armature or a
        mesh, the same object for every column).
    times: (frames,) float64 scene frame of each capture row (may be fractional).
    fps: the scene's frames per second.
    evaluated: columns read by evaluating the scene rather than from keys.
    """

    kind: str
    name: str
    columns: list
    objects: list
    times: np.ndarray
    fps: float
    evaluated: list = field(default_factory=list)


def find_source(scene, name: str):
    """The object or collection of the scene called `name` (objects first)."""
    if not name:
        raise ValueError("no source given: choose the object or collection holding the mocap")
    ob = scene.objects.get(name)
    if ob is not None:
        return ob
    col = bpy.data.collections.get(name)
    if col is not None and (col in scene.collection.children_recursive):
        return col
    raise ValueError(f"the scene has no object or collection named '{name}'")


def looks_like_source(ob) -> bool:
    """Whether an object can be a source without reading it: an animated empty, an imported
    point armature (bones without parents, as io_anim_c3d makes them) or a mesh with a point
    cache. The labeled output is not a source to offer."""
    if ob is None or ob.get("mocap_labeled"):
        return False
    if any("mocaplabel_source" in c.keys() for c in ob.users_collection):  # a labeled result's empty
        return False
    if PROP_POINT_CACHE in ob.keys():
        return True
    if ob.type == "EMPTY":
        return ob.animation_data is not None
    if ob.type == "ARMATURE":
        bones = ob.data.bones
        return len(bones) > 0 and all(b.parent is None for b in bones) and ob.animation_data is not None
    if ob.type == "MESH":
        return any(m.type == "MESH_CACHE" for m in ob.modifiers)
    return False


def parent_collection(scene, source):
    """The collection holding a source (where its results go beside it): a collection's parent
    in the scene, an object's first collection of the scene; else the scene's collection."""
    if isinstance(source, bpy.types.Collection):
        for parent in [scene.collection, *scene.collection.children_recursive]:
            if source.name in parent.children:
                return parent
        return scene.collection
    inside = [c for c in getattr(source, "users_collection", ())
              if c == scene.collection or c in scene.collection.children_recursive]
    return inside[0] if inside else scene.collection


def capture_from_source(source, scene) -> tuple[Capture, SourceInfo]:
    """Reads a source (see the module docstring) into (Capture, SourceInfo).

    An empty chosen alone stands for its collection's empties. ValueError
    says in the user's words what is wrong with a source.
    """
    fps = scene.render.fps / scene.render.fps_base
    if isinstance(source, bpy.types.Collection):
        empties = _empties_of(source.all_objects)
        if not empties:
            raise ValueError(f"the collection '{source.name}' holds no empties; an armature imported by "
                             "io_anim_c3d (File > Import > C3D) is a source too: set the source kind to "
                             "Object and pick it")
        return _read_empties(empties, scene, source.name, fps)
    if isinstance(source, (list, tuple)):
        empties = _empties_of(source)
        if not empties:
            raise ValueError("the selection holds no empties")
        return _read_empties(empties, scene, "selection", fps)
    if not isinstance(source, bpy.types.Object):
        raise ValueError("the source must be an object or a collection")
    if PROP_POINT_CACHE in source.keys():
        return _read_cache_file(source, scene, fps)
    if source.type == "EMPTY":
        home = [c for c in source.users_collection if c != scene.collection]
        if home:
            return capture_from_source(home[0], scene)
        return _read_empties([source], scene, source.name, fps)
    if source.type == "ARMATURE":
        return _read_point_armature(source, scene, fps)
    if source.type == "MESH":
        caches = [m for m in source.modifiers if m.type == "MESH_CACHE"]
        if caches:
            return _read_mesh_cache(source, caches[0], scene, fps)
        raise ValueError(f"the mesh '{source.name}' has no Mesh Cache modifier, so it holds no point animation")
    raise ValueError(f"'{source.name}' is a {source.type.lower()}: choose empties, an imported C3D armature "
                     "or a point-cache mesh")


# --- shared helpers ---------------------------------------------------------------------------


def _empties_of(objects) -> list:
    """The trajectory empties among objects: an unanimated empty that is the
    parent of others in the set is their container (importers use one for the
    axis conversion), not a trajectory."""
    seen, out = set(), []
    for ob in objects:
        if ob.type == "EMPTY" and ob.name not in seen:
            seen.add(ob.name)
            out.append(ob)
    names = {ob.name for ob in out}
    return [ob for ob in out
            if compat.animation_fcurves(ob) or not any(child.name in names for child in ob.children)]


def _is_static(ob) -> bool:
    """Nothing animates the object's world matrix (its own channels or its parents')."""
    if compat.animation_fcurves(ob) or _has_drivers(ob) or compat.nla_in_use(ob) or len(ob.constraints) > 0:
        return False
    return ob.parent is None or (ob.parent_type == "OBJECT" and _is_static(ob.parent))


def _static_parent_matrix(ob):
    """The fixed matrix taking an empty's location to world space (identity
    without a parent), or None when its parent chain moves or is not a plain
    object parent."""
    if ob.parent is None:
        return np.eye(4)
    if ob.parent_type != "OBJECT" or not _is_static(ob.parent):
        return None
    _refresh(ob.users_scene[0] if ob.users_scene else bpy.context.scene)
    return np.array(ob.parent.matrix_world, dtype=np.float64) @ np.array(ob.matrix_parent_inverse, dtype=np.float64)


def _capture(points, labels, times, fps, kind, name) -> Capture:
    rate = fps / float(np.median(np.diff(times))) if len(times) > 1 else fps
    # first_frame stays 1: scene times, not file frame numbers, place the rows (SourceInfo.times)
    return Capture(points=points, labels=list(labels), rate=rate, first_frame=1, up_axis="Z",
                   meta={"source": name, "source_kind": kind})


def _refresh(scene) -> None:
    """Brings world matrices up to date for objects made or moved since the
    last evaluation. Only paths that use matrix_world call it: the first
    evaluation of a long take costs seconds, and plain keyed empties need none."""
    if scene == bpy.context.scene:
        bpy.context.view_layer.update()


def _world(points: np.ndarray, matrix) -> np.ndarray:
    m = np.array(matrix, dtype=np.float64)
    return (points.astype(np.float64) @ m[:3, :3].T + m[:3, 3]).astype(np.float32)


def _has_drivers(ob) -> bool:
    anim = ob.animation_data
    return anim is not None and len(anim.drivers) > 0


def _keys_are_plain(ob) -> bool:
    """No animation layer above the action changes what its keys say."""
    return not _has_drivers(ob) and not compat.nla_in_use(ob) and compat.action_blend_is_plain(ob)


def _channel_keys(fcurves: dict, data_path: str):
    """(key times, values (n,3)) of a 3-channel property keyed on identical
    times, "static" when it has no F-curves, or None when only evaluation can
    tell (partial channel sets, different key times, modifiers, muted curves)."""
    chans = [fcurves.get((data_path, i)) for i in range(3)]
    if all(c is None for c in chans):
        return "static"
    if any(c is None or c.mute or len(c.modifiers) > 0 for c in chans):
        return None
    keyed = [read_keys(c) for c in chans]
    t0 = keyed[0][0]
    for t, _ in keyed[1:]:
        if len(t) != len(t0) or (len(t) and np.abs(t - t0).max() > 1e-4):
            return None
    return t0, np.stack([v for _, v in keyed], axis=1)


def _key_times(fcurves: dict, data_path: str) -> np.ndarray:
    return merge_times([read_keys(fc)[0] for (path, _), fc in fcurves.items() if path == data_path])


def _fcurve_map(ob) -> dict:
    return {(fc.data_path, fc.array_index): fc for fc in compat.animation_fcurves(ob)}


def _evaluate_rows(scene, times: np.ndarray, rows, read_row) -> None:
    """Sets the scene to each needed sample time and calls read_row(row); the
    current frame is restored afterwards."""
    frame, subframe = scene.frame_current, scene.frame_subframe
    try:
        for r in rows:
            t = float(times[r])
            whole = math.floor(t)
            scene.frame_set(int(whole), subframe=t - whole)
            read_row(r)
    finally:
        scene.frame_set(frame, subframe=subframe)


# --- empties ----------------------------------------------------------------------------------


def _read_empties(empties, scene, name, fps):
    plans, parent_matrices = [], []
    for ob in empties:
        parent_matrix = _static_parent_matrix(ob)
        fast = parent_matrix is not None and len(ob.constraints) == 0 and _keys_are_plain(ob)
        fcurves = _fcurve_map(ob)
        keys = _channel_keys(fcurves, "location") if fast else None
        if keys is None:
            plans.append(("eval", _key_times(fcurves, "location")))
        else:
            plans.append(("keys", keys))
        parent_matrices.append(parent_matrix)
    time_sets = []
    for how, data in plans:
        if how == "eval":
            time_sets.append(data)
        elif not isinstance(data, str):
            time_sets.append(data[0])
    times = merge_times(time_sets)
    # An unkeyed empty beside keyed ones has no samples (a marker never seen
    # is written that way); only a take with no keys at all is one static pose.
    all_static = len(times) == 0
    if all_static:
        times = np.array([float(scene.frame_current)])
    points = np.full((len(times), len(empties), 3), np.nan, dtype=np.float32)
    evaluated = []
    for c, (ob, (how, data)) in enumerate(zip(empties, plans)):
        delta = np.array(ob.delta_location, dtype=np.float64)
        if how == "eval":
            evaluated.append(c)
            continue
        m = parent_matrices[c]
        if isinstance(data, str):  # "static": never keyed
            if all_static:
                points[:, c] = _world(np.array(ob.location, dtype=np.float64) + delta, m)
        else:
            key_t, values = data
            points[time_rows(times, key_t), c] = _world(values + delta, m)
    if evaluated:
        _evaluate_empties(scene, empties, plans, evaluated, times, points)
    info = SourceInfo(EMPTIES, name, [ob.name for ob in empties], list(empties), times, fps, evaluated)
    capture = _capture(points, [marker_label(ob) for ob in empties], times, fps, EMPTIES, name)
    capture.confidence = _confidence_keys(empties, times, capture.present())
    return capture, info


def _confidence_keys(empties, times, present):
    """(F, C) confidence from the `confidence` keys labeled empties carry
    (0 where a sample is missing or seen without a key), or None when no
    column has them."""
    confidence = np.zeros(present.shape, np.float32)
    found = False
    for c, ob in enumerate(empties):
        fc = _fcurve_map(ob).get((f'["{PROP_CONFIDENCE}"]', 0))
        if fc is None or fc.mute or len(fc.keyframe_points) == 0:
            continue
        key_t, values = read_keys(fc)
        rows = np.searchsorted(times, key_t - TIME_TOLERANCE)
        rows = np.clip(rows, 0, len(times) - 1)
        hit = (np.abs(times[rows] - key_t) <= TIME_TOLERANCE) & present[rows, c]
        confidence[rows[hit], c] = values[hit]
        found = True
    return confidence if found else None


def _evaluate_empties(scene, empties, plans, evaluated, times, points):
    """World positions of the evaluated columns, one frame_set and one batched
    matrix read per needed time; present at their own key times (every time
    when they have no keys, e.g. a static child of an animated parent)."""
    present = np.zeros((len(times), len(evaluated)), dtype=bool)
    for j, c in enumerate(evaluated):
        own = plans[c][1]
        if len(own):
            present[time_rows(times, own), j] = True
        else:
            present[:, j] = True
    all_objects = bpy.data.objects
    index = np.array([all_objects.find(empties[c].name) for c in evaluated])
    buf = np.empty(len(all_objects) * 16, dtype=np.float32)
    cols = np.array(evaluated)

    def read_row(r):
        all_objects.foreach_get("matrix_world", buf)
        # column-major 4x4: translation is the fourth column, i.e. [3, :3]
        trans = buf.reshape(-1, 4, 4)[index, 3, :3]
        mask = present[r]
        points[r, cols[mask]] = trans[mask]

    _evaluate_rows(scene, times, np.flatnonzero(present.any(axis=1)), read_row)


# --- io_anim_c3d armature -----------------------------------------------------------------------


def _bone_location_path(name: str) -> str:
    return f'pose.bones["{bpy.utils.escape_identifier(name)}"].location'


def _read_point_armature(ob, scene, fps):
    _refresh(scene)
    bones = list(ob.data.bones)
    if not bones:
        raise ValueError(f"the armature '{ob.name}' has no bones")
    if any(b.parent is not None for b in bones):
        raise ValueError(f"the armature '{ob.name}' is a rig (its bones have parents), not imported points: "
                         "choose the collection or object holding the mocap")
    fcurves = _fcurve_map(ob)
    paths = [_bone_location_path(b.name) for b in bones]
    if not any(path in paths for path, _ in fcurves):
        raise ValueError(f"the armature '{ob.name}' has no animated bones")
    object_level = any(not path.startswith("pose.bones") for path, _ in fcurves)
    constrained = any(len(pb.constraints) > 0 for pb in ob.pose.bones)
    fast = (ob.parent is None and len(ob.constraints) == 0 and not object_level and not constrained
            and _keys_are_plain(ob))
    keys = [_channel_keys(fcurves, p) for p in paths] if fast else []
    if not fast or any(k is None for k in keys):
        return _evaluate_point_armature(ob, bones, fcurves, paths, scene, fps)
    times = merge_times([k[0] for k in keys if not isinstance(k, str)])
    points = np.full((len(times), len(bones), 3), np.nan, dtype=np.float32)
    pose_bones = ob.pose.bones
    for c, (bone, k) in enumerate(zip(bones, keys)):
        rest = np.array(bone.matrix_local, dtype=np.float64)
        if isinstance(k, str):  # "static": never keyed
            loc, rows = np.array(pose_bones[bone.name].location, dtype=np.float64)[None], slice(None)
        else:
            rows, loc = time_rows(times, k[0]), k[1]
        # head of an unparented bone = rest matrix applied to its location
        points[rows, c] = loc @ rest[:3, :3].T + rest[:3, 3]
    points = _world(points, ob.matrix_world)
    info = SourceInfo(C3D_ARMATURE, ob.name, [b.name for b in bones], [ob] * len(bones), times, fps, [])
    return _capture(points, info.columns, times, fps, C3D_ARMATURE, ob.name), info


def _evaluate_point_armature(ob, bones, fcurves, paths, scene, fps):
    own = [_key_times(fcurves, p) for p in paths]
    times = merge_times(own)
    present = np.zeros((len(times), len(bones)), dtype=bool)
    for c, t in enumerate(own):
        if len(t):
            present[time_rows(times, t), c] = True
        else:
            present[:, c] = True
    points = np.full((len(times), len(bones), 3), np.nan, dtype=np.float32)
    order = np.array([ob.pose.bones.find(b.name) for b in bones])
    buf = np.empty(len(ob.pose.bones) * 16, dtype=np.float32)

    def read_row(r):
        ob.pose.bones.foreach_get("matrix", buf)
        heads = buf.reshape(-1, 4, 4)[order, 3, :3]
        world = _world(heads[None], ob.matrix_world)[0]
        points[r, present[r]] = world[present[r]]

    _evaluate_rows(scene, times, range(len(times)), read_row)
    info = SourceInfo(C3D_ARMATURE, ob.name, [b.name for b in bones], [ob] * len(bones), times, fps,
                      list(range(len(bones))))
    return _capture(points, info.columns, times, fps, C3D_ARMATURE, ob.name), info


# --- point caches -------------------------------------------------------------------------------


def _mesh_cache_is_plain(ob, mod) -> bool:
    """The modifier's output is the file's sample, unchanged (BLENDER.md).
    flip_axis is a set of axis names in 3.x and a vector of three booleans in 4.x:
    any() reads both."""
    active = [m for m in ob.modifiers if m.show_viewport]
    return (active == [mod] and mod.play_mode == "SCENE" and mod.time_mode == "FRAME"
            and mod.deform_mode == "OVERWRITE" and abs(mod.factor - 1.0) < 1e-6 and not mod.vertex_group
            and mod.forward_axis == "POS_Y" and mod.up_axis == "POS_Z" and not any(mod.flip_axis)
            and ob.parent is None and len(ob.constraints) == 0 and not compat.animation_fcurves(ob)
            and not _has_drivers(ob))


def _read_mesh_cache(ob, mod, scene, fps):
    _refresh(scene)
    path = bpy.path.abspath(mod.filepath, library=ob.library)
    if not mod.filepath:
        raise ValueError(f"the Mesh Cache modifier of '{ob.name}' has no file")
    data = read_pc2(path) if mod.cache_format == "PC2" else read_mdd(path)
    samples, count, _ = data.shape
    if count != len(ob.data.vertices):
        raise ValueError(f"the point cache {path} holds {count} points but the mesh '{ob.name}' has "
                         f"{len(ob.data.vertices)} vertices")
    if mod.frame_scale <= 0:
        raise ValueError(f"the Mesh Cache modifier of '{ob.name}' has a non-positive frame scale")
    labels = [f"point_{i}" for i in range(count)]
    if mod.play_mode == "SCENE" and mod.time_mode == "FRAME":
        # sample index = frame_scale * frame - frame_start (clamped)
        times = (np.arange(samples, dtype=np.float64) + mod.frame_start) / mod.frame_scale
    else:
        times = np.arange(scene.frame_start, scene.frame_end + 1, dtype=np.float64)
    if _mesh_cache_is_plain(ob, mod):
        points = _world(np.asarray(data, dtype=np.float32), ob.matrix_world)
        evaluated = []
    else:
        points = _evaluate_mesh(ob, scene, times, count)
        evaluated = list(range(count))
    info = SourceInfo(MESH_CACHE, ob.name, labels, [ob] * count, times, fps, evaluated)
    return _capture(points, labels, times, fps, MESH_CACHE, ob.name), info


def _evaluate_mesh(ob, scene, times, count):
    points = np.full((len(times), count, 3), np.nan, dtype=np.float32)
    buf = np.empty(count * 3, dtype=np.float32)

    def read_row(r):
        evaluated = ob.evaluated_get(bpy.context.evaluated_depsgraph_get())
        verts = evaluated.data.vertices
        if len(verts) != count:
            raise ValueError(f"the modifiers of '{ob.name}' change its vertex count, so vertices are not points")
        verts.foreach_get("co", buf)
        points[r] = _world(buf.reshape(1, count, 3), evaluated.matrix_world)[0]

    _evaluate_rows(scene, times, range(len(times)), read_row)
    return points


def _read_cache_file(ob, scene, fps):
    try:
        from .mocaplabel import io as mocap_io
    except ImportError:
        raise ValueError("reading point-cache files needs mocaplabel.io, which this build lacks") from None
    _refresh(scene)
    path = bpy.path.abspath(str(ob[PROP_POINT_CACHE]), library=ob.library)
    try:
        # a file without a rate (PC2, plain EXR) plays one sample per scene frame
        cap = mocap_io.read_capture(path, z_up=True, rate=fps)
    except (OSError, RuntimeError) as e:
        raise ValueError(f"the point cache {path} of '{ob.name}' cannot be read: {e}") from None
    start = float(ob.get(PROP_POINT_CACHE_START, scene.frame_start))
    times = start + np.arange(cap.frames, dtype=np.float64) * fps / cap.rate
    points = _world(cap.points, ob.matrix_world)
    info = SourceInfo(POINT_CACHE_FILE, ob.name, list(cap.labels), [ob] * cap.columns, times, fps, [])
    capture = Capture(points=points, labels=list(cap.labels), rate=cap.rate, first_frame=cap.first_frame,
                      residuals=cap.residuals, up_axis="Z", meta=dict(cap.meta, source=ob.name,
                                                                      source_kind=POINT_CACHE_FILE))
    return capture, info

"""Regenerates blend_fixtures/NN_name.blend (numbered simple to complex).

Run inside Blender with the add-on staged (`make fixtures` does both):
    blender -b --factory-startup --python blend_fixtures/make_fixtures.py [-- OUT_DIR]

Every fixture is built from the project's synthetic take (mocaplabel.synthetic,
"full" marker set) with gaps from mocaplabel.scenarios, so the tests know
exactly what each scene holds (`expected_*` and the take helpers below) and
tests/blender/test_fixtures_current.py checks the committed files still match
what this script builds. Never edit the .blend files by hand.

01_empties          collection "Unlabeled" of keyed empties with gaps, 100 Hz on 100 fps
02_c3d_armature     io_anim_c3d-style armature "C3D_Points", 100 Hz on 24 fps (fractional keys)
03_pc2_mesh_cache   mesh "PointCache" + Mesh Cache modifier -> //03_pc2_mesh_cache.pc2, 100 Hz on 25 fps
04_rig_with_markers armature "Rig" (one bone per segment, laid out from the marker clusters
                    by mocaplabel.bone_layout), marker empties parented to its bones
                    (collection "Rig Markers"), and an unlabeled take "Unlabeled"
05_rigless          labeled static take "Static" + unlabeled take "Unlabeled", no rig
"""

from __future__ import annotations

import functools
import pathlib
import sys

import bpy
import numpy as np
from mathutils import Matrix

from mocap_labeler import compat
from mocap_labeler.fcurve_keys import write_keys
from mocap_labeler.mocaplabel import markerset_from_dict, scenarios, synthetic
from mocap_labeler.point_cache import write_pc2
from mocap_labeler.mocaplabel.bone_layout import bone_layout

HERE = pathlib.Path(__file__).resolve().parent
FRAMES = 160
RATE = 100.0
MARKER_SET = "full"
TAKE_SEED = 11
GAP_SHARE = 0.04  # of the samples of each unlabeled take
PC2_NAME = "03_pc2_mesh_cache.pc2"
# The C3D armature object sits off the origin and turned, as an importer's
# axis conversion would leave it: readers must apply the world matrix.
C3D_OBJECT_LOCATION = (0.3, -0.2, 0.0)
C3D_OBJECT_ROTATION_Z = 0.3


# --- what each fixture holds (the tests compare readers against these) -----------------------


@functools.lru_cache(maxsize=1)
def take():
    """The synthetic take every fixture is made from (T-pose, then walking)."""
    return synthetic.make_take(MARKER_SET, frames=FRAMES, rate=RATE, tpose_frames=20, seed=TAKE_SEED)


def truth() -> np.ndarray:
    """(F, markers, 3) float32 labeled positions, never missing."""
    return take().truth


def marker_names() -> list[str]:
    return list(take().markerset.marker_names)


def segment_names() -> list[str]:
    return list(take().markerset.segment_names)


def segment_parent(segment: str):
    ms = take().markerset
    parent = ms.segment_parents[ms.segment_names.index(segment)]
    return ms.segment_names[parent] if parent >= 0 else None


def marker_segment(marker: str) -> str:
    ms = take().markerset
    return ms.segment_names[ms.marker_segments[ms.marker_names.index(marker)]]


def rest() -> np.ndarray:
    """(markers, 3) T-pose rest positions, metres."""
    return np.asarray(take().model.rest, dtype=np.float64)


def markerset_dict() -> dict:
    data = synthetic.marker_set_dict(MARKER_SET)
    data["rest_positions"] = {m: rest()[i].tolist() for i, m in enumerate(marker_names())}
    return data


def unlabeled_names(count: int) -> list[str]:
    return [f"U{j:02d}" for j in range(count)]


def expected_unlabeled(seed: int):
    """(points (F,C,3) NaN = missing, column names, marker index of each column):
    the take with gaps cut and its columns shuffled, as an unlabeled capture."""
    rng = np.random.default_rng(seed)
    gapped = scenarios.random_gaps(truth(), share=GAP_SHARE, min_len=3, max_len=15, rng=rng)
    order = rng.permutation(gapped.shape[1])
    return gapped[:, order], unlabeled_names(gapped.shape[1]), order


STATIC_FRAMES = 30


def static_take() -> np.ndarray:
    """(STATIC_FRAMES, markers, 3): the T-pose held still, sub-millimetre jitter."""
    jitter = np.random.default_rng(5).uniform(-0.0005, 0.0005, size=(STATIC_FRAMES,) + rest().shape)
    return (rest()[None] + jitter).astype(np.float32)


def sample_times(fps: float, start: float = 1.0) -> np.ndarray:
    """Scene frame of each capture sample: sample 0 at `start`."""
    return start + np.arange(FRAMES, dtype=np.float64) * fps / RATE


FIXTURES = {}


def fixture(name):
    def register(builder):
        FIXTURES[name] = builder
        return builder
    return register


# --- scene building ---------------------------------------------------------------------------


def _set_timing(scene, fps: int, last_time: float) -> None:
    scene.render.fps = fps
    scene.render.fps_base = 1.0
    scene.frame_start = 1
    scene.frame_end = int(np.ceil(last_time))


def _new_collection(scene, name: str):
    col = bpy.data.collections.new(name)
    scene.collection.children.link(col)
    return col


def keyed_empties(collection, names, points, times) -> list:
    """One empty per column, location keyed only where the column is seen."""
    objects = []
    for c, name in enumerate(names):
        ob = bpy.data.objects.new(name, None)
        ob.empty_display_size = 0.02
        collection.objects.link(ob)
        seen = np.isfinite(points[:, c]).all(axis=1)
        writer = compat.ChannelWriter(ob, f"{name}Action")
        for axis in range(3):
            fc = writer.new_fcurve("location", axis, "Object Transforms")
            write_keys(fc, times[seen], points[seen, c, axis])
        objects.append(ob)
    return objects


def _armature(scene, name: str, bones: list[tuple]):
    """An armature object with bones (name, head, tail, parent name or None)."""
    arm = bpy.data.armatures.new(name)
    ob = bpy.data.objects.new(name, arm)
    scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        for bone_name, head, tail, parent in bones:
            eb = arm.edit_bones.new(bone_name)
            eb.head, eb.tail = head, tail
            if parent is not None:
                eb.parent = arm.edit_bones[parent]
                eb.use_connect = False
    finally:
        bpy.ops.object.mode_set(mode="OBJECT")
    return ob


@fixture("01_empties")
def build_empties(scene, folder):
    points, names, _ = expected_unlabeled(seed=1)
    times = sample_times(100.0)
    _set_timing(scene, 100, times[-1])
    keyed_empties(_new_collection(scene, "Unlabeled"), names, points, times)


def c3d_object_matrix() -> np.ndarray:
    m = Matrix.Translation(C3D_OBJECT_LOCATION) @ Matrix.Rotation(C3D_OBJECT_ROTATION_Z, 4, "Z")
    return np.array(m, dtype=np.float64)


@fixture("02_c3d_armature")
def build_c3d_armature(scene, folder):
    points, names, _ = expected_unlabeled(seed=2)
    times = sample_times(24.0)
    _set_timing(scene, 24, times[-1])
    # io_anim_c3d: one unparented bone per trajectory, rest (0,0,0) -> +Z
    ob = _armature(scene, "C3D_Points", [(n, (0, 0, 0), (0, 0, 0.02), None) for n in names])
    ob.location = C3D_OBJECT_LOCATION
    ob.rotation_euler = (0.0, 0.0, C3D_OBJECT_ROTATION_Z)
    inv = np.linalg.inv(c3d_object_matrix())
    local = points.astype(np.float64) @ inv[:3, :3].T + inv[:3, 3]
    # armature-space (x, y, z) of a +Z bone is its location (x, -z, y)
    loc = np.stack([local[..., 0], local[..., 2], -local[..., 1]], axis=-1)
    writer = compat.ChannelWriter(ob, "C3D_PointsAction")
    for c, name in enumerate(names):
        seen = np.isfinite(points[:, c]).all(axis=1)
        path = f'pose.bones["{bpy.utils.escape_identifier(name)}"].location'
        for axis in range(3):
            write_keys(writer.new_fcurve(path, axis, name), times[seen], loc[seen, c, axis])


def pc2_frame_start(fps: float) -> tuple[float, float]:
    """(frame_scale, frame_start) of the Mesh Cache modifier: sample 0 at frame 1."""
    scale = RATE / fps
    return scale, scale * 1.0


@fixture("03_pc2_mesh_cache")
def build_pc2_mesh_cache(scene, folder):
    points, names, _ = expected_unlabeled(seed=3)
    _set_timing(scene, 25, sample_times(25.0)[-1])
    write_pc2(str(pathlib.Path(folder) / PC2_NAME), points, start=0.0, rate=RATE)
    mesh = bpy.data.meshes.new("PointCache")
    mesh.from_pydata([(0.0, 0.0, 0.0)] * points.shape[1], [], [])
    ob = bpy.data.objects.new("PointCache", mesh)
    scene.collection.objects.link(ob)
    mod = ob.modifiers.new("MeshCache", "MESH_CACHE")
    mod.cache_format = "PC2"
    mod.filepath = "//" + PC2_NAME
    mod.frame_scale, mod.frame_start = pc2_frame_start(25.0)


def rig_bones() -> list[tuple]:
    """(name, head, tail, parent) per segment, joints placed from the T-pose markers."""
    markerset = markerset_from_dict(markerset_dict())
    layout = bone_layout(markerset, rest())
    return [(seg, tuple(head), tuple(tail), segment_parent(seg))
            for seg, (head, tail) in zip(markerset.segment_names, layout)]


def bone_marker_matrix(rig_ob, bone_name: str, world_position) -> Matrix:
    """matrix_basis that puts a bone-parented child at a world position in rest pose
    (bone parenting hangs the child from the bone's tail)."""
    bone = rig_ob.data.bones[bone_name]
    parent = rig_ob.matrix_world @ bone.matrix_local @ Matrix.Translation((0.0, bone.length, 0.0))
    return parent.inverted() @ Matrix.Translation(world_position)


@fixture("04_rig_with_markers")
def build_rig_with_markers(scene, folder):
    points, names, _ = expected_unlabeled(seed=4)
    times = sample_times(100.0)
    _set_timing(scene, 100, times[-1])
    rig = _armature(scene, "Rig", rig_bones())
    markers = _new_collection(scene, "Rig Markers")
    for marker, position in zip(marker_names(), rest()):
        segment = marker_segment(marker)
        ob = bpy.data.objects.new(marker, None)
        ob.empty_display_size = 0.015
        markers.objects.link(ob)
        ob.parent = rig
        ob.parent_type = "BONE"
        ob.parent_bone = segment
        ob.matrix_parent_inverse = Matrix.Identity(4)
        ob.matrix_basis = bone_marker_matrix(rig, segment, position.tolist())
    keyed_empties(_new_collection(scene, "Unlabeled"), names, points, times)


@fixture("05_rigless")
def build_rigless(scene, folder):
    points, names, _ = expected_unlabeled(seed=5)
    times = sample_times(100.0)
    _set_timing(scene, 100, times[-1])
    static_times = 1.0 + np.arange(STATIC_FRAMES, dtype=np.float64)
    keyed_empties(_new_collection(scene, "Static"), marker_names(), static_take(), static_times)
    keyed_empties(_new_collection(scene, "Unlabeled"), names, points, times)


# --- driver -----------------------------------------------------------------------------------


def build(name: str, folder) -> pathlib.Path:
    """Builds one fixture in a fresh empty file and saves it to folder/name.blend."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    FIXTURES[name](scene, folder)
    path = folder / f"{name}.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), compress=True, relative_remap=False)
    return path


def main(argv: list[str]) -> int:
    out = pathlib.Path(argv[0]) if argv else HERE
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backups beside the fixtures
    for name in FIXTURES:
        path = build(name, out)
        print(f"wrote {path} ({path.stat().st_size // 1024} KiB)")
    return 0


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(main(args))

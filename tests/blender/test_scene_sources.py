"""Readers on the committed fixtures give exactly the take each was made from."""

import math

import bpy
import numpy as np
import pytest

from fixture_scenes import animation_snapshot, assert_same_points, make_fixtures, open_fixture
from mocap_labeler import compat, scene_sources
from mocap_labeler.scene_sources import capture_from_source, find_source


def _evaluated_world(scene, t, read):
    whole = math.floor(t)
    scene.frame_set(int(whole), subframe=t - whole)
    return read()


def test_empties_collection_reads_exact_take_and_times():
    scene = open_fixture("01_empties")
    expected, names, _ = make_fixtures.expected_unlabeled(seed=1)
    cap, info = capture_from_source(find_source(scene, "Unlabeled"), scene)
    assert info.kind == scene_sources.EMPTIES and info.evaluated == []
    assert cap.labels == names == info.columns
    assert_same_points(cap.points, expected)
    np.testing.assert_allclose(info.times, make_fixtures.sample_times(100.0), atol=1e-4)
    assert cap.rate == pytest.approx(100.0, abs=1e-3)


def test_an_empty_stands_for_its_collection():
    scene = open_fixture("01_empties")
    cap, info = capture_from_source(scene.objects["U03"], scene)
    assert info.name == "Unlabeled" and cap.columns == len(info.columns) > 1


def test_c3d_armature_reads_exact_take_at_fractional_times():
    scene = open_fixture("02_c3d_armature")
    expected, names, _ = make_fixtures.expected_unlabeled(seed=2)
    cap, info = capture_from_source(find_source(scene, "C3D_Points"), scene)
    assert info.kind == scene_sources.C3D_ARMATURE and info.evaluated == []
    assert cap.labels == names
    assert_same_points(cap.points, expected)
    times = make_fixtures.sample_times(24.0)
    assert np.any(np.abs(times - np.round(times)) > 0.1), "the fixture must have fractional key times"
    np.testing.assert_allclose(info.times, times, atol=1e-4)
    assert cap.rate == pytest.approx(100.0, abs=0.01)


def test_c3d_armature_matches_blender_pose_at_sample_times():
    scene = open_fixture("02_c3d_armature")
    ob = scene.objects["C3D_Points"]
    cap, info = capture_from_source(ob, scene)
    for row in (0, 37, 121):
        heads = _evaluated_world(scene, info.times[row], lambda: np.array(
            [ob.matrix_world @ ob.pose.bones[n].head for n in info.columns]))
        seen = np.isfinite(cap.points[row]).all(axis=1)
        np.testing.assert_allclose(cap.points[row][seen], heads[seen], atol=1e-5)


def test_pc2_mesh_cache_reads_exact_take_and_matches_evaluated_mesh():
    scene = open_fixture("03_pc2_mesh_cache")
    expected, _, _ = make_fixtures.expected_unlabeled(seed=3)
    ob = scene.objects["PointCache"]
    cap, info = capture_from_source(ob, scene)
    assert info.kind == scene_sources.MESH_CACHE and info.evaluated == []
    assert_same_points(cap.points, expected)
    np.testing.assert_allclose(info.times, make_fixtures.sample_times(25.0), atol=1e-6)
    count = len(ob.data.vertices)
    buf = np.empty(count * 3, dtype=np.float32)
    for row in (0, 45, 130):
        def read():
            ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.vertices.foreach_get("co", buf)
            return buf.reshape(count, 3).copy()
        verts = _evaluated_world(scene, info.times[row], read)
        seen = np.isfinite(cap.points[row]).all(axis=1)
        np.testing.assert_allclose(cap.points[row][seen], verts[seen], atol=1e-5)


def test_parented_empty_is_read_by_evaluating_the_scene():
    scene = open_fixture("01_empties")
    expected, _, _ = make_fixtures.expected_unlabeled(seed=1)
    carrier = bpy.data.objects.new("Carrier", None)
    scene.collection.objects.link(carrier)  # not in the source collection
    move = np.array([0.5, -1.0, 0.25])
    carrier.location = (0.0, 0.0, 0.0)
    carrier.keyframe_insert("location", frame=1)
    carrier.location = move
    carrier.keyframe_insert("location", frame=161)
    for fc in compat.animation_fcurves(carrier):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    child = scene.objects["U00"]
    child.parent = carrier
    child.matrix_parent_inverse.identity()
    cap, info = capture_from_source(find_source(scene, "Unlabeled"), scene)
    assert info.evaluated == [0]
    shifted = expected.copy()
    times = make_fixtures.sample_times(100.0)
    shifted[:, 0] += (((times - 1) / 160)[:, None] * move).astype(np.float32)
    assert_same_points(cap.points, shifted)


def test_constrained_point_bone_falls_back_and_agrees_with_keys():
    scene = open_fixture("02_c3d_armature")
    ob = scene.objects["C3D_Points"]
    fast, _ = capture_from_source(ob, scene)
    con = ob.pose.bones["U05"].constraints.new("LIMIT_LOCATION")
    con.influence = 0.0  # present but changes nothing: results must agree
    slow, info = capture_from_source(ob, scene)
    assert info.evaluated == list(range(len(info.columns)))
    assert_same_points(slow.points, fast.points)


def test_mesh_cache_with_other_modifier_falls_back_and_agrees():
    scene = open_fixture("03_pc2_mesh_cache")
    ob = scene.objects["PointCache"]
    fast, _ = capture_from_source(ob, scene)
    disp = ob.modifiers.new("NoOp", "DISPLACE")
    disp.strength = 0.0
    slow, info = capture_from_source(ob, scene)
    assert len(info.evaluated) == len(info.columns)
    assert_same_points(slow.points, fast.points)


def test_reading_leaves_the_scene_untouched():
    scene = open_fixture("02_c3d_armature")
    scene.frame_set(7)
    before = animation_snapshot()
    ob = scene.objects["C3D_Points"]
    ob.pose.bones["U01"].constraints.new("LIMIT_LOCATION").influence = 0.0  # forces frame_set reads
    before = animation_snapshot()
    capture_from_source(ob, scene)
    assert animation_snapshot() == before
    assert scene.frame_current == 7


@pytest.mark.parametrize("name, message", [
    ("Nope", "no object or collection named 'Nope'"),
    ("Rig", "is a rig"),
])
def test_bad_sources_say_what_is_wrong(name, message):
    scene = open_fixture("04_rig_with_markers")
    with pytest.raises(ValueError, match=message):
        capture_from_source(find_source(scene, name), scene)


def test_mesh_without_cache_and_camera_are_refused(empty_scene):
    mesh = bpy.data.objects.new("Plain", bpy.data.meshes.new("Plain"))
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    empty_scene.collection.objects.link(mesh)
    empty_scene.collection.objects.link(cam)
    with pytest.raises(ValueError, match="no Mesh Cache"):
        capture_from_source(mesh, empty_scene)
    with pytest.raises(ValueError, match="camera"):
        capture_from_source(cam, empty_scene)
    with pytest.raises(ValueError, match="holds no empties"):
        capture_from_source(bpy.data.collections.new("Nothing"), empty_scene)


def test_compat_detects_the_action_layout_of_this_blender():
    from mocap_labeler import compat

    assert compat.HAS_SLOTTED_ACTIONS == ("slots" in bpy.types.Action.bl_rna.properties)
    assert compat.HAS_SLOTTED_ACTIONS == (bpy.app.version >= (4, 4, 0))


def test_mdd_mesh_cache_matches_evaluated_mesh(empty_scene, tmp_path):
    """MDD (big-endian, with a time table) read directly equals what Blender shows."""
    import struct

    scene = empty_scene
    scene.render.fps = 30
    pts = np.random.default_rng(3).uniform(-1, 1, size=(12, 5, 3)).astype(np.float32)
    pts[4, 2] = np.nan
    path = tmp_path / "take.mdd"
    with open(path, "wb") as f:
        f.write(struct.pack(">ii", pts.shape[0], pts.shape[1]))
        f.write((np.arange(pts.shape[0]) / 30.0).astype(">f4").tobytes())
        f.write(pts.astype(">f4").tobytes())
    mesh = bpy.data.meshes.new("M")
    mesh.from_pydata([(0.0, 0.0, 0.0)] * pts.shape[1], [], [])
    ob = bpy.data.objects.new("M", mesh)
    scene.collection.objects.link(ob)
    ob.location = (1.0, 2.0, 3.0)
    mod = ob.modifiers.new("MC", "MESH_CACHE")
    mod.cache_format, mod.filepath, mod.frame_start = "MDD", str(path), 1.0
    cap, info = capture_from_source(ob, scene)
    np.testing.assert_allclose(info.times, np.arange(12) + 1.0)
    assert_same_points(cap.points, pts + np.array([1.0, 2.0, 3.0], dtype=np.float32))
    buf = np.empty(pts.shape[1] * 3, dtype=np.float32)
    scene.frame_set(7)
    ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.vertices.foreach_get("co", buf)
    np.testing.assert_allclose(cap.points[6] - np.array([1.0, 2.0, 3.0]), buf.reshape(-1, 3), atol=1e-6)


def test_empties_under_a_static_root_are_read_from_keys_and_the_root_is_no_trajectory():
    scene = open_fixture("01_empties")
    expected, names, _ = make_fixtures.expected_unlabeled(seed=1)
    col = find_source(scene, "Unlabeled")
    root = bpy.data.objects.new("Root", None)
    col.objects.link(root)
    root.location = (0.2, 0.1, 0.0)
    root.rotation_euler = (0.0, 0.0, 0.5)
    bpy.context.view_layer.update()
    for name in names:
        scene.objects[name].parent = root
        scene.objects[name].matrix_parent_inverse.identity()
    cap, info = capture_from_source(col, scene)
    assert cap.labels == names and info.evaluated == []
    m = np.array(root.matrix_world)
    assert_same_points(cap.points, (expected @ m[:3, :3].T + m[:3, 3]).astype(np.float32))


@pytest.mark.parametrize("ext", [".exr", ".pc2", ".trc"])
def test_point_cache_file_property_reads_through_mocaplabel_io(empty_scene, tmp_path, ext):
    mocap_io = pytest.importorskip("mocap_labeler.mocaplabel.io")
    from mocap_labeler.mocaplabel import Capture

    expected, names, _ = make_fixtures.expected_unlabeled(seed=1)
    path = tmp_path / f"take{ext}"
    if ext == ".trc":  # TRC is Y-up by convention: store the take Y-up, read back Z-up
        stored = np.stack([expected[..., 0], expected[..., 2], -expected[..., 1]], axis=-1)
        mocap_io.write_capture(str(path), Capture(points=stored, labels=names, rate=100.0, up_axis="Y"))
    else:
        mocap_io.write_capture(str(path), Capture(points=expected, labels=names, rate=100.0))
    scene = empty_scene
    scene.render.fps = 50
    holder = bpy.data.objects.new("Cache", None)
    scene.collection.objects.link(holder)
    holder.location = (0.0, 1.0, 0.0)
    holder[scene_sources.PROP_POINT_CACHE] = str(path)
    holder[scene_sources.PROP_POINT_CACHE_START] = 10.0
    cap, info = capture_from_source(holder, scene)
    assert info.kind == scene_sources.POINT_CACHE_FILE
    rate = cap.rate
    if ext != ".pc2":  # PC2 keeps no rate: one sample per scene frame
        assert rate == pytest.approx(100.0)
    np.testing.assert_allclose(info.times, 10.0 + np.arange(len(expected)) * 50.0 / rate)
    assert_same_points(cap.points, expected + np.array([0.0, 1.0, 0.0], dtype=np.float32), tol=2e-5)


def test_a_selection_of_empties_is_a_source():
    scene = open_fixture("01_empties")
    expected, names, _ = make_fixtures.expected_unlabeled(seed=1)
    picked = [scene.objects[n] for n in names[:5]]
    cap, info = capture_from_source(picked, scene)
    assert cap.labels == names[:5] and info.name == "selection"
    assert_same_points(cap.points, expected[:, :5])

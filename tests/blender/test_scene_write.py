"""Writers: labeled empties keyed only where seen with confidence per key; a
new armature that follows the labeled markers; sources untouched."""

import math

import bpy
import numpy as np
import pytest

from fixture_scenes import animation_snapshot, make_fixtures, open_fixture
from mocap_labeler import compat, scene_write
from mocap_labeler.fcurve_keys import read_keys
from mocap_labeler.mocaplabel import Capture, markerset_from_dict, model_from_capture
from mocap_labeler.rig_template import model_from_rig
from mocap_labeler.scene_sources import capture_from_source, find_source


def labeled_take(seed):
    """The fixture's unlabeled take put back in marker order, as a labeler would."""
    points, _, order = make_fixtures.expected_unlabeled(seed)
    labeled = np.full_like(points, np.nan)
    labeled[:, order] = points
    return Capture(points=labeled, labels=make_fixtures.marker_names(), rate=make_fixtures.RATE)


def _set_time(scene, t):
    whole = math.floor(t)
    scene.frame_set(int(whole), subframe=t - whole)


def test_labeled_empties_keyed_only_where_seen_with_confidence():
    scene = open_fixture("05_rigless")
    before = animation_snapshot()
    cap = labeled_take(5)
    conf = np.random.default_rng(0).uniform(0.2, 1.0, size=(cap.frames, cap.columns)).astype(np.float32)
    times = make_fixtures.sample_times(100.0)
    col = scene_write.write_labeled_empties(scene, cap, conf, times, "Labeled")
    objs = {ob["mocap_label"]: ob for ob in col.objects}
    assert sorted(objs) == sorted(cap.labels)
    seen = cap.present()
    for c, label in enumerate(cap.labels):
        fcurves = {(fc.data_path, fc.array_index): fc for fc in compat.animation_fcurves(objs[label])}
        for axis in range(3):
            t, v = read_keys(fcurves[("location", axis)])
            assert len(t) == seen[:, c].sum()
            np.testing.assert_allclose(t, times[seen[:, c]], atol=1e-4)
            np.testing.assert_allclose(v, cap.points[seen[:, c], c, axis], atol=1e-6)
        t, v = read_keys(fcurves[('["confidence"]', 0)])
        np.testing.assert_allclose(t, times[seen[:, c]], atol=1e-4)
        np.testing.assert_allclose(v, conf[seen[:, c], c], atol=1e-6)
    after = animation_snapshot()
    assert {k: after[k] for k in before} == before
    # Blender shows what was written at a seen sample
    row = 50
    _set_time(scene, times[row])
    c = int(np.flatnonzero(seen[row])[0])
    np.testing.assert_allclose(objs[cap.labels[c]].matrix_world.translation, cap.points[row, c], atol=1e-6)
    assert objs[cap.labels[c]]["confidence"] == pytest.approx(conf[row, c], abs=1e-6)


def test_labeled_empties_read_back_as_the_same_capture():
    scene = open_fixture("01_empties")
    cap = labeled_take(1)
    times = make_fixtures.sample_times(100.0)
    col = scene_write.write_labeled_empties(scene, cap, None, times, "Labeled")
    back, info = capture_from_source(col, scene)
    assert [ob["mocap_label"] for ob in info.objects] == cap.labels
    np.testing.assert_array_equal(np.isfinite(back.points), np.isfinite(cap.points))
    np.testing.assert_allclose(np.nan_to_num(back.points), np.nan_to_num(cap.points), atol=1e-6)


def test_y_up_capture_is_written_z_up(empty_scene):
    cap = Capture(points=np.array([[[1.0, 2.0, 3.0]]], dtype=np.float32), labels=["A"], rate=50.0, up_axis="Y")
    col = scene_write.write_labeled_empties(empty_scene, cap, np.ones((1, 1)), [1.0], "Y")
    np.testing.assert_allclose(col.objects[0].location, (1.0, -3.0, 2.0))


def test_bad_confidence_shape_is_refused(empty_scene):
    cap = labeled_take(1)
    with pytest.raises(ValueError, match="confidence must have shape"):
        scene_write.write_labeled_empties(empty_scene, cap, np.ones((3, 3)), None, "X")


def marker_errors(scene, rig, model, truth, seen, times, rows):
    """Distances between where the posed rig carries each rest marker and the
    truth: (at samples the labeler saw, at samples it did not)."""
    inv_w = np.linalg.inv(np.array(rig.matrix_world))
    rest_arm = model.rest @ inv_w[:3, :3].T + inv_w[:3, 3]
    segs = model.marker_set.segment_names
    order = [make_fixtures.marker_names().index(n) for n in model.marker_set.marker_names]
    truth, seen = truth[:, order], seen[:, order]
    errors, was_seen = [], []
    for row in rows:
        _set_time(scene, times[row])
        for m, s in enumerate(model.marker_set.marker_segments):
            bone, pb = rig.data.bones[segs[s]], rig.pose.bones[segs[s]]
            carry = np.array(rig.matrix_world) @ np.array(pb.matrix) @ np.linalg.inv(np.array(bone.matrix_local))
            p = carry[:3, :3] @ rest_arm[m] + carry[:3, 3]
            errors.append(np.linalg.norm(p - truth[row, m]))
            was_seen.append(seen[row, m])
    errors, was_seen = np.array(errors), np.array(was_seen)
    return errors[was_seen], errors[~was_seen]


def test_armature_copy_of_rig_follows_markers_and_rig_is_untouched():
    scene = open_fixture("04_rig_with_markers")
    rig = scene.objects["Rig"]
    ik = rig.pose.bones["shank_r"].constraints.new("IK")  # a user's rig may carry IK
    ik.target, ik.chain_count = scene.objects["RTOE"], 2
    before = animation_snapshot()
    model = model_from_rig(rig)
    cap = labeled_take(4)
    times = make_fixtures.sample_times(100.0)
    out = scene_write.write_armature_animation(scene, rig, model, cap, times, "Fitted")
    assert out != rig and out.data != rig.data and rig.animation_data is None
    assert not rig.pose.bones["shank_r"].constraints[0].mute
    after = animation_snapshot()
    assert {k: after[k] for k in before} == before
    fcurves = compat.animation_fcurves(out)
    assert len(fcurves) == 7 * len(make_fixtures.segment_names())
    assert all(len(fc.keyframe_points) == len(times) for fc in fcurves)
    truth = make_fixtures.truth()
    rows = np.arange(0, len(times), 7)
    err, unseen = marker_errors(scene, out, model, truth, cap.present(), times, rows)
    # exact where three of a segment's markers are seen; with fewer the pose
    # also leans on the rig's joint, which is not the figure's true pivot: mm
    assert np.median(err) < 1e-5 and err.max() < 5e-3, f"median {np.median(err)}, max {err.max():.5f} m"
    # where a marker was not seen, the rig carries it from the rest of the fit
    # (and the rig's joints): centimetres, not decimetres
    assert np.median(unseen) < 0.01 and unseen.max() < 0.15, (np.median(unseen), unseen.max())


def test_armature_from_model_without_rig_follows_markers():
    scene = open_fixture("05_rigless")
    static, _ = capture_from_source(find_source(scene, "Static"), scene)
    model = model_from_capture(markerset_from_dict(make_fixtures.markerset_dict()), static)
    cap = labeled_take(5)
    times = make_fixtures.sample_times(100.0)
    out = scene_write.write_armature_animation(scene, None, model, cap, times, "Fitted")
    assert sorted(b.name for b in out.data.bones) == sorted(make_fixtures.segment_names())
    truth = make_fixtures.truth()
    rows = np.arange(0, len(times), 7)
    err, unseen = marker_errors(scene, out, model, truth, cap.present(), times, rows)
    # the static template jitters by 0.5 mm and joints are estimated: a few mm
    assert np.median(err) < 0.001 and err.max() < 0.03, f"median {np.median(err):.4f}, max {err.max():.4f} m"
    # unseen markers ride on estimated joints: centimetres, not decimetres
    assert np.median(unseen) < 0.02 and unseen.max() < 0.15, (np.median(unseen), unseen.max())


def test_armature_from_fitted_positions_follows_them_everywhere():
    scene = open_fixture("04_rig_with_markers")
    rig = scene.objects["Rig"]
    model = model_from_rig(rig)
    order = [make_fixtures.marker_names().index(n) for n in model.marker_set.marker_names]
    fitted = make_fixtures.truth()[:, order].astype(np.float64)  # complete, in model order
    times = make_fixtures.sample_times(100.0)
    out = scene_write.write_armature_animation(scene, rig, model, fitted, times, "FromPositions")
    truth = make_fixtures.truth()
    err, unseen = marker_errors(scene, out, model, truth, np.ones(truth.shape[:2], bool), times, rows=(0, 80, 159))
    assert len(unseen) == 0 and err.max() < 1e-4, err.max()


def test_armature_writer_refuses_a_rig_without_the_segments():
    scene = open_fixture("04_rig_with_markers")
    rig = scene.objects["Rig"]
    model = model_from_rig(rig)
    other = scene_write.rig_from_rest(scene, markerset_from_dict(
        {"segments": {"root": None}, "markers": {"A": "root"}}), np.zeros((1, 3)), "Other")
    with pytest.raises(ValueError, match="no bone for segment"):
        scene_write.write_armature_animation(scene, other, model, labeled_take(4),
                                             make_fixtures.sample_times(100.0), "Bad")
    with pytest.raises(ValueError, match="times are needed"):
        positions = np.zeros((2, len(model.marker_set.marker_names), 3))
        scene_write.write_armature_animation(scene, rig, model, positions, None, "Bad")


def test_real_capture_round_trips_through_empties(empty_scene):
    """A real C3D (with its real gaps) written as empties reads back identically."""
    from conftest import SHARED_DATA

    path = SHARED_DATA / "c3d_samples" / "sample01_Eb015pr.c3d"
    if not path.exists():
        pytest.skip("shared data is absent")
    mocap_io = pytest.importorskip("mocap_labeler.mocaplabel.io")
    cap = mocap_io.read_capture(str(path), z_up=True)
    assert 0 < cap.missing_share() < 0.5
    empty_scene.render.fps = 25
    times = 1.0 + np.arange(cap.frames) * 25.0 / cap.rate
    col = scene_write.write_labeled_empties(empty_scene, cap, None, times, "Real")
    back, info = capture_from_source(col, empty_scene)
    order = [info.columns.index(ob.name) for ob in col.objects]
    assert [back.labels[i] for i in order] == [ob.name for ob in col.objects]
    seen = cap.present()
    keep = seen.any(axis=1)  # rows where nothing is seen have no keys at all
    np.testing.assert_allclose(info.times, times[keep], atol=1e-4)
    by_label = {ob["mocap_label"]: i for i, ob in zip(order, col.objects)}
    for c, label in enumerate(cap.labels):
        if label in by_label and seen[:, c].any():
            got = back.points[:, by_label[label]]
            np.testing.assert_array_equal(np.isfinite(got).all(axis=1), seen[keep, c])
            np.testing.assert_allclose(got[seen[keep, c]], cap.points[keep][seen[keep, c], c], atol=1e-5)


def test_a_never_seen_marker_is_an_unkeyed_empty_and_reads_back_missing(empty_scene):
    pts = np.full((4, 2, 3), np.nan, dtype=np.float32)
    pts[:, 0] = [[0, 0, 1], [0, 0, 2], [0, 0, 3], [0, 0, 4]]
    cap = Capture(points=pts, labels=["Seen", "Never"], rate=10.0)
    col = scene_write.write_labeled_empties(empty_scene, cap, None, [1.0, 2.0, 3.0, 4.0], "T")
    never = [ob for ob in col.objects if ob["mocap_label"] == "Never"][0]
    assert not compat.animation_fcurves(never)
    back, info = capture_from_source(col, empty_scene)
    missing = ~np.isfinite(back.points[:, info.columns.index(never.name)]).any(axis=1)
    assert missing.all()


def test_a_take_without_keys_is_one_static_pose(empty_scene):
    col = bpy.data.collections.new("Static")
    empty_scene.collection.children.link(col)
    for i in range(3):
        ob = bpy.data.objects.new(f"S{i}", None)
        ob.location = (i, 0.0, 1.0)
        col.objects.link(ob)
    empty_scene.frame_set(5)
    cap, info = capture_from_source(col, empty_scene)
    assert cap.frames == 1 and info.times.tolist() == [5.0]
    np.testing.assert_allclose(cap.points[0], [[0, 0, 1], [1, 0, 1], [2, 0, 1]])


def test_labeled_empties_read_back_with_exact_labels_and_confidence():
    scene = open_fixture("05_rigless")  # "Static" already holds empties named by the labels
    cap = labeled_take(5)
    conf = np.random.default_rng(1).uniform(0.1, 1.0, size=(cap.frames, cap.columns)).astype(np.float32)
    times = make_fixtures.sample_times(100.0)
    col = scene_write.write_labeled_empties(scene, cap, conf, times, "Labeled")
    assert any(ob.name != ob["mocap_label"] for ob in col.objects), "names should have clashed"
    back, info = capture_from_source(col, scene)
    order = [back.labels.index(label) for label in cap.labels]
    seen = cap.present()
    np.testing.assert_allclose(back.confidence[:, order][seen], conf[seen], atol=1e-6)
    assert (back.confidence[:, order][~seen] == 0).all()

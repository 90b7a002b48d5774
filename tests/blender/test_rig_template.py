"""Rig templates: model_from_rig recovers rest positions and hierarchy; rigs
from markers get one bone per segment with joints between the clusters;
marker templates round-trip through model_from_rig."""

import bpy
import numpy as np
import pytest

from fixture_scenes import animation_snapshot, make_fixtures, open_fixture
from mocap_labeler import rig_template
from mocap_labeler.mocaplabel import bone_layout, markerset_from_dict
from mocap_labeler.scene_sources import capture_from_source, find_source


def test_model_from_rig_recovers_rest_positions_and_hierarchy():
    scene = open_fixture("04_rig_with_markers")
    rig = scene.objects["Rig"]
    model = rig_template.model_from_rig(rig)
    ms = model.marker_set
    assert sorted(ms.marker_names) == sorted(make_fixtures.marker_names())
    assert sorted(ms.segment_names) == sorted(make_fixtures.segment_names())
    for seg, parent in zip(ms.segment_names, ms.segment_parents):
        expected = make_fixtures.segment_parent(seg)
        assert (ms.segment_names[parent] if parent >= 0 else None) == expected
    for m, name in enumerate(ms.marker_names):
        seg, rest = make_fixtures.marker_segment(name), make_fixtures.rest()[make_fixtures.marker_names().index(name)]
        assert ms.segment_names[ms.marker_segments[m]] == seg
        np.testing.assert_allclose(model.rest[m], rest, atol=1e-5)
        # Blender's own evaluation puts the empty there too
        np.testing.assert_allclose(scene.objects[name].matrix_world.translation, rest, atol=1e-5)


def test_model_from_rig_ignores_the_current_pose():
    scene = open_fixture("04_rig_with_markers")
    rig = scene.objects["Rig"]
    rest = rig_template.model_from_rig(rig).rest.copy()
    rig.pose.bones["thigh_r"].rotation_euler = (0.7, 0.0, 0.2)
    rig.pose.bones["pelvis"].location = (0.0, 0.3, 0.0)
    bpy.context.view_layer.update()
    np.testing.assert_allclose(rig_template.model_from_rig(rig).rest, rest, atol=1e-6)


def test_rig_without_markers_is_refused():
    scene = open_fixture("04_rig_with_markers")
    bare = scene.objects["Rig"].copy()  # children stay with the original
    bare.data = scene.objects["Rig"].data.copy()
    scene.collection.objects.link(bare)
    with pytest.raises(ValueError, match="no marker empties parented to bones"):
        rig_template.model_from_rig(bare)
    with pytest.raises(ValueError, match="must be an armature"):
        rig_template.model_from_rig(scene.objects["RASI"])


def _rig_from_static(scene):
    markerset = markerset_from_dict(make_fixtures.markerset_dict())
    static = find_source(scene, "Static")
    return rig_template.create_rig_from_markers(scene, static, markerset, frame=1), markerset


def test_rig_from_markers_has_one_bone_per_segment_with_joints_between_clusters():
    scene = open_fixture("05_rigless")
    before = animation_snapshot()
    rig, markerset = _rig_from_static(scene)
    after = animation_snapshot()
    assert {k: after[k] for k in before} == before
    bones = rig.data.bones
    assert sorted(b.name for b in bones) == sorted(markerset.segment_names)
    rest = make_fixtures.rest()
    segs = markerset.segment_names
    centre = {s: rest[[i for i, m in enumerate(markerset.marker_segments) if segs[m] == s]].mean(axis=0)
              for s in segs}
    for seg, parent in zip(segs, markerset.segment_parents):
        bone = bones[seg]
        if parent < 0:
            assert bone.parent is None
            continue
        assert bone.parent.name == segs[parent]
        head = np.array(bone.head_local)
        gap = np.linalg.norm(centre[seg] - centre[segs[parent]])
        # between the clusters: nearer to each centre than the centres are to each other
        assert np.linalg.norm(head - centre[seg]) < gap and np.linalg.norm(head - centre[segs[parent]]) < gap, seg
        assert bone.length >= bone_layout.MIN_BONE_LENGTH
    # laid out as mocaplabel.bone_layout says (its rules are tested in tests/python)
    static, info = capture_from_source(find_source(scene, "Static"), scene)
    row = int(np.argmin(np.abs(info.times - 1)))
    sampled = np.array([static.points[row, static.column(m)] for m in markerset.marker_names])
    for seg, (head, tail) in zip(segs, bone_layout.bone_layout(markerset, sampled)):
        np.testing.assert_allclose(bones[seg].head_local, head, atol=1e-5)
        np.testing.assert_allclose(bones[seg].tail_local, tail, atol=1e-5)


def test_marker_template_round_trips_through_model_from_rig():
    scene = open_fixture("05_rigless")
    rig, markerset = _rig_from_static(scene)
    static, info = capture_from_source(find_source(scene, "Static"), scene)
    empties, _left_out = rig_template.create_marker_template(scene, find_source(scene, "Static"), rig, frame=1)
    assert len(empties) == len(make_fixtures.marker_names())
    assert all(ob.parent == rig and ob.parent_type == "BONE" for ob in empties)
    model = rig_template.model_from_rig(rig)
    row = int(np.argmin(np.abs(info.times - 1)))
    for m, name in enumerate(model.marker_set.marker_names):
        np.testing.assert_allclose(model.rest[m], static.points[row, static.column(name)], atol=1e-5)
    # the nearest bone is the marker's own segment for most markers of this figure
    own = sum(ob.parent_bone == make_fixtures.marker_segment(rig_template.marker_label(ob)) for ob in empties)
    assert own >= 0.6 * len(empties)

"""After a run: labeling again replaces the result in one undo step, the source comes from the
active object after an import, a poor run is marked, its doubtful stretches are listed and jumped
to, and corrections made on the result are held by the next run."""

import json

import bpy
import numpy as np
import pytest

from fixture_scenes import make_fixtures, open_fixture
from label_checks import location_keys, object_names
from mocap_labeler.rig_template import marker_label
from test_ops_label import set_up_label
from test_ops_modal import TIMER, HandDriven


def labeled_empties():
    return {marker_label(ob): ob for ob in bpy.context.scene.mocaplabel.result_collection.objects}


def position_at(ob, frame):
    """The labeled empty's keyed position at a scene frame, or None where it has no key there."""
    times, values = location_keys(ob)
    hit = np.flatnonzero(np.abs(times - frame) < 1e-6)
    return values[hit[0]] if hit.size else None


def source_point(scene, column, frame):
    from mocap_labeler import pipeline

    take = pipeline.take_from_source(scene, scene.mocaplabel.source())
    row = int(np.argmin(np.abs(take.times - frame)))
    return take.capture.points[row, take.capture.labels.index(column)]


def select_only(*obs):
    for ob in bpy.context.view_layer.objects:
        ob.select_set(False)
    for ob in obs:
        ob.select_set(True)
    bpy.context.view_layer.objects.active = obs[0]


def test_labeling_again_replaces_the_earlier_result_in_one_undo_step():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    first = sorted(object_names())
    collection_name = scene.mocaplabel.result_collection.name
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        bpy.ops.ed.undo_push(message="first run")
        assert bpy.ops.mocaplabel.label("EXEC_DEFAULT", True) == {"FINISHED"}
        assert sorted(object_names()) == first  # the same names: no ".001" copies
        assert bpy.context.scene.mocaplabel.result_collection.name == collection_name
        assert len([c for c in bpy.data.collections if c.name.startswith("Unlabeled labeled")]) == 1
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert sorted(object_names()) == first  # the undo step holds the whole replacement


def test_the_skeleton_lands_beside_the_markers():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    holder = bpy.data.collections.new("Session")
    scene.collection.children.link(holder)
    source = bpy.data.collections["Unlabeled"]
    scene.collection.children.unlink(source)
    holder.children.link(source)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    settings = scene.mocaplabel
    assert settings.result_collection.name in holder.children
    assert list(settings.result_armature.users_collection) == [holder]


def test_the_active_imported_armature_is_the_source(tmp_path):
    scene = open_fixture("02_c3d_armature")
    markerset = tmp_path / "set.json"
    markerset.write_text(json.dumps(make_fixtures.markerset_dict()))
    settings = scene.mocaplabel
    settings.template_kind = "FILE"
    settings.markerset_path = str(markerset)
    assert settings.source() is None
    armature = bpy.data.objects["C3D_Points"]
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    bpy.context.view_layer.objects.active = camera
    assert not bpy.ops.mocaplabel.label.poll()  # a camera holds no markers
    bpy.context.view_layer.objects.active = armature  # as io_anim_c3d leaves it after an import
    assert bpy.ops.mocaplabel.label.poll()
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    assert settings.source_kind == "OBJECT" and settings.source_object == armature
    assert len(settings.results) == len(make_fixtures.marker_names())


def test_a_poor_run_is_reported_as_a_warning_and_marked():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    # A template that is no body: every marker moved 15 cm at random on its bone.
    rng = np.random.default_rng(0)
    for ob in bpy.data.collections["Rig Markers"].objects:
        ob.location = ob.location + type(ob.location)(rng.normal(0.0, 0.15, 3).tolist())
    op = HandDriven(bpy.context)
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op.modal(bpy.context, TIMER) == {"FINISHED"}
    kind, message = op.reports[-1]
    # Whichever threshold it crosses (labeled share, fit error, confidence), it says so in both.
    warnings = scene.mocaplabel.result_warnings
    assert kind == {"WARNING"} and "Poor result" in message
    assert warnings and all(line in message for line in warnings.splitlines())


def test_a_good_run_is_reported_as_info():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    op = HandDriven(bpy.context)
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op.modal(bpy.context, TIMER) == {"FINISHED"}
    assert op.reports[-1][0] == {"INFO"} and scene.mocaplabel.result_warnings == ""


def test_jump_to_a_stretch_goes_to_its_frame_and_selects_its_markers():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    settings = scene.mocaplabel
    names = list(labeled_empties())[:2]
    stretch = settings.stretches.add()
    stretch.marker, stretch.frame_start, stretch.frame_end = names[0], 17, 25
    stretch.reasons, stretch.markers = "label change", ", ".join(names)
    assert bpy.ops.mocaplabel.jump_to_stretch(index=len(settings.stretches) - 1) == {"FINISHED"}
    assert scene.frame_current == 17
    assert sorted(marker_label(ob) for ob in bpy.context.selected_objects) == sorted(names)


def test_every_stored_stretch_lies_in_the_take():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    scene.mocaplabel.robust.rigid_fragments = False  # a weaker run: doubtful stretches to list
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    settings = scene.mocaplabel
    names = {item.name for item in settings.results}
    for s in settings.stretches:
        assert s.marker in names and scene.frame_start <= s.frame_start <= s.frame_end <= scene.frame_end + 1
    assert sum(item.doubtful for item in settings.results) == len(settings.stretches)


@pytest.fixture
def labeled():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    return scene


def a_frame_where_both_are_seen(scene, a, b):
    empties = labeled_empties()
    times_a, _ = location_keys(empties[a])
    times_b, _ = location_keys(empties[b])
    both = np.intersect1d(np.round(times_a, 6), np.round(times_b, 6))
    return float(both[len(both) // 3])


def test_assign_label_is_held_by_the_next_run_at_its_frame_and_along_its_point(labeled):
    scene = labeled
    settings = scene.mocaplabel
    a, b = list(labeled_empties())[:2]
    frame = a_frame_where_both_are_seen(scene, a, b)
    scene.frame_set(int(frame))
    frame = float(scene.frame_current)
    was = position_at(labeled_empties()[a], frame)
    select_only(labeled_empties()[a])
    assert bpy.ops.mocaplabel.assign_label(label=b) == {"FINISHED"}
    assert len(settings.corrections) == 1 and settings.corrections[0].label == b
    column = settings.corrections[0].column
    np.testing.assert_allclose(source_point(scene, column, frame), was, atol=1e-6)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}  # Relabel with Corrections
    assert "1 correction held" in settings.result_summary
    np.testing.assert_allclose(position_at(labeled_empties()[b], frame), was, atol=1e-6)
    # along the point's trajectory: the next frame's sample of that column is b's too
    later = frame + 1.0
    point = source_point(scene, column, later)
    if np.isfinite(point).all():
        np.testing.assert_allclose(position_at(labeled_empties()[b], later), point, atol=1e-6)
    # removed, the next run labels as before
    assert bpy.ops.mocaplabel.remove_correction(index=0) == {"FINISHED"}
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    np.testing.assert_allclose(position_at(labeled_empties()[a], frame), was, atol=1e-6)


def test_swap_labels_from_here_exchanges_two_markers(labeled):
    scene = labeled
    a, b = list(labeled_empties())[:2]
    frame = a_frame_where_both_are_seen(scene, a, b)
    scene.frame_set(int(frame))
    frame = float(scene.frame_current)
    pa, pb = position_at(labeled_empties()[a], frame), position_at(labeled_empties()[b], frame)
    select_only(labeled_empties()[a], labeled_empties()[b])
    assert bpy.ops.mocaplabel.swap_labels() == {"FINISHED"}
    assert len(scene.mocaplabel.corrections) == 2
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    np.testing.assert_allclose(position_at(labeled_empties()[a], frame), pb, atol=1e-6)
    np.testing.assert_allclose(position_at(labeled_empties()[b], frame), pa, atol=1e-6)


def test_unlabel_from_here_leaves_the_point_unlabeled(labeled):
    scene = labeled
    a = list(labeled_empties())[0]
    times, _ = location_keys(labeled_empties()[a])
    frame = float(times[len(times) // 2])
    scene.frame_set(int(frame))
    frame = float(scene.frame_current)
    assert position_at(labeled_empties()[a], frame) is not None
    select_only(labeled_empties()[a])
    assert bpy.ops.mocaplabel.unlabel() == {"FINISHED"}
    assert scene.mocaplabel.corrections[0].label == ""
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    assert position_at(labeled_empties()[a], frame) is None


def test_corrections_are_undoable():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    a = list(labeled_empties())[0]
    times, _ = location_keys(labeled_empties()[a])
    scene.frame_set(int(times[len(times) // 2]))
    select_only(labeled_empties()[a])
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen):
        bpy.ops.ed.undo_push(message="before correcting")
        assert bpy.ops.mocaplabel.unlabel("EXEC_DEFAULT", True) == {"FINISHED"}
        assert len(bpy.context.scene.mocaplabel.corrections) == 1
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert len(bpy.context.scene.mocaplabel.corrections) == 0


def test_a_correction_needs_a_result_and_a_selection(empty_scene):
    assert not bpy.ops.mocaplabel.unlabel.poll()
    assert not bpy.ops.mocaplabel.swap_labels.poll()

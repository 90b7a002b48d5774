"""The Label operator on the fixture scenes: labels right, keys where seen,
an animated armature, sources untouched, one undo step, readable errors."""

import bpy
import numpy as np
import pytest

from fixture_scenes import animation_snapshot, make_fixtures, open_fixture
from label_checks import labeled_share_right, location_keys, object_names


def truth_in_marker_order(seed):
    """The fixture's unlabeled take put back in marker order (NaN gaps kept)."""
    points, _names, order = make_fixtures.expected_unlabeled(seed)
    truth = np.full_like(points, np.nan)
    truth[:, order] = points
    return truth


def set_up_label(scene, source="Unlabeled", rig="Rig", method="robust"):
    settings = scene.mocaplabel
    settings.source_kind = "COLLECTION"
    settings.source_collection = bpy.data.collections[source]
    settings.template_kind = "RIG"
    settings.rig = bpy.data.objects[rig]
    settings.method = method
    return settings


@pytest.fixture(scope="module")
def labeled_rig_scene():
    """Fixture 04 labeled once with the rig (the run is shared by the checks below)."""
    scene = open_fixture("04_rig_with_markers")
    before = animation_snapshot()
    names_before = object_names()
    settings = set_up_label(scene)
    # The same run through the bpy-free pipeline, to compare the written scene with.
    from mocap_labeler import pipeline

    job = pipeline.LabelJob(pipeline.take_from_source(scene, settings.source()),
                            pipeline.template_model(rig=settings.rig))
    job.run()
    expected = job.result().markers_only()
    result = bpy.ops.mocaplabel.label()
    return {"scene": scene, "result": result, "before": before, "names_before": names_before,
            "expected": expected}


def test_label_writes_exactly_what_the_labeler_decided(labeled_rig_scene):
    assert labeled_rig_scene["result"] == {"FINISHED"}
    from mocap_labeler.rig_template import marker_label

    expected = labeled_rig_scene["expected"]
    times = make_fixtures.sample_times(100.0)
    empties = {marker_label(ob): ob for ob in bpy.context.scene.mocaplabel.result_collection.objects}
    for m, name in enumerate(expected.labels):
        seen = np.isfinite(expected.points[:, m]).all(axis=1)
        key_t, key_p = location_keys(empties[name])
        assert np.array_equal(key_t, times[seen]), name
        assert np.abs(key_p - expected.points[seen, m]).max(initial=0) < 1e-6, name


def test_labels_are_right_on_the_synthetic_take(labeled_rig_scene):
    settings = bpy.context.scene.mocaplabel
    truth = truth_in_marker_order(4)
    times = make_fixtures.sample_times(100.0)
    right, wrong = labeled_share_right(settings.result_collection, truth, make_fixtures.marker_names(), times)
    # A broken hand-over (labels shuffled, columns crossed, frames shifted) gets a
    # few percent right. The labeler itself is judged in its own tests and benchmarks.
    assert right > 0.85, f"only {right:.1%} of the samples labeled right"
    assert wrong < 0.15, f"{wrong:.1%} of the labeled keys are wrong"


def test_one_empty_per_marker_keyed_only_where_labeled(labeled_rig_scene):
    settings = bpy.context.scene.mocaplabel
    collection = settings.result_collection
    assert collection is not None and collection.name.startswith("Unlabeled labeled")
    from mocap_labeler.rig_template import marker_label

    labels = sorted(marker_label(ob) for ob in collection.objects)
    assert labels == sorted(make_fixtures.marker_names())
    frames = make_fixtures.FRAMES
    results = {r.name: r for r in settings.results}
    assert set(results) == set(make_fixtures.marker_names())
    for ob in collection.objects:
        key_t, _ = location_keys(ob)
        assert len(key_t) <= frames
        assert np.all(np.diff(key_t) > 0)
        # The panel's share is exactly the share of frames with a key.
        assert results[marker_label(ob)].labeled_share == pytest.approx(100.0 * len(key_t) / frames, abs=1e-3)
        assert 0.0 < results[marker_label(ob)].mean_confidence <= 1.0
    assert "markers over 160 frames" in settings.result_summary


def test_the_subject_measured_is_kept_with_the_result(labeled_rig_scene):
    """The fixture's rig is the subject's own: the take measures it at the rig's size."""
    import json

    from mocap_labeler import pipeline

    settings = bpy.context.scene.mocaplabel
    measured = json.loads(settings.result_collection[pipeline.PROP_SUBJECT])
    assert measured["scale"] == pytest.approx(1.0, abs=0.01)
    assert settings.result_subject.startswith(f"subject: {measured['scale']:.3f} x the template's size")
    assert json.loads(settings.result_segment_scales) == pytest.approx(measured["segment_scales"])


def test_armature_follows_the_markers(labeled_rig_scene):
    settings = bpy.context.scene.mocaplabel
    arm = settings.result_armature
    rig = bpy.data.objects["Rig"]
    assert arm is not None and arm.type == "ARMATURE" and arm != rig and arm.data != rig.data
    from mocap_labeler import compat

    curves = compat.animation_fcurves(arm)
    assert curves, "the new armature has no animation"
    bones_keyed = {fc.data_path.split('"')[1] for fc in curves if fc.data_path.startswith("pose.bones")}
    assert bones_keyed == {b.name for b in rig.data.bones}
    assert all(len(fc.keyframe_points) == make_fixtures.FRAMES for fc in curves)
    # At a frame in the walk, the pelvis bone sits where its markers say it does.
    scene = bpy.context.scene
    start = scene.frame_current
    scene.frame_set(80)
    try:
        head = np.array(arm.matrix_world @ arm.pose.bones["pelvis"].head)
    finally:
        scene.frame_set(start)  # the other checks compare the scene at its start frame
    names = make_fixtures.marker_names()
    pelvis = [i for i, n in enumerate(names) if make_fixtures.marker_segment(n) == "pelvis"]
    rest_head = np.array(rig.data.bones["pelvis"].head_local)
    # Where the pelvis markers' rigid motion from rest (Kabsch) takes the bone's head.
    rotation, shift = rigid_motion(make_fixtures.rest()[pelvis], make_fixtures.truth()[79, pelvis])
    assert np.linalg.norm(head - (rotation @ rest_head + shift)) < 0.02


def rigid_motion(a, b):
    """(R, t) with b ~ R a + t in the least-squares sense."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _s, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rotation, cb - rotation @ ca


def test_sources_and_rig_are_untouched(labeled_rig_scene):
    before = labeled_rig_scene["before"]
    after = animation_snapshot()
    for name, snap in before.items():
        assert after[name] == snap, f"{name} changed"
    added = set(object_names()) - set(labeled_rig_scene["names_before"])
    assert len(added) == len(make_fixtures.marker_names()) + 1


def test_label_is_one_undo_step():
    scene = open_fixture("04_rig_with_markers")
    before = object_names()
    snapshot = animation_snapshot()
    set_up_label(scene)
    window = bpy.context.window_manager.windows[0]
    # Background mode keeps an undo stack once a step is pushed; operators
    # called from Python push their own step only when asked (undo=True).
    with bpy.context.temp_override(window=window, screen=window.screen):
        bpy.ops.ed.undo_push(message="before labeling")
        assert bpy.ops.mocaplabel.label("EXEC_DEFAULT", True) == {"FINISHED"}
        assert len(object_names()) > len(before)
        assert bpy.ops.ed.undo() == {"FINISHED"}
    assert object_names() == before
    assert animation_snapshot() == snapshot
    assert len(bpy.context.scene.mocaplabel.results) == 0


def test_rig_without_markers_is_reported():
    scene = open_fixture("04_rig_with_markers")
    for ob in list(bpy.data.collections["Rig Markers"].objects):
        bpy.data.objects.remove(ob)
    before = object_names()
    set_up_label(scene)
    with pytest.raises(RuntimeError, match="(?i)the rig has no marker empties parented to bones"):
        bpy.ops.mocaplabel.label()
    assert object_names() == before


def test_empty_source_is_reported():
    scene = open_fixture("04_rig_with_markers")
    empty = bpy.data.collections.new("Nothing")
    scene.collection.children.link(empty)
    before = object_names()
    set_up_label(scene, source="Nothing")
    with pytest.raises(RuntimeError, match="(?i)holds no empties"):
        bpy.ops.mocaplabel.label()
    assert object_names() == before


def test_cancelled_run_writes_nothing():
    from mocap_labeler import ops_label
    from mocap_labeler.mocaplabel import Cancelled

    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    before = object_names()
    worker = ops_label._Worker(ops_label.prepare_job(bpy.context))
    worker.cancel = True  # as Esc does: the native loop stops at its next progress call
    worker.thread.start()
    worker.thread.join(timeout=60)
    assert isinstance(worker.error, Cancelled)
    assert worker.job.labeling is None
    assert object_names() == before


def test_worker_thread_reports_progress():
    from mocap_labeler import ops_label

    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    worker = ops_label._Worker(ops_label.prepare_job(bpy.context))
    worker.thread.start()
    worker.thread.join(timeout=60)
    assert worker.error is None
    assert worker.total > 0 and worker.done == worker.total
    assert worker.job.labeling.labels.shape[0] == make_fixtures.FRAMES


def _has_som():
    from mocap_labeler import properties

    return properties.native_defaults("som") is not None


@pytest.mark.skipif(not _has_som(), reason="this build has no SOM method")
def test_panel_parameters_reach_the_native_method():
    scene = open_fixture("04_rig_with_markers")
    settings = set_up_label(scene, method="som")
    settings.som.epsilon = 5.0
    assert settings.som.epsilon == pytest.approx(1.0)  # the panel holds the native range's closed bound
    settings.som.epsilon = 0.0  # outside (0, 1] at its open end: the native check must see the panel's value
    before = object_names()
    with pytest.raises(RuntimeError, match="epsilon"):
        bpy.ops.mocaplabel.label()
    assert object_names() == before
    settings.som.epsilon = type(settings.som).bl_rna.properties["epsilon"].default
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    assert len(settings.results) == len(make_fixtures.marker_names())

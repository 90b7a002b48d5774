"""Making a template from labeled markers: a rig from the markers, then the
markers parented to it, then labeling with the result."""

import json

import numpy as np

import bpy
import pytest

from fixture_scenes import make_fixtures, open_fixture
from label_checks import object_names


@pytest.fixture
def rigless(tmp_path):
    scene = open_fixture("05_rigless")
    markerset = tmp_path / "set.json"
    markerset.write_text(json.dumps(make_fixtures.markerset_dict()))
    settings = scene.mocaplabel
    settings.source_kind = "COLLECTION"
    settings.source_collection = bpy.data.collections["Static"]
    settings.markerset_path = str(markerset)
    scene.frame_set(1)
    return scene


def test_rig_from_markers_then_marker_template_then_label(rigless):
    settings = rigless.mocaplabel
    assert bpy.ops.mocaplabel.create_rig_from_markers() == {"FINISHED"}
    rig = settings.rig
    assert rig is not None and rig.type == "ARMATURE"
    assert sorted(b.name for b in rig.data.bones) == sorted(make_fixtures.segment_names())

    assert bpy.ops.mocaplabel.create_marker_template() == {"FINISHED"}
    from mocap_labeler import rig_template

    assert sorted(rig_template.marker_label(ob) for ob in rig_template.marker_empties(rig)) == \
        sorted(make_fixtures.marker_names())

    settings.source_collection = bpy.data.collections["Unlabeled"]
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    assert len(settings.results) == len(make_fixtures.marker_names())
    assert min(r.labeled_share for r in settings.results) > 50.0


def test_template_tools_need_their_inputs(rigless):
    settings = rigless.mocaplabel
    assert not bpy.ops.mocaplabel.create_marker_template.poll()  # no rig yet
    settings.markerset_path = ""
    assert not bpy.ops.mocaplabel.create_rig_from_markers.poll()


def test_rig_from_markers_names_markers_the_source_lacks(rigless, tmp_path):
    data = make_fixtures.markerset_dict()
    data["markers"]["EXTRA"] = "pelvis"
    path = tmp_path / "bigger.json"
    path.write_text(json.dumps(data))
    rigless.mocaplabel.markerset_path = str(path)
    before = object_names()
    with pytest.raises(RuntimeError, match="EXTRA"):
        bpy.ops.mocaplabel.create_rig_from_markers()
    assert object_names() == before


def smaller_set(tmp_path, drop=("LKNE", "RKNE")):
    """The fixture's marker set without two of the static's markers (a static trial carries more
    markers than the set labeled: calibration markers, a medial knee)."""
    data = make_fixtures.markerset_dict()
    dropped = [m for m in drop if m in data["markers"]]
    assert len(dropped) == 2, f"the fixture's set has no {drop}"
    for m in dropped:
        data["markers"].pop(m)
        data.get("rest_positions", {}).pop(m, None)
    path = tmp_path / "smaller.json"
    path.write_text(json.dumps(data))
    return path, dropped


def test_the_rig_route_uses_only_the_marker_sets_markers_and_labels_like_the_file_route(rigless, tmp_path):
    """Create Rig from Markers, then Create Marker Template, with a marker set smaller than the
    static: the template holds exactly the set's markers, says which it left out, and labels the
    take as well as the file route's model (the static and the set) does."""
    path, dropped = smaller_set(tmp_path)
    settings = rigless.mocaplabel
    settings.markerset_path = str(path)
    assert bpy.ops.mocaplabel.create_rig_from_markers() == {"FINISHED"}
    assert bpy.ops.mocaplabel.create_marker_template() == {"FINISHED"}
    from mocap_labeler import pipeline, rig_template
    from mocap_labeler.mocaplabel import load_markerset, model_from_capture
    from mocap_labeler.scene_sources import capture_from_source

    markerset = load_markerset(str(path))
    on_rig = sorted(rig_template.marker_label(ob) for ob in rig_template.marker_empties(settings.rig))
    assert on_rig == sorted(markerset.marker_names) and not set(dropped) & set(on_rig)

    static, _info = capture_from_source(bpy.data.collections["Static"], rigless)
    file_model = model_from_capture(markerset, static)
    settings.source_collection = bpy.data.collections["Unlabeled"]
    take = pipeline.take_from_source(rigless, settings.source())
    file_job = pipeline.LabelJob(take, file_model)
    file_job.run()
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    from label_checks import labeled_share_right

    truth = make_fixtures.truth()
    names = make_fixtures.marker_names()
    kept = [names.index(m) for m in markerset.marker_names]
    times = make_fixtures.sample_times(100.0)
    rig_right, rig_wrong = labeled_share_right(settings.result_collection, truth[:, kept],
                                               list(markerset.marker_names), times)
    file_labels = file_job.result().markers_only()
    seen = np.isfinite(truth[:, kept]).all(axis=2)
    file_right = float((np.abs(file_labels.points - truth[:, kept]).max(axis=2) < 1e-4)[seen].mean())
    # The same template either way: the same labels (the dropped markers' points are ghosts to both).
    assert abs(rig_right - file_right) < 0.005 and rig_right > 0.9, (rig_right, file_right)
    assert rig_wrong < 0.05


def test_the_marker_template_operator_names_what_it_left_out(rigless, tmp_path):
    path, dropped = smaller_set(tmp_path)
    settings = rigless.mocaplabel
    settings.markerset_path = str(path)
    assert bpy.ops.mocaplabel.create_rig_from_markers() == {"FINISHED"}
    from mocap_labeler import rig_template
    from mocap_labeler.mocaplabel import load_markerset

    empties, left_out = rig_template.create_marker_template(rigless, settings.source(), settings.rig, 1,
                                                            markerset=load_markerset(str(path)))
    assert sorted(left_out) == sorted(dropped) and len(empties) == len(make_fixtures.marker_names()) - 2
